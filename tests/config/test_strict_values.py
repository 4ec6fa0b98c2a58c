"""Strict config values (issue 22, items 8 and 9): a bool or a string where a number is
expected, or a number where a bool is, is refused naming the key, not converted; an
integer where a float is expected stays fine; one --set holds one KEY=VALUE."""

from __future__ import annotations

import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.config.loading import parse_set, with_values
from cobotgear_cli.errors import ConfigError


def test_an_integer_for_a_float_is_fine():  # the negative control of the refusals below
    cfg = load_config("point-to-point", ["controller.d_at=1", "task.timeout_s=12"])
    assert cfg.controller.d_at == 1.0 and cfg.task.timeout_s == 12.0


@pytest.mark.parametrize(
    ("item", "needle"),
    [
        ("controller.d_at=true", "key 'controller.d_at': expected a number, got True"),
        ('controller.d_at="0.25"', "key 'controller.d_at': expected a number, got '0.25'"),
        ("task.timeout_s=true", "key 'task.timeout_s': expected a number, got True"),
        ('task.goal=[0.3,"0.8",0.7]', "key 'task.goal[1]': expected a number, got '0.8'"),
        ("human.forearm=1", "key 'human.forearm': expected true or false, got 1"),
    ],
)
def test_a_value_of_the_wrong_kind_is_refused(item, needle):
    with pytest.raises(ConfigError, match=needle.replace("[", r"\[").replace("]", r"\]")):
        load_config("point-to-point", [item])


def test_program_values_are_as_strict():
    cfg = load_config("point-to-point")
    assert with_values(cfg, {"controller.d_at": 0.3}).controller.d_at == 0.3
    with pytest.raises(ConfigError, match="expected a number, got True"):
        with_values(cfg, {"controller.d_at": True})


@pytest.mark.parametrize(
    "item", ["controller.d_at=0.25\ntask.timeout_s=1", "controller.d_at=0.25\rx=1"]
)
def test_a_line_break_in_a_set_is_refused(item):
    with pytest.raises(ConfigError, match="one KEY=VALUE per"):
        parse_set(item)
