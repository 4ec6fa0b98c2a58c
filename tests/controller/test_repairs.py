"""The named repairs of the default controller (docs/interpretation.md, I21-I24), each
against its printed alternative: the repair must change the quantity it is about."""

import numpy as np
import pytest

from cobotgear_cli.controller import CobotGearController, ControllerParams, Mode
from cobotgear_cli.controller.blend import blend_weight
from cobotgear_cli.controller.repulsive import repulsive_force
from cobotgear_cli.controller.vec3 import closest_on_segment, norm, sub
from tests.controller.test_cobotgear import LIMITS, MODEL, Q0, make_state


def _f2_x(tcp_x: float, senses):
    """F_rep2's x component for a hand on the far side of the TCP, on the line from the
    base axis through the TCP (the trap geometry), with the TCP slightly left or right."""
    p = ControllerParams(c_rule="per_tick")
    tcp = (tcp_x, 0.6, 0.6)
    hand = (0.0, 0.8, 0.6)
    x_ro = sub(hand, tcp)
    d = norm(x_ro)
    n = (x_ro[0] / d, x_ro[1] / d, x_ro[2] / d)
    toward = (-tcp[0], -tcp[1], 0.0)
    f = repulsive_force(True, n, d, (0.0, 0.2, 0.0), (0.0, 1.0, 0.0), toward, p, senses)
    return f.f2[0], f.senses


def test_printed_c_rule_flips_the_sense_across_the_base_hand_line():
    left, s_left = _f2_x(-0.01, None)
    right, s_right = _f2_x(0.01, None)
    assert left * right < 0  # negative control: the printed rule pushes back from both sides
    assert s_left != s_right


def test_a_latched_sense_keeps_one_rotation_across_the_line():
    _, senses = _f2_x(-0.01, None)
    left, _ = _f2_x(-0.01, senses)
    right, _ = _f2_x(0.01, senses)
    assert left * right > 0


def test_rigid_end_point_is_the_nearest_point_of_the_wrist_tool_segment():
    k = MODEL.kinematics(Q0)
    tcp, wrist = k.tcp_in_base, k.wrist_in_base
    assert 0.18 < np.linalg.norm(wrist - tcp) < 0.2  # d6 0.0922 m + 0.1 m tool
    axis = (tcp - wrist) / np.linalg.norm(tcp - wrist)
    perp = np.cross(axis, [0.0, 1.0, 0.0])
    hand = tuple(0.5 * (tcp + wrist) + 0.09 * perp / np.linalg.norm(perp))
    x = closest_on_segment(tuple(wrist), tuple(tcp), hand)
    assert np.linalg.norm(np.subtract(hand, x)) == pytest.approx(0.09, abs=1e-9)
    rigid = CobotGearController(ControllerParams(), LIMITS)
    printed = CobotGearController(ControllerParams(robot_point="tcp"), LIMITS)
    state = make_state(Q0, np.zeros(6), hand)
    assert rigid.step(state).d_ro_m == pytest.approx(0.09, abs=1e-9)
    assert printed.step(state).d_ro_m == pytest.approx(np.linalg.norm(np.subtract(hand, tcp)))
    assert printed.step(state).d_ro_m > 0.12


def test_goal_first_makes_a_hand_beyond_the_goal_type_2():
    tcp = MODEL.kinematics(Q0).tcp_in_base
    goal = tcp + np.array([0.05, 0.0, 0.0])
    hand = tcp + np.array([0.15, 0.0, 0.0])  # straight ahead, behind the goal
    on = CobotGearController(ControllerParams(), LIMITS).step(
        make_state(Q0, np.zeros(6), hand, goal=goal)
    )
    off = CobotGearController(ControllerParams(goal_first=False), LIMITS).step(
        make_state(Q0, np.zeros(6), hand, goal=goal)
    )
    assert off.mode is Mode.AVOID_TYPE1  # negative control: the printed rule
    assert on.mode is Mode.AVOID_TYPE2
    far_goal = tcp + np.array([0.4, 0.0, 0.0])
    ahead = CobotGearController(ControllerParams(), LIMITS).step(
        make_state(Q0, np.zeros(6), hand, goal=far_goal)
    )
    assert ahead.mode is Mode.AVOID_TYPE1  # a hand before the goal stays imminent


@pytest.mark.parametrize("d_at", [0.1, 0.2, 0.3])
def test_tapered_blend_is_continuous_at_d_at(d_at):
    p = ControllerParams(d_at=d_at, d_dct=d_at)
    eps = 1e-6
    assert blend_weight(d_at - eps, p) < 1e-4
    assert blend_weight(d_at + eps, p) == 0.0 or d_at + eps > d_at
    printed = ControllerParams(d_at=d_at, d_dct=d_at, blend_taper_m=0.0)
    assert blend_weight(d_at - eps, printed) > 0.2  # negative control: the printed jump
    # inside the band's inner edge the weight is the printed one
    inner = d_at - min(0.05, 0.5 * (d_at - p.d_act)) - 1e-3
    assert blend_weight(inner, p) == pytest.approx(blend_weight(inner, printed))
