"""Position controller, paper eqs. (1) to (3)."""

from __future__ import annotations

import math
from collections.abc import Sequence

from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.controller.vec3 import Vec3, norm, saturate, scale, sub, v3


def position_error(tcp_in_base: Sequence[float], goal_in_base: Sequence[float]) -> Vec3:
    """Eq. (1): e = x_R - x_G, in metres."""
    return sub(v3(tcp_in_base), v3(goal_in_base))


def position_velocity(
    error_m: Sequence[float], goal_velocity_in_base: Sequence[float], params: ControllerParams
) -> Vec3:
    """Eq. (2), sign corrected: v_PC = xdot_G - k_PC1 tanh(k_PC2 e), then |v_PC| <= v_max.

    As printed, with e = x_R - x_G, eq. (2) adds +k_PC1 tanh(k_PC2 e) and drives the TCP
    away from the goal; the minus sign makes it converge (e . v_PC <= 0 for every e).
    ``tanh_form = "elementwise"`` applies tanh per axis as printed; ``"norm"`` applies it to
    |e| and keeps the direction of e, so that paths are straight lines. Eq. (3) is the
    joint-space mapping (joint_mapping.py).
    """
    e = v3(error_m)
    g = v3(goal_velocity_in_base)
    k1, k2 = params.k_pc1, params.k_pc2
    if params.tanh_form == "elementwise":
        v = (
            g[0] - k1 * math.tanh(k2 * e[0]),
            g[1] - k1 * math.tanh(k2 * e[1]),
            g[2] - k1 * math.tanh(k2 * e[2]),
        )
    else:
        dist = norm(e)
        if dist < 1e-12:
            v = g
        else:
            s = -k1 * math.tanh(k2 * dist) / dist
            v = (g[0] + s * e[0], g[1] + s * e[1], g[2] + s * e[2])
    return saturate(v, params.v_max)


__all__ = ["position_error", "position_velocity", "saturate", "scale"]
