"""Position controller, paper eqs. (1) to (3)."""

from __future__ import annotations

import numpy as np

from cobotgear_cli.controller.params import ControllerParams


def position_error(tcp_in_base: np.ndarray, goal_in_base: np.ndarray) -> np.ndarray:
    """Eq. (1): e = x_R - x_G, in metres."""
    return tcp_in_base - goal_in_base


def position_velocity(
    error_m: np.ndarray, goal_velocity_in_base: np.ndarray, params: ControllerParams
) -> np.ndarray:
    """Eq. (2), sign corrected: v_PC = xdot_G - k_PC1 tanh(k_PC2 e), then |v_PC| <= v_max.

    As printed, with e = x_R - x_G, eq. (2) adds +k_PC1 tanh(k_PC2 e) and drives the TCP
    away from the goal; the minus sign makes it converge (docs/interpretation.md, I1).
    ``tanh_form = "elementwise"`` applies tanh per axis as printed; ``"norm"`` applies it to
    |e| and keeps the direction of e, so that paths are straight lines.
    """
    if params.tanh_form == "elementwise":
        v = goal_velocity_in_base - params.k_pc1 * np.tanh(params.k_pc2 * error_m)
    else:
        dist = float(np.linalg.norm(error_m))
        if dist < 1e-12:
            v = goal_velocity_in_base.copy()
        else:
            v = goal_velocity_in_base - params.k_pc1 * np.tanh(params.k_pc2 * dist) * (
                error_m / dist
            )
    return saturate(v, params.v_max)


def saturate(v: np.ndarray, v_max: float) -> np.ndarray:
    """Scale ``v`` down to norm ``v_max`` when it is longer (direction kept)."""
    speed = float(np.linalg.norm(v))
    if speed > v_max:
        return v * (v_max / speed)
    return v
