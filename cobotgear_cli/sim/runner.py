"""One simulated run: config -> PyBullet -> trace and summary.

The controller ticks every ``sim.control_period_s``; its joint-speed command is held
between ticks (UR ``speedj``). In free drive the motors are off and the joints get
gravity-compensation torques every physics step, plus an optional external TCP force
(the push hook, ``push``).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd

from cobotgear_cli.config import ExperimentConfig, Placement
from cobotgear_cli.controller import (
    ControlState,
    Mode,
    RobotState,
)
from cobotgear_cli.controller.registry import make_controller
from cobotgear_cli.errors import ConfigError, UnreachableError
from cobotgear_cli.pick_place import TaskPlan, human_plan, robot_plan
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
from cobotgear_cli.sim.scene import Scene
from cobotgear_cli.sim.tracker import Tracker, make_tracker
from cobotgear_cli.sim.world import World, WorldSpec

#: External TCP force (N, base frame) as a function of (t_s, tcp_in_base, hand_in_base).
PushFn = Callable[[float, np.ndarray, np.ndarray], np.ndarray]

#: Where the hand is parked for runs without the human (base frame, m): far behind the robot.
FAR_AWAY_IN_BASE = (0.0, -3.0, 0.5)

TRACE_COLUMNS = (
    ["t", "mode"]
    + [f"q{i}" for i in range(1, 7)]
    + [f"dq{i}" for i in range(1, 7)]
    + ["tcp_x", "tcp_y", "tcp_z", "goal_x", "goal_y", "goal_z"]
    + ["hand_x", "hand_y", "hand_z", "hand_meas_x", "hand_meas_y", "hand_meas_z"]
    + ["d_ro", "clearance", "contact", "v_cmd_x", "v_cmd_y", "v_cmd_z", "blend_weight"]
    + ["tcp_speed"]
)


@dataclass(frozen=True, slots=True)
class RunSpec:
    """A fully resolved run: the effective config, the hand placement and the identity."""

    run_id: str
    experiment: str
    scenario: Placement
    config: ExperimentConfig
    seed: int


@dataclass(frozen=True, slots=True)
class RunOutcome:
    """The raw product of a simulation: its trace and the control-tick modes."""

    spec: RunSpec
    trace: pd.DataFrame
    tick_modes: tuple[str, ...]
    tick_commands: tuple[tuple[float, ...], ...]
    contact_steps: int
    reached_goal: bool
    duration_s: float
    final_error_m: float
    tcp_offset: tuple[float, float, float]
    physics_steps: int = 0
    loop_wall_s: float = 0.0
    goals_reached_s: tuple[float, ...] = ()
    contact_events: int = 0
    env_contact_events: int = 0
    objects_placed: int | None = None
    human_objects_placed: int | None = None
    frames: tuple[np.ndarray, ...] = ()
    snapshot: np.ndarray | None = None
    faults_injected: int = 0


@lru_cache(maxsize=4)
def robot_model(tool_offset: tuple[float, float, float]) -> UR10Model:
    return UR10Model(tool_offset)


@lru_cache(maxsize=2)
def _world(physics_hz: float, pedestal_height_m: float, damping: float) -> World:
    model = robot_model((0.0, 0.0, 0.0))
    return World(
        WorldSpec(physics_hz, pedestal_height_m, tuple(model.effort_limits_nm.tolist()), damping)
    )


def task_plan(config: ExperimentConfig) -> TaskPlan:
    """The TCP's goals and the actions on reaching them."""
    if config.task.kind == "pick_and_place":
        return robot_plan(config)
    goals = tuple(np.array(g, dtype=float) for g in config.task.goals())
    return TaskPlan(goals, (None,) * len(goals))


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
    where = {"point_to_point": "task.goal", "triangle": "task.waypoints"}.get(
        config.task.kind, "scene.objects"
    )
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
        return load_replay(Path(h.replay_csv or ""), h.elbow_offset)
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


def human_push(cfg: ExperimentConfig) -> PushFn:
    """The hand's push on the TCP in free drive: a spring that acts when the hand is within
    ``push_range_m`` of the TCP, directed from the hand to the TCP, capped at
    ``push_max_n``."""
    h = cfg.human
    k, r0, fmax = h.push_stiffness_npm, h.push_range_m, h.push_max_n

    def push(t_s: float, tcp: np.ndarray, hand: np.ndarray) -> np.ndarray:
        d = tcp - hand
        dist = float(np.linalg.norm(d))
        if dist >= r0 or dist < 1e-9:
            return np.zeros(3)
        return d / dist * min(k * (r0 - dist), fmax)

    return push


