"""Tracked points (sim/points.py): a tracker each, trace columns, the controller state,
refusals; and a recorded-motion run end to end."""

import numpy as np
import pytest
from typer.testing import CliRunner

from cobotgear_cli.cli import app
from cobotgear_cli.config import load_config
from cobotgear_cli.controller.state import HandEstimate
from cobotgear_cli.errors import ConfigError
from cobotgear_cli.robot.model import JOINT_NAMES
from cobotgear_cli.sim.human import StaticHand
from cobotgear_cli.sim.loop import simulate
from cobotgear_cli.sim.outcome import RunSpec
from cobotgear_cli.sim.points import TrackedPoints
from cobotgear_cli.sim.setup import body_offsets, run_tracker
from cobotgear_cli.sim.trace import trace_columns

TRACE_COLUMNS = trace_columns(len(JOINT_NAMES))

ALL = '["hand","elbow","shoulder","head"]'


def _run(sets, seed=0):
    cfg = load_config("triangle", ["task.laps=1", "task.timeout_s=3.0", *sets])
    return simulate(RunSpec("t", "triangle", cfg.human.scenarios()[0], cfg, seed))


def test_default_trace_has_only_todays_columns():
    out = _run([])
    assert list(out.trace.columns) == TRACE_COLUMNS


def test_every_tracked_point_gets_truth_and_measurement_columns():
    out = _run(["human.body=whole_arm", f"human.tracked_points={ALL}", "tracker.model=ideal"])
    tr = out.trace
    assert list(tr.columns[: len(TRACE_COLUMNS)]) == TRACE_COLUMNS
    for p in ("elbow", "shoulder", "head"):
        for c in ("x", "y", "z"):
            assert f"{p}_{c}" in tr and f"{p}_meas_{c}" in tr
    assert "hand_meas_x" in tr and "hand_x_1" not in tr  # the hand's columns as today
    cfg = load_config("triangle")
    elbow = tr[["elbow_x", "elbow_y", "elbow_z"]].to_numpy()
    hand = tr[["hand_x", "hand_y", "hand_z"]].to_numpy()
    assert np.allclose(elbow - hand, cfg.human.elbow_offset)
    shoulder = tr[["shoulder_x", "shoulder_y", "shoulder_z"]].to_numpy()
    assert np.allclose(shoulder - elbow, cfg.human.whole_arm.shoulder_offset)
    # the ideal tracker reports the truth at the control ticks (every 0.1 s)
    ticks = tr[np.isclose((tr["t"] * 10) % 1, 0) | np.isclose((tr["t"] * 10) % 1, 1)]
    meas = ticks[["head_meas_x", "head_meas_y", "head_meas_z"]].to_numpy()
    assert np.allclose(meas, ticks[["head_x", "head_y", "head_z"]].to_numpy())


def test_each_point_has_its_own_tracker_and_noise():
    cfg = load_config("triangle", ["human.body=whole_arm", f"human.tracked_points={ALL}"])
    assert cfg.tracker.model == "htc_vive"
    motion = StaticHand((0.0, 1.2, 0.5), cfg.human.elbow_offset, body_offsets(cfg.human))
    points = TrackedPoints(cfg.human.tracked_points, motion, lambda: run_tracker(cfg), 7)
    hand_est = HandEstimate(np.zeros(3), 0.0)
    out = points.measure(1.0, hand_est)
    assert [p.name for p in out] == ["hand", "elbow", "shoulder", "head"]
    assert out[0].position_in_base is hand_est.position_in_base  # the run's own, passed on
    pose = motion.pose_at(1.0)
    errs = [p.position_in_base - pose.point(p.name) for p in out[1:]]
    for e in errs:
        assert 0.0 < np.linalg.norm(e) < 0.02  # jitter of mm, not the truth, not far off
    assert not np.allclose(errs[0], errs[1])  # independent noise per point


