"""The contact classifier and the ISO/TS 15066 limits, with synthetic numbers."""

import math

import pytest

from cobotgear_cli.analysis.pfl import summarize_contacts
from cobotgear_cli.controller.params import SsmParams
from cobotgear_cli.safety.pfl import (
    REGION_LIMITS,
    contact_event,
    reduced_mass_kg,
    region_limits,
    transferred_energy_j,
)
from cobotgear_cli.safety.separation import protective_distance_m


def tap(speed_mps, robot_speed_mps=0.2, guiding=False, region="hand", robot_kg=10.0):
    return contact_event(1.0, 1.1, "tool", region, guiding, robot_speed_mps, speed_mps, robot_kg)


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


def test_a_slow_tap_is_within_the_limit_and_a_fast_one_is_not():
    slow, fast = tap(0.1), tap(2.0)
    assert slow.energy_j < slow.energy_limit_j and not slow.pfl_exceeded
    assert fast.energy_j > fast.energy_limit_j and fast.pfl_exceeded


def test_the_limit_sits_at_the_speed_the_standard_derives():
    """At v_max = F / sqrt(mu k) the energy is exactly the limit; just below is within,
    just above is over."""
    lim = region_limits("forearm")
    v = lim.max_speed_mps(10.0)
    assert transferred_energy_j(2.0, 10.0, v) == pytest.approx(lim.energy_limit_j)
    assert not tap(0.99 * v, region="forearm").pfl_exceeded
    assert tap(1.01 * v, region="forearm").pfl_exceeded


def test_moving_means_faster_than_a_centimetre_per_second_and_not_free_drive():
    assert tap(0.3, robot_speed_mps=0.02).moving
    assert not tap(0.3, robot_speed_mps=0.005).moving  # a standing robot struck by the hand
    guided = tap(3.0, robot_speed_mps=0.5, guiding=True)
    assert not guided.moving and not guided.collision and not guided.pfl_exceeded


def test_a_person_running_into_a_standing_robot_is_not_a_pfl_excess():
    """PFL limits what the robot's motion does: the same 2 m/s closing speed is over the
    hand's limit when the robot moves, and not a PFL excess when it stands."""
    assert tap(2.0, robot_speed_mps=0.2).pfl_exceeded
    standing = tap(2.0, robot_speed_mps=0.005)
    assert standing.collision and standing.energy_j > standing.energy_limit_j
    assert not standing.pfl_exceeded


def test_run_summary_counts_collisions_only():
    events = [tap(0.1), tap(2.0, robot_speed_mps=0.005), tap(5.0, guiding=True)]
    s = summarize_contacts(events)
    assert s.robot_moving_contacts == 1
    assert s.max_contact_speed_mps == 2.0  # the guiding contact's 5 m/s is not a collision
    assert not s.pfl_exceeded  # the fast one hit a standing robot
    assert summarize_contacts([*events, tap(3.0)]).pfl_exceeded
    assert summarize_contacts([tap(0.1)]).pfl_exceeded is False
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
