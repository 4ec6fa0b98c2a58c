"""The shared safety layer (controller/base.py), for every controller of the registry:
the protective stop, and finite commands within the limits for any non-finite state.
Each check has a negative control: a controller that breaks the property must fail it."""

import dataclasses
import itertools

import numpy as np
import pytest

from cobotgear_cli.controller import ControllerParams, ControlOutput, Mode, SafeController
from cobotgear_cli.controller.registry import CONTROLLER_NAMES, check_name, make_controller
from tests.controller.test_cobotgear import LIMITS, Q0, make_state

FAR = (0.0, -1.0, 0.7)  # a hand far from the TCP: every controller moves
PERIOD = 0.02  # s, finer than stop_ramp_s so that the ramp has several steps


class NoStop(SafeController):
    """Negative control: keeps moving with no usable hand."""

    def step(self, state):
        cmd = self.joint_command(state, (0.1, 0.0, 0.0), state.robot.q.tolist())
        return ControlOutput(cmd.dq_radps, Mode.POSITION, (0.1, 0.0, 0.0), 0.0, 0.0, 0, 1, 0)


class HoldsOnLoss(SafeController):
    """Negative control: enters the stop mode but holds the last command (no ramp)."""

    def reset(self):
        super().reset()
        self.held = np.zeros(6)

    def step(self, state):
        if self.checked_inputs(state) is None:
            return ControlOutput(self.held, Mode.PROTECTIVE_STOP, (0.0, 0.0, 0.0), 0, 0, 0, 0, 0)
        self.held = self.joint_command(state, (0.1, 0.0, 0.0), state.robot.q.tolist()).dq_radps
        return ControlOutput(self.held, Mode.POSITION, (0.1, 0.0, 0.0), 0.0, 0.0, 0, 1, 0)


class EmitsNan(SafeController):
    """Negative control: passes a non-finite state through to its command."""

    def step(self, state):
        dq = np.full(6, state.robot.tcp_in_base[0])
        return ControlOutput(dq, Mode.POSITION, (0.0, 0.0, 0.0), 0.0, 0.0, 0, 1, 0)


def lost_run(c: SafeController, ramp_s: float) -> tuple[float, list[tuple[float, np.ndarray]]]:
    """Move with a fresh hand, then lose it (invalid samples). Returns the time of the first
    tick without a usable hand and the (t, dq) of the ticks after it."""
    t = 0.0
    c.step(make_state(Q0, np.zeros(6), FAR, t=t, stamp=t))
    timeout = c.params.hand_timeout_s
    ticks = []
    while t < 2.0 * (timeout + ramp_s):
        t = round(t + PERIOD, 9)
        ticks.append((t, c.step(make_state(Q0, np.zeros(6), FAR, t=t, stamp=t, valid=False))))
    t_loss = next(t for t, out in ticks if out.mode is Mode.PROTECTIVE_STOP)
    return t_loss, [(t, out.dq_radps) for t, out in ticks if t >= t_loss]


def stops_within(c: SafeController, ramp_s: float) -> bool:
    """The commands after the loss never grow and are zero from t_loss + ramp_s - PERIOD on
    (each command is held one period: the joints stand still by t_loss + ramp_s)."""
    try:
        t_loss, after = lost_run(c, ramp_s)
    except StopIteration:  # never entered the stop
        return False
    peaks = [float(np.abs(dq).max()) for _, dq in after]
    never_grows = all(b <= a for a, b in itertools.pairwise(peaks))
    held_from = t_loss + ramp_s - PERIOD - 1e-9
    zero = all(p == 0.0 for (t, _), p in zip(after, peaks, strict=True) if t >= held_from)
    return peaks[0] > 0.0 and never_grows and zero and (after[-1][0] - t_loss) >= ramp_s


