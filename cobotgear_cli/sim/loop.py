"""The run loop: one episode, config -> PyBullet -> trace. Nothing else lives here.

The controller ticks every ``sim.control_period_s``; its joint-speed command is reached
at ``robot.joint_accel_radps2`` and held between ticks (UR ``speedj``). In free drive the
joints follow the admittance of ``sim/free_drive.py`` every physics step, under the
hand's push on the TCP (``sim/push.py``). Contacts between the robot and the human are
queried every physics step while the last clearance sample is within
``sim.contact_check_margin_m`` (plus the distance the hand can cover in a trace period).
"""

from __future__ import annotations

import math
import time

import numpy as np

from cobotgear_cli.controller import Mode
from cobotgear_cli.controller.registry import make_controller
from cobotgear_cli.sim.contacts import ContactMonitor
from cobotgear_cli.sim.control_state import control_state, wants_point_jacobians
from cobotgear_cli.sim.free_drive import Admittance
from cobotgear_cli.sim.human import SegmentMotion, StaticHand
from cobotgear_cli.sim.outcome import (
    ContactCounts,
    LoopStats,
    Media,
    RunOutcome,
    RunSpec,
    SimOptions,
    TaskProgress,
)
from cobotgear_cli.sim.points import tracked_points_for
from cobotgear_cli.sim.push import human_push
from cobotgear_cli.sim.scene import Scene
from cobotgear_cli.sim.setup import (
    FAR_AWAY_IN_BASE,
    contact_margin_m,
    human_motion,
    place_human,
    robot_model,
    run_tracker,
    start_configuration,
    world_for,
)
from cobotgear_cli.sim.trace import TraceRecorder
from cobotgear_cli.tasks.goals import task_plan
from cobotgear_cli.tasks.pick_place import human_plan
from cobotgear_cli.tasks.plan import Attach, Release


def simulate(spec: RunSpec, options: SimOptions | None = None) -> RunOutcome:
    """Run one episode headless and return its trace and counts.

    ``options.human_present = False`` runs the same task with the human far away (the
    baseline of the human-in-the-loop tasks).
    """
    return _Episode(spec, options or SimOptions()).run()


