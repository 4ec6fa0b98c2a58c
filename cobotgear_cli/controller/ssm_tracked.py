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

with S the separation (m). The joint command qdot of the position controller's nominal
velocity v_PC is scaled by one factor

    k = min over robot points i, human bodies b of min(1, v_allow(S_ib, v_h,ib) / |J_i qdot|),

so every point slows continuously as its separation shrinks and the robot stops (k = 0)
when any S_ib reaches S_p(0). The robot points are the control points of
``cobotgear-arm`` (robot/model.py, with their link radii) when the state carries them,
else the TCP; the human bodies are the tracked points and segments (``state.human_points``)
or the gated hand, a sphere of radius ``ssm_separation_offset_m``. A point's full speed
|J_i qdot| bounds its speed toward the person, so the bound holds for any direction.
Each tracked point has its own velocity estimate; a segment takes the faster end.
"""

from __future__ import annotations

import math

import numpy as np

from cobotgear_cli.controller.arm import human_bodies
from cobotgear_cli.controller.arm_law import closest_pair
from cobotgear_cli.controller.modes import Mode
from cobotgear_cli.controller.output import ControlOutput
from cobotgear_cli.controller.params import SsmParams
from cobotgear_cli.controller.state import ControlState
from cobotgear_cli.controller.tracked_nominal import TrackedNominalController, robot_points
from cobotgear_cli.controller.vec3 import ZERO, Vec3, dot, norm, scale, sub, v3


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


class TrackedSsmController(TrackedNominalController):
    """SSM on the nominal path with the measured, directed human speed, over the whole arm
    when the state carries the control points (else the TCP alone)."""

    def step(self, state: ControlState) -> ControlOutput:
        t = state.t_s
        nom = self.nominal(state)
        if nom is None:
            return self.protective_stop(t)
        hand, tcp, speeds, v, cmd = nom.hand, nom.tcp, nom.speeds, nom.v, nom.cmd
        factor = self._scale(state, hand, speeds, cmd.dq_radps)
        dq = cmd.dq_radps * factor
        self.record_command(dq, t)
        mode = Mode.POSITION if factor >= 1.0 else Mode.SSM_SLOW
        return ControlOutput(
            dq,
            mode,
            scale(v, cmd.scale * factor),
            norm(sub(hand, tcp)),
            float("nan"),
            0.0,
            cmd.scale * factor,
            cmd.damping,
        )

    def _scale(
        self, state: ControlState, hand: Vec3, speeds: dict[str, Vec3], dq: np.ndarray
    ) -> float:
        """k = min over robot points i and human bodies b of min(1, v_allow(S_ib, v_h,ib) /
        |J_i qdot|): the nominal joint command slowed by one factor."""
        p = self.params
        points = robot_points(state.robot)
        bodies = human_bodies(state, hand, p.ssm_separation_offset_m)
        factor = 1.0
        for cp in points:
            for body in bodies:
                c = closest_pair(cp, body)
                v_r = float(np.linalg.norm(c.jacobian @ dq))
                ends = body.ends or (body.name,)
                hp, rp = v3(c.human_point), v3(c.robot_point)
                v_h = max(
                    (directed_human_speed(speeds.get(e, ZERO), hp, rp) for e in ends),
                    default=0.0,
                )
                k = speed_scale(v_r, allowed_speed_measured(c.surface_m, v_h, p.ssm))
                factor = min(factor, k if math.isfinite(k) else 0.0)
        return factor
