"""Recorded human motion: the DeepMimic clips in the pybullet wheel, through the real
humanoid's forward kinematics.

A clip (``pybullet_data/data/motions/humanoid3d_<name>.txt``) is JSON: ``"Loop"`` ("wrap"
for cyclic clips, "none") and ``"Frames"``, each frame = [duration s, root position (3),
root quaternion (w, x, y, z), then chest, neck, right hip (quaternions), right knee
(angle), right ankle, right shoulder (quaternions), right elbow (angle), left hip
(quaternion), left knee (angle), left ankle, left shoulder (quaternions), left elbow
(angle)] = 44 numbers, as the DeepMimic README documents it and pybullet's own
``pybullet_envs/deep_mimic/env/humanoid_pose_interpolator.py`` reads it. Its y axis is up.

The frames are put on ``pybullet_data/humanoid/humanoid.urdf`` at ``globalScaling`` 0.25
(as pybullet's ``humanoid_stable_pd.py`` loads it) in a private DIRECT client, with the
joint rotations slerped between frames onto a 240 Hz grid; the link frames give wrist
(our ``hand``), elbow and shoulder of one arm, the neck link's centre of mass (the head
sphere's centre, ``head``), and the chest and root links' centres of mass (the torso's
ends). The table is computed once per clip and arm in a process.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from cobotgear_cli.config.human_body import MocapConfig, motions_dir
from cobotgear_cli.errors import InputFileError
from cobotgear_cli.sim.bullet import pb
from cobotgear_cli.sim.human import MotionDefaults
from cobotgear_cli.sim.pose import POSE_POINTS, HumanPose

#: humanoid.urdf joint indices (URDF_MAINTAIN_LINK_ORDER), as in humanoid_stable_pd.py.
CHEST, NECK, ROOT = 1, 2, 0
ARM_LINKS = {"right": (6, 7, 8), "left": (12, 13, 14)}  # shoulder, elbow, wrist
#: offsets of the spherical joints' quaternions (w first) and the elbows' angles in a frame
CHEST_Q, NECK_Q = 8, 12
SHOULDER_Q = {"right": 25, "left": 39}
ELBOW_A = {"right": 29, "left": 43}
FRAME_LEN = 44
SCALE = 0.25
GRID_HZ = 240.0

#: clip frame (y up, x forward, z right) -> z up (x forward, y left)
_Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


@dataclass(frozen=True)
class ClipTable:
    """A clip's points on a fine time grid, in its own z-up frame (m, s).

    ``points[k, i]`` is point ``POSE_POINTS[i]`` at ``t[k]``; ``cyclic`` is the file's
    ``"Loop": "wrap"``; ``root0`` and ``heading0_rad`` are the root's floor point and
    heading at the first frame; ``cycle_shift`` the root's horizontal displacement over
    the clip (a cyclic clip's next cycle starts shifted by it; ``close_cycle`` makes its
    last frame the first one shifted)."""

    name: str
    t: np.ndarray
    points: np.ndarray
    cyclic: bool
    root0: np.ndarray
    heading0_rad: float
    cycle_shift: np.ndarray

    @property
    def duration_s(self) -> float:
        return float(self.t[-1])


def _xyzw(wxyz: list[float]) -> list[float]:
    return [wxyz[1], wxyz[2], wxyz[3], wxyz[0]]


def read_frames(name: str) -> tuple[np.ndarray, bool]:
    """The frames (n x 44) and the loop flag of clip ``name``; InputFileError if malformed."""
    path = motions_dir() / f"humanoid3d_{name}.txt"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        frames = np.array(data["Frames"], dtype=float)
    except (OSError, ValueError, KeyError) as exc:
        raise InputFileError(f"{path}: not a DeepMimic clip ({exc})") from None
    if frames.ndim != 2 or frames.shape[1] != FRAME_LEN or len(frames) < 2:
        raise InputFileError(f"{path}: expected frames of {FRAME_LEN} numbers")
    if not np.all(np.isfinite(frames)) or np.any(frames[:-1, 0] <= 0.0):
        raise InputFileError(f"{path}: non-finite values or non-positive frame durations")
    return frames, data.get("Loop") == "wrap"


@lru_cache(maxsize=8)
def clip_table(name: str, arm: str = "right") -> ClipTable:
    """Forward kinematics of clip ``name`` for ``arm`` (cached per process)."""
    frames, cyclic = read_frames(name)
    import pybullet_data

    c = pb.connect(pb.DIRECT)
    try:
        with _quiet_c_output():  # the URDF's spherical joints have no axis: one warning each
            body = pb.loadURDF(
                f"{pybullet_data.getDataPath()}/humanoid/humanoid.urdf",
                globalScaling=SCALE,
                useFixedBase=True,
                flags=pb.URDF_MAINTAIN_LINK_ORDER,
                physicsClientId=c,
            )
        ts, pts = _sample(c, body, close_cycle(frames, arm) if cyclic else frames, arm)
    finally:
        pb.disconnect(c)
    root0 = _Y_UP_TO_Z_UP @ frames[0, 1:4]
    shift = _Y_UP_TO_Z_UP @ (frames[-1, 1:4] - frames[0, 1:4])
    return ClipTable(
        name,
        ts,
        pts,
        cyclic,
        np.array([root0[0], root0[1], 0.0]),
        _heading(frames[0]),
        np.array([shift[0], shift[1], 0.0]),
    )


#: how long before its end a cyclic clip eases into its first frame's pose (s)
CLOSE_S = 0.25


def close_cycle(frames: np.ndarray, arm: str, ease_s: float = CLOSE_S) -> np.ndarray:
    """The frames of a cyclic clip whose last ``ease_s`` ease into the first frame's pose:
    the chest, neck and arm joints and the root's orientation slerp to the first frame's,
    the root's height lerps to it (smoothstep weight), so that the last frame is the first
    one shifted by the clip's root displacement and cycle n + 1 starts where cycle n ends.
    The DeepMimic files do not close: the walk's last frame differs from its first by 0.24
    in a quaternion component and its hand by 8.6 cm from the root (a jump of 20 m/s at
    every wrap in a 240 Hz step), the spinkick's by 0.84 and 35 cm. The root's heading is
    eased back too, so that a walk stays on its line (its heading differs by 6.9 deg at
    the last frame, a phase of the gait rather than a turn)."""
    out = frames.copy()
    t = np.concatenate([[0.0], np.cumsum(frames[:-1, 0])])
    d = float(t[-1])
    first = frames[0]
    quats = [4, CHEST_Q, NECK_Q, SHOULDER_Q[arm]]  # root, chest, neck, shoulder (w first)
    for k in range(len(frames)):
        x = min((t[k] - (d - ease_s)) / ease_s, 1.0)
        if x <= 0.0:
            continue
        w = x * x * (3.0 - 2.0 * x)
        f = out[k]
        for off in quats:
            q = pb.getQuaternionSlerp(
                _xyzw(list(f[off : off + 4])), _xyzw(list(first[off : off + 4])), w
            )
            f[off : off + 4] = [q[3], q[0], q[1], q[2]]
        f[ELBOW_A[arm]] += w * (first[ELBOW_A[arm]] - f[ELBOW_A[arm]])
        f[2] += w * (first[2] - f[2])  # the root's height (y up)
    return out


def _heading(frame: np.ndarray) -> float:
    """The root's heading (rad, about z up) in a frame: its forward (x) axis, z-up."""
    rot = np.array(pb.getMatrixFromQuaternion(_xyzw(list(frame[4:8])))).reshape(3, 3)
    fwd = _Y_UP_TO_Z_UP @ rot[:, 0]
    return math.atan2(fwd[1], fwd[0])


