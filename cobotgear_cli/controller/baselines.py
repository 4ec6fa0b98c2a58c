"""Alternative controllers, one class each, sharing the interface of ``base.Controller``.

- ``none``: the position controller only, eqs. (1)-(3): the paper's "without obstacle"
  reference. It ignores the hand entirely (no avoidance, no free drive, no stop).
- ``apf``: the classic Khatib potential field: F_rep1 only (eq. 4) with the same blend,
  no obstacle types and no rotational forces.
- ``cobotgear-velocity``: the paper's future work, taking the hand's velocity into
  account. The law: the hand velocity v_O is estimated from the accepted tracker samples
  (finite difference, exponential smoothing with ``velocity_smoothing``); the controller
  acts on the predicted hand x_O + v_O * ``velocity_horizon_s`` (so the zones d_AT and
  d_ACT are entered earlier when the hand approaches, later when it withdraws), and adds
  to v_rep the hand's approach speed along n_RO: v_rep += max(0, -v_O . n_RO) * (-n_RO),
  so that the TCP backs off at least as fast as the hand comes (before saturation at
  v_max). With v_O = 0 it is the cobotgear controller.
"""

from __future__ import annotations

import numpy as np

from cobotgear_cli.controller.cobotgear import CobotGearController
from cobotgear_cli.controller.modes import Mode
from cobotgear_cli.controller.output import ControlOutput
from cobotgear_cli.controller.position import position_error, position_velocity
from cobotgear_cli.controller.state import ControlState
from cobotgear_cli.controller.vec3 import ZERO, Vec3, dot, scale, sub, v3


class PositionOnlyController(CobotGearController):
    """``none``: eqs. (1)-(3) only; the hand is ignored."""

    name = "none"

    def step(self, state: ControlState) -> ControlOutput:
        p = self.params
        robot = state.robot
        tcp = v3(robot.tcp_in_base)
        v = position_velocity(
            position_error(tcp, state.goal_in_base), state.goal_velocity_in_base, p
        )
        cmd = self._joint_command(state, v, robot.q.tolist())
        self._last_dq = cmd.dq_radps
        return ControlOutput(
            cmd.dq_radps,
            Mode.POSITION,
            scale(v, cmd.scale),
            float("nan"),
            float("nan"),
            0.0,
            cmd.scale,
            cmd.damping,
        )


class ApfController(CobotGearController):
    """``apf``: classic potential field, F_rep1 only, every obstacle treated alike."""

    name = "apf"
    use_obstacle_types = False


class VelocityAwareController(CobotGearController):
    """``cobotgear-velocity``: acts on the predicted hand and backs off at its speed."""

    name = "cobotgear-velocity"
    uses_hand_velocity = True

    def reset(self) -> None:
        super().reset()
        self._prev: tuple[Vec3, float] | None = None
        self._v_hand: Vec3 = ZERO

    def _predict(self, hand: Vec3, hand_stamp_s: float) -> Vec3:
        p = self.params
        if self._prev is not None and hand_stamp_s > self._prev[1]:
            dt = hand_stamp_s - self._prev[1]
            raw = scale(sub(hand, self._prev[0]), 1.0 / dt)
            a = p.velocity_smoothing
            self._v_hand = tuple(
                a * r + (1.0 - a) * o for r, o in zip(raw, self._v_hand, strict=True)
            )
        if self._prev is None or hand_stamp_s > self._prev[1]:
            self._prev = (hand, hand_stamp_s)
        if not all(np.isfinite(self._v_hand)):
            self._v_hand = ZERO
        h = p.velocity_horizon_s
        return (
            hand[0] + self._v_hand[0] * h,
            hand[1] + self._v_hand[1] * h,
            hand[2] + self._v_hand[2] * h,
        )

    def _extra_repulsion(self, n_ro: Vec3) -> Vec3:
        approach = -dot(self._v_hand, n_ro)  # > 0: the hand comes toward the TCP
        return scale(n_ro, -approach) if approach > 0.0 else ZERO
