"""The contact labels, the ISO/TS 15066 limits and the PFL verdicts, with constructed
events: each verdict has a negative control (an event that must violate it)."""

import math

import pytest

from cobotgear_cli.analysis.pfl import summarize_contacts
from cobotgear_cli.controller.params import SsmParams
from cobotgear_cli.safety.limits import (
    GUIDING_SPEED_MPS,
    MOVING_SPEED_MPS,
    REGION_LIMITS,
    reduced_mass_kg,
    region_limits,
    transferred_energy_j,
)
from cobotgear_cli.safety.pfl import contact_event, contact_label
from cobotgear_cli.safety.separation import protective_distance_m

URDF_KG, ANNEX_A_KG = 0.25, 14.35  # a wrist point of the URDF; half the UR10's moving mass


def touch(region="hand", robot=0.2, human=0.0, **kw):
    kw = {"robot_mass_urdf_kg": URDF_KG, "robot_mass_annex_a_kg": ANNEX_A_KG} | kw
    return contact_event(region, robot, human, **kw)


def test_energy_limits_follow_from_force_and_stiffness():
    """E_max = F^2 / (2 k) with F twice the quasi-static limit: the hand's 280 N on
    75 N/mm give 0.523 J; the published derived values (SaRA papers, secondary) for the
    forearm, upper arm, chest and face agree to their rounding."""
    assert region_limits("hand").energy_limit_j == pytest.approx(280.0**2 / 150_000.0)
    quoted = {"forearm": 1.3, "upper_arm": 1.5, "torso": 1.6, "head": 0.11}
    for region, e in quoted.items():
        assert REGION_LIMITS[region].energy_limit_j == pytest.approx(e, abs=0.05), region


def test_reduced_mass_and_energy():
    assert reduced_mass_kg(0.6, math.inf) == 0.6
    assert reduced_mass_kg(2.0, 2.0) == pytest.approx(1.0)
    assert transferred_energy_j(2.0, 2.0, 1.0) == pytest.approx(0.5)
    assert transferred_energy_j(2.0, 2.0, -1.0) == 0.0  # separating: nothing transferred


def test_labels_are_decided_from_the_motion_in_order():
    """robot_moving whatever the person does; then human_into_still_robot above the
    guiding speed; guiding otherwise. Free drive (the mode) decides nothing."""
    assert contact_label(0.02, 3.0) == "robot_moving"
    assert contact_label(MOVING_SPEED_MPS, 0.3) == "human_into_still_robot"
    assert contact_label(-0.5, GUIDING_SPEED_MPS) == "guiding"
    assert contact_label(0.0, 1.01 * GUIDING_SPEED_MPS) == "human_into_still_robot"
    assert touch(robot=0.3, free_drive=True).label == "robot_moving"
    assert touch(robot=0.0, human=1.0, free_drive=True).label == "human_into_still_robot"
    slow = touch(robot=0.005, human=0.1)
    assert slow.label == "guiding" and not slow.collision and not slow.moving


def test_a_slow_tap_is_within_every_limit_and_a_fast_one_is_not():
    slow, fast = touch(robot=0.1), touch(robot=3.0)
    assert not (slow.pfl_exceeded or slow.pfl_exceeded_robot_share)
    assert fast.pfl_exceeded_urdf and fast.pfl_exceeded_annex_a and fast.pfl_exceeded


def test_the_limit_sits_at_the_speed_the_standard_derives():
    """At v_max = F / sqrt(mu k) the energy is exactly the limit; just below is within,
    just above is over."""
    lim = region_limits("forearm")
    v = lim.max_speed_mps(ANNEX_A_KG)
    assert transferred_energy_j(2.0, ANNEX_A_KG, v) == pytest.approx(lim.energy_limit_j)
    assert not touch("forearm", 0.99 * v).pfl_exceeded_annex_a
    assert touch("forearm", 1.01 * v).pfl_exceeded_annex_a


def test_a_robot_moving_head_contact_is_a_violation_at_any_energy():
    """Negative control of the head rule: 2 cm/s into the face, far below its 0.11 J."""
    e = touch("head", robot=0.02)
    assert e.energy_annex_a_j < 0.01 * e.energy_limit_j and e.head_violation
    assert e.pfl_exceeded_urdf and e.pfl_exceeded_annex_a and e.pfl_exceeded_robot_share
    still = touch("head", robot=0.0, human=0.1)  # the person's face touches a still robot
    assert still.label == "guiding" and not still.head_violation and not still.pfl_exceeded


