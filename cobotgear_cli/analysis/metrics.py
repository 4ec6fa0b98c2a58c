"""Per-run metrics from a trace: the columns of ``summary.csv``."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from itertools import pairwise

import numpy as np
import pandas as pd

from cobotgear_cli.analysis.outcome import OutcomeView
from cobotgear_cli.analysis.pfl import summarize_contacts
from cobotgear_cli.analysis.smoothness import smoothness
from cobotgear_cli.controller import Mode
from cobotgear_cli.robot.base import joint_columns_in


@dataclass(frozen=True, slots=True)
class RunSummary:
    """One row of ``summary.csv`` (distances m, times s, angles deg). ``hand_x..z`` are
    the placement of a static hand and empty (NaN) for a moving one (``human_motion``)."""

    run_id: str
    experiment: str
    scenario: str
    sweep: str
    theta_obs_deg: float
    d_at_m: float
    d_act_m: float
    d_dct_m: float
    seed: int
    hand_x: float
    hand_y: float
    hand_z: float
    hand_radius_m: float
    reached_goal: bool
    duration_s: float
    final_error_m: float
    path_length_m: float
    min_d_ro_m: float
    min_clearance_m: float
    contact_steps: int
    max_path_deviation_m: float
    time_position_s: float
    time_avoid_type1_s: float
    time_avoid_type2_s: float
    time_free_drive_s: float
    time_protective_stop_s: float
    mode_switches: int
    tracker: str = "ideal"
    laps: float = float("nan")
    objects_placed: float = float("nan")
    human_objects_placed: float = float("nan")
    task_time_s: float = float("nan")
    baseline_task_time_s: float = float("nan")
    baseline_duration_s: float = float("nan")
    collisions: int = 0
    env_collisions: int = 0
    free_drive_entries: int = 0
    faults_injected: int = 0
    protective_stops: int = 0
    max_tcp_speed_lost_mps: float = float("nan")
    max_joint_accel_radps2: float = float("nan")
    free_drive_push_impulse_ns: float = 0.0
    guiding_contacts: int = 0
    stalled: bool = False
    #: ran to ``task.timeout_s`` without reaching the last goal at rest (stalled runs too)
    timed_out: bool = False
    controller: str = ""
    human_motion: str = "static"
    config_hash: str = ""
    robot_moving_contacts: int = 0
    max_contact_speed_mps: float = 0.0
    max_contact_energy_j: float = 0.0
    pfl_exceeded: bool = False
    ssm_violation_s: float = 0.0
    #: time in mode ``ssm_slow`` (s): ``ssm``, ``ssm-iso13855`` and ``cobotgear-ssm`` slowing
    time_ssm_slow_s: float = 0.0
    #: claim C5 (analysis/smoothness.py): the smallest XY radius of curvature (m, 40 mm
    #: arc window) and the peak TCP acceleration averaged over a control period (m/s^2),
    #: both while avoiding; NaN for a run that never avoids
    min_turn_radius_m: float = float("nan")
    max_avoid_accel_mps2: float = float("nan")
    #: time in mode ``goal_blocked`` (s): holding at the standoff of an occupied goal (I26)
    time_goal_blocked_s: float = 0.0
    #: the same time under the name the geometry suite's ``blocked`` check reads (s)
    goal_blocked_s: float = 0.0
    #: contact events labelled ``human_into_still_robot``; the PFL verdicts under the URDF
    #: and Annex A masses and on the robot's own share (``pfl_exceeded``: either mass)
    human_into_still_robot_contacts: int = 0
    pfl_exceeded_urdf: bool = False
    pfl_exceeded_annex_a: bool = False
    pfl_exceeded_robot_share: bool = False
    #: the robot's own protective stops on UR's general safety limits (sim/safety_stop.py;
    #: not the controller's ``protective_stop`` mode, counted in ``protective_stops``)
    safety_stops: int = 0
    time_safety_stop_s: float = 0.0

    def as_row(self) -> dict[str, object]:
        return asdict(self)


def deviation_from_segment(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of each point (N x 3) to the segment a-b."""
    ab = b - a
    s = np.clip(((points - a) @ ab) / float(ab @ ab), 0.0, 1.0)
    return np.linalg.norm(points - (a + s[:, None] * ab), axis=1)


