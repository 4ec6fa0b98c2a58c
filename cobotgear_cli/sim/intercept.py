"""The robot's nominal path and reaches planned against it (interception, handover).

Without the human the task's timing is deterministic: the unobstructed run of ``none``
(``study/nominal.py`` simulates it once per process) gives where the TCP and the links
are at every time. :class:`NominalPath` holds those points on the trace's time grid
(base frame, m); :func:`plan_reach` plans a minimum-jerk reach from the rest position
that arrives at a robot point's nominal position at a chosen time, no faster than the
human's peak speed allows (peak 1.875 D / T, Flash & Hogan 1985).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from cobotgear_cli.robot.base import joint_columns_in

#: Robot points a reach can aim at: the TCP, the wrist (wrist 2 joint's origin) and the
#: middle of the forearm link (elbow joint to wrist 1 joint), from the URDF's frames.
ROBOT_POINTS = ("tcp", "wrist", "forearm")

#: Minimum-jerk peak speed = PEAK_FACTOR * distance / duration.
PEAK_FACTOR = 1.875


@dataclass(frozen=True)
class NominalPath:
    """Robot points of the unobstructed run at times ``t_s`` (s); ``points[name]`` is an
    (n, 3) array, base frame, m; ``end_s`` is the nominal task time."""

    t_s: np.ndarray
    points: dict[str, np.ndarray]
    end_s: float

    def at(self, point: str, t_s: float) -> np.ndarray:
        """Where ``point`` is at ``t_s`` (linear interpolation, held beyond the ends)."""
        if point not in self.points:
            raise KeyError(f"no robot point {point!r} (valid: {', '.join(self.points)})")
        p = self.points[point]
        return np.array([np.interp(t_s, self.t_s, p[:, k]) for k in range(3)])


def path_from_trace(trace: pd.DataFrame, frame_position, end_s: float) -> NominalPath:  # type: ignore[no-untyped-def]
    """The nominal path from a run's trace (``tcp_*`` and ``q1..qN``) and a function
    ``frame_position(q, frame) -> base-frame point`` (the pinocchio model's)."""
    qs = trace[joint_columns_in(trace.columns, "q")].to_numpy()
    wrist = np.array([frame_position(q, "wrist_2_link") for q in qs])
    elbow = np.array([frame_position(q, "forearm_link") for q in qs])
    wrist1 = np.array([frame_position(q, "wrist_1_link") for q in qs])
    points = {
        "tcp": trace[["tcp_x", "tcp_y", "tcp_z"]].to_numpy(),
        "wrist": wrist,
        "forearm": 0.5 * (elbow + wrist1),
    }
    return NominalPath(trace["t"].to_numpy(dtype=float), points, float(end_s))


def min_duration_s(rest: np.ndarray, target: np.ndarray, max_speed_mps: float) -> float:
    """The shortest minimum-jerk reach from ``rest`` to ``target`` within the speed."""
    return PEAK_FACTOR * float(np.linalg.norm(target - rest)) / max_speed_mps


def _up(x: float, digits: int = 3) -> float:
    """``x`` rounded up to ``digits`` decimals."""
    f = 10.0**digits
    return math.ceil(x * f - 1e-6) / f


@dataclass(frozen=True, slots=True)
class PlannedReach:
    """A reach as ``[[human.reaches]]`` takes it, and the time the hand arrives (s)."""

    start_s: float
    target: tuple[float, float, float]
    duration_s: float
    dwell_s: float

    @property
    def arrive_s(self) -> float:
        return self.start_s + self.duration_s

    @property
    def end_s(self) -> float:
        """When the hand is back at rest."""
        return self.start_s + 2.0 * self.duration_s + self.dwell_s

    def as_override(self) -> dict[str, object]:
        return {
            "start_s": self.start_s,
            "target": list(self.target),
            "duration_s": self.duration_s,
            "dwell_s": self.dwell_s,
        }


def plan_reach(
    path: NominalPath,
    point: str,
    rest: np.ndarray,
    not_before_s: float,
    arrive_s: float,
    duration_s: float,
    dwell_s: float,
    max_speed_mps: float,
    offset: np.ndarray | None = None,
) -> PlannedReach:
    """A reach that starts no earlier than ``not_before_s`` and arrives at ``point``'s
    nominal position (plus ``offset``) at its arrival time, lasting ``duration_s`` or,
    when that would exceed ``max_speed_mps``, as long as the speed needs. The arrival
    is ``arrive_s`` unless the reach would then start too early; it is then moved
    later until the reach fits. Times are rounded to ms, the target to 0.1 mm."""
    off = np.zeros(3) if offset is None else offset
    ta = max(arrive_s, not_before_s + duration_s)
    for _ in range(100):
        target = np.round(path.at(point, ta) + off, 4)
        dur = _up(max(duration_s, min_duration_s(rest, target, max_speed_mps)))
        if ta - dur >= not_before_s - 1e-9:
            start = round(ta - dur, 3)
            if start < not_before_s:
                start = _up(not_before_s)
            target = np.round(path.at(point, start + dur) + off, 4)
            dur = _up(max(dur, min_duration_s(rest, target, max_speed_mps)))
            return PlannedReach(start, tuple(float(v) for v in target), dur, round(dwell_s, 3))  # type: ignore[arg-type]
        ta = not_before_s + dur
    raise ValueError(f"no reach to {point} fits after {not_before_s:g} s")  # pragma: no cover