@pytest.mark.parametrize("name", CONTROLLER_NAMES)
def test_protective_stop_ramps_to_zero_within_stop_ramp(name):
    p = ControllerParams(kind=name, stop_ramp_s=0.2)
    c = make_controller(p, LIMITS)
    if c.watches_hand:
        assert stops_within(c, p.stop_ramp_s)
    else:  # ``none`` ignores the hand: it never stops
        c.step(make_state(Q0, np.zeros(6), FAR))
        out = c.step(make_state(Q0, np.zeros(6), FAR, t=1.0, stamp=1.0, valid=False))
        assert out.mode is Mode.POSITION and np.abs(out.dq_radps).max() > 0.0


def test_stop_check_catches_a_controller_that_keeps_moving():
    assert not stops_within(NoStop(ControllerParams(), LIMITS), 0.2)
    assert not stops_within(HoldsOnLoss(ControllerParams(), LIMITS), 0.2)


def nan_states():
    good = make_state(Q0, np.zeros(6), FAR, t=0.1, stamp=0.1)
    r = good.robot
    nan3, nan33, nan6 = np.full(3, np.nan), np.full((3, 3), np.nan), np.full(6, np.nan)
    robot = {
        "tcp_in_base": nan3,
        "q": nan6,
        "dq": nan6,
        "jacobian_in_base": np.full((6, 6), np.nan),
        "manipulability": np.nan,
        "tcp_velocity_in_base": nan3,
        "tcp_rot_in_base": nan33,
    }
    for field, value in robot.items():
        yield field, dataclasses.replace(good, robot=dataclasses.replace(r, **{field: value}))
    for field, value in {
        "goal_in_base": nan3,
        "goal_rot_in_base": nan33,
        "goal_velocity_in_base": nan3,
    }.items():
        yield field, dataclasses.replace(good, **{field: value})
    yield "hand", make_state(Q0, np.zeros(6), nan3, t=0.1, stamp=0.1)
    yield "hand stamp", make_state(Q0, np.zeros(6), FAR, t=0.1, stamp=np.nan)
    yield "everything", make_state(nan6, nan6, nan3, t=0.1, stamp=np.nan, goal=nan3)


def command_is_safe(out: ControlOutput) -> bool:
    dq = out.dq_radps
    return bool(np.isfinite(dq).all() and np.all(np.abs(dq) <= LIMITS.speed_radps))


@pytest.mark.parametrize("name", CONTROLLER_NAMES)
def test_no_nan_command_for_a_nan_state(name):
    for field, state in nan_states():
        c = make_controller(ControllerParams(kind=name), LIMITS)
        c.step(make_state(Q0, np.zeros(6), FAR))  # moving, so that a stop has a ramp
        assert command_is_safe(c.step(state)), field


def test_nan_check_catches_a_controller_that_passes_nan_through():
    c = EmitsNan(ControllerParams(), LIMITS)
    assert not all(command_is_safe(c.step(s)) for _, s in nan_states())


def test_the_base_is_abstract_and_the_registry_names_every_controller():
    with pytest.raises(TypeError):
        SafeController(ControllerParams(), LIMITS)  # type: ignore[abstract]
    assert len(set(CONTROLLER_NAMES)) == len(CONTROLLER_NAMES) > 1
    for name in CONTROLLER_NAMES:
        c = make_controller(ControllerParams(kind=name), LIMITS)
        assert isinstance(c, SafeController) and c.name == name
    with pytest.raises(ValueError, match="choose from none, apf, cobotgear"):
        check_name("foo")
    with pytest.raises(ValueError, match=r"controller\.kind 'foo'"):
        make_controller(ControllerParams(kind="foo"), LIMITS)


def test_reset_forgets_the_stop():
    p = ControllerParams(kind="cobotgear")
    c = make_controller(p, LIMITS)
    lost_run(c, p.stop_ramp_s)
    c.reset()
    out = c.step(make_state(Q0, np.zeros(6), FAR))
    assert out.mode is Mode.POSITION and np.abs(out.dq_radps).max() > 0.0
