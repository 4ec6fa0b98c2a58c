"""``cobotgear evaluate``: randomized, paired episodes per controller (a Monte Carlo safety
evaluation).

The episodes are drawn by ``study/episodes.py``. Every (episode, controller) job goes
through the one road (``study/road.py``) and the one executor (processes or Dask); the
rows are written in (episode, controller) order whatever the worker count or backend, so
a seed gives one ``evaluation.csv``; an interrupted evaluation resumes without redoing
finished rows.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures.process import BrokenProcessPool
from contextlib import ExitStack
from pathlib import Path
from typing import Any

import pandas as pd

from cobotgear_cli.analysis.comparison import comparison
from cobotgear_cli.controller.registry import CONTROLLER_NAMES
from cobotgear_cli.errors import ConfigError, Interrupted
from cobotgear_cli.outputs import atomic_write_csv, atomic_write_text, write_json
from cobotgear_cli.sim.setup import human_motion
from cobotgear_cli.study.episode_run import (
    EVAL_COLUMNS,
    baseline_time,
    episode_config,
    episode_hash,
    run_episode,
)
from cobotgear_cli.study.episodes import (
    DEFAULT_DISTRIBUTION,
    DEFAULT_TRACKED,
    Episode,
    check_distribution,
    episode_jobs,
)
from cobotgear_cli.study.executor import check_scheduler, run_ordered
from cobotgear_cli.study.lock import output_lock
from cobotgear_cli.study.manifest import write_manifest
from cobotgear_cli.study.nominal import nominal_task_time
from cobotgear_cli.study.outdir import check_owner, move_stale, stale_dest, stale_figures
from cobotgear_cli.study.resume import EVAL_MANIFEST, finished_episode_rows, why_not_resumable

TASKS = ("triangle", "pick-and-place")


def check_request(task: str, episodes: int, controllers: tuple[str, ...]) -> None:
    if task not in TASKS:
        raise ConfigError(f"evaluation task {task!r}: choose {' or '.join(TASKS)}")
    bad = [c for c in controllers if c not in CONTROLLER_NAMES]
    if bad or not controllers:
        raise ConfigError(
            f"evaluation controllers: unknown {bad}; choose from {', '.join(CONTROLLER_NAMES)}"
        )
    twice = sorted({c for c in controllers if controllers.count(c) > 1})
    if twice:
        raise ConfigError(f"evaluation controllers: {', '.join(twice)} given twice")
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
        self.why = why_not_resumable(self.path) if resume and not self.kept else None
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


def check_episodes(
    task: str,
    episodes: int,
    controllers: tuple[str, ...],
    cells: Sequence[tuple[tuple[str, Any], ...]] = ((),),
    seed: int = 0,
    distribution: str = DEFAULT_DISTRIBUTION,
    tracked: tuple[str, ...] = DEFAULT_TRACKED,
) -> None:
    """Refuse a request whose first episode cannot run (ConfigError), before anything is
    locked, written or shown: the task, the controllers, the distribution and the first
    episode's config and human motion in every cell."""
    check_request(task, episodes, controllers)
    check_distribution(distribution)
    for cell in cells:
        first = episode_jobs(task, 1, controllers, seed, cell, distribution, tracked)
        for job in first:
            try:
                cfg = episode_config(job)
            except ConfigError as exc:  # name the options, not the config's inner key path
                if tuple(tracked) == DEFAULT_TRACKED:
                    raise
                why = str(exc).split(": key 'human': ")[-1]
                raise ConfigError(
                    f"--tracked {','.join(tracked)} with --distribution {distribution}: {why}"
                ) from None
            human_motion(cfg, cfg.human.scenarios()[0], job.seed)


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
    if scheduler:
        check_scheduler(scheduler)
    check_episodes(task, episodes, controllers, [c for _o, c in cells], seed, distribution, tracked)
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
    t0 = time.perf_counter()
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
        if not cell and (len(df) > run.kept or not (out / RUN_RECORD).is_file()):
            # how the last invocation that ran rows ran (untracked but for the long ones)
            line = command_line(task, episodes, controllers, seed, workers, out, distribution)
            if tuple(tracked) != DEFAULT_TRACKED:
                line += f" --tracked {','.join(tracked)}"
            record = {"command": line, "wall_time_s": round(time.perf_counter() - t0, 1)}
            record |= {"workers": workers, "cpu_count": os.cpu_count() or 1}
            write_json(out / RUN_RECORD, record | {"rows_run": len(df) - run.kept})
        df.attrs["kept"] = run.kept
        df.attrs["why"] = run.why
        frames.append(df)
    return frames


#: the file in DIR saying how the last ``evaluate`` into DIR ran (command, wall time, cores)
RUN_RECORD = "run.json"


def command_line(
    task: str,
    episodes: int,
    controllers: tuple[str, ...],
    seed: int,
    workers: int,
    out: Path,
    distribution: str,
) -> str:
    """The ``cobotgear evaluate`` command that runs this evaluation."""
    line = f"cobotgear evaluate --task {task} --episodes {episodes} --controllers "
    line += f"{','.join(controllers)} --seed {seed} --workers {workers} --out {out}"
    return line + (
        "" if distribution == DEFAULT_DISTRIBUTION else f" --distribution {distribution}"
    )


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
    from cobotgear_cli.report.evaluation import comparison_markdown, draw_evaluation, write_kinds

    write_rows(out / "evaluation.csv", df)
    cmp = comparison(df)
    atomic_write_csv(out / "comparison.csv", cmp)
    atomic_write_text(out / "comparison.md", comparison_markdown(cmp))
    write_kinds(out, df)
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
