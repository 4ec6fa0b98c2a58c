"""Repairs I26 (an occupied goal is held off) and I27 (free drive on the surface gap),
each against its printed alternative (negative controls)."""

import dataclasses

import numpy as np
import pytest

from cobotgear_cli.controller import CobotGearController, ControllerParams, Mode
from cobotgear_cli.controller.goal_guard import check_goal
from cobotgear_cli.controller.surface import surface_gap
from tests.controller.test_cobotgear import LIMITS, MODEL, Q0, make_state

TOOL_RADIUS_M = 0.0175
HAND_RADIUS_M = 0.04


def body_state(hand, goal=None, hand_radius_m=HAND_RADIUS_M, t=0.0):
    """``make_state`` with the link capsules and the tool (as the simulation hands them
    in) and the hand's radius."""
    kw = {} if goal is None else {"goal": np.asarray(goal, dtype=float)}
    s = make_state(Q0, np.zeros(6), hand, t=t, stamp=t, **kw)
    robot = dataclasses.replace(s.robot, point_jacobians=MODEL.point_jacobians(Q0, TOOL_RADIUS_M))
    return dataclasses.replace(s, robot=robot, hand_radius_m=hand_radius_m)


def _beside_tool(gap_m):
    """A hand beside the tool's tip (the TCP, tool pointing down), ``gap_m`` from the tool's
    surface (m); the wrist 3 link, 0.1 m higher, is farther from it."""
    tcp = MODEL.kinematics(Q0).tcp_in_base
    return tuple(tcp + np.array([0.0, 1.0, 0.0]) * (TOOL_RADIUS_M + HAND_RADIUS_M + gap_m))


def test_the_surface_gap_subtracts_both_radii():
    hand = _beside_tool(0.02)
    assert surface_gap(body_state(hand), hand) == pytest.approx(0.02, abs=1e-6)


def test_without_capsules_the_gap_is_the_rigid_end_distance_to_the_hand_surface():
    hand = _beside_tool(0.02)
    s = dataclasses.replace(make_state(Q0, np.zeros(6), hand), hand_radius_m=HAND_RADIUS_M)
    assert surface_gap(s, hand) == pytest.approx(0.02 + TOOL_RADIUS_M, abs=1e-6)  # radius 0


def test_free_drive_starts_on_the_surface_gap_before_the_tool_touches():
    """A hand 2 cm from the tool's surface: 7.75 cm from its axis, above d_ACT = 5 cm, so the
    printed distance never starts free drive there; the surface gap (< d_ACT) does."""
    hand = _beside_tool(0.02)
    surface = CobotGearController(ControllerParams(), LIMITS).step(body_state(hand))
    centre = CobotGearController(ControllerParams(free_drive_distance="centre"), LIMITS).step(
        body_state(hand)
    )
    assert surface.mode is Mode.FREE_DRIVE
    assert centre.mode is not Mode.FREE_DRIVE  # negative control: the printed distance
    assert centre.d_ro_m > 0.05


def test_free_drive_on_the_surface_gap_is_left_above_d_dct():
    c = CobotGearController(ControllerParams(), LIMITS)
    assert c.step(body_state(_beside_tool(0.04), t=0.0)).mode is Mode.FREE_DRIVE
    assert c.step(body_state(_beside_tool(0.19), t=1.0)).mode is Mode.FREE_DRIVE  # latched
    assert c.step(body_state(_beside_tool(0.25), t=2.0)).mode is not Mode.FREE_DRIVE


def _goal_case(beyond_m):
    """The TCP 0.2 m before its goal along +x, the hand ``beyond_m`` beyond the goal."""
    tcp = MODEL.kinematics(Q0).tcp_in_base
    goal = tcp + np.array([0.2, 0.0, 0.0])
    return goal, tuple(goal + np.array([beyond_m, 0.0, 0.0]))


def test_a_hand_just_beyond_the_goal_occupies_it():
    goal, hand = _goal_case(0.06)  # 2.5 mm from the tool's surface at the goal
    check = check_goal(body_state(hand, goal), hand, 0.1, ControllerParams())
    assert check.occupied and check.hold
    assert check.gap_at_goal_m == pytest.approx(0.06 - TOOL_RADIUS_M - HAND_RADIUS_M, abs=1e-6)
    far_goal, far_hand = _goal_case(0.15)
    free = check_goal(body_state(far_hand, far_goal), far_hand, 0.1, ControllerParams())
    assert not free.occupied and not free.hold  # control: a free goal is approached


def test_the_robot_approaches_an_occupied_goal_until_the_standoff():
    goal, hand = _goal_case(0.06)
    out = CobotGearController(ControllerParams(), LIMITS).step(body_state(hand, goal))
    assert out.mode is not Mode.GOAL_BLOCKED  # gap 0.26 - 0.0575 m: beyond the standoff
    assert np.linalg.norm(out.v_cmd_in_base) > 0.05


def test_with_the_guard_off_the_robot_drives_on_to_the_occupied_goal():
    tcp = MODEL.kinematics(Q0).tcp_in_base
    goal = tcp + np.array([0.07, 0.0, 0.0])
    hand = tuple(goal + np.array([0.06, 0.0, 0.0]))  # the TCP's gap is 0.0725 m: within it
    on = CobotGearController(ControllerParams(), LIMITS).step(body_state(hand, goal))
    off = CobotGearController(ControllerParams(goal_guard=False), LIMITS).step(
        body_state(hand, goal)
    )
    assert on.mode is Mode.GOAL_BLOCKED
    assert off.mode is not Mode.GOAL_BLOCKED  # negative control: the printed law
    assert np.linalg.norm(off.v_cmd_in_base) > 0.0


def test_a_standoff_inside_free_drive_is_refused():
    with pytest.raises(ValueError, match="goal_standoff_m"):
        ControllerParams(d_act=0.1, goal_standoff_m=0.1)
    ControllerParams(d_act=0.1, goal_standoff_m=0.1, goal_guard=False)
