"""The DeepMimic clips through the humanoid's forward kinematics (sim/mocap.py)."""

import json

import numpy as np
import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.config.human_body import MocapConfig, clip_names
from cobotgear_cli.errors import ConfigError, InputFileError
from cobotgear_cli.sim import mocap
from cobotgear_cli.sim.mocap import MocapMotion, clip_table, read_frames

# humanoid.urdf joint offsets times globalScaling 0.25: shoulder-elbow, elbow-wrist
UPPER_ARM_M = 1.099152 * 0.25
FOREARM_M = 1.035788 * 0.25
FLOOR_Z = -0.8


def _speeds(tab, i=0):
    return np.linalg.norm(np.diff(tab.points[:, i], axis=0), axis=1) / np.diff(tab.t)


def test_the_wheel_ships_the_clips_the_issue_names():
    names = clip_names()
    assert {"punch", "walk", "dance_a"} <= set(names) and len(names) >= 10


@pytest.mark.parametrize("clip", ["punch", "walk", "dance_b"])
def test_limb_lengths_are_the_urdf_ones_in_every_sample(clip):
    tab = clip_table(clip)
    pts = tab.points
    upper = np.linalg.norm(pts[:, 2] - pts[:, 1], axis=1)
    fore = np.linalg.norm(pts[:, 1] - pts[:, 0], axis=1)
    assert np.abs(upper - UPPER_ARM_M).max() < 1e-3
    assert np.abs(fore - FOREARM_M).max() < 1e-3
    # the fine grid is at 240 Hz and covers the clip (frames of 1/30 or 1/60 s)
    assert np.diff(tab.t).max() < 1.0 / 200 and tab.duration_s > 0.5


def _walk_is_upright(tab) -> bool:
    z = tab.points[:, :, 2]  # hand, elbow, shoulder, head, chest, pelvis
    return bool(np.all(z[:, 3] > z[:, 2]) and np.all(z[:, 2] > z[:, 0] + 0.2))


def test_walk_is_upright_and_a_wrong_quaternion_order_is_not(monkeypatch):
    tab = clip_table("walk")
    assert _walk_is_upright(tab)
    head = tab.points[:, 3, 2]
    assert 1.3 < head.mean() < 1.7  # the head centre of a ~1.6-1.7 m person above the floor
    # negative control: reading the quaternions as x y z w (not w x y z) breaks the pose
    monkeypatch.setattr(mocap, "_xyzw", lambda q: list(q))
    clip_table.cache_clear()
    try:
        assert not _walk_is_upright(clip_table("walk"))
    finally:
        monkeypatch.undo()
        clip_table.cache_clear()


def test_peak_hand_speeds_are_plausible_and_scale_with_speed_scale():
    walk, punch = clip_table("walk"), clip_table("punch")
    # walking at ~1 m/s with an arm swing: below 3 m/s; a punch: several m/s
    assert 1.0 < _speeds(walk).max() < 3.0
    assert 5.0 < _speeds(punch).max() < 12.0
    slow = MocapMotion(MocapConfig(clip="punch", speed_scale=0.5), FLOOR_Z)
    fast = MocapMotion(MocapConfig(clip="punch", speed_scale=2.0), FLOOR_Z)
    assert fast.peak_speed_mps == pytest.approx(4.0 * slow.peak_speed_mps)
    assert slow.peak_speed_mps >= 0.5 * _speeds(punch).max() - 1e-9


@pytest.mark.parametrize("facing_deg,side", [(-90.0, -1.0), (90.0, 1.0)])
def test_placement_puts_the_person_where_and_facing_as_asked(facing_deg, side):
    cfg = MocapConfig(clip="walk", placement={"position": (0.3, 1.6), "facing_deg": facing_deg})
    m = MocapMotion(cfg, FLOOR_Z)
    p0 = m.pose_at(0.0)
    assert np.linalg.norm(p0.pelvis[:2] - np.array([0.3, 1.6])) < 0.05
    assert 0.7 < p0.pelvis[2] - FLOOR_Z < 1.0  # hip height above the floor
    # facing -y (the robot) the right hand is at -x; facing +y it is at +x
    assert side * (p0.hand[0] - 0.3) > 0.1
    # and the walk goes forward: about 1 m/s along the facing direction
    ahead = m.pose_at(1.0).pelvis[:2] - p0.pelvis[:2]
    assert side * ahead[1] > 0.8


