"""Controllers by name: the one list of names. Adding a controller means adding a file
and a line here; ``controller.kind`` is validated against this list (config/schema.py)."""

from __future__ import annotations

import difflib
from collections.abc import Callable

from cobotgear_cli.controller.arm import CobotGearArmController, CobotGearSsmController
from cobotgear_cli.controller.base import SafeController
from cobotgear_cli.controller.cbf import CbfController
from cobotgear_cli.controller.cobotgear import CobotGearController
from cobotgear_cli.controller.none import PositionOnlyController
from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.controller.ssm import SsmController
from cobotgear_cli.controller.ssm_tracked import TrackedSsmController
from cobotgear_cli.controller.state import JointLimits
from cobotgear_cli.controller.velocity import HandVelocityPredictor

Factory = Callable[[ControllerParams, JointLimits, str], SafeController]


def _apf(params: ControllerParams, limits: JointLimits, name: str) -> SafeController:
    """Classic potential field: F_rep1 only (eq. 4), every obstacle treated as type 2."""
    return CobotGearController(params, limits, obstacle_types=False, name=name)


def _velocity_aware(params: ControllerParams, limits: JointLimits, name: str) -> SafeController:
    """The paper's law on the predicted hand, backing off at its approach speed."""
    return CobotGearController(params, limits, predictor=HandVelocityPredictor(params), name=name)


def _plain(cls: type[SafeController]) -> Factory:
    return lambda params, limits, name: cls(params, limits, name=name)


#: name -> factory, in the order of the comparison tables.
CONTROLLERS: dict[str, Factory] = {
    "none": _plain(PositionOnlyController),
    "apf": _apf,
    "cobotgear": _plain(CobotGearController),
    "cobotgear-velocity": _velocity_aware,
    "cobotgear-arm": _plain(CobotGearArmController),
    "cobotgear-ssm": _plain(CobotGearSsmController),
    "ssm": _plain(TrackedSsmController),
    "ssm-iso13855": _plain(SsmController),
    "cbf": _plain(CbfController),
}

#: The controller names, in the order of the comparison tables.
CONTROLLER_NAMES: tuple[str, ...] = tuple(CONTROLLERS)


def check_name(kind: str) -> str:
    """``kind`` if it names a controller, else ValueError listing the valid names."""
    if kind not in CONTROLLERS:
        near = difflib.get_close_matches(kind, CONTROLLER_NAMES, n=1)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        raise ValueError(
            f"controller.kind {kind!r} is not a controller{hint}; choose from "
            f"{', '.join(CONTROLLER_NAMES)}"
        )
    return kind


def make_controller(params: ControllerParams, limits: JointLimits) -> SafeController:
    """The controller ``params.kind``, built on the shared parameters."""
    kind = check_name(params.kind)
    return CONTROLLERS[kind](params, limits, kind)
