"""The registry (controller/registry.py): the one list of names."""

from cobotgear_cli.controller import ControllerParams
from cobotgear_cli.controller.registry import CONTROLLER_NAMES, CONTROLLERS, make_controller
from tests.controller.test_cobotgear import LIMITS


def test_registry_names():
    # the one list: the registry's keys, the reference ``none`` first (evaluate's order)
    assert tuple(CONTROLLERS) == CONTROLLER_NAMES and CONTROLLER_NAMES[0] == "none"
    for name in CONTROLLERS:
        c = make_controller(ControllerParams(kind=name), LIMITS)
        assert c.name == name
