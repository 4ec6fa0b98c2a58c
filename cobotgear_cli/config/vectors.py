"""Position checks shared by the config models: finite vectors, and hands within the
workspace (``WORKSPACE_RADIUS_M`` of the robot base)."""

from __future__ import annotations

import math

Vec3 = tuple[float, float, float]

#: Hand positions farther than this from the robot base (m) are refused (a UR10 reaches
#: 1.3 m; a number like 1e308 is a typo, and breaks the physics).
WORKSPACE_RADIUS_M = 3.0


def finite_vec(v: Vec3) -> Vec3:
    if not all(math.isfinite(x) for x in v):
        raise ValueError("must be three finite numbers")
    return v


def hand_vec(v: Vec3) -> Vec3:
    """``v`` if finite and within ``WORKSPACE_RADIUS_M`` of the base, else ValueError."""
    finite_vec(v)
    dist = math.hypot(*v)
    if dist > WORKSPACE_RADIUS_M:
        raise ValueError(
            f"{list(v)} is {dist:.3g} m from the robot base (at most {WORKSPACE_RADIUS_M} m)"
        )
    return v
