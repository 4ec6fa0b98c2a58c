"""``ssm-iso13855``: ISO/TS 15066 speed and separation monitoring on the nominal path, with
ISO 13855's constant human speed (the measured-speed version is ``ssm``, ssm_tracked.py).

Not in the paper: the standard's alternative, for comparison. The TCP follows the position
controller's path (eqs. 1-3); its speed is scaled so that the separation S (m, TCP to hand
surface: d_RO minus ``ssm_separation_offset_m``) stays above the protective separation
distance (m)

    S_p(v_r) = S_h + S_r + S_s + C + Z_d + Z_r
    S_h = v_h (T_r + T_s), S_r = v_r T_r, S_s = v_r T_s / 2,

with the robot speed v_r (m/s), the reaction and stopping times T_r, T_s (s), the intrusion
distance C and the uncertainties Z_d, Z_r (m), and the human speed v_h = 1.6 m/s beyond
0.5 m and 2.0 m/s within (ISO 13855). Solving S_p(v_r) <= S for
v_r gives the allowed speed v_allow = (S - S_h - C - Z_d - Z_r) / (T_r + T_s / 2), and the
nominal velocity is scaled by min(1, v_allow / |v_PC|). Mode ``ssm_slow`` marks ticks with
a scale below 1. Defaults of T_r and T_s: docs/controllers.md.
"""

from __future__ import annotations

from cobotgear_cli.controller.base import SafeController
from cobotgear_cli.controller.modes import Mode
from cobotgear_cli.controller.output import ControlOutput
from cobotgear_cli.controller.params import SsmParams
from cobotgear_cli.controller.position import position_error, position_velocity
from cobotgear_cli.controller.state import ControlState
from cobotgear_cli.controller.vec3 import norm, scale, sub


def human_speed(separation_m: float, p: SsmParams) -> float:
    """v_h (m/s) at the separation S (m): ISO 13855's 2.0 m/s within 0.5 m, else 1.6."""
    return p.human_speed_near_mps if separation_m < p.near_m else p.human_speed_mps


def protective_separation(v_robot_mps: float, separation_m: float, p: SsmParams) -> float:
    """S_p for a robot speed v_r (m/s) at the current separation (m)."""
    t_r, t_s = p.reaction_time_s, p.stopping_time_s
    s_h = human_speed(separation_m, p) * (t_r + t_s)
    s_r = v_robot_mps * t_r
    s_s = v_robot_mps * t_s / 2.0
    return s_h + s_r + s_s + p.intrusion_m + p.human_uncertainty_m + p.robot_uncertainty_m


def allowed_speed(separation_m: float, p: SsmParams) -> float:
    """The largest v_r (m/s) with S_p(v_r) <= S (m): v_allow = (S - S_h - C - Z_d - Z_r) /
    (T_r + T_s / 2); 0 when even a standing robot is too close."""
    t_r, t_s = p.reaction_time_s, p.stopping_time_s
    rest = separation_m - protective_separation(0.0, separation_m, p)
    denom = t_r + t_s / 2.0
    if rest <= 0.0:
        return 0.0
    return rest / denom if denom > 0.0 else float("inf")


class SsmController(SafeController):
    """Speed and separation monitoring: the nominal path, slowed to keep S >= S_p."""

    def step(self, state: ControlState) -> ControlOutput:
        p = self.params
        t = state.t_s
        inputs = self.checked_inputs(state)
        if inputs is None:
            return self.protective_stop(t)
        hand, tcp, q_list = inputs
        d_ro = norm(sub(hand, tcp))
        separation = d_ro - p.ssm_separation_offset_m
        v = position_velocity(
            position_error(tcp, state.goal_in_base), state.goal_velocity_in_base, p
        )
        speed = norm(v)
        v_allow = allowed_speed(separation, p.ssm)
        factor = 1.0 if speed <= v_allow else (v_allow / speed if speed > 0.0 else 1.0)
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