def _duration(outcome: OutcomeView) -> float:
    """The control tick at which the last goal was first within ``task.goal_tolerance_m``
    and at rest (``tasks/run.py``), for a run that reached it; the simulated time of the
    run (its timeout) for one that did not (stalled or timed out)."""
    progress = outcome.progress
    if progress.reached_goal and len(progress.goals_reached_s) >= progress.goal_count:
        return round(progress.goals_reached_s[-1], 6)
    return progress.duration_s


#: The summary's ``time_<mode>_s`` columns, one per controller mode, in the enum's order.
MODE_TIME_COLUMNS = tuple(f"time_{m.value}_s" for m in Mode)


def mode_times(modes: Sequence[str], period: float) -> dict[str, float]:
    """Seconds spent in each mode (``modes``: one per controller tick of ``period`` s), by
    column (:data:`MODE_TIME_COLUMNS`), rounded to 9 decimals."""
    count = dict.fromkeys(Mode, 0)
    for m in modes:
        count[Mode(m)] += 1
    return {c: round(count[m] * period, 9) for c, m in zip(MODE_TIME_COLUMNS, Mode, strict=True)}


def summarize(outcome: OutcomeView, sweep: str, baseline: OutcomeView | None = None) -> RunSummary:
    spec = outcome.spec
    cfg = spec.config
    tr = outcome.trace
    tcp = tr[["tcp_x", "tcp_y", "tcp_z"]].to_numpy()
    steps = np.linalg.norm(np.diff(tcp, axis=0), axis=1)
    dev = deviation_from_segment(tcp, np.array(cfg.task.start), np.array(cfg.task.goal))
    period = cfg.sim.steps_per_tick / cfg.sim.physics_hz
    modes = outcome.tick_modes
    switches = sum(a != b for a, b in pairwise(modes))
    c = cfg.controller
    # the hand columns say where a static hand was; a moving hand has no one position
    static = cfg.human.motion == "static"
    hand = spec.scenario.position if static else (float("nan"),) * 3
    pfl = summarize_contacts(outcome.contact_events)
    avoiding = tr["mode"].isin([Mode.AVOID_TYPE1.value, Mode.AVOID_TYPE2.value]).to_numpy()
    smooth = smoothness(tr["t"].to_numpy(), tcp, avoiding, period)
    times = mode_times(modes, period)
    return RunSummary(
        run_id=spec.run_id,
        experiment=spec.experiment,
        scenario=spec.scenario.name,
        sweep=sweep,
        theta_obs_deg=c.theta_obs_deg,
        d_at_m=c.d_at,
        d_act_m=c.d_act,
        d_dct_m=c.d_dct,
        seed=spec.seed,
        hand_x=hand[0],
        hand_y=hand[1],
        hand_z=hand[2],
        hand_radius_m=cfg.human.radius_m,
        reached_goal=outcome.progress.reached_goal,
        duration_s=_duration(outcome),
        final_error_m=round(outcome.progress.final_error_m, 9),
        path_length_m=float(steps.sum()),
        min_d_ro_m=float(tr["d_ro"].min()),
        min_clearance_m=float(tr["clearance"].min()),
        contact_steps=outcome.contacts.steps,
        max_path_deviation_m=float(dev.max()),
        **times,
        goal_blocked_s=times[f"time_{Mode.GOAL_BLOCKED.value}_s"],
        mode_switches=switches,
        tracker=cfg.tracker.model,
        laps=_laps(outcome),
        objects_placed=_num(outcome.progress.objects_placed),
        human_objects_placed=_num(outcome.progress.human_objects_placed),
        task_time_s=_task_time(outcome),
        baseline_task_time_s=_task_time(baseline) if baseline is not None else float("nan"),
        baseline_duration_s=_duration(baseline) if baseline is not None else float("nan"),
        collisions=outcome.contacts.events,
        env_collisions=outcome.contacts.env_events,
        free_drive_entries=sum(b == Mode.FREE_DRIVE.value and a != b for a, b in pairwise(modes)),
        faults_injected=outcome.faults_injected,
        protective_stops=sum(
            b == Mode.PROTECTIVE_STOP.value and a != b for a, b in pairwise(["", *modes])
        ),
        max_tcp_speed_lost_mps=max_speed_while_lost(tr, cfg.controller.stop_ramp_s + period),
        max_joint_accel_radps2=max_joint_accel(tr),
        free_drive_push_impulse_ns=round(outcome.progress.push_impulse_ns, 6),
        guiding_contacts=outcome.contacts.guiding_events,
        stalled=outcome.progress.stalled,
        timed_out=outcome.progress.timed_out,
        controller=c.kind,
        human_motion=cfg.human.motion,
        config_hash=spec.config_hash,
        robot_moving_contacts=pfl.robot_moving_contacts,
        max_contact_speed_mps=round(pfl.max_contact_speed_mps, 9),
        max_contact_energy_j=round(pfl.max_contact_energy_j, 9),
        pfl_exceeded=pfl.pfl_exceeded,
        ssm_violation_s=outcome.ssm_violation_s,
        min_turn_radius_m=round(smooth.min_radius_m, 9),
        max_avoid_accel_mps2=round(smooth.max_accel_mps2, 9),
        human_into_still_robot_contacts=pfl.human_into_still_robot_contacts,
        pfl_exceeded_urdf=pfl.pfl_exceeded_urdf,
        pfl_exceeded_annex_a=pfl.pfl_exceeded_annex_a,
        pfl_exceeded_robot_share=pfl.pfl_exceeded_robot_share,
        safety_stops=outcome.safety_stops,
        time_safety_stop_s=outcome.safety_stop_s,
    )


