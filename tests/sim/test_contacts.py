"""Contact events from the simulation: labels from the motion, the event record, SSM time."""

import numpy as np
import pandas as pd
import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.safety.limits import GUIDING_SPEED_MPS, MOVING_SPEED_MPS
from cobotgear_cli.safety.pfl import CONTACT_COLUMNS
from cobotgear_cli.sim.human import Segment, SegmentMotion
from cobotgear_cli.sim.loop import simulate
from cobotgear_cli.sim.outcome import RunSpec, SimOptions
from cobotgear_cli.study.road import simulate_run
from cobotgear_cli.study.runs import plan
from cobotgear_cli.study.writing import write_run


def in_path(tmp_path, controller):
    cfg = load_config("point-to-point", values={"controller.kind": controller})
    runs = plan(cfg, tmp_path, sweep="d_at", values=[0.2]).runs
    return next(s for s in runs if s.scenario.name == "in_path")


@pytest.fixture(scope="module")
def none_in_path(tmp_path_factory):
    spec = in_path(tmp_path_factory.mktemp("none"), "none")
    return spec, simulate_run(spec, "d_at")


def test_no_avoidance_drives_the_moving_robot_into_the_hand(none_in_path):
    """``none`` on point-to-point with the in-path hand: a robot-moving collision of the
    tool with the hand. The hand stands still, so the closing speed is the robot point's
    speed along the normal: at most its speed, and near the 0.2 m/s v_max."""
    _, res = none_in_path
    events = res.outcome.contact_events
    assert len(events) == res.outcome.contacts.events == 1  # one pair, one event
    e = events[0]
    assert (e.robot_body, e.region, e.free_drive, e.label) == (
        "tool",
        "hand",
        False,
        "robot_moving",
    )
    assert e.human_speed_normal_mps == 0.0  # the hand stands: closing is the robot's speed
    assert 0.1 < e.closing_speed_mps == e.robot_speed_normal_mps <= e.robot_speed_mps + 1e-9
    assert e.robot_speed_mps <= 0.2 + 0.01
    # the URDF energy is the largest over the steps (with that step's mass and speed)
    mu = 1.0 / (1.0 / e.human_mass_kg + 1.0 / e.robot_mass_urdf_kg)
    assert 0.5 * mu * e.closing_speed_mps**2 * 0.9 < e.energy_urdf_j
    assert e.energy_urdf_j <= 0.5 * mu * e.max_closing_speed_mps**2 * (1 + 1e-9)
    mu_a = 1.0 / (1.0 / e.human_mass_kg + 1.0 / e.robot_mass_annex_a_kg)
    assert e.energy_annex_a_j == pytest.approx(0.5 * mu_a * e.max_closing_speed_mps**2)
    assert e.robot_mass_annex_a_kg == pytest.approx(28.7 / 2, abs=0.01)  # URDF: 28.7 kg moves
    assert 0.0 < e.energy_urdf_j < e.energy_annex_a_j < e.energy_limit_j  # a gentle tap ...
    # ... but the robot keeps pressing the hand (which does not yield): quasi-static
    assert e.duration_s > 0.5 and e.quasi_static and e.peak_force_n > 140.0
    assert e.force_exceeded and e.pfl_exceeded_robot_share and not e.head_violation
    s = res.summary
    assert s.robot_moving_contacts == 1 and s.pfl_exceeded and s.pfl_exceeded_robot_share
    assert s.max_contact_energy_j == pytest.approx(e.energy_annex_a_j, rel=1e-6)
    assert s.ssm_violation_s > 0.0  # it drove on, well inside S_p, until it hit the hand


def test_the_paper_controller_and_the_absent_human_give_no_contact(tmp_path, none_in_path):
    res = simulate_run(in_path(tmp_path, "cobotgear"), "d_at")
    assert res.outcome.contact_events == () and res.summary.robot_moving_contacts == 0
    spec, _ = none_in_path
    alone = simulate(spec, SimOptions(human_present=False))
    assert alone.contact_events == () and alone.ssm_violation_s == 0.0


def test_a_fast_hand_in_free_drive_is_a_collision_not_guiding():
    """The hand comes up fast under the tool; the paper's controller enters free drive
    (d_RO < d_act) before the touch. The mode stays a column, but the label comes from
    the motion: the hand closes faster than the guiding speed, into a robot that does not
    move toward it, so the contact is a collision of the person with a still robot."""
    cfg = load_config("point-to-point", values={"task.timeout_s": 2.0})
    start = np.array(cfg.task.start)
    p0, p1 = start + np.array([0.0, 0.0, -0.12]), start + np.array([0.0, 0.0, -0.02])
    hand = SegmentMotion(tuple(p0), [Segment(0.0, 0.3, p0, p1)], cfg.human.elbow_offset)
    spec = RunSpec("guide", "point-to-point", cfg.human.scenarios()[0], cfg, 0)
    out = simulate(spec, SimOptions(hand=hand))
    assert out.contacts.guiding_events == 0 and out.contacts.events == 1
    (e,) = out.contact_events
    assert e.free_drive and e.label == "human_into_still_robot" and e.collision
    assert e.robot_speed_normal_mps <= MOVING_SPEED_MPS < GUIDING_SPEED_MPS < e.closing_speed_mps
    assert e.energy_robot_j < e.energy_annex_a_j  # the person brought the energy


def test_contacts_csv_has_one_row_per_event(tmp_path, none_in_path):
    spec, res = none_in_path
    write_run(tmp_path, spec, res, "d_at")
    df = pd.read_csv(tmp_path / "runs" / spec.run_id / "contacts.csv")
    assert list(df.columns) == CONTACT_COLUMNS
    assert len(df) == 1 and df.loc[0, "region"] == "hand" and df.loc[0, "label"] == "robot_moving"


def test_every_human_body_has_a_region_with_limits(none_in_path):
    """The world's body -> region map covers the hand and the forearm (when there is one),
    and every region it names has ISO/TS 15066 limits (a body added without one fails
    here, not mid-run)."""
    from cobotgear_cli.robot.model import ELBOW_UP_SEED_RAD
    from cobotgear_cli.safety.limits import REGION_LIMITS
    from cobotgear_cli.sim.setup import world_for

    spec, _ = none_in_path
    world = world_for(spec.config)
    far = np.array([0.0, -3.0, 0.5])
    world.reset(ELBOW_UP_SEED_RAD, far, 0.04, (far + np.array([0.0, 0.25, 0.0]), 0.035, 0.25))
    regions = world.human.regions
    assert set(regions) == {world.human.hand, world.human.forearm}
    assert sorted(regions.values()) == ["forearm", "hand"]
    assert set(regions.values()) <= set(REGION_LIMITS)
    world.reset(ELBOW_UP_SEED_RAD, far, 0.04, None)
    assert list(world.human.regions.values()) == ["hand"]
