import math

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st

from cobotgear_cli.controller import ControllerParams
from cobotgear_cli.controller.repulsive import (
    f_rep1,
    repulsive_force,
    repulsive_velocity,
    rotational_direction,
    toward_base_perpendicular,
)

P = ControllerParams(k_ca1=0.002, k_ca2=0.003, k_ca3=0.004, k_rep=0.5)
vec = st.tuples(*[st.floats(-1.5, 1.5, allow_nan=False)] * 3)


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def test_f_rep1_hand_computed():
    # rho = 0.1 m, k = 0.002: |F| = 0.002 / 0.01 = 0.2, directed away from the obstacle
    f = f_rep1((1.0, 0.0, 0.0), 0.1, P)
    assert np.allclose(f, (-0.2, 0.0, 0.0))


def test_rho_floor_keeps_force_finite():
    f = f_rep1((0.0, 0.0, 1.0), 0.0, P)
    assert np.allclose(f, (0.0, 0.0, -0.002 / P.rho_min_m**2))


@given(vec, st.floats(0.0, 1.0))
def test_f_rep1_points_away_from_obstacle(n, rho):
    assume(np.linalg.norm(n) > 1e-3)
    n_ro = unit(n)
    f = np.array(f_rep1(n_ro, rho, P))
    assert float(f @ n_ro) < 0.0


def test_rotational_hand_computed():
    # TCP at (0.2, 0.8, 0.7), obstacle straight ahead along +x, moving along +x with a
    # small +y component: b = -(v perpendicular) = (0, -0.05, 0), which already points
    # toward the base (-x_R has y = -0.8), so c = +1 and n_b = (0, -1, 0).
    to_base = (-0.2, -0.8, -0.7)  # -x_R
    t = rotational_direction((0.2, 0.05, 0.0), (1.0, 0.0, 0.0), to_base)
    assert not t.degenerate
    assert t.c == 1.0
    assert np.allclose(t.direction, (0.0, -1.0, 0.0))
    # moving with a -y component: b = (0, +0.05, 0) points away from the base, c = -1
    t = rotational_direction((0.2, -0.05, 0.0), (1.0, 0.0, 0.0), to_base)
    assert t.c == -1.0
    assert np.allclose(t.direction, (0.0, -1.0, 0.0))


def test_head_on_fallback_points_toward_base():
    tcp = np.array([-0.1, 0.8, 0.7])
    n_ro = np.array([1.0, 0.0, 0.0])
    t = rotational_direction(n_ro * 0.2, n_ro, -tcp)
    assert t.degenerate
    expected = unit([0.0, -0.8, -0.7])
    assert np.allclose(t.direction, expected)


def test_fallback_when_base_is_behind_obstacle_line():
    # -x_R parallel to n_RO: falls back to the base z axis, still perpendicular
    d = toward_base_perpendicular((0.0, -1.0, 0.0), (0.0, -0.8, 0.0))
    assert abs(float(np.dot(d, (0.0, -1.0, 0.0)))) < 1e-12
    assert math.isclose(float(np.linalg.norm(d)), 1.0)


@given(vec, vec, vec)
def test_rotational_forces_perpendicular_and_toward_base(aux, n, tcp):
    assume(np.linalg.norm(n) > 1e-3 and np.linalg.norm(tcp) > 1e-3)
    n_ro = unit(n)
    t = rotational_direction(aux, n_ro, -np.asarray(tcp))
    d = np.asarray(t.direction)
    assert math.isclose(float(np.linalg.norm(d)), 1.0, rel_tol=1e-9)
    assert abs(float(d @ n_ro)) < 1e-6
    # c1/c2 rule: the force lies in the half-space toward the base (angle to -x_R < 90 deg)
    # unless it is exactly perpendicular to -x_R, which the rule sends to c = -1.
    # (when -x_R is itself parallel to n_RO every perpendicular is orthogonal to it: the
    # dot product is zero up to the fallback threshold of 1e-6)
    assert float(d @ -np.asarray(tcp)) >= -1e-6 * np.linalg.norm(tcp)


def test_type2_is_f_rep1_only_and_type1_sums_three():
    n_ro, tcp = (1.0, 0.0, 0.0), (0.0, -0.8, -0.7)
    f2 = repulsive_force(False, n_ro, 0.1, (0.2, 0.01, 0.0), n_ro, tcp, P)
    assert np.allclose(f2.total, f2.f1) and np.allclose(f2.f2, 0) and np.allclose(f2.f3, 0)
    f1 = repulsive_force(True, n_ro, 0.1, (0.2, 0.01, 0.0), n_ro, tcp, P)
    assert np.allclose(f1.total, np.add(np.add(f1.f1, f1.f2), f1.f3))
    assert math.isclose(float(np.linalg.norm(f1.f2)), 0.003 / 0.01)
    assert math.isclose(float(np.linalg.norm(f1.f3)), 0.004 / 0.01)


def test_repulsive_velocity_eq12():
    v = repulsive_velocity((0.1, 0.0, 0.0), (0.0, 2.0, 0.0), P)
    assert np.allclose(v, (0.1, 1.0, 0.0))
