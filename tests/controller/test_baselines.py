"""The baseline controllers' laws on hand-computed cases, and SSM's S_p."""

import math

import numpy as np

from cobotgear_cli.controller import ControllerParams, Mode
from cobotgear_cli.controller.params import SsmParams
from cobotgear_cli.controller.registry import CONTROLLERS, make_controller
from cobotgear_cli.controller.ssm import allowed_speed, protective_separation
from tests.controller.test_cobotgear import LIMITS, MODEL, Q0, make_state


def test_registry_names():
    assert set(CONTROLLERS) == {"none", "apf", "cobotgear", "cobotgear-velocity", "ssm"}
    for name in CONTROLLERS:
        c = make_controller(ControllerParams(kind=name), LIMITS)
        assert c.name == name


def test_none_ignores_the_hand():
    c = make_controller(ControllerParams(kind="none"), LIMITS)
    tcp = MODEL.kinematics(Q0).tcp_in_base
    on_tcp = c.step(make_state(Q0, np.zeros(6), tcp))
    lost = c.step(make_state(Q0, np.zeros(6), (np.nan,) * 3))
    assert on_tcp.mode is Mode.POSITION and lost.mode is Mode.POSITION
    assert np.allclose(on_tcp.dq_radps, lost.dq_radps) and np.abs(lost.dq_radps).max() > 0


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


def test_velocity_aware_predicts_and_backs_off():
    p = ControllerParams(kind="cobotgear-velocity", velocity_horizon_s=0.3, velocity_smoothing=1.0)
    c = make_controller(p, LIMITS)
    tcp = MODEL.kinematics(Q0).tcp_in_base
    # the hand approaches along -x at 1 m/s from 0.40 m: plain cobotgear sees 0.30 m
    # (outside d_AT), the velocity-aware one predicts 0.30 - 0.3 = 0.0 ... clipped by d_ACT
    c.step(make_state(Q0, np.zeros(6), tcp + np.array([0.40, 0.0, 0.0]), t=0.0, stamp=0.0))
    out = c.step(make_state(Q0, np.zeros(6), tcp + np.array([0.30, 0.0, 0.0]), t=0.1, stamp=0.1))
    assert np.allclose(c._v_hand, (-1.0, 0.0, 0.0))
    assert out.mode is not Mode.POSITION  # predicted within the zones
    plain = make_controller(ControllerParams(), LIMITS)
    plain.step(make_state(Q0, np.zeros(6), tcp + np.array([0.40, 0.0, 0.0]), t=0.0, stamp=0.0))
    ref = plain.step(
        make_state(Q0, np.zeros(6), tcp + np.array([0.30, 0.0, 0.0]), t=0.1, stamp=0.1)
    )
    assert ref.mode is Mode.POSITION
    # the back-off term: the approach speed along -n_RO
    n = (1.0, 0.0, 0.0)
    assert np.allclose(c._extra_repulsion(n), (-1.0, 0.0, 0.0))


def test_ssm_protective_separation_worked_example():
    # T_r 0.2 s, T_s 0.45 s, v_h 1.6 m/s (S >= 0.5 m), v_r 0.2 m/s, C 0, Z_d 0.02, Z_r 0.01:
    # S_h = 1.6 * 0.65 = 1.04, S_r = 0.2 * 0.2 = 0.04, S_s = 0.2 * 0.45 / 2 = 0.045
    # S_p = 1.04 + 0.04 + 0.045 + 0 + 0.02 + 0.01 = 1.155 m
    p = SsmParams(
        reaction_time_s=0.2,
        stopping_time_s=0.45,
        human_speed_mps=1.6,
        human_speed_near_mps=2.0,
        intrusion_m=0.0,
        human_uncertainty_m=0.02,
        robot_uncertainty_m=0.01,
    )
    assert math.isclose(protective_separation(0.2, 1.2, p), 1.155)
    # within 0.5 m ISO 13855's 2.0 m/s applies: S_h = 2.0 * 0.65 = 1.3
    assert math.isclose(protective_separation(0.0, 0.4, p), 1.3 + 0.03)
    # allowed speed at S = 1.2 m: (1.2 - 1.04 - 0.03) / (0.2 + 0.225) = 0.30588 m/s
    assert math.isclose(allowed_speed(1.2, p), 0.13 / 0.425)
    assert allowed_speed(0.9, p) == 0.0
    assert math.isclose(protective_separation(allowed_speed(1.5, p), 1.5, p), 1.5)


def test_ssm_controller_scales_the_nominal_speed():
    tcp = MODEL.kinematics(Q0).tcp_in_base

    def ssm():
        return make_controller(ControllerParams(kind="ssm"), LIMITS)

    far = ssm().step(make_state(Q0, np.zeros(6), tcp + np.array([0.0, -3.0, 0.0])))
    near = ssm().step(make_state(Q0, np.zeros(6), tcp + np.array([0.0, -0.5, 0.0])))
    assert far.mode is Mode.POSITION and near.mode is Mode.SSM_SLOW
    assert np.linalg.norm(near.v_cmd_in_base) < np.linalg.norm(far.v_cmd_in_base)
