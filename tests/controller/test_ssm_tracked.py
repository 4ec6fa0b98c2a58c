"""``ssm``: ISO/TS 15066 SSM with the measured, directed human speed (ssm_tracked.py)."""

import itertools
import math

import numpy as np

from cobotgear_cli.controller import ControllerParams, Mode
from cobotgear_cli.controller.params import SsmParams
from cobotgear_cli.controller.registry import make_controller
from cobotgear_cli.controller.ssm_guard import (
    allowed_speed_measured,
    directed_human_speed,
    protective_separation_measured,
    speed_scale,
)
from tests.controller.test_cobotgear import LIMITS, MODEL, Q0, make_state

P = SsmParams()


def test_protective_separation_worked_example():
    # v_h 0.5 m/s toward the robot, v_r 0.2 m/s, T_r 0.2 s, T_s 0.45 s, C 0, Z 0.03 m:
    # S_h = 0.5 * 0.65 = 0.325, S_r + S_s = 0.2 * (0.2 + 0.225) = 0.085 -> S_p = 0.44 m
    assert math.isclose(protective_separation_measured(0.2, 0.5, P), 0.44)
    # the allowed speed puts S_p exactly at S
    v = allowed_speed_measured(0.6, 0.5, P)
    assert math.isclose(protective_separation_measured(v, 0.5, P), 0.6)


def test_speed_scale_is_monotone_in_separation_and_zero_at_s_p():
    for v_h in (0.0, 0.3, 1.6):
        s_p0 = protective_separation_measured(0.0, v_h, P)
        seps = np.linspace(0.0, 2.0, 201)
        k = [speed_scale(0.2, allowed_speed_measured(s, v_h, P)) for s in seps]
        assert all(a <= b for a, b in itertools.pairwise(k))
        assert speed_scale(0.2, allowed_speed_measured(s_p0, v_h, P)) == 0.0
        assert speed_scale(0.2, allowed_speed_measured(s_p0 + 0.01, v_h, P)) > 0.0
        assert k[-1] == 1.0 if v_h < 1.0 else True
    # negative control: a faster human needs a larger separation for the same speed
    assert allowed_speed_measured(0.8, 1.0, P) < allowed_speed_measured(0.8, 0.2, P)


def test_directed_speed_is_the_approach_component_only():
    hand, tcp = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0)
    assert math.isclose(directed_human_speed((1.2, 0.0, 0.0), hand, tcp), 1.2)  # toward
    assert directed_human_speed((-1.2, 0.0, 0.0), hand, tcp) == 0.0  # away
    assert directed_human_speed((0.0, 1.5, 0.0), hand, tcp) == 0.0  # across
    assert math.isclose(directed_human_speed((0.6, 0.8, 0.0), hand, tcp), 0.6)


def test_resting_hand_lets_ssm_move_where_iso13855_keeps_it_still():
    tcp = MODEL.kinematics(Q0).tcp_in_base
    hand = tcp + np.array([0.0, -0.5, 0.0])
    ssm = make_controller(ControllerParams(kind="ssm"), LIMITS)
    old = make_controller(ControllerParams(kind="ssm-iso13855"), LIMITS)
    for i in range(3):  # a hand at rest: v_h = 0
        out = ssm.step(make_state(Q0, np.zeros(6), hand, t=0.1 * i, stamp=0.1 * i))
    assert out.mode is Mode.POSITION and np.linalg.norm(out.v_cmd_in_base) > 0.1
    ref = old.step(make_state(Q0, np.zeros(6), hand))  # negative control: S_h = 1.3 m
    assert np.linalg.norm(ref.v_cmd_in_base) == 0.0


def test_approaching_hand_slows_ssm_and_a_receding_one_does_not():
    tcp = MODEL.kinematics(Q0).tcp_in_base
    toward = np.array([0.0, 1.0, 0.0])  # the hand starts 0.5 m on -y of the TCP

    def run(speed_mps):
        c = make_controller(ControllerParams(kind="ssm"), LIMITS)
        for i in range(4):
            t = 0.1 * i
            hand = tcp + np.array([0.0, -0.5, 0.0]) + toward * speed_mps * t
            out = c.step(make_state(Q0, np.zeros(6), hand, t=t, stamp=t))
        return out

    coming, going = run(1.0), run(-1.0)
    assert coming.mode is Mode.SSM_SLOW
    assert going.mode is Mode.POSITION
    assert np.linalg.norm(coming.v_cmd_in_base) < np.linalg.norm(going.v_cmd_in_base)


def test_a_hand_at_a_link_slows_ssm_when_it_sees_the_arm():
    """The separation is taken to every control point, not the TCP alone."""
    from cobotgear_cli.controller import ControlState, RobotState

    k = MODEL.kinematics(Q0)
    pts = MODEL.point_jacobians(Q0, 0.0175)
    elbow = {p.name: p for p in pts}["elbow"]
    hand = elbow.position_in_base + np.array([0.0, 0.0, elbow.radius_m + 0.04 + 0.02])  # 2 cm
    assert np.linalg.norm(hand - k.tcp_in_base) > 0.5  # far from the TCP
    s = make_state(Q0, np.zeros(6), hand)
    whole = ControlState(
        0.0,
        RobotState.from_kinematics(Q0, np.zeros(6), k, pts),
        s.hand,
        s.goal_in_base,
        s.goal_rot_in_base,
        s.goal_velocity_in_base,
    )
    out = make_controller(ControllerParams(kind="ssm"), LIMITS).step(whole)
    assert out.mode is Mode.SSM_SLOW and np.allclose(out.dq_radps, 0.0)
    # negative control: with the TCP alone (no control points) it moves at full speed
    tcp_only = make_controller(ControllerParams(kind="ssm"), LIMITS).step(s)
    assert tcp_only.mode is Mode.POSITION and np.linalg.norm(tcp_only.dq_radps) > 0.0
