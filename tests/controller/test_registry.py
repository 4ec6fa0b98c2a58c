"""The registry (controller/registry.py): the one list of names."""

from cobotgear_cli.controller import ControllerParams
from cobotgear_cli.controller.registry import CONTROLLERS, make_controller
from tests.controller.test_cobotgear import LIMITS


def test_registry_names():
    assert set(CONTROLLERS) == {
        "none",
        "apf",
        "cobotgear",
        "cobotgear-velocity",
        "cobotgear-arm",
        "cobotgear-ssm",
        "ssm",
        "ssm-iso13855",
        "cbf",
    }
    for name in CONTROLLERS:
        c = make_controller(ControllerParams(kind=name), LIMITS)
        assert c.name == name
