"""What a controller tick returns."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from cobotgear_cli.controller.modes import Mode


class ControlOutput(NamedTuple):
    """A joint-speed command and the quantities that explain it.

    ``dq_radps`` is always finite and within the joint speed limits. In FREE_DRIVE it is
    zero and ``torque_mode`` asks the robot to switch to gravity-compensated torque control.
    """

    dq_radps: np.ndarray
    mode: Mode
    v_cmd_in_base: tuple[float, float, float]
    d_ro_m: float
    cos_angle: float
    blend_weight: float
    joint_scale: float
    damping: float
    degenerate: bool = False

    @property
    def torque_mode(self) -> bool:
        return self.mode is Mode.FREE_DRIVE
