"""``cobotgear evaluate``: randomized, paired episodes per controller (a Monte Carlo safety
evaluation).

The episodes are drawn by ``study/episodes.py``. Every (episode, controller) job goes
through the one road (``study/road.py``) and the one executor (processes or Dask); the
rows are written in (episode, controller) order whatever the worker count or backend, so
a seed gives one ``evaluation.csv``; an interrupted evaluation resumes without redoing
finished rows.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures.process import BrokenProcessPool
from contextlib import ExitStack
from pathlib import Path
from typing import Any

import pandas as pd

from cobotgear_cli.analysis.comparison import MODES, comparison, rms_jerk
from cobotgear_cli.config import ExperimentConfig, load_config
from cobotgear_cli.controller.registry import CONTROLLER_NAMES
from cobotgear_cli.errors import ConfigError, Interrupted
from cobotgear_cli.outputs import atomic_write_csv, atomic_write_text, write_json
from cobotgear_cli.sim.setup import human_motion
from cobotgear_cli.study.episodes import (
    DEFAULT_DISTRIBUTION,
    DEFAULT_TRACKED,
    Episode,
    check_distribution,
    episode_jobs,
)
from cobotgear_cli.study.executor import check_scheduler, run_ordered
from cobotgear_cli.study.identity import config_hash
from cobotgear_cli.study.lock import output_lock
from cobotgear_cli.study.manifest import write_manifest
from cobotgear_cli.study.nominal import nominal_task_time
from cobotgear_cli.study.outdir import check_owner, move_stale, stale_dest, stale_figures
from cobotgear_cli.study.resume import EVAL_MANIFEST, finished_episode_rows
from cobotgear_cli.study.road import RunSpec, simulate_baseline, simulate_run

TASKS = ("triangle", "pick-and-place")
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


def check_request(task: str, episodes: int, controllers: tuple[str, ...]) -> None:
    if task not in TASKS:
        raise ConfigError(f"evaluation task {task!r}: choose {' or '.join(TASKS)}")
    bad = [c for c in controllers if c not in CONTROLLER_NAMES]
    if bad or not controllers:
        raise ConfigError(
            f"evaluation controllers: unknown {bad}; choose from {', '.join(CONTROLLER_NAMES)}"
        )
    if episodes < 1:
        raise ConfigError("evaluation episodes: must be at least 1")


#: One evaluation of a batch: its output directory and its grid cell's overrides.
CellTarget = tuple[Path, tuple[tuple[str, Any], ...]]


class _CellRows:
    """The rows of one evaluation as they arrive, kept in (episode, controller) order and
    rewritten to its evaluation.csv after each one."""

    def __init__(self, out: Path, jobs: list[Episode], resume: bool) -> None:
        self.path = out / "evaluation.csv"
        wanted = {(j.episode, j.controller): episode_hash(j) for j in jobs} if resume else {}
        self.done = finished_episode_rows(self.path, wanted) if resume else {}
        self.kept = len(self.done)
        self.order = {(j.episode, j.controller): k for k, j in enumerate(jobs)}
        self.todo = [j for j in jobs if (j.episode, j.controller) not in self.done]
        self.base = float("nan")

    def add(self, job: Episode, row: dict) -> None:
        self.done[(job.episode, job.controller)] = row
        write_rows(self.path, self.frame())

    def frame(self) -> pd.DataFrame:
        keys = sorted((k for k in self.done if k in self.order), key=self.order.__getitem__)
        return pd.DataFrame([self.done[k] for k in keys], columns=EVAL_COLUMNS)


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
    cell: tuple[tuple[str, Any], ...] = (),
    distribution: str = DEFAULT_DISTRIBUTION,
    tracked: tuple[str, ...] = DEFAULT_TRACKED,
) -> pd.DataFrame:
    """Run the paired episodes of ``distribution`` (study/episodes.py) and write
    evaluation.csv, comparison.csv/.md and (with ``report``) the figures under ``out``;
    returns the evaluation table, whose
    ``attrs["kept"]`` counts the rows ``resume`` kept (same ``config_hash``, file matching
    ``evaluation.manifest.json``). ``cell`` (dotted key -> value pairs, one cell of
    ``--grid``) overrides every episode's config; ``tracked`` is every episode's
    ``human.tracked_points``. Holds ``out``'s lock throughout."""
    batch = [(out, cell)]
    return evaluate_cells(
        task,
        episodes,
        controllers,
        batch,
        seed,
        workers,
        scheduler,
        resume,
        progress,
        report,
        distribution,
        tracked,
    )[0]


