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

import numpy as np
import pandas as pd

from cobotgear_cli.config import ExperimentConfig, Placement
from cobotgear_cli.controller import (
    CobotGearController,
    ControlState,
    Mode,
    RobotState,
)
from cobotgear_cli.robot.model import UR10Model
from cobotgear_cli.sim.human import HandMotion, StaticHand
from cobotgear_cli.sim.tracker import IdealTracker, Tracker
from cobotgear_cli.sim.world import World, WorldSpec

#: External TCP force (N, base frame) as a function of (t_s, tcp_in_base, hand_in_base).
PushFn = Callable[[float, np.ndarray, np.ndarray], np.ndarray]

TRACE_COLUMNS = (
    ["t", "mode"]
    + [f"q{i}" for i in range(1, 7)]
    + [f"dq{i}" for i in range(1, 7)]
    + ["tcp_x", "tcp_y", "tcp_z", "goal_x", "goal_y", "goal_z"]
    + ["hand_x", "hand_y", "hand_z", "hand_meas_x", "hand_meas_y", "hand_meas_z"]
    + ["d_ro", "clearance", "contact", "v_cmd_x", "v_cmd_y", "v_cmd_z", "blend_weight"]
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


@lru_cache(maxsize=4)
def robot_model(tool_offset: tuple[float, float, float]) -> UR10Model:
    return UR10Model(tool_offset)


@lru_cache(maxsize=2)
def _world(physics_hz: float, pedestal_height_m: float, damping: float) -> World:
    model = robot_model((0.0, 0.0, 0.0))
    return World(
        WorldSpec(physics_hz, pedestal_height_m, tuple(model.effort_limits_nm.tolist()), damping)
    )


def start_configuration(
    model: UR10Model, config: ExperimentConfig
) -> tuple[np.ndarray, np.ndarray]:
    """IK for the start from the elbow-up seed; the goal is checked reachable with the same
    (held) tool orientation. Returns (q0, held rotation). Raises UnreachableError."""
    start = np.array(config.task.start)
    goal = np.array(config.task.goal)
    rot = model.tool_down_rotation(start)
    q0 = model.inverse_kinematics(start, rot, model.aimed_seed(start))
    model.inverse_kinematics(goal, rot, q0)
    return q0, rot


def simulate(
    spec: RunSpec,
    hand: HandMotion | None = None,
    tracker: Tracker | None = None,
    push: PushFn | None = None,
) -> RunOutcome:
    """Run one experiment episode headless and return its trace."""
    cfg = spec.config
    sim = cfg.sim
    model = robot_model(tuple(cfg.robot.tool_offset))
    world = _world(sim.physics_hz, cfg.robot.pedestal_height_m, sim.free_drive_damping_nms)
    hand = hand or StaticHand(spec.scenario.position)
    tracker = tracker or IdealTracker()
    tracker.reset(spec.seed)
    q0, rot_goal = start_configuration(model, cfg)
    controller = CobotGearController(cfg.controller, model.limits)
    controller.reset()
    world.reset(q0, hand.position_at(0.0), cfg.human.radius_m)

    goal = np.array(cfg.task.goal, dtype=float)
    goal_vel = np.zeros(3)
    dt = 1.0 / sim.physics_hz
    n_tick, n_trace = sim.steps_per_tick, sim.steps_per_trace
    max_steps = math.ceil(cfg.task.timeout_s * sim.physics_hz)
    damping = sim.free_drive_damping_nms
    rows: list[list[object]] = []
    tick_modes: list[str] = []
    tick_commands: list[tuple[float, ...]] = []
    contact_steps = 0
    mode = Mode.POSITION
    out_v = np.zeros(3)
    weight = 0.0
    meas = hand.position_at(0.0)
    reached = False
    step = 0
    t = 0.0
    true_hand = hand.position_at(0.0)
    check_contacts = True
    loop_start = time.perf_counter()
    while step <= max_steps:
        t = step * dt
        need_tick = step % n_tick == 0
        need_trace = step % n_trace == 0
        if need_tick or need_trace or world.free_drive:
            true_hand = hand.position_at(t)
            q, dq = world.joint_state()
            kin = model.kinematics(q)
        if need_tick:
            world.move_hand(true_hand)
            est = tracker.measure(t, true_hand)
            meas = est.position_in_base
            v_tcp = kin.jacobian_in_base[:3] @ dq
            err = float(np.linalg.norm(kin.tcp_in_base - goal))
            if err < cfg.task.settle_tolerance_m and float(np.linalg.norm(v_tcp)) < 0.005:
                reached = True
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
            # Contact is only possible within the next trace period if the hand is this close
            check_contacts = clearance < sim.contact_check_margin_m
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
                ]
            )
        if reached:
            break
        if world.free_drive:
            world.apply_torques(model.gravity_torques(q) - damping * dq)
            if push is not None:
                world.apply_tcp_force(push(t, kin.tcp_in_base, true_hand), kin.tcp_in_base)
        world.step()
        if check_contacts and world.hand_in_contact():
            contact_steps += 1
        step += 1

    loop_wall_s = time.perf_counter() - loop_start
    q, _ = world.joint_state()
    final_err = float(np.linalg.norm(model.kinematics(q).tcp_in_base - goal))
    trace = pd.DataFrame(rows, columns=TRACE_COLUMNS)
    return RunOutcome(
        spec=spec,
        trace=trace,
        tick_modes=tuple(tick_modes),
        tick_commands=tuple(tick_commands),
        contact_steps=contact_steps,
        reached_goal=final_err < cfg.task.goal_tolerance_m,
        duration_s=round(t, 9),
        final_error_m=final_err,
        tcp_offset=tuple(cfg.robot.tool_offset),
        physics_steps=step,
        loop_wall_s=loop_wall_s,
    )
