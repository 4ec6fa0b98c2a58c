"""The one read-only state object every controller term reads.

All positions are in UR's robot base frame (URDF link ``base``), in metres; velocities in
m/s and rad/s. The arrays are not copied: treat them as read-only.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np


@dataclass(frozen=True, slots=True)
class HandEstimate:
    """What the tracker reports of the hand centre (never the ground truth).

    ``stamp_s`` is the simulation time at which the sample was taken; ``valid`` is False
    when the tracker reports no pose at all.
    """

    position_in_base: np.ndarray
    stamp_s: float
    valid: bool = True


@dataclass(frozen=True, slots=True)
class TrackedPoint:
    """One tracked point of the human (``human.tracked_points``: "hand", "elbow",
    "shoulder", "head") and what its own tracker reported."""

    name: str
    estimate: HandEstimate


class TcpKinematics(Protocol):
    """What a robot model computes for one configuration (``robot/model.py``'s Kinematics)."""

    tcp_in_base: np.ndarray
    tcp_rot_in_base: np.ndarray
    jacobian_in_base: np.ndarray
    manipulability: float
    wrist_in_base: np.ndarray


@dataclass(frozen=True, slots=True)
class RobotState:
    """Robot configuration with its kinematics already computed.

    ``jacobian_in_base`` is the 6x6 TCP Jacobian, linear rows first, expressed in the base
    frame at the TCP origin (pinocchio's LOCAL_WORLD_ALIGNED, rotated into ``base``);
    ``manipulability`` is |det J| (the robot model knows a closed form);
    ``wrist_in_base`` is the wrist 3 joint's origin: the wrist 3 link and the tool (the rigid
    end that translates with the TCP while the tool orientation is held) lie on the segment
    from it to the TCP.
    """

    q: np.ndarray
    dq: np.ndarray
    tcp_in_base: np.ndarray
    tcp_rot_in_base: np.ndarray
    jacobian_in_base: np.ndarray
    tcp_velocity_in_base: np.ndarray
    manipulability: float
    wrist_in_base: np.ndarray | None = None

    @classmethod
    def from_kinematics(cls, q: np.ndarray, dq: np.ndarray, kin: TcpKinematics) -> RobotState:
        """The state at joint positions ``q`` (rad) and speeds ``dq`` (rad/s), with the TCP
        velocity v = J[:3] dq (m/s) from the kinematics of ``q``."""
        return cls(
            q,
            dq,
            kin.tcp_in_base,
            kin.tcp_rot_in_base,
            kin.jacobian_in_base,
            kin.jacobian_in_base[:3] @ dq,
            kin.manipulability,
            kin.wrist_in_base,
        )

    @classmethod
    def point_mass(cls, tcp_in_base: np.ndarray, v_in_base: np.ndarray) -> RobotState:
        """A TCP that moves as commanded (identity Jacobian, no joints): the calibration
        surrogate's robot."""
        return cls(np.zeros(6), np.zeros(6), tcp_in_base, np.eye(3), np.eye(6), v_in_base, 1.0)


@dataclass(frozen=True, slots=True)
class ControlState:
    """Everything a controller tick may read: time, robot, hand estimate and goal.

    ``tracked`` holds every tracked point's estimate in ``human.tracked_points`` order (the
    hand's is ``hand`` itself); empty where no run loop fills it (the calibration
    surrogate, tests). The paper's controllers read ``hand`` only."""

    t_s: float
    robot: RobotState
    hand: HandEstimate | None
    goal_in_base: np.ndarray
    goal_rot_in_base: np.ndarray
    goal_velocity_in_base: np.ndarray
    tracked: tuple[TrackedPoint, ...] = ()

    def tracked_point(self, name: str) -> HandEstimate | None:
        """The estimate of tracked point ``name``, or None when it is not tracked."""
        for p in self.tracked:
            if p.name == name:
                return p.estimate
        return None


@dataclass(frozen=True, slots=True)
class JointLimits:
    """Joint speed limits (rad/s) and position limits (rad) the output must respect."""

    speed_radps: np.ndarray
    lower_rad: np.ndarray
    upper_rad: np.ndarray

    def __post_init__(self) -> None:
        for name in ("speed_radps", "lower_rad", "upper_rad"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (6,) or not np.all(np.isfinite(value)):
                raise ValueError(f"JointLimits.{name} must be 6 finite numbers")
        if np.any(self.speed_radps <= 0.0):
            raise ValueError("JointLimits.speed_radps must be positive")
        if np.any(self.lower_rad >= self.upper_rad):
            raise ValueError("JointLimits.lower_rad must be below upper_rad")