#: The modes whose commands go to the motors through ``speedj`` at
#: ``robot.joint_accel_radps2`` (``sim/ticks.py``): free drive (the admittance) and the
#: protective stop (its own ramp) set the joint speeds at once and have no speedj ramp.
SPEEDJ_MODES = frozenset(Mode) - {Mode.FREE_DRIVE, Mode.PROTECTIVE_STOP}


def max_joint_accel(trace: pd.DataFrame) -> float:
    """The largest joint acceleration (rad/s^2) while speedj commands the arm: the change of
    the simulated joint speeds between consecutive trace rows over their time step, over
    the intervals whose first row's mode (the mode commanding the interval) is one of
    :data:`SPEEDJ_MODES`; NaN when there is no such interval. The ramp changes the leading
    joint's speed by at most ``robot.joint_accel_radps2`` per second, so the value is that
    acceleration while the joints follow their motors (a contact's push can exceed it)."""
    if len(trace) < 2:
        return float("nan")
    t = trace["t"].to_numpy()
    dq = trace[joint_columns_in(trace.columns, "dq")].to_numpy()
    speedj = trace["mode"].isin([m.value for m in SPEEDJ_MODES]).to_numpy()[:-1]
    if not speedj.any():
        return float("nan")
    acc = np.abs(np.diff(dq, axis=0)) / np.diff(t)[:, None]
    return float(acc[speedj].max())


def max_speed_while_lost(trace: pd.DataFrame, stop_bound_s: float) -> float:
    """The largest TCP speed (m/s) in protective stop, counted from ``stop_bound_s`` after
    each stop began (the documented deceleration time); NaN when never stopped that long."""
    t = trace["t"].to_numpy()
    lost = (trace["mode"] == Mode.PROTECTIVE_STOP.value).to_numpy()
    speed = trace["tcp_speed"].to_numpy()
    best = float("nan")
    start = None
    for i, flag in enumerate(lost):
        if flag and start is None:
            start = t[i]
        elif not flag:
            start = None
        if flag and start is not None and t[i] >= start + stop_bound_s - 1e-9:
            best = speed[i] if best != best else max(best, float(speed[i]))
    return best


def _num(v: int | None) -> float:
    return float("nan") if v is None else float(v)


def _laps(outcome: OutcomeView) -> float:
    task = outcome.spec.config.task
    if not task.waypoints:
        return float("nan")
    return float(len(outcome.progress.goals_reached_s) // len(task.waypoints))


def _task_time(outcome: OutcomeView) -> float:
    """Time at which the last goal was reached (NaN when it was not)."""
    progress = outcome.progress
    if len(progress.goals_reached_s) < progress.goal_count:
        return float("nan")
    return round(progress.goals_reached_s[-1], 6)
