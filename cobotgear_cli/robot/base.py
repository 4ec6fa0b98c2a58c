"""What the tool asks of a robot: :class:`RobotModel`, and the names of its joint columns.

A robot model owns the joints: their count, names and limits (position, speed,
acceleration, effort), the links, the URDF and the tool; everything else (the controller's
arrays, the trace columns ``q1..qN`` / ``dq1..dqN``, the world's motors, the metrics) reads
them from it. The controller gets only ``limits``, a :class:`JointLimits` (controller/),
never the model. ``robot/model.py``'s :class:`UR10Model` is the implementation.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np

from cobotgear_cli.controller.state import JointLimits, PointJacobian, TcpKinematics


def joint_columns(prefix: str, n_joints: int) -> list[str]:
    """The per-joint column names ``prefix1 .. prefixN`` (``q``: rad, ``dq``: rad/s)."""
    return [f"{prefix}{i}" for i in range(1, n_joints + 1)]


def joint_columns_in(columns: Iterable[str], prefix: str) -> list[str]:
    """The per-joint columns ``prefix1 .. prefixN`` among ``columns`` (a trace's), in order."""
    pattern = re.compile(rf"{re.escape(prefix)}[1-9][0-9]*")
    return [c for c in columns if pattern.fullmatch(c)]


@runtime_checkable
class RobotModel(Protocol):
    """A serial arm's kinematic model, every position and Jacobian in the robot's base
    frame (m, rad). Jacobians have one column per joint (``n_joints``)."""

    #: the actuated joints in URDF order (the order of q, dq and every joint array)
    joint_names: tuple[str, ...]
    #: position (rad) and speed (rad/s) limits: the controller's joint space
    limits: JointLimits
    #: acceleration limits, rad/s^2
    accel_limits_radps2: np.ndarray
    #: effort limits, N m
    effort_limits_nm: np.ndarray
    #: the TCP's offset from the flange (m, flange frame)
    tool_offset_in_flange: np.ndarray

    @property
    def n_joints(self) -> int: ...

    @property
    def urdf(self) -> Path: ...

    @property
    def link_names(self) -> tuple[str, ...]:
        """The URDF links of the arm, base to flange."""
        ...

    @property
    def control_link_names(self) -> tuple[str, ...]:
        """The link capsules of :meth:`point_jacobians`, in order."""
        ...

    def kinematics(self, q: np.ndarray) -> TcpKinematics: ...

    def point_jacobians(
        self, q: np.ndarray, tool_radius_m: float = 0.0
    ) -> tuple[PointJacobian, ...]: ...

    def frame_position_in_base(self, q: np.ndarray, frame: str) -> np.ndarray: ...

    def gravity_torques(self, q: np.ndarray) -> np.ndarray: ...
