"""Velocities of the tracked human points, estimated from their accepted samples (one
``controller/velocity.py`` estimator per point name), for ``ssm`` and ``cbf``."""

from __future__ import annotations

from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.controller.state import ControlState
from cobotgear_cli.controller.vec3 import Vec3, finite, v3
from cobotgear_cli.controller.velocity import HandVelocityPredictor


class HumanSpeeds:
    """v (m/s, base frame) per tracked point name: finite difference of the accepted
    samples with exponential smoothing ``velocity_smoothing``."""

    def __init__(self, params: ControllerParams):
        self.params = params
        self.estimators: dict[str, HandVelocityPredictor] = {}

    def reset(self) -> None:
        self.estimators = {}

    def update(self, name: str, position: Vec3, stamp_s: float) -> Vec3:
        est = self.estimators.get(name)
        if est is None:
            est = self.estimators[name] = HandVelocityPredictor(self.params)
        est.predict(position, stamp_s)
        return est.velocity_mps

    def all(self, state: ControlState, hand: Vec3, hand_stamp_s: float) -> dict[str, Vec3]:
        """The velocities of the gated hand and every valid tracked point this tick."""
        speeds = {"hand": self.update("hand", hand, hand_stamp_s)}
        for pt in state.human_points:
            if pt.name != "hand" and pt.valid and finite(pt.position_in_base):
                speeds[pt.name] = self.update(pt.name, v3(pt.position_in_base), pt.stamp_s)
        return speeds
