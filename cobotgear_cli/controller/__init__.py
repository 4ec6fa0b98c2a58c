"""The pure controller package: it imports neither PyBullet nor the CLI.

It reads one :class:`ControlState` per tick and returns a :class:`ControlOutput`, so that
the same code can run against a real UR10 later. Every controller is a
:class:`SafeController` (base.py); ``registry.py`` lists them by name.
"""

from cobotgear_cli.controller.base import SafeController
from cobotgear_cli.controller.cobotgear import CobotGearController
from cobotgear_cli.controller.hand_gate import HandGate
from cobotgear_cli.controller.modes import Mode, ModeSelector
from cobotgear_cli.controller.output import ControlOutput
from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.controller.state import (
    ControlState,
    HandEstimate,
    JointLimits,
    RobotState,
    TrackedPoint,
)

__all__ = [
    "CobotGearController",
    "ControlOutput",
    "ControlState",
    "ControllerParams",
    "HandEstimate",
    "HandGate",
    "JointLimits",
    "Mode",
    "ModeSelector",
    "RobotState",
    "SafeController",
    "TrackedPoint",
]
