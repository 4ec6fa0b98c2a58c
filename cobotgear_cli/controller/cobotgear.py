"""The paper's controller (section II-B): position control, two-type APF avoidance, and
free drive, chosen by the behaviour tree of Fig. 2; wrapped in the safety layer that
stops it on lost tracking (mode ``protective_stop``)."""

from __future__ import annotations

import math

import numpy as np

from cobotgear_cli.controller.blend import blend_velocity, blend_weight
from cobotgear_cli.controller.joint_mapping import (
    JointCommand,
    map_to_joints,
    orientation_error,
    singularity_scale,
)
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


class HandGate:
    """Rejects hand samples farther from the last accepted one than a hand moving at
    ``gate_speed_mps`` could have gone, plus ``gate_noise_m``. After ``gate_reacquire_s``
    of rejections the new pose is accepted (the hand, or the tracker's offset, really
    moved). Accepted samples age: once the last one is older than the timeout, there is
    no usable hand."""

    __slots__ = ("_p", "_rejected_since", "_stamp", "params")

    def __init__(self, params: ControllerParams):
        self.params = params
        self.reset()

    def reset(self) -> None:
        self._p: Vec3 | None = None
        self._stamp = -math.inf
        self._rejected_since: float | None = None

    @property
    def stamp_s(self) -> float:
        """Stamp of the last accepted sample (s)."""
        return self._stamp

    def accept(self, hand: HandEstimate | None, t_s: float) -> Vec3 | None:
        p = self.params
        fresh = usable_hand(hand, t_s, p.hand_timeout_s)
        if fresh is not None and hand is not None:
            if self._p is None or hand.stamp_s <= self._stamp:
                if self._p is None or hand.stamp_s > self._stamp:
                    self._p, self._stamp = fresh, hand.stamp_s
                return self._p if t_s - self._stamp <= p.hand_timeout_s else None
            jump = norm(sub(fresh, self._p))
            if jump <= p.gate_speed_mps * (hand.stamp_s - self._stamp) + p.gate_noise_m:
                self._p, self._stamp, self._rejected_since = fresh, hand.stamp_s, None
                return fresh
            if self._rejected_since is None:
                self._rejected_since = t_s
            if t_s - self._rejected_since >= p.gate_reacquire_s:
                self._p, self._stamp, self._rejected_since = fresh, hand.stamp_s, None
                return fresh
        if self._p is not None and t_s - self._stamp <= p.hand_timeout_s:
            return self._p
        return None


