"""The controllers of issue 9 end to end: a few seconds of point-to-point with a hand."""

import numpy as np
import pytest

from cobotgear_cli.analysis.metrics import summarize
from cobotgear_cli.config import load_config
from cobotgear_cli.controller import ControllerParams
from cobotgear_cli.controller.registry import make_controller
from cobotgear_cli.robot.model import UR10Model
from cobotgear_cli.sim.control_state import wants_point_jacobians
from cobotgear_cli.sim.loop import simulate
from cobotgear_cli.sim.outcome import RunSpec


def run(kind: str, placement: str):
    cfg = load_config("point-to-point", [f'controller.kind="{kind}"'])
    scenario = next(s for s in cfg.human.scenarios() if s.name == placement)
    out = simulate(RunSpec("t", "point-to-point", scenario, cfg, 0))
    return out, cfg


@pytest.mark.parametrize("placement", ["in_path", "beside_path"])
def test_cobotgear_arm_passes_the_hand_without_contact(placement):
    out, _ = run("cobotgear-arm", placement)
    assert out.progress.reached_goal and out.contacts.events == 0
    assert out.trace["clearance"].min() > 0.1  # it keeps the links 10 cm from the hand
    assert out.progress.duration_s < 8.0
    if placement == "in_path":  # negative control: the TCP-only law comes closer (0.09 m)
        paper, _ = run("cobotgear", placement)
        assert paper.trace["clearance"].min() < out.trace["clearance"].min() - 0.02


def test_ssm_stops_short_of_a_resting_hand_and_passes_one_beside_the_path():
    blocked, cfg = run("ssm", "in_path")
    p = cfg.controller
    # the hand rests (v_h = 0): S_p = C + Z_d + Z_r = 0.03 m of separation, then it stops
    s_p = p.ssm.intrusion_m + p.ssm.human_uncertainty_m + p.ssm.robot_uncertainty_m
    sep = np.linalg.norm(
        blocked.trace[["hand_meas_x", "hand_meas_y", "hand_meas_z"]].to_numpy()
        - blocked.trace[["tcp_x", "tcp_y", "tcp_z"]].to_numpy(),
        axis=1,
    )
    assert not blocked.progress.reached_goal and blocked.contacts.events == 0
    slow = summarize(blocked, "none").time_ssm_slow_s  # summary.csv's column
    ticks = sum(m == "ssm_slow" for m in blocked.tick_modes)
    assert slow > 1.0 and slow == pytest.approx(ticks * cfg.sim.control_period_s)
    # it stops within a control period's travel (0.2 m/s * 0.1 s) of S_p, not before 10 cm
    assert s_p - 0.02 < sep.min() - p.ssm_separation_offset_m < 0.1
    free, _ = run("ssm", "beside_path")
    assert free.progress.reached_goal and free.contacts.events == 0
    # negative control: the ISO 13855 version (S_h >= 1.04 m) does not even start
    still, _ = run("ssm-iso13855", "beside_path")
    assert not still.progress.reached_goal
    assert summarize(free, "none").time_ssm_slow_s < slow  # control: it passes, less slowed


def test_point_jacobians_only_for_the_controller_that_asks():
    limits = UR10Model().limits
    asks = {
        name: wants_point_jacobians(make_controller(ControllerParams(kind=name), limits))
        for name in ("none", "cobotgear", "ssm", "cobotgear-arm", "cbf")
    }
    printed = ControllerParams(kind="cobotgear", goal_guard=False, free_drive_distance="centre")
    # cobotgear reads the link capsules for its repairs I26 and I27 only
    assert not wants_point_jacobians(make_controller(printed, limits))
    assert asks == {
        "none": False,
        "cobotgear": True,
        "ssm": True,
        "cobotgear-arm": True,
        "cbf": True,
    }


def test_cbf_passes_a_resting_hand_and_keeps_its_distance():
    out, cfg = run("cbf", "in_path")
    assert out.progress.reached_goal and out.contacts.events == 0
    # the barrier keeps d_s = 2 cm of surface distance (to the measured hand; 5 mm slack
    # for the tracker noise and one control period)
    assert out.trace["clearance"].min() > cfg.controller.cbf.safety_m - 0.005