def test_looping_cyclic_clips_carry_on_and_others_play_back_and_forth():
    walk = MocapMotion(MocapConfig(clip="walk"), FLOOR_Z)
    d = walk.table.duration_s
    assert walk.table.cyclic
    jump = np.linalg.norm(walk.position_at(d + 1e-6) - walk.position_at(d - 1e-6))
    assert jump < 0.1  # the clip's own mismatch at the seam, not a return to the start
    start_gap = np.linalg.norm(walk.position_at(d + 1e-6) - walk.position_at(0.0))
    assert start_gap > 0.8  # negative control: without the carried shift it would be ~0
    punch = MocapMotion(MocapConfig(clip="punch"), FLOOR_Z)
    dp = punch.table.duration_s
    assert not punch.table.cyclic
    assert np.linalg.norm(punch.position_at(dp + 1e-6) - punch.position_at(dp - 1e-6)) < 0.01
    assert np.allclose(punch.position_at(dp + 0.5), punch.position_at(dp - 0.5), atol=1e-6)
    held = MocapMotion(MocapConfig(clip="punch", loop=False), FLOOR_Z)
    assert np.allclose(held.position_at(dp + 3.0), held.position_at(dp))
    late = MocapMotion(MocapConfig(clip="punch", loop=False, start_s=1.0), FLOOR_Z)
    assert np.allclose(late.position_at(0.0), held.position_at(1.0))


def test_unknown_clip_is_refused_listing_the_valid_ones():
    with pytest.raises(ConfigError) as e:
        load_config("triangle", ["human.motion=mocap", "human.mocap.clip=moonwalk"])
    msg = str(e.value)
    assert "moonwalk" in msg and "punch" in msg and "walk" in msg and "\n" not in msg


def test_a_malformed_clip_file_is_an_input_error(tmp_path, monkeypatch):
    frames, cyclic = read_frames("walk")  # the real file reads
    assert frames.shape[1] == 44 and cyclic
    bad = tmp_path / "humanoid3d_bad.txt"
    bad.write_text(json.dumps({"Loop": "none", "Frames": [[0.03, 0.0, 0.8]] * 3}))
    monkeypatch.setattr(mocap, "motions_dir", lambda: tmp_path)
    with pytest.raises(InputFileError, match="44 numbers"):
        read_frames("bad")


def test_the_left_arm_is_on_the_other_side():
    place = {"position": (0.0, 1.6), "facing_deg": -90.0}
    right = MocapMotion(MocapConfig(clip="walk", placement=place), FLOOR_Z).pose_at(0.0)
    left = MocapMotion(MocapConfig(clip="walk", arm="left", placement=place), FLOOR_Z).pose_at(0.0)
    assert right.shoulder[0] < -0.1 and left.shoulder[0] > 0.1  # facing -y: right is -x
    assert np.allclose(right.head, left.head)  # the same body


CYCLIC = [n for n in clip_names() if read_frames(n)[1]]


@pytest.mark.parametrize("clip", CYCLIC)
def test_a_cyclic_clip_crosses_its_wrap_without_a_jump(clip):
    """Every point's step across the wrap is no larger than its steps just before it (a
    240 Hz step: a jump there is a speed no person has)."""
    m = MocapMotion(MocapConfig(clip=clip), FLOOR_Z)
    d, dt = m.table.duration_s, 1.0 / 240.0
    before = max(
        float(np.linalg.norm(m.pose_at(d - k * dt).point(p) - m.pose_at(d - (k + 1) * dt).point(p)))
        for k in range(1, 12)
        for p in ("hand", "elbow", "head", "chest", "pelvis")
    )
    across = max(
        float(np.linalg.norm(m.pose_at(d + 1e-9).point(p) - m.pose_at(d - dt).point(p)))
        for p in ("hand", "elbow", "head", "chest", "pelvis")
    )
    assert across <= 2.0 * before + 1e-3


def test_the_files_do_not_close_their_cycles_and_close_cycle_does():
    """The negative control of the test above: the walk's raw last frame is not its first
    (its hand jumped 8.6 cm at every wrap), the eased one is."""
    frames, cyclic = read_frames("walk")
    assert cyclic
    joints = slice(8, None)
    assert np.abs(frames[-1, joints] - frames[0, joints]).max() > 0.2
    closed = mocap.close_cycle(frames, "right")
    for off in (4, mocap.CHEST_Q, mocap.NECK_Q, mocap.SHOULDER_Q["right"]):
        q, q0 = closed[-1, off : off + 4], frames[0, off : off + 4]
        assert min(np.abs(q - q0).max(), np.abs(q + q0).max()) < 1e-6  # the same rotation
    assert np.allclose(closed[: len(frames) // 2], frames[: len(frames) // 2])  # untouched


def test_negative_control_without_closing_the_walk_jumps_at_its_wrap(monkeypatch):
    monkeypatch.setattr(mocap, "close_cycle", lambda frames, arm, ease_s=0.25: frames)
    clip_table.cache_clear()
    try:
        m = MocapMotion(MocapConfig(clip="walk"), FLOOR_Z)
        d, dt = m.table.duration_s, 1.0 / 240.0
        across = np.linalg.norm(m.pose_at(d + 1e-9).hand - m.pose_at(d - dt).hand)
        before = np.linalg.norm(m.pose_at(d - dt).hand - m.pose_at(d - 2 * dt).hand)
        assert across > 0.05 and across > 5.0 * before  # 8.6 cm in one step: 20 m/s
    finally:
        clip_table.cache_clear()
