"""The SSM speed factor over robot points and human bodies (ISO/TS 15066 5.5.4, with the
measured human speed), shared by ``ssm`` (on the position controller's nominal command)
and ``cobotgear-ssm`` (on ``cobotgear-arm``'s command).

With x_R the TCP and x_O a tracked human point (m, base frame), its velocity v_O (m/s), and
u = (x_R - x_O) / |x_R - x_O| the unit vector from the person to the robot:

    v_h = max(0, v_O . u)                       (approach component only, m/s)
    S_p(v_r) = v_h (T_r + T_s) + v_r T_r + v_r T_s / 2 + C + Z_d + Z_r
    v_allow = max(0, S - v_h (T_r + T_s) - C - Z_d - Z_r) / (T_r + T_s / 2)

with S the separation (m). A joint command qdot is scaled by one factor

    k = min over robot points i, human bodies b of min(1, v_allow(S_ib, v_h,ib) / |J_i qdot|),

so every point slows continuously as its separation shrinks and the robot stops (k = 0)
when any S_ib reaches S_p(0). A point's full speed |J_i qdot| bounds its speed toward the
person, so the bound holds for any direction. A segment takes its faster end.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from cobotgear_cli.controller.arm_law import HumanBody, closest_pair
from cobotgear_cli.controller.params import SsmParams
from cobotgear_cli.controller.state import PointJacobian
from cobotgear_cli.controller.vec3 import ZERO, Vec3, dot, norm, sub, v3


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


def ssm_factor(
    points: Sequence[PointJacobian],
    bodies: Sequence[HumanBody],
    speeds: dict[str, Vec3],
    dq_radps: np.ndarray,
    p: SsmParams,
) -> float:
    """k in [0, 1]: the largest uniform factor of ``dq_radps`` that keeps every robot point
    at or below its allowed speed toward every human body (module docstring)."""
    factor = 1.0
    for cp in points:
        for body in bodies:
            c = closest_pair(cp, body)
            v_r = float(np.linalg.norm(c.jacobian @ dq_radps))
            ends = body.ends or (body.name,)
            hp, rp = v3(c.human_point), v3(c.robot_point)
            v_h = max(
                (directed_human_speed(speeds.get(e, ZERO), hp, rp) for e in ends),
                default=0.0,
            )
            k = speed_scale(v_r, allowed_speed_measured(c.surface_m, v_h, p))
            factor = min(factor, k if math.isfinite(k) else 0.0)
    return factor
