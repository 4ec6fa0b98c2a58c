"""Assembling the controller's read-only state for one tick (used by sim/loop.py).

The point Jacobians of the control points (``robot/model.py``) are computed only for a
controller that asks for them (``needs_point_jacobians``), so the default runs cost
nothing extra. ``human_points`` are the tracked human points beyond the hand estimate
(empty: the hand alone, the paper's setup).
"""

from __future__ import annotations

import numpy as np

from cobotgear_cli.controller import ControlState, HandEstimate, RobotState
from cobotgear_cli.controller.base import SafeController
from cobotgear_cli.controller.state import TrackedPoint, TrackedSegment
from cobotgear_cli.robot.base import RobotModel
from cobotgear_cli.robot.model import Kinematics


def wants_point_jacobians(controller: SafeController) -> bool:
    """True when the controller reads ``state.robot.point_jacobians``."""
    return controller.needs_point_jacobians


def control_state(
    t_s: float,
    q: np.ndarray,
    dq: np.ndarray,
    kin: Kinematics,
    hand: HandEstimate,
    goal: tuple[np.ndarray, np.ndarray, np.ndarray],
    *,
    model: RobotModel | None = None,
    tool_radius_m: float = 0.0,
    human_points: tuple[TrackedPoint, ...] = (),
    human_segments: tuple[TrackedSegment, ...] = (),
    hand_radius_m: float = 0.0,
) -> ControlState:
    """The state at time ``t_s`` (s); ``goal`` = (position m, rotation, velocity m/s).
    ``model`` given: the point Jacobians at ``q`` are computed and handed in;
    ``hand_radius_m`` is the hand body's radius (m)."""
    points = model.point_jacobians(q, tool_radius_m) if model is not None else None
    robot = RobotState.from_kinematics(q, dq, kin, points)
    return ControlState(t_s, robot, hand, *goal, human_points, human_segments, hand_radius_m)
