"""``none``: the position controller alone, paper eqs. (1)-(3), the "without obstacle"
reference. It ignores the hand entirely: no avoidance, no free drive, no protective stop.

    e = x_R - x_G                           (1)  m
    v_PC = xdot_G - k_PC1 tanh(k_PC2 e)     (2)  m/s, |v_PC| <= v_max (sign corrected)
    qdot_PC = J^-1 v_PC                     (3)  rad/s, here damped least squares (base.py)
"""

from __future__ import annotations

from cobotgear_cli.controller.base import SafeController
from cobotgear_cli.controller.modes import Mode
from cobotgear_cli.controller.output import ControlOutput
from cobotgear_cli.controller.position import position_error, position_velocity
from cobotgear_cli.controller.state import ControlState
from cobotgear_cli.controller.vec3 import scale, v3


class PositionOnlyController(SafeController):
    """Eqs. (1)-(3) only; the hand is ignored (mode ``position`` always)."""

    def step(self, state: ControlState) -> ControlOutput:
        p = self.params
        robot = state.robot
        tcp = v3(robot.tcp_in_base)
        v = position_velocity(
            position_error(tcp, state.goal_in_base), state.goal_velocity_in_base, p
        )
        cmd = self.joint_command(state, v, robot.q.tolist())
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
