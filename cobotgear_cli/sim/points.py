"""Tracked points (``human.tracked_points``): one tracker instance per point, the
estimates the controller state carries, and the trace columns of every tracked point but
the hand (whose columns ``hand_*``/``hand_meas_*`` the trace always has).

The hand's tracker is the run's own (``sim/setup.run_tracker``, seeded with the run seed,
so a hand-only run is unchanged); every other point gets a tracker of the same model and
faults, seeded with ``seed + k * 2**33`` for the k-th extra point (run seeds are below
2**32, so no two trackers of any two runs share a noise stream).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from cobotgear_cli.config import ExperimentConfig, HumanConfig
from cobotgear_cli.controller.state import HandEstimate, TrackedPoint
from cobotgear_cli.sim.human import HandMotion, MotionDefaults
from cobotgear_cli.sim.pose import HumanPose
from cobotgear_cli.sim.setup import run_tracker
from cobotgear_cli.sim.tracker import Tracker

_SEED_STRIDE = 2**33


class PointView(MotionDefaults):
    """A motion seen as one of its points, for a tracker (which reads ``position_at``)."""

    def __init__(self, motion: HandMotion, name: str):
        self.motion, self.name = motion, name
        self.is_static = motion.is_static

    def position_at(self, t_s: float) -> np.ndarray:
        return self.motion.pose_at(t_s).point(self.name)

    def elbow_at(self, t_s: float) -> np.ndarray:
        return self.motion.elbow_at(t_s)

    def pose_at(self, t_s: float) -> HumanPose:
        return self.motion.pose_at(t_s)


def point_columns(name: str) -> list[str]:
    """Trace columns of tracked point ``name``: truth, then the measurement (m, base frame)."""
    return [f"{name}_{a}" for a in "xyz"] + [f"{name}_meas_{a}" for a in "xyz"]


def point_radii(h: HumanConfig) -> dict[str, float]:
    """The radius (m) of the body around each trackable point: the hand sphere, the
    forearm at the elbow, the upper arm at the shoulder, the head."""
    w = h.whole_arm
    return {
        "hand": h.radius_m,
        "elbow": h.forearm_radius_m,
        "shoulder": w.upper_arm_radius_m,
        "head": w.head_radius_m,
    }


class TrackedPoints:
    """The trackers of ``names`` (in order; "hand" is measured by the run's tracker)."""

    def __init__(
        self,
        names: tuple[str, ...],
        motion: HandMotion,
        make_tracker: Callable[[], Tracker],
        seed: int,
        radii_m: dict[str, float] | None = None,
    ):
        self.names = names
        self.radii_m = radii_m or {}
        self.motion = motion
        self.others = tuple(n for n in names if n != "hand")
        self.views = {n: PointView(motion, n) for n in self.others}
        self.trackers: dict[str, Tracker] = {}
        for k, n in enumerate(self.others, start=1):
            tr = make_tracker()
            tr.reset(seed + k * _SEED_STRIDE)
            self.trackers[n] = tr
        pose0 = motion.pose_at(0.0) if self.others else None
        self.last = {n: pose0.point(n) for n in self.others} if pose0 else {}

    @property
    def columns(self) -> tuple[str, ...]:
        return tuple(c for n in self.others for c in point_columns(n))

    def measure(self, t_s: float, hand: HandEstimate) -> tuple[TrackedPoint, ...]:
        """Every tracked point's estimate at control tick ``t_s`` (the hand's is given)."""
        out = []
        for n in self.names:
            est = hand if n == "hand" else self.trackers[n].measure(t_s, self.views[n])
            if n != "hand":
                self.last[n] = est.position_in_base
            radius = self.radii_m.get(n, 0.0)
            out.append(TrackedPoint(n, est.position_in_base, est.stamp_s, est.valid, radius))
        return tuple(out)

    def trace_values(self, t_s: float) -> list[float]:
        """The truth at ``t_s`` and the last measurement of every point but the hand."""
        if not self.others:
            return []
        pose = self.motion.pose_at(t_s)
        vals: list[float] = []
        for n in self.others:
            vals.extend(float(v) for v in pose.point(n))
            vals.extend(float(v) for v in self.last[n])
        return vals


def tracked_points_for(cfg: ExperimentConfig, motion: HandMotion, seed: int) -> TrackedPoints:
    """The trackers of ``cfg.human.tracked_points`` for one run (the run's tracker model,
    wrapped in its fault injector, one instance per point)."""
    return TrackedPoints(
        cfg.human.tracked_points, motion, lambda: run_tracker(cfg), seed, point_radii(cfg.human)
    )
