"""The whole controller tick: modes, safety of its output for any input."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cobotgear_cli.controller import (
    CobotGearController,
    ControllerParams,
    ControlState,
    HandEstimate,
    Mode,
    RobotState,
)
from cobotgear_cli.controller.registry import make_controller
from cobotgear_cli.robot.model import UR10Model

MODEL = UR10Model((0.0, 0.0, 0.1))
LIMITS = MODEL.limits
GOAL = np.array([0.3, 0.8, 0.7])


def make_state(q, dq, hand, t=0.0, stamp=0.0, valid=True, goal=GOAL):
    k = MODEL.kinematics(q)
    v = k.jacobian_in_base[:3] @ dq
    return ControlState(
        t,
        RobotState(
            q,
            dq,
            k.tcp_in_base,
            k.tcp_rot_in_base,
            k.jacobian_in_base,
            v,
            k.manipulability,
            k.wrist_in_base,
        ),
        HandEstimate(np.asarray(hand, dtype=float), stamp, valid),
        goal,
        np.diag([1.0, -1.0, -1.0]),
        np.zeros(3),
    )


Q0 = np.array([-1.405, -1.314, 1.187, -1.443, -1.571, 0.041])


def test_far_hand_is_position_control_toward_goal():
    c = CobotGearController(ControllerParams(), LIMITS)
    out = c.step(make_state(Q0, np.zeros(6), (0.0, -1.0, 0.7)))
    assert out.mode is Mode.POSITION
    tcp = MODEL.kinematics(Q0).tcp_in_base
    assert float(np.dot(out.v_cmd_in_base, GOAL - tcp)) > 0.0


def test_hand_at_tcp_is_free_drive_with_zero_command():
    c = CobotGearController(ControllerParams(), LIMITS)
    tcp = MODEL.kinematics(Q0).tcp_in_base
    out = c.step(make_state(Q0, np.zeros(6), tcp))
    assert out.mode is Mode.FREE_DRIVE and out.torque_mode
    assert np.all(out.dq_radps == 0.0)


@pytest.mark.parametrize(
    "hand,valid,stamp",
    [
        ((np.nan, 0.8, 0.7), True, 0.0),
        ((np.inf, 0.8, 0.7), True, 0.0),
        ((0.0, 0.8, 0.7), False, 0.0),
        ((0.0, 0.8, 0.7), True, -1.0),  # 1 s old: stale
    ],
)
def test_broken_or_stale_hand_stops(hand, valid, stamp):
    c = CobotGearController(ControllerParams(), LIMITS)
    out = c.step(make_state(Q0, np.ones(6) * 0.1, hand, stamp=stamp, valid=valid))
    assert out.mode is Mode.PROTECTIVE_STOP
    assert np.all(out.dq_radps == 0.0)


def test_head_on_at_rest_uses_fallback_and_avoids():
    c = CobotGearController(ControllerParams(), LIMITS)
    tcp = MODEL.kinematics(Q0).tcp_in_base
    out = c.step(make_state(Q0, np.zeros(6), tcp + np.array([0.12, 0.0, 0.0])))
    assert out.mode is Mode.AVOID_TYPE1
    assert np.all(np.isfinite(out.dq_radps))


finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)
anyf = st.floats(allow_nan=True, allow_infinity=True)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    q=st.lists(st.floats(-6.28, 6.28), min_size=6, max_size=6),
    dq=st.lists(st.floats(-5, 5), min_size=6, max_size=6),
    hand=st.one_of(
        st.tuples(finite, finite, finite),
        st.tuples(anyf, anyf, anyf),
    ),
    near=st.floats(0.0, 0.3),
    use_near=st.booleans(),
    stamp=st.floats(-1.0, 0.0),
    theta=st.floats(3.0, 177.0),
    source=st.sampled_from(["measured", "commanded"]),
)
def test_output_finite_and_within_limits_for_any_input(
    q, dq, hand, near, use_near, stamp, theta, source
):
    q = np.array(q)
    params = ControllerParams(theta_obs_deg=theta, velocity_source=source)
    c = CobotGearController(params, LIMITS)
    if use_near:  # put the hand close to the TCP, in the avoidance zone or at the TCP
        tcp = MODEL.kinematics(q).tcp_in_base
        hand = tuple(tcp + np.array([near, 0.0, 0.0]))
    for _ in range(3):
        out = c.step(make_state(q, np.array(dq), hand, stamp=stamp))
        assert np.all(np.isfinite(out.dq_radps))
        assert np.all(np.abs(out.dq_radps) <= LIMITS.speed_radps)


def test_near_singular_configurations_stay_within_limits():
    c = CobotGearController(ControllerParams(), LIMITS)
    for q in (
        np.zeros(6),
        np.array([0, -np.pi / 2, 0, -np.pi / 2, 0, 0]),
        np.array([0.3, -1.0, 1e-6, -1.0, 1e-6, 0.0]),
    ):
        out = c.step(make_state(q, np.zeros(6), (0.0, 0.8, 0.7)))
        assert np.all(np.isfinite(out.dq_radps))
        assert np.all(np.abs(out.dq_radps) <= LIMITS.speed_radps)


def test_latched_sense_is_kept_through_an_episode_and_forgotten_outside():
    p = ControllerParams(c_rule="latched")
    c = CobotGearController(p, LIMITS)
    tcp = MODEL.kinematics(Q0).tcp_in_base
    c.step(make_state(Q0, np.zeros(6), tcp + np.array([0.12, 0.0, 0.0])))
    assert c.latched_senses in {(1.0, 1.0), (-1.0, -1.0)}
    # leaving the zone forgets it (the hand moves 0.23 m in 0.1 s: under the jump gate)
    c.step(make_state(Q0, np.zeros(6), tcp + np.array([0.35, 0.0, 0.0]), t=0.1, stamp=0.1))
    assert c.latched_senses is None


def test_protective_stop_ramps_to_zero_and_resumes():
    p = ControllerParams(stop_ramp_s=0.2)
    c = CobotGearController(p, LIMITS)
    far = (0.0, -1.0, 0.7)
    moving = c.step(make_state(Q0, np.zeros(6), far, t=0.0, stamp=0.0))
    assert np.abs(moving.dq_radps).max() > 0
    # an invalid sample: the last good one (0.1 s old) is still within the timeout
    held = c.step(make_state(Q0, np.zeros(6), far, t=0.1, stamp=0.1, valid=False))
    assert held.mode is Mode.POSITION
    moving = held
    lost1 = c.step(make_state(Q0, np.zeros(6), far, t=0.2, stamp=0.2, valid=False))
    lost2 = c.step(make_state(Q0, np.zeros(6), far, t=0.3, stamp=0.3, valid=False))
    lost3 = c.step(make_state(Q0, np.zeros(6), far, t=0.4, stamp=0.4, valid=False))
    assert lost1.mode is Mode.PROTECTIVE_STOP
    assert np.allclose(lost1.dq_radps, 0.5 * moving.dq_radps)  # half way down the ramp
    assert np.all(lost2.dq_radps == 0.0) and np.all(lost3.dq_radps == 0.0)
    back = c.step(make_state(Q0, np.zeros(6), far, t=0.5, stamp=0.5))
    assert back.mode is Mode.POSITION and np.abs(back.dq_radps).max() > 0


def test_apf_never_uses_rotational_forces():
    tcp = MODEL.kinematics(Q0).tcp_in_base
    hand = tcp + np.array([0.12, 0.0, 0.0])  # head on: the paper's type 1
    apf = make_controller(ControllerParams(kind="apf"), LIMITS).step(
        make_state(Q0, np.zeros(6), hand)
    )
    cg = make_controller(ControllerParams(kind="cobotgear"), LIMITS).step(
        make_state(Q0, np.zeros(6), hand)
    )
    assert apf.mode is Mode.AVOID_TYPE2 and cg.mode is Mode.AVOID_TYPE1
    # without the rotational forces the command differs from the paper's controller
    assert not np.allclose(apf.v_cmd_in_base, cg.v_cmd_in_base)