def simulate(
    spec: RunSpec,
    hand: HandMotion | None = None,
    tracker: Tracker | None = None,
    push: PushFn | None = None,
    human_present: bool = True,
    snapshot: bool = False,
    animate: bool = True,
) -> RunOutcome:
    """Run one episode headless and return its trace.

    ``human_present = False`` runs the same task with the human far away (the baseline).
    """
    cfg = spec.config
    sim = cfg.sim
    model = robot_model(tuple(cfg.robot.tool_offset))
    world = _world(sim.physics_hz, cfg.robot.pedestal_height_m, sim.free_drive_damping_nms)
    if hand is None:
        hand = human_motion(cfg, spec.scenario, spec.seed)
    if not human_present:
        hand = StaticHand(FAR_AWAY_IN_BASE, cfg.human.elbow_offset)
    if tracker is None:
        tracker = make_tracker(cfg.tracker)
        if cfg.faults.any:
            tracker = FaultyTracker(tracker, cfg.faults)
    tracker.reset(spec.seed)
    if push is None:
        push = human_push(cfg)
    q0, rot_goal = start_configuration(model, cfg)
    controller = make_controller(cfg.controller, model.limits)
    controller.reset()
    forearm_len = float(np.linalg.norm(cfg.human.elbow_offset))
    forearm = (
        (hand.elbow_at(0.0), cfg.human.forearm_radius_m, forearm_len) if cfg.human.forearm else None
    )
    world.reset(q0, hand.position_at(0.0), cfg.human.radius_m, forearm)
    moving = not hand.is_static

    plan = task_plan(cfg)
    goals = list(plan.goals)
    carries = human_plan(cfg)[1] if (cfg.human.motion == "task" and human_present) else ()
    dropped: set[str] = set()
    # a pick-and-place run lasts until the person has finished their objects too
    human_end_s = hand.end_s if carries and isinstance(hand, SegmentMotion) else 0.0
    scene = Scene.build(world, cfg.scene) if cfg.task.kind == "pick_and_place" else None
    grip = np.array([0.0, 0.0, cfg.human.radius_m + cfg.scene.object_half_size_m])
    goal_index = 0
    goal = goals[0]
    goal_vel = np.zeros(3)
    dt = 1.0 / sim.physics_hz
    n_tick, n_trace = sim.steps_per_tick, sim.steps_per_trace
    max_steps = math.ceil(cfg.task.timeout_s * sim.physics_hz)
    damping = sim.free_drive_damping_nms
    # contacts are possible before the next clearance sample only if the hand is this close
    margin = sim.contact_check_margin_m + (
        cfg.human.max_speed_mps * sim.trace_period_s if moving else 0.0
    )
    rows: list[list[object]] = []
    tick_modes: list[str] = []
    tick_commands: list[tuple[float, ...]] = []
    goals_reached: list[float] = []
    contact_steps = 0
    contact_events = 0
    env_events = 0
    in_contact = False
    in_env = False
    mode = Mode.POSITION
    out_v = np.zeros(3)
    weight = 0.0
    meas = hand.position_at(0.0)
    reached = False
    step = 0
    t = 0.0
    true_hand = hand.position_at(0.0)
    check_contacts = True
    renderer = None
    frames: list[np.ndarray] = []
    snap = None
    n_frame = round(sim.physics_hz / sim.render_fps) if (sim.render_fps > 0 and animate) else 0
    if n_frame or snapshot:
        from cobotgear_cli.sim.render import Renderer

        marks = (
            list(dict.fromkeys(tuple(g) for g in cfg.task.waypoints)) if cfg.task.waypoints else []
        )
        renderer = Renderer(world, cfg.controller.d_at, [np.array(m) for m in marks])
        snap = renderer.frame(true_hand) if snapshot else None
    loop_start = time.perf_counter()
    while step <= max_steps:
        t = step * dt
        need_tick = step % n_tick == 0
        need_trace = step % n_trace == 0
        if moving:
            true_hand = hand.position_at(t)
            world.move_hand(true_hand)
            if forearm is not None:
                world.move_forearm(hand.elbow_at(t), true_hand)
            for carry in carries:
                if carry.t0_s <= t <= carry.t1_s:
                    scene.place(carry.name, true_hand - grip)
                elif t > carry.t1_s and carry.name not in dropped:
                    scene.place(carry.name, np.array(carry.drop_at))
                    dropped.add(carry.name)
        if need_tick or need_trace or world.free_drive:
            q, dq = world.joint_state()
            kin = model.kinematics(q)
        if need_tick:
            est = tracker.measure(t, hand)
            meas = est.position_in_base
            v_tcp = kin.jacobian_in_base[:3] @ dq
            err = float(np.linalg.norm(kin.tcp_in_base - goal))
            last = goal_index == len(goals) - 1
            if last:
                if err < cfg.task.settle_tolerance_m and float(np.linalg.norm(v_tcp)) < 0.005:
                    if len(goals_reached) < len(goals):
                        goals_reached.append(t)
                    reached = t >= human_end_s
            elif err < cfg.task.goal_tolerance_m:
                goals_reached.append(t)
                action = plan.actions[goal_index]
                if scene is not None and action is not None:
                    if action == "release":
                        scene.release()
                    else:
                        scene.attach(action.split(":", 1)[1], kin.tcp_in_base)
                goal_index += 1
                goal = goals[goal_index]
            state = ControlState(
                t,
                RobotState(
                    q,
                    dq,
                    kin.tcp_in_base,
                    kin.tcp_rot_in_base,
                    kin.jacobian_in_base,
                    v_tcp,
                    kin.manipulability,
                ),
                est,
                goal,
                rot_goal,
                goal_vel,
            )
            out = controller.step(state)
            mode = out.mode
            out_v = out.v_cmd_in_base
            weight = out.blend_weight
            tick_modes.append(mode.value)
            tick_commands.append(tuple(out.dq_radps.tolist()))
            if out.torque_mode:
                world.enter_free_drive()
            else:
                world.command_velocity(out.dq_radps)
        if need_trace:
            tcp = kin.tcp_in_base
            clearance = world.clearance_m()
            check_contacts = clearance < margin
            rows.append(
                [
                    round(t, 9),
                    mode.value,
                    *q,
                    *dq,
                    *tcp,
                    *goal,
                    *true_hand,
                    *meas,
                    float(np.linalg.norm(true_hand - tcp)),
                    clearance,
                    int(check_contacts and world.hand_in_contact()),
                    *out_v,
                    weight,
                    float(np.linalg.norm(kin.jacobian_in_base[:3] @ dq)),
                ]
            )
        if n_frame and step % n_frame == 0:
            frames.append(renderer.frame(true_hand))
        if reached:
            break
        if world.free_drive:
            world.apply_torques(model.gravity_torques(q) - damping * dq)
            world.apply_tcp_force(push(t, kin.tcp_in_base, true_hand), kin.tcp_in_base)
        world.step()
        if check_contacts:
            touching = world.hand_in_contact()
            if touching:
                contact_steps += 1
                if not in_contact:
                    contact_events += 1
            in_contact = touching
        if need_trace:
            env = world.scene_in_contact(scene.grasp_ignore() if scene is not None else None)
            if env and not in_env:
                env_events += 1
            in_env = env
        step += 1
    loop_wall_s = time.perf_counter() - loop_start
    if renderer is not None:
        renderer.close()
    placed = (None, None)
    if scene is not None:
        objs = cfg.scene.objects
        placed = (
            sum(scene.in_box(o.name, "robot") for o in objs if o.owner == "robot"),
            sum(scene.in_box(o.name, "human") for o in objs if o.owner == "human"),
        )
        scene.remove()
    q, _ = world.joint_state()
    final_err = float(np.linalg.norm(model.kinematics(q).tcp_in_base - goals[-1]))
    trace = pd.DataFrame(rows, columns=TRACE_COLUMNS)
    return RunOutcome(
        spec=spec,
        trace=trace,
        tick_modes=tuple(tick_modes),
        tick_commands=tuple(tick_commands),
        contact_steps=contact_steps,
        reached_goal=reached or (len(goals) == 1 and final_err < cfg.task.goal_tolerance_m),
        duration_s=round(t, 9),
        final_error_m=final_err,
        tcp_offset=tuple(cfg.robot.tool_offset),
        physics_steps=step,
        loop_wall_s=loop_wall_s,
        goals_reached_s=tuple(goals_reached),
        contact_events=contact_events,
        env_contact_events=env_events,
        objects_placed=placed[0],
        human_objects_placed=placed[1],
        frames=tuple(frames),
        snapshot=snap,
        faults_injected=getattr(tracker, "injected_ticks", 0),
    )
