"""The paper's controller (section II-B): position control, two-type APF avoidance, and
free drive, chosen by the behaviour tree of Fig. 2."""

from __future__ import annotations

import math

import numpy as np

from cobotgear_cli.controller.blend import blend_velocity, blend_weight
from cobotgear_cli.controller.joint_mapping import map_to_joints, orientation_error
from cobotgear_cli.controller.modes import Mode, ModeSelector
from cobotgear_cli.controller.output import ControlOutput
from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.controller.position import position_error, position_velocity
from cobotgear_cli.controller.repulsive import repulsive_force, repulsive_velocity
from cobotgear_cli.controller.state import ControlState, HandEstimate, JointLimits
from cobotgear_cli.controller.vec3 import ZERO, Vec3, dot, finite, norm, saturate, scale, sub, v3

_DOWN: Vec3 = (0.0, 0.0, -1.0)


def usable_hand(hand: HandEstimate | None, t_s: float, timeout_s: float) -> Vec3 | None:
    """The hand position if the estimate is valid, finite and fresh, else None."""
    if hand is None or not hand.valid:
        return None
    if not math.isfinite(hand.stamp_s) or t_s - hand.stamp_s > timeout_s:
        return None
    try:
        p = v3(hand.position_in_base)
    except (TypeError, ValueError, IndexError):
        return None
    return p if finite(p) else None


class CobotGearController:
    """Position controller + type-1/type-2 APF avoidance + free drive (paper, Fig. 2)."""

    name = "cobotgear"

    def __init__(self, params: ControllerParams, limits: JointLimits):
        self.params = params
        self.limits = limits
        self.selector = ModeSelector(
            params.d_at,
            params.d_act,
            params.d_dct,
            params.theta_obs_deg,
            params.type_hysteresis_deg,
        )
        self._last_v: Vec3 = ZERO
        self._base_ref: Vec3 | None = None
        self._speed_limits = tuple(limits.speed_radps.tolist())

    def reset(self) -> None:
        self.selector.reset()
        self._last_v = ZERO
        self._base_ref = None

    def _stop(self, mode: Mode, d_ro: float) -> ControlOutput:
        self._last_v = ZERO
        return ControlOutput(np.zeros(6), mode, np.zeros(3), d_ro, float("nan"), 0.0, 0.0, 0.0)

    def step(self, state: ControlState) -> ControlOutput:
        p = self.params
        robot = state.robot
        hand = usable_hand(state.hand, state.t_s, p.hand_timeout_s)
        tcp = v3(robot.tcp_in_base)
        if hand is None or not finite(tcp) or not finite(robot.q):
            self.selector.select(None, 0.0)
            return self._stop(Mode.PROTECTIVE_STOP, float("nan"))

        x_ro = sub(hand, tcp)
        d_ro = norm(x_ro)
        n_ro = scale(x_ro, 1.0 / d_ro) if d_ro > 1e-9 else _DOWN

        error = position_error(tcp, state.goal_in_base)
        v_pc = position_velocity(error, state.goal_velocity_in_base, p)

        if p.velocity_source == "measured":
            v_r = v3(robot.tcp_velocity_in_base)
            if not finite(v_r):
                v_r = ZERO
        else:
            v_r = self._last_v
        speed_r = norm(v_r)
        v_dir = v_r if speed_r > p.v_rest_mps else v_pc  # v_R undefined at rest (I5)
        if p.angle_velocity == "nominal":
            v_cls = v_pc
        elif p.angle_velocity == "commanded":
            v_cls = self._last_v
        else:
            v_cls = v3(robot.tcp_velocity_in_base)
        speed_cls = norm(v_cls)
        if speed_cls <= p.v_rest_mps:
            v_cls = v_pc
            speed_cls = norm(v_pc)
        cos_angle = dot(v_cls, n_ro) / speed_cls if speed_cls > p.v_rest_mps else -1.0

        mode = self.selector.select(d_ro, cos_angle)
        if mode is Mode.FREE_DRIVE:
            self._base_ref = None
            return self._stop(Mode.FREE_DRIVE, d_ro)

        weight = 0.0
        degenerate = False
        if mode is Mode.POSITION:
            self._base_ref = None
            v = v_pc
        else:
            dist_goal = norm(error)
            n_rg = scale(error, -1.0 / dist_goal) if dist_goal > 1e-9 else ZERO
            imminent = mode is Mode.AVOID_TYPE1
            if p.base_reference == "axis":  # toward the base's vertical axis
                toward_base = (-tcp[0], -tcp[1], 0.0)
            else:  # toward the base origin, -x_R as printed
                toward_base = (-tcp[0], -tcp[1], -tcp[2])
            if p.c_rule == "latched":
                if self._base_ref is None and imminent:
                    self._base_ref = toward_base
                toward_base = self._base_ref or toward_base
            force = repulsive_force(imminent, n_ro, d_ro, v_dir, n_rg, toward_base, p)
            degenerate = force.degenerate
            v_rep = repulsive_velocity(v_r, force.total, p)
            weight = blend_weight(d_ro, p)
            v = blend_velocity(v_pc, v_rep, weight)
        v = saturate(v, p.v_max)

        omega = saturate(
            scale(orientation_error(robot.tcp_rot_in_base, state.goal_rot_in_base), p.k_ori),
            p.omega_max_radps,
        )
        cmd = map_to_joints(
            robot.jacobian_in_base,
            (*v, *omega),
            self._speed_limits,
            p.dls_lambda_max,
            p.dls_w0,
            robot.manipulability,
        )
        v_out = scale(v, cmd.scale)
        self._last_v = v_out
        return ControlOutput(
            cmd.dq_radps,
            mode,
            np.array(v_out),
            d_ro,
            cos_angle,
            weight,
            cmd.scale,
            cmd.damping,
            degenerate,
        )
