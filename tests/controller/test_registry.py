"""The registry (controller/registry.py): the one list of names."""

import pytest

from cobotgear_cli.controller import ControllerParams, SafeController
from cobotgear_cli.controller.registry import (
    CONTROLLER_NAMES,
    CONTROLLERS,
    check_name,
    make_controller,
)
from tests.controller.test_cobotgear import LIMITS


def test_the_registry_names_every_controller_in_table_order():
    assert (
        CONTROLLER_NAMES
        == tuple(CONTROLLERS)
        == (
            "none",
            "apf",
            "cobotgear",
            "cobotgear-velocity",
            "cobotgear-arm",
            "cobotgear-ssm",
            "ssm",
            "ssm-iso13855",
            "cbf",
        )
    )
    for name in CONTROLLER_NAMES:
        c = make_controller(ControllerParams(kind=name), LIMITS)
        assert isinstance(c, SafeController) and c.name == name


def test_an_unknown_name_is_refused_with_the_valid_ones():
    with pytest.raises(ValueError, match="choose from none, apf, cobotgear"):
        check_name("foo")
    with pytest.raises(ValueError, match=r"controller\.kind 'foo'"):
        make_controller(ControllerParams(kind="foo"), LIMITS)
