"""Repulsive fields of the collision avoidance, paper eqs. (4) to (12), (14) and (15).

Vectors are in the base frame. ``n_ro`` is the unit vector from the TCP to the obstacle
(the paper's Robot-Obstacle vector), so F_rep1 = -k n_ro / rho^2 points away from it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cobotgear_cli.controller.params import ControllerParams

_EPS = 1e-9
_BASE_Z = np.array([0.0, 0.0, 1.0])
_BASE_X = np.array([1.0, 0.0, 0.0])


@dataclass(frozen=True, slots=True)
class RotationalTerm:
    """One rotational force of eqs. (5)-(7) or (8)-(10): its unit direction ``n_b``
    (already multiplied by the base-direction constant c) and whether the printed cross
    products degenerated so that the fallback direction was used."""

    direction: np.ndarray
    c: float
    degenerate: bool


def clamp_rho(rho_m: float, params: ControllerParams) -> float:
    """rho used in the 1/rho^2 laws, floored at ``rho_min_m`` so they stay finite."""
    return rho_m if rho_m > params.rho_min_m else params.rho_min_m


def f_rep1(n_ro: np.ndarray, rho_m: float, params: ControllerParams) -> np.ndarray:
    """Eq. (4): F_rep1 = -k_CA1 / rho^2 * n_RO (classic Khatib-style radial repulsion)."""
    r = clamp_rho(rho_m, params)
    return (-params.k_ca1 / (r * r)) * n_ro


def _perpendicular_part(v: np.ndarray, n: np.ndarray) -> np.ndarray:
    return v - float(v @ n) * n


def toward_base_perpendicular(n_ro: np.ndarray, tcp_in_base: np.ndarray) -> np.ndarray:
    """Unit vector perpendicular to n_RO that points most toward the robot base (-x_R).

    The fallback when the printed cross products vanish. If -x_R is itself parallel to
    n_RO, the base z axis, then the base x axis, give the direction.
    """
    for candidate in (-tcp_in_base, _BASE_Z, _BASE_X):
        p = _perpendicular_part(candidate, n_ro)
        norm = float(np.linalg.norm(p))
        if norm > 1e-6 * max(1.0, float(np.linalg.norm(candidate))):
            return p / norm
    raise AssertionError("unreachable: two of three orthogonal axes are never both parallel")


def rotational_direction(
    aux_m: np.ndarray, n_ro: np.ndarray, tcp_in_base: np.ndarray
) -> RotationalTerm:
    """Eqs. (5)-(6) and (8)-(9) with the c rule: the oriented unit vector c * n_b.

    a = aux x n_RO, b = a x n_RO (so b = -(aux perpendicular to n_RO)); c = +1 when the
    angle between n_b and -x_R (TCP toward base) is below pi/2, else -1. When aux is
    (nearly) parallel to n_RO, or zero, a and b vanish: the head-on case that the type-1
    branch exists for. Then the direction is the one perpendicular to n_RO that points
    toward the base (docs/interpretation.md, I4), which is what the c rule selects anyway.
    """
    a = np.cross(aux_m, n_ro)
    b = np.cross(a, n_ro)
    norm_b = float(np.linalg.norm(b))
    scale = float(np.linalg.norm(aux_m))
    if norm_b <= 1e-6 * max(scale, _EPS) or scale < _EPS:
        return RotationalTerm(toward_base_perpendicular(n_ro, tcp_in_base), 1.0, True)
    n_b = b / norm_b
    c = 1.0 if float(n_b @ -tcp_in_base) > 0.0 else -1.0
    return RotationalTerm(c * n_b, c, False)


@dataclass(frozen=True, slots=True)
class RepulsiveForce:
    """F_rep (eq. 11 for type 1, eq. 14 for type 2) and its parts, in m/s^2-like units."""

    total: np.ndarray
    f1: np.ndarray
    f2: np.ndarray
    f3: np.ndarray
    degenerate: bool


def repulsive_force(
    imminent: bool,
    n_ro: np.ndarray,
    rho_m: float,
    v_dir: np.ndarray,
    n_rg: np.ndarray,
    tcp_in_base: np.ndarray,
    params: ControllerParams,
) -> RepulsiveForce:
    """F_rep: eq. (11) F1 + F2 + F3 for an imminent (type 1) obstacle, eq. (14) F1 otherwise.

    ``v_dir`` is the TCP velocity used for a_1 (eq. 5), ``n_rg`` the unit TCP-to-goal
    vector used for a_2 (eq. 8).
    """
    f1 = f_rep1(n_ro, rho_m, params)
    zero = np.zeros(3)
    if not imminent:
        return RepulsiveForce(f1, f1, zero, zero, False)
    r = clamp_rho(rho_m, params)
    inv_r2 = 1.0 / (r * r)
    t2 = rotational_direction(v_dir, n_ro, tcp_in_base)
    t3 = rotational_direction(n_rg, n_ro, tcp_in_base)
    f2 = (params.k_ca2 * inv_r2) * t2.direction  # eq. (7)
    f3 = (params.k_ca3 * inv_r2) * t3.direction  # eq. (10)
    return RepulsiveForce(f1 + f2 + f3, f1, f2, f3, t2.degenerate or t3.degenerate)


def repulsive_velocity(v_r: np.ndarray, force: np.ndarray, params: ControllerParams) -> np.ndarray:
    """Eqs. (12) and (15): v_rep = v_R + k_rep F_rep."""
    return v_r + params.k_rep * force
