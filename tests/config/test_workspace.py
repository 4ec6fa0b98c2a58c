"""Hand positions farther than 3 m from the robot base, or not finite, are refused."""

import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.config.vectors import WORKSPACE_RADIUS_M
from cobotgear_cli.errors import ConfigError


@pytest.mark.parametrize(
    "item,key",
    [
        ("human.position=[1e308,0,0]", "human.position"),
        ("human.position=[0,3.01,0]", "human.position"),
        ("human.position=[nan,0,0]", "human.position"),
        ("human.rest=[0,0,-3.5]", "human.rest"),
        ("human.placements=[{name='far',position=[2.5,2.5,0]}]", "human.placements"),
    ],
)
def test_far_or_non_finite_hands_are_refused(item, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        load_config("point-to-point", [item])


def test_a_reach_target_beyond_3_m_is_refused():
    with pytest.raises(ConfigError, match=r"at most 3\.0 m"):
        load_config(
            "triangle",
            ["human.reaches=[{start_s=1.0,target=[0,4,0],duration_s=1.0}]"],
        )


def test_hands_within_3_m_are_accepted():
    assert WORKSPACE_RADIUS_M == 3.0
    cfg = load_config("point-to-point", ["human.position=[0,2.99,0]"])
    assert cfg.human.position == (0.0, 2.99, 0.0)
