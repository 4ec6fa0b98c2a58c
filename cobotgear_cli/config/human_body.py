"""``[human.whole_arm]`` and ``[human.mocap]``: the whole-arm human's geometry and the
recorded (DeepMimic) motion that can drive it. Sizes and their sources: docs/trackers.md.

The clip names are the files ``pybullet_data/data/motions/humanoid3d_<name>.txt`` that
ship in the pybullet wheel (listed here from the data directory; no simulation import).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, field_validator

Vec3 = tuple[float, float, float]

#: ``human.body`` values -> the points a tracker can be put on (a point on one of its bodies).
BODY_POINTS: dict[str, tuple[str, ...]] = {
    "hand_forearm": ("hand", "elbow"),
    "whole_arm": ("hand", "elbow", "shoulder", "head"),
}

#: Every point ``human.tracked_points`` can name, in trace-column order.
TRACKABLE_POINTS = ("hand", "elbow", "shoulder", "head")


def trackable_points(body: str, forearm: bool) -> tuple[str, ...]:
    """The points of ``body`` that lie on a body (the elbow needs the forearm capsule)."""
    pts = BODY_POINTS[body]
    return pts if (forearm or body == "whole_arm") else tuple(p for p in pts if p != "elbow")


class TrackedPointsError(ValueError):
    """``human.tracked_points`` breaks :func:`check_tracked_points`: ``problem`` is
    ``"no_body"`` (``point`` lies on no body), ``"twice"`` or ``"no_hand"``."""

    def __init__(self, message: str, problem: str, point: str = "") -> None:
        super().__init__(message)
        self.problem, self.point = problem, point


def check_tracked_points(points: Sequence[str], body: str, forearm: bool) -> None:
    """The rule of ``human.tracked_points``: every point on a body of ``body``, none
    listed twice, the hand among them (the controllers' TCP law reads it)."""
    valid = trackable_points(body, forearm)
    for p in points:
        if p not in valid:
            raise TrackedPointsError(
                f"human.tracked_points: {p!r} has no body on human.body = {body!r}"
                f"{'' if forearm else ' without the forearm'} (valid: {', '.join(valid)})",
                "no_body",
                p,
            )
    if len(set(points)) != len(points):
        raise TrackedPointsError("human.tracked_points: a point is listed twice", "twice")
    if "hand" not in points:
        raise TrackedPointsError(
            "human.tracked_points must include 'hand' (the controllers' TCP law reads it)",
            "no_hand",
        )


class _P(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _finite(v: tuple[float, ...]) -> tuple[float, ...]:
    if not all(math.isfinite(x) for x in v):
        raise ValueError("must be finite numbers")
    return v


class WholeArmConfig(_P):
    """The bodies beyond hand and forearm (``human.body = "whole_arm"``), and, for the
    motions that only script the hand and elbow, where the other points sit relative to
    them (base frame, m; the person stands at +y facing the robot, right arm tracked, so
    the body's midline is at +x of the right shoulder). Sources: docs/trackers.md."""

    upper_arm_radius_m: float = Field(0.045, gt=0.0, le=0.3)
    head_radius_m: float = Field(0.10, gt=0.0, le=0.3)
    torso_radius_m: float = Field(0.15, gt=0.0, le=0.5)
    shoulder_offset: Vec3 = Field((0.0, 0.30, 0.13), description="shoulder minus elbow, m")
    head_offset: Vec3 = Field((0.227, 0.0, 0.21), description="head centre minus shoulder, m")
    chest_offset: Vec3 = Field(
        (0.227, 0.0, -0.12), description="torso capsule's upper end minus shoulder, m"
    )
    torso_length_m: float = Field(
        0.40, gt=0.0, le=1.5, description="chest to pelvis (the torso capsule's axis), m"
    )

    _v = field_validator("shoulder_offset", "head_offset", "chest_offset")(_finite)


@lru_cache(maxsize=1)
def motions_dir() -> Path:
    """``pybullet_data/data/motions`` of the installed pybullet wheel."""
    import pybullet_data

    return Path(pybullet_data.getDataPath()) / "data" / "motions"


@lru_cache(maxsize=1)
def clip_names() -> tuple[str, ...]:
    """Short names of the DeepMimic humanoid clips in the wheel (``punch``, ``walk``, ...)."""
    return tuple(
        sorted(p.stem.removeprefix("humanoid3d_") for p in motions_dir().glob("humanoid3d_*.txt"))
    )


class MocapPlacement(_P):
    """Where the person stands at the clip's first frame (the root's floor point, base frame
    x, y in m; the floor is at z = -robot.pedestal_height_m) and which way they face then
    (degrees from base +x toward +y; -90 faces the robot from +y)."""

    position: tuple[float, float] = (0.0, 1.5)
    facing_deg: float = Field(-90.0, ge=-360.0, le=360.0)

    _v = field_validator("position")(_finite)


class MocapConfig(_P):
    """``human.motion = "mocap"``: a DeepMimic clip from the pybullet wheel, played from
    ``start_s`` (clip time) at ``speed_scale`` times its recorded speed, looped or held."""

    clip: str = "punch"
    arm: str = Field("right", pattern="^(right|left)$", description="the arm whose hand is 'hand'")
    placement: MocapPlacement = MocapPlacement()
    speed_scale: float = Field(1.0, gt=0.0, le=5.0)
    start_s: float = Field(0.0, ge=0.0, le=3600.0)
    loop: bool = Field(
        True,
        description="repeat the clip (cyclic clips carry their root displacement on, the "
        "others play back and forth); false holds the last frame",
    )

    @field_validator("clip")
    @classmethod
    def _known(cls, v: str) -> str:
        names = clip_names()
        if v not in names:
            raise ValueError(f"unknown clip {v!r} (valid: {', '.join(names)})")
        return v
