"""The jobs of an evaluation: one (episode, controller) simulation (its config, its
identity and its evaluation row, the columns of ``evaluation.csv``) and the task's
baseline time without the human; :class:`EpisodeJob` and :class:`BaselineJob` run them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

from cobotgear_cli.analysis.comparison import rms_jerk
from cobotgear_cli.analysis.metrics import MODE_TIME_COLUMNS
from cobotgear_cli.config import ExperimentConfig, load_config
from cobotgear_cli.study.episodes import Episode
from cobotgear_cli.study.identity import config_hash
from cobotgear_cli.study.road import RunSpec, simulate_baseline, simulate_run

#: Where an evaluation's configs start: an experiment file (None: the task's) and
#: ``--set KEY=VALUE`` items.
Base = tuple[str | None, tuple[str, ...]]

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
    *MODE_TIME_COLUMNS,
    "safety_stops",
    "time_safety_stop_s",
    "worst_case",
    "episode_kind",
    "config_hash",
]


def episode_config(ep: Episode) -> ExperimentConfig:
    """The episode's experiment file, its ``--set`` items, then its own overrides."""
    return load_config(ep.config or ep.task, ep.sets, values=ep.overrides())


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
    for col in MODE_TIME_COLUMNS:
        row[col] = round(getattr(s, col), 6)
    row["safety_stops"] = s.safety_stops
    row["time_safety_stop_s"] = round(s.time_safety_stop_s, 6)
    row["worst_case"] = ep.worst_case
    row["episode_kind"] = ep.kind
    row["config_hash"] = spec.config_hash
    return row


def baseline_time(
    task: str, cell: tuple[tuple[str, Any], ...] = (), base: Base = (None, ())
) -> float:
    """Task time of ``none`` without the human (the overhead reference), with a grid
    cell's overrides when there is one, from ``base`` (an experiment file, None: the
    task's, and ``--set`` items)."""
    path, sets = base
    cfg = load_config(path or task, sets, values={**dict(cell), "controller.kind": "none"})
    spec = RunSpec("baseline", task, cfg.human.scenarios()[0], cfg, 0)
    return simulate_baseline(spec).summary.task_time_s


class CellRows(Protocol):
    """Where the results of one cell's jobs go (``study/evaluate.py``)."""

    base: float

    def add(self, job: Episode, row: dict[str, object]) -> None: ...


@dataclass(frozen=True, slots=True)
class EpisodeJob:
    """One (episode, controller) simulation of cell number ``cell``: its evaluation row."""

    cell: int
    episode: Episode

    def run(self) -> dict[str, object]:
        return run_episode(self.episode)

    def record(self, rows: CellRows, result: Any) -> int:
        """Keep the row; one episode done."""
        rows.add(self.episode, result)
        return 1


@dataclass(frozen=True, slots=True)
class BaselineJob:
    """The task time without the human in cell number ``cell`` (its overrides ``values``)."""

    cell: int
    task: str
    values: tuple[tuple[str, Any], ...] = ()
    base: Base = (None, ())

    def run(self) -> float:
        return baseline_time(self.task, self.values, self.base)

    def record(self, rows: CellRows, result: Any) -> int:
        """Keep the cell's overhead reference; no episode done."""
        rows.base = result
        return 0


Job = EpisodeJob | BaselineJob


def run_job(job: Job) -> dict[str, object] | float:
    """What a worker runs (a module-level function, so that it pickles)."""
    return job.run()