def evaluate_cells(
    task: str,
    episodes: int,
    controllers: tuple[str, ...],
    cells: Sequence[CellTarget],
    seed: int = 0,
    workers: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Callable[[int], None] | None = None,
    report: bool = True,
    distribution: str = DEFAULT_DISTRIBUTION,
    tracked: tuple[str, ...] = DEFAULT_TRACKED,
) -> list[pd.DataFrame]:
    """:func:`evaluate` for several cells (``--grid``) in one batch of jobs, so that the
    workers stay busy across cells; one evaluation table per cell, in order. Every cell's
    folder is locked for the whole batch. Every cell faces the same humans (the crossing
    distribution plans them against the task file's nominal path, not the cell's)."""
    check_request(task, episodes, controllers)
    check_distribution(distribution)
    if scheduler:
        check_scheduler(scheduler)
    for _out, cell in cells:  # validate the episode configs before locking or writing
        first = episode_jobs(task, episodes, controllers, seed, cell, distribution, tracked)
        for job in first[: len(controllers)]:
            cfg = episode_config(job)
            human_motion(cfg, cfg.human.scenarios()[0], job.seed)
    with ExitStack() as stack:
        for out, _cell in cells:
            stack.enter_context(output_lock(out))
            check_owner(out, None)
        return _evaluate_locked(
            task,
            episodes,
            controllers,
            cells,
            seed,
            workers,
            scheduler,
            resume,
            progress,
            report,
            distribution,
            tracked,
        )


def _evaluate_locked(
    task: str,
    episodes: int,
    controllers: tuple[str, ...],
    cells: Sequence[CellTarget],
    seed: int,
    workers: int,
    scheduler: str | None,
    resume: bool,
    progress: Callable[[int], None] | None,
    report: bool,
    distribution: str,
    tracked: tuple[str, ...],
) -> list[pd.DataFrame]:
    runs: list[_CellRows] = []
    items: list[Episode | tuple[str, tuple]] = []
    owner: list[int] = []
    for k, (out, cell) in enumerate(cells):
        jobs = episode_jobs(task, episodes, controllers, seed, cell, distribution, tracked)
        runs.append(_CellRows(out, jobs, resume))
        # the baseline is one more job, first, so that it overlaps the episodes; without a
        # cell, the crossing distribution's nominal run is that baseline, simulated already
        known = distribution != "legacy" and not cell
        if known:
            runs[-1].base = nominal_task_time(task)
        head: list[Episode | tuple[str, tuple]] = [] if known else [(task, cell)]
        items += [*head, *runs[-1].todo]
        owner += [k] * (len(head) + len(runs[-1].todo))
    try:
        for i, (item, row) in enumerate(run_ordered(_job, items, workers, scheduler)):
            run = runs[owner[i]]
            if isinstance(item, tuple):
                run.base = row  # type: ignore[assignment]
                continue
            run.add(item, row)  # type: ignore[arg-type]
            if progress:
                progress(1)
    except (KeyboardInterrupt, BrokenProcessPool):
        where = runs[0].path if len(runs) == 1 else runs[0].path.parent.parent
        raise Interrupted(
            f"interrupted: the finished rows are in {where}",
            sum(len(r.done) for r in runs),
            sum(len(r.order) for r in runs),
        ) from None
    frames = []
    for run, (out, cell) in zip(runs, cells, strict=True):
        df = run.frame()
        df["overhead_s"] = df["task_time_s"].astype(float) - run.base
        meta: dict[str, Any] = {"distribution": distribution, "tracked_points": list(tracked)}
        meta |= {"cell": dict(cell)} if cell else {}
        _write_tables(out, df, task, episodes, controllers, seed, run.base, report, meta)
        df.attrs["kept"] = run.kept
        frames.append(df)
    return frames


def _job(item: Episode | tuple[str, tuple]) -> dict[str, object] | float:
    """An episode's row, or (for a (task, cell) pair) the task's baseline time."""
    return baseline_time(*item) if isinstance(item, tuple) else run_episode(item)


def write_rows(path: Path, df: pd.DataFrame) -> None:
    """``evaluation.csv`` and then its manifest (what ``--resume`` verifies)."""
    atomic_write_csv(path, df)
    write_manifest(path.parent / EVAL_MANIFEST, [path])


def _write_tables(
    out: Path,
    df: pd.DataFrame,
    task: str,
    episodes: int,
    controllers: tuple[str, ...],
    seed: int,
    base: float,
    report: bool,
    meta: dict[str, Any],
) -> None:
    from cobotgear_cli.report.evaluation import comparison_markdown, draw_evaluation

    write_rows(out / "evaluation.csv", df)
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
    if report:  # figures it no longer draws (another version's) go to DIR/stale/
        drawn = draw_evaluation(df, cmp, out)
        df.attrs["stale"] = move_stale(out, stale_figures(out, drawn, ()), stale_dest(out))
