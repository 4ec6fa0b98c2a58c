"""The shared front of the controllers that filter the position controller's nominal
command against the tracked human (``ssm``, ``cbf``): the human point speeds, the safety
gate, the nominal velocity of eqs. (1)-(2) and its joint command."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from cobotgear_cli.controller.base import SafeController
from cobotgear_cli.controller.human_speeds import HumanSpeeds
from cobotgear_cli.controller.joint_mapping import JointCommand
from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.controller.position import position_error, position_velocity
from cobotgear_cli.controller.state import ControlState, JointLimits, PointJacobian, RobotState
from cobotgear_cli.controller.vec3 import Vec3


@dataclass(frozen=True, slots=True)
class Nominal:
    """One tick's gated inputs, the human point speeds (m/s), the nominal TCP velocity
    v_PC (m/s) and its joint command."""

    hand: Vec3
    tcp: Vec3
    q_list: list[float]
    speeds: dict[str, Vec3]
    v: Vec3
    cmd: JointCommand


def robot_points(robot: RobotState) -> tuple[PointJacobian, ...]:
    """The link control points of the state, or the TCP alone when it carries none."""
    if robot.point_jacobians is not None:
        return robot.point_jacobians
    return (PointJacobian("tcp", robot.tcp_in_base, robot.jacobian_in_base[:3]),)


class TrackedNominalController(SafeController):
    """A SafeController that estimates the tracked points' speeds and starts every tick
    from the position controller's nominal command."""

    needs_point_jacobians: ClassVar[bool] = True

    def __init__(self, params: ControllerParams, limits: JointLimits, *, name: str | None = None):
        self.speeds = HumanSpeeds(params)
        super().__init__(params, limits, name=name)

    def reset(self) -> None:
        super().reset()
        self.speeds.reset()

    def nominal(self, state: ControlState) -> Nominal | None:
        """The tick's :class:`Nominal`, or None (speeds forgotten) when the inputs are not
        usable: the caller then returns :meth:`protective_stop`."""
        inputs = self.checked_inputs(state)
        if inputs is None:
            self.speeds.reset()
            return None
        hand, tcp, q_list = inputs
        speeds = self.speeds.all(state, hand, self.gate.stamp_s)
        p = self.params
        v = position_velocity(
            position_error(tcp, state.goal_in_base), state.goal_velocity_in_base, p
        )
        return Nominal(hand, tcp, q_list, speeds, v, self.joint_command(state, v, q_list))
