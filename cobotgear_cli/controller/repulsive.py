"""Repulsive fields of the collision avoidance, paper eqs. (4) to (12), (14) and (15).

Vectors are in the base frame. ``n_ro`` is the unit vector from the TCP to the obstacle
(the paper's Robot-Obstacle vector), so F_rep1 = -k n_ro / rho^2 points away from it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.controller.vec3 import ZERO, Vec3, add, cross, dot, norm, scale, sub, v3

_BASE_Z: Vec3 = (0.0, 0.0, 1.0)
_BASE_X: Vec3 = (1.0, 0.0, 0.0)


class RotationalTerm(NamedTuple):
    """One rotational force direction of eqs. (5)-(7) or (8)-(10): the unit vector
    c * n_b, the constant c, and whether the printed cross products degenerated so that
    the fallback direction was used."""

    direction: Vec3
    c: float
    degenerate: bool


def clamp_rho(rho_m: float, params: ControllerParams) -> float:
    """rho used in the 1/rho^2 laws, floored at ``rho_min_m`` so they stay finite."""
    return rho_m if rho_m > params.rho_min_m else params.rho_min_m


def f_rep1(n_ro: Sequence[float], rho_m: float, params: ControllerParams) -> Vec3:
    """Eq. (4): F_rep1 = -k_CA1 / rho^2 * n_RO (classic Khatib-style radial repulsion)."""
    r = clamp_rho(rho_m, params)
    return scale(v3(n_ro), -params.k_ca1 / (r * r))


def _perpendicular_part(v: Vec3, n: Vec3) -> Vec3:
    return sub(v, scale(n, dot(v, n)))


def toward_base_perpendicular(n_ro: Sequence[float], toward_base: Sequence[float]) -> Vec3:
    """Unit vector perpendicular to n_RO that points most along ``toward_base`` (-x_R).

    The fallback when the printed cross products vanish. If ``toward_base`` is itself
    parallel to n_RO, the base z axis, then the base x axis, give the direction.
    """
    n = v3(n_ro)
    for candidate in (v3(toward_base), _BASE_Z, _BASE_X):
        p = _perpendicular_part(candidate, n)
        length = norm(p)
        if length > 1e-6 * max(1.0, norm(candidate)):
            return scale(p, 1.0 / length)
    raise AssertionError("unreachable: two orthogonal axes are never both parallel to n")


def _sense(direction: Vec3, toward_base: Sequence[float], sense: float | None) -> float:
    """The constant c of eqs. (7) and (10): +1 when ``direction`` points toward the base
    (angle below pi/2), else -1; a latched ``sense`` (the episode's first) replaces the
    rule."""
    if sense is not None:
        return sense
    return 1.0 if dot(direction, v3(toward_base)) > 0.0 else -1.0


def rotational_direction(
    aux: Sequence[float],
    n_ro: Sequence[float],
    toward_base: Sequence[float],
    sense: float | None = None,
) -> RotationalTerm:
    """Eqs. (5)-(6) and (8)-(9) with the c rule: the oriented unit vector c * n_b.

    a = aux x n_RO, b = a x n_RO (so b = -(aux perpendicular to n_RO)); c = +1 when the
    angle between n_b and the robot-base direction ``toward_base`` (the paper's -x_R) is
    below pi/2, else -1. When aux is (nearly) parallel to n_RO, or zero, a and b vanish:
    the head-on case that the type-1 branch exists for. Then the direction is the one
    perpendicular to n_RO that points most toward the base, which is what the c rule
    selects anyway. ``sense`` given: c is that value (latched for the episode).
    """
    aux3, n = v3(aux), v3(n_ro)
    b = cross(cross(aux3, n), n)
    norm_b = norm(b)
    size = norm(aux3)
    if size < 1e-12 or norm_b <= 1e-6 * size:
        return RotationalTerm(toward_base_perpendicular(n, toward_base), 1.0, True)
    n_b = scale(b, 1.0 / norm_b)
    c = _sense(n_b, toward_base, sense)
    return RotationalTerm(scale(n_b, c), c, False)


def horizontal(v: Sequence[float]) -> Vec3:
    """``v`` with its base-z component removed (its projection on the horizontal plane)."""
    return (float(v[0]), float(v[1]), 0.0)


def horizontal_direction(
    aux: Sequence[float],
    n_ro: Sequence[float],
    toward_base: Sequence[float],
    sense: float | None = None,
) -> RotationalTerm:
    """The ``rotation_plane = "horizontal"`` reading: eqs. (5)-(6) / (8)-(9) and the
    c rule applied to the horizontal projections of ``aux``, n_RO and ``toward_base``, so
    that the rotational force lies along the horizontal tangent t = n_RO x z: a rotation
    about the vertical through the obstacle (with n_RO horizontal, the printed direction).

    The returned ``c`` is the rotation sense about +z (direction = c t / |t|), which is
    continuous as the TCP moves around the hand; a latched ``sense`` replaces what the
    printed equations give. In the head-on case (aux parallel to n_RO) the fallback within
    the horizontal plane is the tangent signed toward the base. Only a vertical n_RO
    falls back to the 3-D rule (degenerate).
    """
    n = v3(n_ro)
    length = math.hypot(n[0], n[1])
    if length < 1e-6:
        return RotationalTerm(toward_base_perpendicular(n, toward_base), 1.0, True)
    n_h = (n[0] / length, n[1] / length, 0.0)
    tangent = (n_h[1], -n_h[0], 0.0)  # n_h x z, a unit vector
    if sense is None:
        base_h = horizontal(toward_base)
        printed = rotational_direction(horizontal(aux), n_h, base_h)
        along = dot(printed.direction, tangent) if not printed.degenerate else 0.0
        if along == 0.0:  # head-on: the tangent signed toward the base
            along = dot(tangent, base_h)
        sense = 1.0 if along > 0.0 else -1.0
    return RotationalTerm((sense * tangent[0], sense * tangent[1], 0.0), sense, False)


class RepulsiveForce(NamedTuple):
    """F_rep (eq. 11 for type 1, eq. 14 for type 2), its parts, and the constants c1, c2
    of eqs. (7) and (10) that oriented F_rep2 and F_rep3 (None for type 2)."""

    total: Vec3
    f1: Vec3
    f2: Vec3
    f3: Vec3
    degenerate: bool
    senses: tuple[float, float] | None = None


def repulsive_force(
    imminent: bool,
    n_ro: Sequence[float],
    rho_m: float,
    v_dir: Sequence[float],
    n_rg: Sequence[float],
    toward_base: Sequence[float],
    params: ControllerParams,
    senses: tuple[float, float] | None = None,
) -> RepulsiveForce:
    """F_rep: eq. (11) F1 + F2 + F3 for an imminent (type 1) obstacle, eq. (14) F1 otherwise.

    ``v_dir`` is the TCP velocity used for a_1 (eq. 5), ``n_rg`` the unit TCP-to-goal
    vector used for a_2 (eq. 8), ``toward_base`` the reference of the c rule (-x_R).
    ``senses``: latched (c1, c2) that replace the c rule, or None for the rule.
    """
    f1 = f_rep1(n_ro, rho_m, params)
    if not imminent:
        return RepulsiveForce(f1, f1, ZERO, ZERO, False)
    r = clamp_rho(rho_m, params)
    inv_r2 = 1.0 / (r * r)
    c1, c2 = senses if senses is not None else (None, None)
    if params.rotation_plane == "horizontal":
        t2 = horizontal_direction(v_dir, n_ro, toward_base, c1)
        same = c1 is not None and c1 == c2  # latched alike: one tangent for both
        t3 = t2 if same else horizontal_direction(n_rg, n_ro, toward_base, c2)
    else:
        t2 = rotational_direction(v_dir, n_ro, toward_base, c1)
        t3 = rotational_direction(n_rg, n_ro, toward_base, c2)
    f2 = scale(t2.direction, params.k_ca2 * inv_r2)  # eq. (7)
    f3 = scale(t3.direction, params.k_ca3 * inv_r2)  # eq. (10)
    total = add(add(f1, f2), f3)
    return RepulsiveForce(total, f1, f2, f3, t2.degenerate or t3.degenerate, (t2.c, t3.c))


def repulsive_velocity(
    v_r: Sequence[float], force: Sequence[float], params: ControllerParams
) -> Vec3:
    """Eqs. (12) and (15): v_rep = v_R + k_rep F_rep."""
    return add(v3(v_r), scale(v3(force), params.k_rep))