@contextlib.contextmanager
def _quiet_c_output():  # type: ignore[no-untyped-def]
    """Silence the C library's stdout and stderr (file descriptors 1 and 2) for the block."""
    import sys

    sys.stdout.flush()
    sys.stderr.flush()
    try:
        saved = [os.dup(1), os.dup(2)]
    except OSError:
        yield
        return
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            os.dup2(null.fileno(), 2)
            yield
    finally:
        for fd, copy in zip((1, 2), saved, strict=True):
            os.dup2(copy, fd)
            os.close(copy)


def _sample(c: int, body: int, frames: np.ndarray, arm: str) -> tuple[np.ndarray, np.ndarray]:
    shoulder_l, elbow_l, wrist_l = ARM_LINKS[arm]
    sq, ea = SHOULDER_Q[arm], ELBOW_A[arm]
    times: list[float] = []
    rows: list[np.ndarray] = []
    t0 = 0.0
    for k in range(len(frames) - 1):
        a, b = frames[k], frames[k + 1]
        n = max(1, math.ceil(a[0] * GRID_HZ - 1e-9))
        last = k == len(frames) - 2
        for j in range(n + 1 if last else n):
            f = j / n
            pos = a[1:4] + f * (b[1:4] - a[1:4])
            orn = pb.getQuaternionSlerp(_xyzw(list(a[4:8])), _xyzw(list(b[4:8])), f)
            pb.resetBasePositionAndOrientation(body, pos.tolist(), orn, physicsClientId=c)
            for joint, off in ((CHEST, CHEST_Q), (NECK, NECK_Q), (shoulder_l, sq)):
                q = pb.getQuaternionSlerp(
                    _xyzw(list(a[off : off + 4])), _xyzw(list(b[off : off + 4])), f
                )
                pb.resetJointStateMultiDof(body, joint, q, physicsClientId=c)
            angle = a[ea] + f * (b[ea] - a[ea])
            pb.resetJointStateMultiDof(body, elbow_l, [float(angle)], physicsClientId=c)
            st = pb.getLinkStates(
                body,
                [wrist_l, elbow_l, shoulder_l, NECK, CHEST, ROOT],
                computeForwardKinematics=True,
                physicsClientId=c,
            )
            frame_origin = [st[i][4] for i in range(3)]  # joint positions
            com = [st[i][0] for i in range(3, 6)]  # link centres of mass
            rows.append(np.array(frame_origin + com) @ _Y_UP_TO_Z_UP.T)
            times.append(t0 + f * a[0])
        t0 += a[0]
    return np.array(times), np.array(rows)


