import math

from hypothesis import given
from hypothesis import strategies as st

from cobotgear_cli.controller import ControllerParams
from cobotgear_cli.controller.blend import blend_velocity, blend_weight

FORMS = ["exp_rate", "exp_rate_shifted", "exp_length"]


def test_hand_computed_weights():
    p = ControllerParams(tau_per_m=20.0, d_act=0.05, blend_length_m=0.2)
    assert math.isclose(blend_weight(0.1, p.model_copy(update={"blend": "exp_rate"})), math.exp(-2))
    shifted = p.model_copy(update={"blend": "exp_rate_shifted"})
    assert math.isclose(blend_weight(0.1, shifted), math.exp(-1))
    assert blend_weight(0.03, shifted) == 1.0
    assert math.isclose(
        blend_weight(0.1, p.model_copy(update={"blend": "exp_length"})), math.exp(-0.5)
    )


@given(
    st.sampled_from(FORMS),
    st.floats(0.1, 100),
    st.floats(0.01, 1.0),
    st.floats(-1.0, 5.0),
    st.floats(0.0, 5.0),
)
def test_weight_in_unit_interval_and_non_increasing(form, tau, length, rho, extra):
    p = ControllerParams(blend=form, tau_per_m=tau, blend_length_m=length)
    w1, w2 = blend_weight(rho, p), blend_weight(rho + extra, p)
    assert 0.0 <= w2 <= w1 <= 1.0


def test_blend_velocity_eq13():
    v = blend_velocity((0.2, 0.0, 0.0), (0.0, 0.4, 0.0), 0.25)
    assert v == (0.15000000000000002, 0.1, 0.0) or all(
        math.isclose(a, b) for a, b in zip(v, (0.15, 0.1, 0.0), strict=True)
    )