class _Episode:
    """The state of one running episode; ``run`` steps it to the end."""

    def __init__(self, spec: RunSpec, opts: SimOptions):
        cfg = spec.config
        self.spec, self.cfg, self.sim = spec, cfg, cfg.sim
        self.model = robot_model(tuple(cfg.robot.tool_offset))
        self.world = world_for(cfg)
        hand = opts.hand if opts.hand is not None else human_motion(cfg, spec.scenario, spec.seed)
        if not opts.human_present:
            hand = StaticHand(FAR_AWAY_IN_BASE, cfg.human.elbow_offset)
        self.hand = hand
        self.tracker = opts.tracker if opts.tracker is not None else run_tracker(cfg)
        self.tracker.reset(spec.seed)
        self.points = tracked_points_for(cfg, hand, spec.seed)
        self.push = opts.push if opts.push is not None else human_push(cfg.human)
        q0, self.rot_goal = start_configuration(self.model, cfg)
        self.controller = make_controller(cfg.controller, self.model.limits)
        self.controller.reset()
        self.point_jacobians = wants_point_jacobians(self.controller)
        sim, limits = self.sim, self.model.limits.speed_radps
        self.admittance = Admittance(sim.free_drive_mass_kg, sim.free_drive_damping_nspm, limits)
        self.push_impulse_ns = 0.0
        self._reset_world(q0)
        self.contacts = ContactMonitor(self.world, self.model, cfg)
        self._init_task(opts.human_present)
        self.trace = TraceRecorder(self.model.n_joints, self.points.columns)
        self.tick_modes: list[str] = []
        self.tick_commands: list[tuple[float, ...]] = []
        self.contact_steps = self.contact_events = self.env_events = self.guiding_events = 0
        self.in_contact = self.in_env = False
        self.check_contacts = True
        self.mode = Mode.POSITION
        self.v_cmd = np.zeros(3)
        self.weight = 0.0
        self.meas = hand.position_at(0.0)
        self.true_hand = hand.position_at(0.0)
        self._init_media(opts)

    def _reset_world(self, q0: np.ndarray) -> None:
        hand = self.hand
        self.forearm = place_human(self.world, q0, hand, self.cfg.human)
        self.extras = self.world.extras
        self.moving = not hand.is_static
        self.margin = contact_margin_m(self.cfg, hand)

    def _init_task(self, human_present: bool) -> None:
        cfg = self.cfg
        self.plan = task_plan(cfg)
        self.goals = list(self.plan.goals)
        self.carries = human_plan(cfg)[1] if (cfg.human.motion == "task" and human_present) else ()
        self.dropped: set[str] = set()
        # a pick-and-place run lasts until the person has finished their objects too
        hand = self.hand
        self.human_end_s = hand.end_s if self.carries and isinstance(hand, SegmentMotion) else 0.0
        self.scene = (
            Scene.build(self.world, cfg.scene) if cfg.task.kind == "pick_and_place" else None
        )
        self.grip = np.array([0.0, 0.0, cfg.human.radius_m + cfg.scene.object_half_size_m])
        self.goal_index = 0
        self.goal = self.goals[0]
        self.goal_vel = np.zeros(3)
        self.goals_reached: list[float] = []
        self.reached = False
        self.stalled = False
        self._best_err = float("inf")
        self._progress_t = 0.0

    def _init_media(self, opts: SimOptions) -> None:
        sim, cfg = self.sim, self.cfg
        self.renderer = None
        self.frames: list[np.ndarray] = []
        self.snap = None
        animate = sim.render_fps > 0 and opts.animate
        self.n_frame = round(sim.physics_hz / sim.render_fps) if animate else 0
        self.follow_human = bool(self.carries or self.n_frame)  # place it every step
        if self.n_frame or opts.snapshot:
            from cobotgear_cli.sim.render import Renderer

            wps = cfg.task.waypoints
            marks = list(dict.fromkeys(tuple(g) for g in wps)) if wps else []
            self.renderer = Renderer(self.world, cfg.controller.d_at, [np.array(m) for m in marks])
            self.snap = self.renderer.frame(self.true_hand) if opts.snapshot else None

    # -- one physics step ---------------------------------------------------------------

    def run(self) -> RunOutcome:
        sim = self.sim
        dt = 1.0 / sim.physics_hz
        n_tick, n_trace = sim.steps_per_tick, sim.steps_per_trace
        max_steps = math.ceil(self.cfg.task.timeout_s * sim.physics_hz)
        step, t = 0, 0.0
        loop_start = time.perf_counter()
        while step <= max_steps:
            t = step * dt
            need_tick = step % n_tick == 0
            need_trace = step % n_trace == 0
            near = self.check_contacts or self.follow_human or self.world.free_drive
            if self.moving and (need_trace or near):  # far: placed at the trace samples only
                self._move_human(t)
            if need_tick or need_trace or self.world.free_drive:
                self.q, self.dq = self.world.joint_state()
                self.kin = self.model.kinematics(self.q)
            if need_tick:
                self._tick(t)
            if need_trace:
                self._record(t)
            if self.n_frame and step % self.n_frame == 0:
                self.frames.append(self.renderer.frame(self.true_hand))
            if self.reached or self.stalled:
                break
            if self.world.free_drive:
                self._free_drive_step(t, dt)
            self.world.step()
            if self.check_contacts:
                self._count_contact(t + dt, step)
            if need_trace:
                self._count_scene_contact()
            step += 1
        stats = LoopStats(step, time.perf_counter() - loop_start)
        return self._finish(t, stats)

    def _move_human(self, t: float) -> None:
        pose = self.hand.pose_at(t) if self.extras is not None else None
        self.true_hand = self.hand.position_at(t) if pose is None else pose.hand
        self.world.move_hand(self.true_hand)
        if self.forearm is not None:
            elbow = self.hand.elbow_at(t) if pose is None else pose.elbow
            self.world.move_forearm(elbow, self.true_hand)
        if pose is not None:
            self.extras.place(pose)
        for carry in self.carries:
            if carry.t0_s <= t <= carry.t1_s:
                self.scene.place(carry.name, self.true_hand - self.grip)
            elif t > carry.t1_s and carry.name not in self.dropped:
                self.scene.place(carry.name, np.array(carry.drop_at))
                self.dropped.add(carry.name)

    def _tick(self, t: float) -> None:
        """One control tick: measure the hand, advance the goal, run the controller."""
        est = self.tracker.measure(t, self.hand)
        self.meas = est.position_in_base
        v_tcp = self.kin.jacobian_in_base[:3] @ self.dq
        self._advance_goal(t, v_tcp)
        goal = (self.goal, self.rot_goal, self.goal_vel)
        model, pts = (self.model if self.point_jacobians else None), self.points.measure(t, est)
        radius = self.cfg.robot.tool_radius_m
        kin = self.kin
        state = control_state(
            t, self.q, self.dq, kin, est, goal, model=model, tool_radius_m=radius, human_points=pts
        )
        robot = state.robot
        out = self.controller.step(state)
        self.mode, self.v_cmd, self.weight = out.mode, out.v_cmd_in_base, out.blend_weight
        self.tick_modes.append(out.mode.value)
        self.tick_commands.append(tuple(out.dq_radps.tolist()))
        if out.torque_mode:
            if not self.world.free_drive:  # enter at the current TCP velocity
                self.admittance.reset(robot.tcp_velocity_in_base)
                self.world.enter_free_drive()
        elif out.mode is Mode.PROTECTIVE_STOP:  # the stop's own ramp, not the speedj limit
            self.world.command_velocity(out.dq_radps)
        else:
            self.world.command_velocity(out.dq_radps, self.cfg.robot.joint_accel_radps2)

    def _advance_goal(self, t: float, v_tcp: np.ndarray) -> None:
        """Mark the goal reached (the last one once settled) and take the next one."""
        task = self.cfg.task
        err = float(np.linalg.norm(self.kin.tcp_in_base - self.goal))
        if self.goal_index == len(self.goals) - 1:
            if err < task.settle_tolerance_m and float(np.linalg.norm(v_tcp)) < 0.005:
                if len(self.goals_reached) < len(self.goals):
                    self.goals_reached.append(t)
                self.reached = t >= self.human_end_s
        elif err < task.goal_tolerance_m:
            self.goals_reached.append(t)
            action = self.plan.actions[self.goal_index]
            if self.scene is not None:
                if isinstance(action, Release):
                    self.scene.release()
                elif isinstance(action, Attach):
                    self.scene.attach(action.name, self.kin.tcp_in_base)
            self.goal_index += 1
            self.goal = self.goals[self.goal_index]
            self._best_err, self._progress_t = float("inf"), t
        self._watch_progress(t, err)

    def _watch_progress(self, t: float, err: float) -> None:
        """Stalled: the distance to the current goal has not shrunk by
        ``task.stall_progress_m`` for ``task.stall_time_s`` (while not at the goal)."""
        task = self.cfg.task
        if err < self._best_err - task.stall_progress_m or err < task.goal_tolerance_m:
            self._best_err = min(err, self._best_err)
            self._progress_t = t
        elif t - self._progress_t > task.stall_time_s:
            self.stalled = True

    def _record(self, t: float) -> None:
        clearance = self.world.clearance_m()
        self.check_contacts = clearance < self.margin
        contact = self.check_contacts and self.world.hand_in_contact()
        v_tcp = self.kin.jacobian_in_base[:3] @ self.dq
        self.contacts.ssm_sample(t, self.kin.tcp_in_base, v_tcp, self.world.free_drive, clearance)
        self.trace.record(
            t,
            self.mode.value,
            self.q,
            self.dq,
            v_tcp,
            self.kin.tcp_in_base,
            self.goal,
            self.true_hand,
            self.meas,
            clearance,
            contact,
            self.v_cmd,
            self.weight,
            self.points.trace_values(t),
        )

    def _free_drive_step(self, t: float, dt: float) -> None:
        """The admittance (``sim/free_drive.py``) under the hand's push, every step."""
        force = self.push(t, self.kin.tcp_in_base, self.true_hand)
        self.push_impulse_ns += float(np.linalg.norm(force)) * dt
        dq = self.admittance.step(force, self.kin.jacobian_in_base, self.q, dt)
        self.world.free_drive_velocity(dq)

    def _count_contact(self, t: float, step: int) -> None:
        touching = self.contacts.step(t, step, self.world.free_drive)
        if touching:
            self.contact_steps += 1
            if not self.in_contact:
                if self.world.free_drive:  # the hand guiding the robot in free drive
                    self.guiding_events += 1
                else:
                    self.contact_events += 1
        self.in_contact = touching

    def _count_scene_contact(self) -> None:
        ignore = None
        if self.scene is not None:
            ignore = self.scene.grasp_ignore()
            action = self.plan.actions[self.goal_index]
            if isinstance(action, Attach):  # the suction cup meeting the object it picks
                ignore |= {self.scene.bodies[action.name]}
        env = self.world.scene_in_contact(ignore)
        if env and not self.in_env:
            self.env_events += 1
        self.in_env = env

    # -- the end ------------------------------------------------------------------------

    def _finish(self, t: float, stats: LoopStats) -> RunOutcome:
        if self.renderer is not None:
            self.renderer.close()
        placed: tuple[int | None, int | None] = (None, None)
        if self.scene is not None:
            placed = self.scene.placed()
            self.scene.remove()
        q, _ = self.world.joint_state()
        final_err = float(np.linalg.norm(self.model.kinematics(q).tcp_in_base - self.goals[-1]))
        single_goal_done = len(self.goals) == 1 and final_err < self.cfg.task.goal_tolerance_m
        progress = TaskProgress(
            reached_goal=(self.reached or single_goal_done) and not self.stalled,
            duration_s=round(t, 9),
            final_error_m=final_err,
            goals_reached_s=tuple(self.goals_reached),
            goal_count=len(self.goals),
            objects_placed=placed[0],
            human_objects_placed=placed[1],
            stalled=self.stalled,
            push_impulse_ns=self.push_impulse_ns,
        )
        return RunOutcome(
            spec=self.spec,
            trace=self.trace.frame(),
            tick_modes=tuple(self.tick_modes),
            tick_commands=tuple(self.tick_commands),
            contacts=ContactCounts(
                self.contact_steps, self.contact_events, self.env_events, self.guiding_events
            ),
            progress=progress,
            stats=stats,
            media=Media(tuple(self.frames), self.snap),
            tcp_offset=tuple(self.cfg.robot.tool_offset),
            faults_injected=getattr(self.tracker, "injected_ticks", 0),
            contact_events=self.contacts.finish(),
            ssm_violation_s=round(self.contacts.ssm_violation_s, 9),
        )
