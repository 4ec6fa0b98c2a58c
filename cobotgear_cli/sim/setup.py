"""Everything a run needs before its first step: the cached robot model and PyBullet world,
the start configuration (IK, with every goal checked reachable), the human's motion and
the tracker the controller sees it through."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from cobotgear_cli.config import ExperimentConfig, HumanConfig, Placement
from cobotgear_cli.errors import ConfigError, UnreachableError
from cobotgear_cli.robot.model import UR10Model
from cobotgear_cli.sim.faults import FaultyTracker
from cobotgear_cli.sim.human import (
    HandMotion,
    SegmentMotion,
    StaticHand,
    load_replay,
    random_reaches,
    reach_segments,
)
from cobotgear_cli.sim.tracker import Tracker, make_tracker
from cobotgear_cli.sim.world import World, WorldSpec
from cobotgear_cli.tasks.goals import GOALS_KEY, task_plan
from cobotgear_cli.tasks.pick_place import human_plan

#: Where the hand is parked for runs without the human (base frame, m): far behind the robot.
FAR_AWAY_IN_BASE = (0.0, -3.0, 0.5)

#: The forearm capsule as the world takes it: (elbow in base, radius m, length m).
Forearm = tuple[np.ndarray, float, float]


@lru_cache(maxsize=4)
def robot_model(tool_offset: tuple[float, float, float]) -> UR10Model:
    """The pinocchio UR10 with its TCP ``tool_offset`` (m, flange frame) from tool0."""
    return UR10Model(tool_offset)


@lru_cache(maxsize=2)
def _world(
    physics_hz: float,
    pedestal_height_m: float,
    tool_offset: tuple[float, float, float],
    tool_radius_m: float,
) -> World:
    model = robot_model((0.0, 0.0, 0.0))
    efforts = tuple(model.effort_limits_nm.tolist())
    return World(WorldSpec(physics_hz, pedestal_height_m, efforts, tool_offset, tool_radius_m))


def world_for(cfg: ExperimentConfig) -> World:
    """The PyBullet world of this process for ``cfg``'s physics rate, pedestal and tool
    (built once per setting, reset per run)."""
    r = cfg.robot
    return _world(cfg.sim.physics_hz, r.pedestal_height_m, tuple(r.tool_offset), r.tool_radius_m)


def start_configuration(
    model: UR10Model, config: ExperimentConfig
) -> tuple[np.ndarray, np.ndarray]:
    """IK for the start from the elbow-up seed; every goal is checked reachable with the
    same (held) tool orientation. Returns (q0, held rotation). Raises UnreachableError."""
    start = np.array(config.task.start)
    rot = model.tool_down_rotation(start)
    try:
        q0 = model.inverse_kinematics(start, rot, model.aimed_seed(start))
    except UnreachableError as exc:
        raise UnreachableError(f"task.start: {exc}") from None
    where = GOALS_KEY.get(config.task.kind, "scene.objects")
    seen: set[tuple[float, ...]] = set()
    for goal in task_plan(config).goals:
        key = tuple(np.round(goal, 9))
        if key not in seen:
            seen.add(key)
            try:
                model.inverse_kinematics(goal, rot, q0)
            except UnreachableError as exc:
                raise UnreachableError(f"{where}: {exc}") from None
    return q0, rot


def human_motion(cfg: ExperimentConfig, scenario: Placement, seed: int) -> HandMotion:
    """The configured motion source (static placements use the scenario's position)."""
    h = cfg.human
    if h.motion == "task":
        return human_plan(cfg)[0]
    if h.motion == "static":
        return StaticHand(scenario.position, h.elbow_offset)
    if h.motion == "replay":
        return load_replay(Path(h.replay_csv or ""), h.elbow_offset, h.replay_max_mb)
    if h.motion == "reaches":
        reaches = [(r.start_s, r.target, r.duration_s, r.dwell_s) for r in h.reaches]
    else:
        r = h.random
        reaches = random_reaches(
            seed,
            h.rest,
            r.box_min,
            r.box_max,
            r.horizon_s,
            r.mean_interval_s,
            (r.duration_min_s, r.duration_max_s),
            (r.dwell_min_s, r.dwell_max_s),
            h.max_speed_mps,
        )
    try:
        motion = SegmentMotion(h.rest, reach_segments(h.rest, reaches), h.elbow_offset)
    except ValueError as exc:
        raise ConfigError(f"human.reaches: {exc}") from None
    peak = motion.peak_speed()
    if peak > h.max_speed_mps + 1e-9:
        raise ConfigError(
            f"human.{h.motion}: peak hand speed {peak:.2f} m/s exceeds human.max_speed_mps "
            f"= {h.max_speed_mps} (minimum-jerk peak is 1.875 D/T)"
        )
    return motion


def run_tracker(cfg: ExperimentConfig) -> Tracker:
    """The configured tracker model, wrapped in the fault injector when ``[faults]`` has any."""
    tracker = make_tracker(cfg.tracker)
    return FaultyTracker(tracker, cfg.faults) if cfg.faults.any else tracker


def place_human(w: World, q0: np.ndarray, hand: HandMotion, h: HumanConfig) -> Forearm | None:
    """Reset ``w`` with the robot at rest at ``q0`` and the human at its pose at t = 0;
    returns the forearm capsule (elbow, radius m, length m) placed, or None."""
    forearm = None
    if h.forearm:
        forearm = (hand.elbow_at(0.0), h.forearm_radius_m, float(np.linalg.norm(h.elbow_offset)))
    w.reset(q0, hand.position_at(0.0), h.radius_m, forearm)
    return forearm


def check_start_clear(
    cfg: ExperimentConfig, scenario: Placement, q0: np.ndarray, hand: HandMotion
) -> None:
    """Refuse a human that overlaps the robot (links or tool) at the start pose ``q0``."""
    h = cfg.human
    w = world_for(cfg)
    place_human(w, q0, hand, h)
    clearance = w.clearance_m()
    if clearance <= 0.0:
        if h.motion != "static":
            key = f"human.{h.motion} (the hand at t = 0)"
        elif scenario.name == "custom":
            key = "human.position"
        else:
            key = f"human.placements '{scenario.name}'"
        raise ConfigError(
            f"{key}: the human overlaps the robot at the start pose (clearance "
            f"{clearance * 1000:.0f} mm); move the hand or task.start"
        )
