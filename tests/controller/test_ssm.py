"""``ssm-iso13855``: ISO/TS 15066 S_p on a worked example, and the controller
(controller/ssm.py)."""

import math

import numpy as np

from cobotgear_cli.controller import ControllerParams, Mode
from cobotgear_cli.controller.params import SsmParams
from cobotgear_cli.controller.registry import make_controller
from cobotgear_cli.controller.ssm import allowed_speed, protective_separation
from tests.controller.test_cobotgear import LIMITS, MODEL, Q0, make_state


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
        return make_controller(ControllerParams(kind="ssm-iso13855"), LIMITS)

    far = ssm().step(make_state(Q0, np.zeros(6), tcp + np.array([0.0, -3.0, 0.0])))
    near = ssm().step(make_state(Q0, np.zeros(6), tcp + np.array([0.0, -0.5, 0.0])))
    assert far.mode is Mode.POSITION and near.mode is Mode.SSM_SLOW
    assert np.linalg.norm(near.v_cmd_in_base) < np.linalg.norm(far.v_cmd_in_base)