class CobotGearController:
    """Position controller + type-1/type-2 APF avoidance + free drive (paper, Fig. 2).

    Subclasses change one thing each (``controller/baselines.py``): ``use_obstacle_types``
    (False: every obstacle is type 2, classic APF), ``_predict`` (where the hand is taken
    to be) and ``_extra_repulsion`` (a velocity added to v_rep).
    """

    name = "cobotgear"
    use_obstacle_types = True
    uses_hand_velocity = False  # True: _predict and _extra_repulsion are applied

    def _predict(self, hand: Vec3, hand_stamp_s: float) -> Vec3:
        return hand

    def _extra_repulsion(self, n_ro: Vec3) -> Vec3:
        return ZERO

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
        self.gate = HandGate(params)
        self._speed_limits = tuple(limits.speed_radps.tolist())
        self._lower = tuple(limits.lower_rad.tolist())
        self._upper = tuple(limits.upper_rad.tolist())
        self.reset()

    def reset(self) -> None:
        self.selector.reset()
        self.gate.reset()
        self._last_v: Vec3 = ZERO
        self._base_ref: Vec3 | None = None
        self._last_dq = np.zeros(6)
        self._lost_since: float | None = None
        self._dq_at_loss = np.zeros(6)
        self._last_t: float | None = None

    def _protective_stop(self, t_s: float) -> ControlOutput:
        """Ramp the last joint command linearly to zero over ``stop_ramp_s``.

        The command issued at a tick is held until the next one, so the ramp is evaluated
        one control period ahead: the commands reach zero within ``stop_ramp_s`` of the
        first tick without a usable hand.
        """
        period = t_s - self._last_t if self._last_t is not None else 0.0
        if self._lost_since is None:
            self._lost_since = t_s
            self._dq_at_loss = self._last_dq.copy()
        ramp = 1.0 - (t_s - self._lost_since + max(period, 0.0)) / self.params.stop_ramp_s
        dq = self._dq_at_loss * ramp if ramp > 1e-9 else np.zeros(6)
        if not np.isfinite(dq).all():
            dq = np.zeros(6)
        self._last_dq = dq
        self._last_v = ZERO
        self._last_t = t_s
        return ControlOutput(
            dq, Mode.PROTECTIVE_STOP, ZERO, float("nan"), float("nan"), 0.0, 0.0, 0.0
        )

    def _zero(self, mode: Mode, d_ro: float, t_s: float) -> ControlOutput:
        self._last_v = ZERO
        self._last_dq = np.zeros(6)
        self._last_t = t_s
        return ControlOutput(np.zeros(6), mode, ZERO, d_ro, float("nan"), 0.0, 0.0, 0.0)

    def _joint_command(self, state: ControlState, v: Vec3, q_list: list[float]) -> JointCommand:
        """The linear TCP velocity ``v`` plus the orientation hold, mapped to joint speeds
        with DLS, singularity slowing, the joint-limit margin and the speed limits."""
        p = self.params
        robot = state.robot
        omega = saturate(
            scale(orientation_error(robot.tcp_rot_in_base, state.goal_rot_in_base), p.k_ori),
            p.omega_max_radps,
        )
        w = robot.manipulability
        extra = 1.0
        if not (w >= p.singular_check_w):  # near a singularity (or w not finite)
            extra = (
                singularity_scale(
                    robot.jacobian_in_base, p.singular_cond_slow, p.singular_cond_stop
                )
                if math.isfinite(w)
                else 0.0
            )
        return map_to_joints(
            robot.jacobian_in_base,
            (*v, *omega),
            self._speed_limits,
            p.dls_lambda_max,
            p.dls_w0,
            w,
            extra,
            (q_list, self._lower, self._upper, p.joint_limit_margin_rad),
        )

    def _checked_inputs(self, state: ControlState) -> tuple[Vec3, Vec3, list[float]] | None:
        """(hand, tcp, q) when the gated hand and the robot state are usable, else None
        (then the caller enters the protective stop)."""
        hand = self.gate.accept(state.hand, state.t_s)
        tcp = v3(state.robot.tcp_in_base)
        q_list = state.robot.q.tolist()
        if hand is None or not finite(tcp) or not finite(q_list):
            return None
        self._lost_since = None
        return hand, tcp, q_list

    def step(self, state: ControlState) -> ControlOutput:
        p = self.params
        robot = state.robot
        t = state.t_s
        inputs = self._checked_inputs(state)
        if inputs is None:
            self.selector.select(None, 0.0)
            self._base_ref = None
            return self._protective_stop(t)
        hand, tcp, q_list = inputs
        if self.uses_hand_velocity:
            hand = self._predict(hand, self.gate.stamp_s)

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
            v_cls = v_r
        speed_cls = norm(v_cls)
        if speed_cls <= p.v_rest_mps:
            v_cls = v_pc
            speed_cls = norm(v_pc)
        cos_angle = dot(v_cls, n_ro) / speed_cls if speed_cls > p.v_rest_mps else -1.0

        mode = self.selector.select(d_ro, cos_angle)
        if mode is Mode.AVOID_TYPE1 and not self.use_obstacle_types:
            mode = Mode.AVOID_TYPE2
        if mode is Mode.FREE_DRIVE:
            self._base_ref = None
            return self._zero(Mode.FREE_DRIVE, d_ro, t)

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
            if self.uses_hand_velocity:
                ex = self._extra_repulsion(n_ro)
                v_rep = (v_rep[0] + ex[0], v_rep[1] + ex[1], v_rep[2] + ex[2])
            weight = blend_weight(d_ro, p)
            v = blend_velocity(v_pc, v_rep, weight)
        v = saturate(v, p.v_max)

        cmd = self._joint_command(state, v, q_list)
        dq = cmd.dq_radps
        total = cmd.scale
        v_out = scale(v, total)
        self._last_v = v_out
        self._last_dq = dq
        self._last_t = t
        return ControlOutput(
            dq, mode, v_out, d_ro, cos_angle, weight, total, cmd.damping, degenerate
        )
