"""One (episode, controller) job: its config, its identity and its evaluation row (the
columns of ``evaluation.csv``), and the task's baseline time without the human."""

from __future__ import annotations

from typing import Any

import pandas as pd

from cobotgear_cli.analysis.comparison import MODES, rms_jerk
from cobotgear_cli.config import ExperimentConfig, load_config
from cobotgear_cli.study.episodes import Episode
from cobotgear_cli.study.identity import config_hash
from cobotgear_cli.study.road import RunSpec, simulate_baseline, simulate_run

EVAL_COLUMNS = [
    "episode",
    "controller",
    "seed",
    "collisions",
    "robot_moving_contacts",
    "max_contact_speed_mps",
    "max_contact_energy_j",
    "pfl_exceeded",
    "ssm_violation_s",
    "min_clearance_m",
    "task_time_s",
    "overhead_s",
    "completed",
    "path_length_m",
    "rms_jerk_mps3",
    "free_drive_entries",
    "protective_stops",
    *[f"time_{m}_s" for m in MODES],
    "worst_case",
    "episode_kind",
    "config_hash",
]


def episode_config(ep: Episode) -> ExperimentConfig:
    return load_config(ep.task, values=ep.overrides())


def episode_hash(ep: Episode) -> str:
    """The ``config_hash`` of one (episode, controller) job (``study/identity.py``)."""
    cfg = episode_config(ep)
    return config_hash(cfg, ep.seed, cfg.human.scenarios()[0])


def run_episode(ep: Episode) -> dict[str, object]:
    """Simulate one (episode, controller) pair and return its evaluation row."""
    cfg = episode_config(ep)
    sc = cfg.human.scenarios()[0]
    spec = RunSpec(f"ep{ep.episode}", ep.task, sc, cfg, ep.seed, config_hash(cfg, ep.seed, sc))
    res = simulate_run(spec, "evaluate")
    s = res.summary
    modes = pd.Series(res.outcome.tick_modes).value_counts()
    period = cfg.sim.steps_per_tick / cfg.sim.physics_hz
    row: dict[str, object] = {
        "episode": ep.episode,
        "controller": ep.controller,
        "seed": ep.seed,
        "collisions": s.collisions,
        "robot_moving_contacts": s.robot_moving_contacts,
        "max_contact_speed_mps": s.max_contact_speed_mps,
        "max_contact_energy_j": s.max_contact_energy_j,
        "pfl_exceeded": s.pfl_exceeded,
        "ssm_violation_s": s.ssm_violation_s,
        "min_clearance_m": s.min_clearance_m,
        "task_time_s": s.task_time_s,
        "overhead_s": float("nan"),
        "completed": bool(s.task_time_s == s.task_time_s),
        "path_length_m": s.path_length_m,
        "rms_jerk_mps3": rms_jerk(res.outcome.trace),
        "free_drive_entries": s.free_drive_entries,
        "protective_stops": s.protective_stops,
    }
    for m in MODES:
        row[f"time_{m}_s"] = round(float(modes.get(m, 0)) * period, 6)
    row["worst_case"] = ep.worst_case
    row["episode_kind"] = ep.kind
    row["config_hash"] = spec.config_hash
    return row


def baseline_time(task: str, cell: tuple[tuple[str, Any], ...] = ()) -> float:
    """Task time of ``none`` without the human (the overhead reference), with a grid
    cell's overrides when there is one."""
    cfg = load_config(task, values={**dict(cell), "controller.kind": "none"})
    spec = RunSpec("baseline", task, cfg.human.scenarios()[0], cfg, 0)
    return simulate_baseline(spec).summary.task_time_s
