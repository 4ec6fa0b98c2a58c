"""A geometry case may move its hand (its own ``human`` keys) and states what it expects."""

import pytest
from pydantic import ValidationError

from cobotgear_cli.config.motions import Placement

REACH = {"start_s": 0.5, "target": [0.3, 0.86, 0.7], "duration_s": 1.0, "dwell_s": 3.0}


def test_a_moving_case_replaces_its_human_keys_only():
    p = Placement(
        name="arriving",
        position=(0.3, 1.1, 0.7),
        start=(-0.3, 0.8, 0.7),
        goal=(0.3, 0.8, 0.7),
        human={"motion": "reaches", "rest": [0.3, 1.1, 0.7], "reaches": [REACH]},
        expect="blocked",
    )
    assert p.overrides() == {
        "task.start": [-0.3, 0.8, 0.7],
        "task.goal": [0.3, 0.8, 0.7],
        "human.motion": "reaches",
        "human.rest": [0.3, 1.1, 0.7],
        "human.reaches": [REACH],
    }


def test_a_static_case_expects_to_reach_and_overrides_nothing_else():
    p = Placement(name="c", position=(0.0, 0.8, 0.7))
    assert p.expect == "reach" and p.overrides() == {}


def test_unknown_expectations_and_nested_placements_are_refused():
    with pytest.raises(ValidationError):
        Placement(name="c", position=(0.0, 0.8, 0.7), expect="touch")
    with pytest.raises(ValidationError, match="placements"):
        Placement(name="c", position=(0.0, 0.8, 0.7), human={"placements": []})
