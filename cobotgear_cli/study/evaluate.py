"""``cobotgear evaluate``: randomized, paired episodes per controller (a Monte Carlo safety
evaluation).

The episodes are drawn by ``study/episodes.py``. Every (episode, controller) job goes
through the one road (``study/road.py``) and the one executor (processes or Dask); the
rows are written in (episode, controller) order whatever the worker count or backend, so
a seed gives one ``evaluation.csv``; an interrupted evaluation resumes without redoing
finished rows.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import pandas as pd

from cobotgear_cli.analysis.comparison import MODES, comparison, rms_jerk
from cobotgear_cli.config import ExperimentConfig, load_config
from cobotgear_cli.controller.registry import CONTROLLER_NAMES
from cobotgear_cli.errors import ConfigError, Interrupted
from cobotgear_cli.outputs import atomic_write_csv, atomic_write_text, write_json
from cobotgear_cli.sim.setup import human_motion
from cobotgear_cli.study.episodes import (
    DEFAULT_DISTRIBUTION,
    Episode,
    check_distribution,
    episode_jobs,
)
from cobotgear_cli.study.executor import run_ordered
from cobotgear_cli.study.nominal import nominal_task_time
from cobotgear_cli.study.resume import finished_episode_rows
from cobotgear_cli.study.road import RunSpec, simulate_baseline, simulate_run

TASKS = ("triangle", "pick-and-place")
EVAL_COLUMNS = [
    "episode",
    "controller",
    "seed",
    "collisions",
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
]


def _episode_config(ep: Episode) -> ExperimentConfig:
    return load_config(ep.task, values=ep.overrides())


def run_episode(ep: Episode) -> dict[str, object]:
    """Simulate one (episode, controller) pair and return its evaluation row."""
    cfg = _episode_config(ep)
    spec = RunSpec(f"ep{ep.episode}", ep.task, cfg.human.scenarios()[0], cfg, ep.seed)
    res = simulate_run(spec, "evaluate")
    s = res.summary
    modes = pd.Series(res.outcome.tick_modes).value_counts()
    period = cfg.sim.steps_per_tick / cfg.sim.physics_hz
    row: dict[str, object] = {
        "episode": ep.episode,
        "controller": ep.controller,
        "seed": ep.seed,
        "collisions": s.collisions,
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
    return row


def baseline_time(task: str) -> float:
    """Task time of ``none`` without the human (the overhead reference)."""
    cfg = load_config(task, values={"controller.kind": "none"})
    spec = RunSpec("baseline", task, cfg.human.scenarios()[0], cfg, 0)
    return simulate_baseline(spec).summary.task_time_s


def _check(task: str, episodes: int, controllers: tuple[str, ...]) -> None:
    if task not in TASKS:
        raise ConfigError(f"evaluation task {task!r}: choose {' or '.join(TASKS)}")
    bad = [c for c in controllers if c not in CONTROLLER_NAMES]
    if bad or not controllers:
        raise ConfigError(
            f"evaluation controllers: unknown {bad}; choose from {', '.join(CONTROLLER_NAMES)}"
        )
    if episodes < 1:
        raise ConfigError("evaluation episodes: must be at least 1")


def evaluate(
    task: str,
    episodes: int,
    controllers: tuple[str, ...],
    out: Path,
    seed: int = 0,
    workers: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Callable[[int], None] | None = None,
    report: bool = True,
    distribution: str = DEFAULT_DISTRIBUTION,
) -> pd.DataFrame:
    """Run the paired episodes of ``distribution`` (study/episodes.py) and write
    evaluation.csv, comparison.csv/.md and (with ``report``) the figures under ``out``;
    returns the evaluation table."""
    _check(task, episodes, controllers)
    check_distribution(distribution)
    jobs = episode_jobs(task, episodes, controllers, seed, distribution)
    for job in jobs[: len(controllers)]:  # validate the episode configs before writing
        cfg = _episode_config(job)
        human_motion(cfg, cfg.human.scenarios()[0], job.seed)
    path = out / "evaluation.csv"
    done = finished_episode_rows(path) if resume else {}
    same = {(j.episode, j.controller): (j.seed, j.kind) for j in jobs}
    done = {k: r for k, r in done.items() if _row_id(r) == same.get(k)}  # same episode only
    todo = [j for j in jobs if (j.episode, j.controller) not in done]
    order = {(j.episode, j.controller): k for k, j in enumerate(jobs)}

    def ordered() -> list[dict]:
        return [done[k] for k in sorted(done, key=order.__getitem__) if k in order]

    # the baseline is one more job, first, so that it overlaps the episodes; the crossing
    # distribution has simulated it already (its nominal path)
    crossing = distribution != "legacy"
    items: list[Episode | str] = [*todo] if crossing else [task, *todo]
    base = nominal_task_time(task) if crossing else float("nan")
    try:
        for item, row in run_ordered(_job, items, workers, scheduler):
            if isinstance(item, str):
                base = row  # type: ignore[assignment]
                continue
            done[(item.episode, item.controller)] = row  # type: ignore[assignment]
            atomic_write_csv(path, pd.DataFrame(ordered(), columns=EVAL_COLUMNS))
            if progress:
                progress(1)
    except (KeyboardInterrupt, BrokenProcessPool):
        raise Interrupted(
            f"interrupted: the finished rows are in {path}",
            len(done),
            len(jobs),
        ) from None
    df = pd.DataFrame(ordered(), columns=EVAL_COLUMNS)
    df["overhead_s"] = df["task_time_s"].astype(float) - base
    meta = {"distribution": distribution}
    _write_tables(out, df, task, episodes, controllers, seed, base, report, meta)
    return df


def _row_id(row: dict) -> tuple[int, str]:
    """(seed, episode kind) of a finished row (rows from before the kinds are legacy)."""
    kind = row.get("episode_kind", "legacy")
    return int(row["seed"]), kind if isinstance(kind, str) else "legacy"


def _job(item: Episode | str) -> dict[str, object] | float:
    """An episode's row, or (for the task name) the task's baseline time."""
    return baseline_time(item) if isinstance(item, str) else run_episode(item)


def _write_tables(
    out: Path,
    df: pd.DataFrame,
    task: str,
    episodes: int,
    controllers: tuple[str, ...],
    seed: int,
    base: float,
    report: bool,
    meta: dict[str, object],
) -> None:
    from cobotgear_cli.report.evaluation import comparison_markdown, draw_evaluation

    atomic_write_csv(out / "evaluation.csv", df)
    cmp = comparison(df)
    atomic_write_csv(out / "comparison.csv", cmp)
    atomic_write_text(out / "comparison.md", comparison_markdown(cmp))
    write_json(
        out / "evaluation.json",
        {
            "task": task,
            "episodes": episodes,
            "controllers": list(controllers),
            "seed": seed,
            "baseline_task_time_s": base,
            **meta,
        },
    )
    if report:
        draw_evaluation(df, cmp, out)