def _rz(angle_rad: float) -> np.ndarray:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class MocapMotion(MotionDefaults):
    """A clip placed in the base frame: the person's root floor point at the first frame
    at ``placement.position``, facing ``placement.facing_deg``; the clip's floor at
    ``floor_z_m`` (base frame). Clip time = ``start_s + speed_scale * t``. Its peak speed
    and forearm length are the clip's own."""

    def __init__(self, cfg: MocapConfig, floor_z_m: float):
        self.cfg = cfg
        self.table = clip_table(cfg.clip, cfg.arm)
        tab = self.table
        self._rot = _rz(math.radians(cfg.placement.facing_deg) - tab.heading0_rad)
        self._origin = np.array([*cfg.placement.position, floor_z_m])
        self._memo_t, self._memo = math.nan, np.zeros((len(POSE_POINTS), 3))
        lengths = np.linalg.norm(tab.points[:, 1] - tab.points[:, 0], axis=1)
        self.forearm_length_m = float(np.median(lengths))
        self.peak_speed_mps = cfg.speed_scale * max(
            float(
                np.max(np.linalg.norm(np.diff(tab.points[:, i], axis=0), axis=1) / np.diff(tab.t))
            )
            for i in range(len(POSE_POINTS))
        )

    def _clip_time(self, t_s: float) -> tuple[float, int]:
        """(time in [0, duration], cycles completed) for simulation time ``t_s``."""
        d = self.table.duration_s
        tc = self.cfg.start_s + self.cfg.speed_scale * t_s
        if not self.cfg.loop:
            return min(max(tc, 0.0), d), 0
        if self.table.cyclic:
            n = math.floor(tc / d)
            return tc - n * d, n
        tau = tc % (2.0 * d)  # back and forth: continuous
        return (tau if tau <= d else 2.0 * d - tau), 0

    def _points(self, t_s: float) -> np.ndarray:
        if t_s == self._memo_t:
            return self._memo
        tau, n = self._clip_time(t_s)
        tab = self.table
        k = min(int(np.searchsorted(tab.t, tau, side="right")) - 1, len(tab.t) - 2)
        k = max(k, 0)
        f = (tau - tab.t[k]) / (tab.t[k + 1] - tab.t[k])
        p = tab.points[k] + f * (tab.points[k + 1] - tab.points[k])
        p = p - tab.root0 + n * tab.cycle_shift
        self._memo_t, self._memo = t_s, p @ self._rot.T + self._origin
        return self._memo

    def pose_at(self, t_s: float) -> HumanPose:
        return HumanPose(*self._points(t_s))

    def position_at(self, t_s: float) -> np.ndarray:
        return self._points(t_s)[0]

    def elbow_at(self, t_s: float) -> np.ndarray:
        return self._points(t_s)[1]
