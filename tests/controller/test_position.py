import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from cobotgear_cli.controller import ControllerParams
from cobotgear_cli.controller.position import position_error, position_velocity

P = ControllerParams(k_pc1=0.2, k_pc2=10.0, v_max=0.2, tanh_form="elementwise")


def test_error_is_tcp_minus_goal():
    assert np.allclose(position_error((0.1, 0.2, 0.3), (0.4, 0.2, 0.0)), (-0.3, 0.0, 0.3))


def test_hand_computed_elementwise():
    # e = (0.05, 0, 0): v = -0.2 tanh(0.5) along x = -0.09242 m/s, toward the goal
    v = position_velocity((0.05, 0.0, 0.0), (0.0, 0.0, 0.0), P)
    assert math.isclose(v[0], -0.2 * math.tanh(0.5), rel_tol=1e-12)
    assert v[1] == 0.0 and v[2] == 0.0


def test_saturated_at_v_max():
    v = position_velocity((-0.6, 0.5, 0.0), (0.0, 0.0, 0.0), P)
    assert math.isclose(float(np.linalg.norm(v)), 0.2, rel_tol=1e-12)


def test_norm_form_points_at_goal():
    p = P.model_copy(update={"tanh_form": "norm"})
    e = (0.03, -0.04, 0.0)
    v = position_velocity(e, (0.0, 0.0, 0.0), p)
    expected = 0.2 * math.tanh(10.0 * 0.05)
    assert math.isclose(float(np.linalg.norm(v)), expected, rel_tol=1e-12)
    assert np.allclose(np.array(v) / np.linalg.norm(v), -np.array(e) / 0.05)


@given(st.tuples(*[st.floats(-2, 2)] * 3), st.sampled_from(["elementwise", "norm"]))
def test_always_decreases_distance_and_within_v_max(e, form):
    p = P.model_copy(update={"tanh_form": form})
    v = position_velocity(e, (0.0, 0.0, 0.0), p)
    assert float(np.linalg.norm(v)) <= p.v_max * (1 + 1e-12)
    # d/dt |e|^2 = 2 e.v <= 0: the corrected sign of eq. (2) converges
    assert float(np.dot(e, v)) <= 1e-15
