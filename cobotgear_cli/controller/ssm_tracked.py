"""``ssm``: ISO/TS 15066 speed and separation monitoring with the measured human speed.

ISO/TS 15066 (clause 5.5.4.2.3) lets v_h be the human's measured speed in the direction of
the robot when the person is tracked; ISO 13855's constant 1.6/2.0 m/s is for an untracked
person (that version stays as ``ssm-iso13855``, controller/ssm.py). With x_R the TCP and
x_O the gated hand (m, base frame), the hand velocity v_O (m/s) estimated from the
accepted samples (``controller/velocity.py``: finite difference, smoothing
``velocity_smoothing``), and the unit vector u = (x_R - x_O) / |x_R - x_O| from the hand
to the TCP:

    v_h = max(0, v_O . u)                       (approach component only, m/s)
    S_p(v_r) = v_h (T_r + T_s) + v_r T_r + v_r T_s / 2 + C + Z_d + Z_r
    v_allow = max(0, S - v_h (T_r + T_s) - C - Z_d - Z_r) / (T_r + T_s / 2)

with S the separation (d_RO minus ``ssm_separation_offset_m``, m). The nominal velocity
v_PC of the position controller is scaled by k = min(1, v_allow / |v_PC|): it slows
continuously as S shrinks and stops (k = 0) at S = S_p(0). |v_PC| bounds the robot's
speed toward the person, so the bound holds for any direction of travel.
"""

from __future__ import annotations

import math

from cobotgear_cli.controller.base import SafeController
from cobotgear_cli.controller.modes import Mode
from cobotgear_cli.controller.output import ControlOutput
from cobotgear_cli.controller.params import ControllerParams, SsmParams
from cobotgear_cli.controller.position import position_error, position_velocity
from cobotgear_cli.controller.state import ControlState, JointLimits
from cobotgear_cli.controller.vec3 import Vec3, dot, norm, scale, sub
from cobotgear_cli.controller.velocity import HandVelocityPredictor


def directed_human_speed(v_hand_mps: Vec3, hand: Vec3, tcp: Vec3) -> float:
    """v_h = max(0, v_O . u), u the unit vector from the hand to the TCP (m/s)."""
    x = sub(tcp, hand)
    d = norm(x)
    if d < 1e-9:
        return norm(v_hand_mps)
    return max(0.0, dot(v_hand_mps, x) / d)


def protective_separation_measured(v_robot_mps: float, v_human_mps: float, p: SsmParams) -> float:
    """S_p (m) for the robot speed v_r and the directed human speed v_h (m/s)."""
    t_r, t_s = p.reaction_time_s, p.stopping_time_s
    return (
        v_human_mps * (t_r + t_s)
        + v_robot_mps * (t_r + t_s / 2.0)
        + p.intrusion_m
        + p.human_uncertainty_m
        + p.robot_uncertainty_m
    )


def allowed_speed_measured(separation_m: float, v_human_mps: float, p: SsmParams) -> float:
    """The largest v_r (m/s) with S_p(v_r, v_h) <= S; 0 at and inside S_p(0)."""
    rest = separation_m - protective_separation_measured(0.0, v_human_mps, p)
    if rest <= 0.0:
        return 0.0
    denom = p.reaction_time_s + p.stopping_time_s / 2.0
    return rest / denom if denom > 0.0 else math.inf


def speed_scale(speed_mps: float, v_allow_mps: float) -> float:
    """k = min(1, v_allow / |v|) (1 for a robot at rest)."""
    if speed_mps <= v_allow_mps:
        return 1.0
    return v_allow_mps / speed_mps if speed_mps > 0.0 else 1.0


class TrackedSsmController(SafeController):
    """SSM on the nominal path with the measured, directed human speed."""

    def __init__(self, params: ControllerParams, limits: JointLimits, *, name: str | None = None):
        self.predictor = HandVelocityPredictor(params)
        super().__init__(params, limits, name=name)

    def reset(self) -> None:
        super().reset()
        self.predictor.reset()

    def step(self, state: ControlState) -> ControlOutput:
        p = self.params
        t = state.t_s
        inputs = self.checked_inputs(state)
        if inputs is None:
            self.predictor.reset()
            return self.protective_stop(t)
        hand, tcp, q_list = inputs
        self.predictor.predict(hand, self.gate.stamp_s)
        v_h = directed_human_speed(self.predictor.velocity_mps, hand, tcp)
        d_ro = norm(sub(hand, tcp))
        separation = d_ro - p.ssm_separation_offset_m
        v = position_velocity(
            position_error(tcp, state.goal_in_base), state.goal_velocity_in_base, p
        )
        factor = speed_scale(norm(v), allowed_speed_measured(separation, v_h, p.ssm))
        v = scale(v, factor)
        cmd = self.joint_command(state, v, q_list)
        mode = Mode.POSITION if factor >= 1.0 else Mode.SSM_SLOW
        return ControlOutput(
            cmd.dq_radps,
            mode,
            scale(v, cmd.scale),
            d_ro,
            float("nan"),
            0.0,
            cmd.scale * factor,
            cmd.damping,
        )