def test_controller_state_carries_the_tracked_points(monkeypatch):
    seen = []
    from cobotgear_cli.controller.cobotgear import CobotGearController

    real = CobotGearController.step

    def spy(self, state):
        seen.append(tuple(p.name for p in state.human_points))
        hand = state.tracked_point("hand")
        assert hand is not None and hand.position_in_base is state.hand.position_in_base
        return real(self, state)

    monkeypatch.setattr(CobotGearController, "step", spy)
    _run(["human.body=whole_arm", 'human.tracked_points=["hand","head"]', "task.timeout_s=0.5"])
    assert seen and set(seen) == {("hand", "head")}


@pytest.mark.parametrize(
    "sets,needle",
    [
        (['human.tracked_points=["hand","shoulder"]'], "valid: hand, elbow"),
        (['human.tracked_points=["hand","head"]'], "'head' has no body"),
        (["human.forearm=false", 'human.tracked_points=["hand","elbow"]'], "valid: hand)"),
        (
            ["human.body=whole_arm", 'human.tracked_points=["hand","knee"]'],
            "valid: hand, elbow, shoulder, head",
        ),
        (["human.body=whole_arm", 'human.tracked_points=["elbow"]'], "must include 'hand'"),
        (['human.tracked_points=["hand","hand"]'], "twice"),
        (["human.body=whole_leg"], "human.body"),
    ],
)
def test_bad_tracked_points_are_refused(sets, needle):
    with pytest.raises(ConfigError, match=None) as e:
        load_config("triangle", sets)
    assert needle in str(e.value) and "\n" not in str(e.value)


def test_whole_arm_points_are_accepted():
    cfg = load_config("triangle", ["human.body=whole_arm", f"human.tracked_points={ALL}"])
    assert cfg.human.tracked_points == ("hand", "elbow", "shoulder", "head")


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--set", "human.motion=mocap", "--set", "human.mocap.clip=moonwalk"], "punch"),
        (["--set", 'human.tracked_points=["hand","shoulder"]'], "valid: hand, elbow"),
    ],
)
def test_cli_refuses_with_exit_2_and_one_line(tmp_path, args, needle):
    out = tmp_path / "out"
    r = CliRunner().invoke(app, ["run", "triangle", "--out", str(out), *args])
    assert r.exit_code == 2 and needle in r.output
    assert len([ln for ln in r.output.strip().splitlines() if ln.strip()]) == 1
    assert not out.exists()


def test_a_mocap_run_end_to_end():
    out = _run(
        [
            "human.motion=mocap",
            "human.body=whole_arm",
            "human.mocap.clip=walk",
            "human.mocap.placement.position=[-1.5,1.4]",
            "human.mocap.placement.facing_deg=0",  # walks past in front of the robot, +x
            'human.tracked_points=["hand","head"]',
            "tracker.model=ideal",
        ]
    )
    tr = out.trace
    assert tr["t"].iloc[-1] == pytest.approx(3.0)
    head = tr[["head_x", "head_y", "head_z"]].to_numpy()
    assert head[-1, 0] - head[0, 0] > 2.5  # ~1 m/s for 3 s along +x
    assert np.all(np.abs(head[:, 1] - 1.4) < 0.2)
    assert np.all((head[:, 2] > 0.4) & (head[:, 2] < 0.9))  # 1.2-1.7 m above the floor
    hand = tr[["hand_x", "hand_y", "hand_z"]].to_numpy()
    v = np.linalg.norm(np.diff(hand, axis=0), axis=1) / np.diff(tr["t"].to_numpy())
    assert 0.5 < v.max() < 3.0
    assert (tr["clearance"] > 0).all() and out.contacts.events == 0


def test_untracked_whole_arm_bodies_count_in_contacts():
    # a person walking through the triangle's plane, only the hand tracked, no avoidance:
    # the head meets the robot; the paper's hand and forearm alone never come near it
    sets = [
        "controller.kind=none",
        "human.motion=mocap",
        "human.mocap.clip=walk",
        "human.mocap.placement.position=[-1.5,0.85]",
        "human.mocap.placement.facing_deg=0",
        "tracker.model=ideal",
        "task.timeout_s=4.0",
    ]
    whole = _run([*sets, "human.body=whole_arm"])
    assert whole.contacts.events >= 1 and whole.trace["clearance"].min() < 0.0
    paper = _run([*sets, "human.body=hand_forearm"])
    assert paper.contacts.events == 0 and paper.trace["clearance"].min() > 0.1