def test_a_long_clamp_over_the_quasi_static_limit_is_a_violation():
    """Negative control of the force rule: 200 N on the hand (140 N quasi-static, 280 N
    transient) is over the limit when the contact lasts 0.6 s or clamps, and not judged by
    force when it is a short, free (transient) contact."""
    slow = {"robot": 0.005, "peak_force_n": 200.0}
    long, clamp = touch(duration_s=0.6, **slow), touch(clamped=True, **slow)
    short = touch(duration_s=0.1, **slow)
    for e in (long, clamp):
        assert e.quasi_static and e.force_exceeded
        assert e.pfl_exceeded_urdf and e.pfl_exceeded_annex_a and e.pfl_exceeded_robot_share
    assert not short.quasi_static and not short.force_exceeded and not short.pfl_exceeded
    assert not touch(duration_s=0.6, robot=0.005, peak_force_n=139.0).force_exceeded


def test_an_energy_over_the_limit_only_under_the_annex_a_mass():
    """Negative control of the mass models: the forearm (1.28 J) struck at a speed between
    the limit speeds of the two masses (1.2 m/s under Annex A's 14.35 kg, 3.4 m/s under a
    0.25 kg URDF wrist mass) is over the limit only under Annex A's."""
    lim = region_limits("forearm")
    v = 0.5 * (lim.max_speed_mps(ANNEX_A_KG) + lim.max_speed_mps(URDF_KG))
    e = touch("forearm", robot=v)
    assert e.energy_urdf_j < e.energy_limit_j < e.energy_annex_a_j
    assert not e.pfl_exceeded_urdf and e.pfl_exceeded_annex_a
    assert e.pfl_exceeded  # the headline is the conservative verdict
    assert e.pfl_exceeded_robot_share  # the robot brought it all


def test_a_human_brought_energy_violates_in_total_but_not_in_the_robots_share():
    """Negative control of the robot's share: a hand punching a still robot at 3 m/s
    (0.5 * 0.58 * 9 = 2.6 J against 0.52 J) is over the limit in total, and the robot's own
    motion brings nothing; a robot at 0.2 m/s into that punch brings 0.01 J of it."""
    punch = touch("hand", robot=0.0, human=3.0)
    assert punch.label == "human_into_still_robot"
    assert punch.energy_annex_a_j > punch.energy_limit_j and punch.pfl_exceeded
    assert punch.energy_robot_j == 0.0 and not punch.pfl_exceeded_robot_share
    into = touch("hand", robot=0.2, human=3.0)
    assert into.label == "robot_moving" and into.pfl_exceeded
    assert 0.0 < into.energy_robot_j < into.energy_limit_j
    assert not into.pfl_exceeded_robot_share


def test_run_summary_aggregates_every_event_whatever_its_label():
    events = [touch(robot=0.1), touch(robot=0.0, human=3.0), touch(robot=0.0, human=0.1)]
    s = summarize_contacts(events)
    assert (s.robot_moving_contacts, s.human_into_still_robot_contacts) == (1, 1)
    assert s.max_contact_speed_mps == 3.0
    assert s.pfl_exceeded and s.pfl_exceeded_urdf and s.pfl_exceeded_annex_a
    assert not s.pfl_exceeded_robot_share  # the only excess was brought by the person
    assert summarize_contacts([touch(robot=0.1)]).pfl_exceeded is False
    assert summarize_contacts([]).max_contact_energy_j == 0.0


def test_unknown_region_names_the_known_ones():
    with pytest.raises(KeyError, match="hand, forearm, upper_arm, head, torso"):
        region_limits("knee")


def test_protective_distance():
    p = SsmParams()
    fixed = p.intrusion_m + p.human_uncertainty_m + p.robot_uncertainty_m
    assert protective_distance_m(0.0, 0.0, p) == pytest.approx(fixed)
    assert protective_distance_m(-1.0, -1.0, p) == pytest.approx(fixed)  # moving apart
    t_r, t_s = p.reaction_time_s, p.stopping_time_s
    assert protective_distance_m(1.0, 0.0, p) == pytest.approx(fixed + (t_r + t_s))
    assert protective_distance_m(0.0, 1.0, p) == pytest.approx(fixed + t_r + t_s / 2)
