"""From a Cartesian TCP command to joint speeds for the 6-DoF arm.

The paper writes qdot = J^-1 v with a 3-D v. The tool maps a full 6-D twist (the linear
velocity plus an angular velocity that holds the tool orientation) with damped least
squares, qdot = J^T (J J^T + lambda^2 I)^-1 twist, the damping growing as the
manipulability w = |det J| falls below w0: lambda^2 = (1 - (w/w0)^2) lambda_max^2. One
uniform factor then scales all joints so that every joint speed limit holds; the
direction of qdot is kept.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_EYE6 = np.eye(6)


@dataclass(frozen=True, slots=True)
class JointCommand:
    """Joint speeds (rad/s) with the damping and the uniform scale that produced them."""

    dq_radps: np.ndarray
    damping: float
    scale: float
    manipulability: float


def orientation_error(rot_in_base: np.ndarray, rot_goal_in_base: np.ndarray) -> np.ndarray:
    """Rotation vector (rad, base frame) that turns ``rot_in_base`` into the goal rotation."""
    r = rot_goal_in_base @ rot_in_base.T
    cos_a = max(-1.0, min(1.0, 0.5 * (r[0, 0] + r[1, 1] + r[2, 2] - 1.0)))
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    sin2 = float(np.linalg.norm(axis))  # = 2 sin(angle)
    angle = float(np.arctan2(0.5 * sin2, cos_a))
    if sin2 < 1e-9:
        if cos_a > 0.0:
            return np.zeros(3)
        # 180 degrees: axis from the diagonal
        d = np.sqrt(np.clip((np.diag(r) + 1.0) / 2.0, 0.0, None))
        return np.pi * d
    return axis * (angle / sin2)


def damped_least_squares(
    jacobian: np.ndarray, twist: np.ndarray, lambda_max: float, w0: float
) -> tuple[np.ndarray, float, float]:
    """qdot = J^T (J J^T + lambda^2 I)^-1 twist with manipulability-dependent damping."""
    jjt = jacobian @ jacobian.T
    w = float(abs(np.linalg.det(jacobian)))
    lam2 = (1.0 - (w / w0) ** 2) * lambda_max * lambda_max if w < w0 else 0.0
    dq = jacobian.T @ np.linalg.solve(jjt + lam2 * _EYE6, twist)
    return dq, lam2, w


def uniform_speed_scale(dq_radps: np.ndarray, limits_radps: np.ndarray) -> float:
    """The largest factor s <= 1 with |s dq_i| <= limit_i for every joint."""
    ratio = float(np.max(np.abs(dq_radps) / limits_radps))
    return 1.0 / ratio if ratio > 1.0 else 1.0


def map_to_joints(
    jacobian: np.ndarray,
    twist: np.ndarray,
    limits_radps: np.ndarray,
    lambda_max: float,
    w0: float,
) -> JointCommand:
    """DLS mapping then uniform scaling; a non-finite result becomes a zero command."""
    if not (np.all(np.isfinite(jacobian)) and np.all(np.isfinite(twist))):
        return JointCommand(np.zeros(6), float("nan"), 0.0, 0.0)
    try:
        dq, lam2, w = damped_least_squares(jacobian, twist, lambda_max, w0)
    except np.linalg.LinAlgError:
        return JointCommand(np.zeros(6), float("nan"), 0.0, 0.0)
    if not np.all(np.isfinite(dq)):
        return JointCommand(np.zeros(6), lam2, 0.0, w)
    s = uniform_speed_scale(dq, limits_radps)
    out = dq * s
    # Rounding can leave |out_i| a hair above its limit; clip as the last word.
    np.clip(out, -limits_radps, limits_radps, out=out)
    return JointCommand(out, lam2, s, w)
