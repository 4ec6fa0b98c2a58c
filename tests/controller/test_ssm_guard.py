"""``cobotgear-ssm``: ``cobotgear-arm`` with the SSM guard (controller/ssm_guard.py). The
guard must stop the arm for a fast approach that the arm alone meets while moving, and
change nothing for a hand at rest or going away."""

import dataclasses

import numpy as np

from cobotgear_cli.controller import ControllerParams, Mode
from cobotgear_cli.controller.registry import make_controller
from tests.controller.test_arm import arm_state
from tests.controller.test_cobotgear import LIMITS, MODEL, Q0

TCP = MODEL.kinematics(Q0).tcp_in_base
SIDE = np.array([0.0, 1.0, 0.0])  # the hand comes from +y of the TCP (off the arm)


def _run(kind: str, speed_mps: float, start_m: float = 0.6, ticks: int = 4):
    """Ticks of 0.1 s with the hand ``start_m`` from the TCP moving toward it at
    ``speed_mps`` (negative: away); the last output."""
    c = make_controller(ControllerParams(kind=kind), LIMITS)
    for i in range(ticks):
        t = 0.1 * i
        hand = TCP + SIDE * (start_m - speed_mps * t)
        out = c.step(_at(arm_state(Q0, hand), t))
    return out


def _at(state, t):
    """``state`` at time ``t`` with the hand stamped ``t``."""
    hand = dataclasses.replace(state.hand, stamp_s=t)
    return dataclasses.replace(state, t_s=t, hand=hand)


def test_a_fast_approach_stops_the_guarded_arm_but_not_the_plain_one():
    guarded, plain = _run("cobotgear-ssm", 2.0, 0.9), _run("cobotgear-arm", 2.0, 0.9)
    assert guarded.mode is Mode.SSM_SLOW
    assert np.linalg.norm(guarded.dq_radps) < 1e-9  # inside S_p(0): stopped
    # negative control: the guard switched off keeps moving into the person
    assert plain.mode is not Mode.SSM_SLOW and np.linalg.norm(plain.dq_radps) > 1e-3


def test_a_resting_or_receding_hand_leaves_the_arm_command_unchanged():
    for speed in (0.0, -1.0):
        guarded, plain = _run("cobotgear-ssm", speed), _run("cobotgear-arm", speed)
        assert guarded.mode is plain.mode and guarded.mode is not Mode.SSM_SLOW
        assert np.array_equal(guarded.dq_radps, plain.dq_radps)  # to the last bit


def test_the_guarded_command_is_the_arm_command_scaled_down():
    """A slower approach farther away slows without stopping: same direction, smaller."""
    # 1 m/s, 0.75 m away at the last tick: S_p(0) = 0.68 m, just inside v_allow < v_max
    guarded, plain = _run("cobotgear-ssm", 1.0, 1.05), _run("cobotgear-arm", 1.0, 1.05)
    assert guarded.mode is Mode.SSM_SLOW
    ratio = np.linalg.norm(guarded.dq_radps) / np.linalg.norm(plain.dq_radps)
    assert 0.0 < ratio < 1.0
    assert np.allclose(guarded.dq_radps / ratio, plain.dq_radps, atol=1e-9)
