"""Plain functions behind ``cobotgear run`` and ``cobotgear sweep``: plan, simulate, write.

``plan`` validates everything (config, sweep values, reachability) before anything is
written; ``execute`` runs the plan through the one road (``study/road.py``) and the one
executor, and writes the output contract (``study/writing.py``): ``DIR/runs/<run_id>/``
and ``DIR/summary.csv``, the summary after every finished run so that an interrupted
sweep leaves it consistent.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from cobotgear_cli.analysis.metrics import RunSummary
from cobotgear_cli.config import SWEEP_KEYS, ExperimentConfig, Placement, with_value, with_values
from cobotgear_cli.errors import ConfigError, Interrupted
from cobotgear_cli.outputs import git_commit, package_versions, write_json
from cobotgear_cli.sim.setup import (
    check_goal_clear,
    check_start_clear,
    human_motion,
    robot_model,
    start_configuration,
)
from cobotgear_cli.study.executor import run_ordered
from cobotgear_cli.study.resume import finished_summary_rows
from cobotgear_cli.study.road import RunResult, RunSpec, simulate_run
from cobotgear_cli.study.writing import write_run, write_summary


@dataclass(frozen=True, slots=True)
class Plan:
    """The runs of one command, in order, and where they go."""

    experiment: str
    sweep: str
    runs: tuple[RunSpec, ...]
    out_dir: Path


@dataclass(frozen=True, slots=True)
class ExperimentResult:
    """What ``execute`` produced: the runs simulated now, and every row of summary.csv."""

    plan: Plan
    summaries: tuple[RunSummary, ...]
    rows: tuple[dict, ...] = ()

    @property
    def summary(self) -> pd.DataFrame:
        return pd.DataFrame(list(self.rows) or [s.as_row() for s in self.summaries])


class RunInterrupted(Interrupted):
    """Ctrl-C during ``execute``: the finished runs and ``summary.csv`` are on disk."""

    def __init__(self, finished: int, total: int, out_dir: Path):
        super().__init__(
            f"interrupted: {finished} of {total} runs finished in {out_dir}; summary.csv "
            "lists them",
            finished,
            total,
        )
        self.out_dir = out_dir


def _run_id(cfg: ExperimentConfig, scenario: str, seed: int) -> str:
    c = cfg.controller
    if cfg.task.kind == "point_to_point":
        return f"{scenario}__theta{c.theta_obs_deg:g}__dat{c.d_at:g}"
    return f"{cfg.experiment.name}__{scenario}__seed{seed}"


def sweep_configs(
    config: ExperimentConfig, sweep: str, values: Sequence[float] | None
) -> list[ExperimentConfig]:
    """One config per value of the sweep parameter ``sweep`` (``SWEEP_KEYS``)."""
    if sweep not in SWEEP_KEYS:
        raise ConfigError(f"sweep parameter {sweep!r}: choose one of {', '.join(SWEEP_KEYS)}")
    vals = list(values) if values else list(getattr(config.sweeps, sweep).values)
    if not vals:
        raise ConfigError(f"sweeps.{sweep}.values: no values to sweep")
    if len(set(vals)) != len(vals):
        raise ConfigError(f"sweep values: repeated values {vals}")
    return [with_value(config, SWEEP_KEYS[sweep], v) for v in vals]


def plan(
    config: ExperimentConfig,
    out_dir: Path,
    seed: int | None = None,
    sweep: str | None = None,
    values: Sequence[float] | None = None,
) -> Plan:
    """Resolve the runs of a single run (``sweep=None``) or a sweep; raise ConfigError."""
    seed = config.experiment.seed if seed is None else seed
    configs = [config] if sweep is None else sweep_configs(config, sweep, values)
    runs = []
    for cfg in configs:  # a sweep varies controller keys only
        for sc in cfg.human.scenarios():
            run_cfg = _with_task_of(cfg, sc)
            q0 = _start_pose(run_cfg)
            hand = human_motion(run_cfg, sc, seed)  # validates reaches and replay files
            check_start_clear(run_cfg, sc, q0, hand)
            check_goal_clear(run_cfg, sc, q0, hand)
            rid = _run_id(run_cfg, sc.name, seed)
            runs.append(RunSpec(rid, cfg.experiment.name, sc, run_cfg, seed))
    return Plan(config.experiment.name, sweep or "none", tuple(runs), out_dir)


def _with_task_of(cfg: ExperimentConfig, sc: Placement) -> ExperimentConfig:
    """``cfg`` with the placement's own start and goal (the geometry suite), if it has any."""
    values = {k: list(v) for k, v in (("task.start", sc.start), ("task.goal", sc.goal)) if v}
    if not values:
        return cfg
    where = f"human.placements '{sc.name}'"
    try:
        return with_values(cfg, values)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None


def _start_pose(cfg: ExperimentConfig) -> np.ndarray:
    """The start configuration (IK), cached per start point and tool: raises
    UnreachableError (a ConfigError) naming the key."""
    key = cfg.model_dump_json(include={"task", "robot"})
    if key not in _START_POSES:
        model = robot_model(tuple(cfg.robot.tool_offset))
        _START_POSES[key] = start_configuration(model, cfg)[0]
    return _START_POSES[key]


_START_POSES: dict[str, np.ndarray] = {}


class _Job:
    """A picklable call of the road for one run of a plan."""

    def __init__(self, sweep: str):
        self.sweep = sweep

    def __call__(self, spec: RunSpec) -> RunResult:
        cfg = spec.config
        is_task = cfg.task.kind != "point_to_point"
        baseline = is_task or cfg.experiment.checks == "geometry"
        return simulate_run(spec, self.sweep, snapshot=is_task, with_baseline=baseline)


def finished_rows(p: Plan) -> dict[str, dict]:
    """Rows of ``summary.csv`` for runs of this plan whose trace and meta are on disk."""
    return finished_summary_rows(p.out_dir, {s.run_id for s in p.runs})


def execute(
    p: Plan,
    workers: int = 1,
    on_done: Callable[[RunSummary], None] | None = None,
    resume: bool = False,
) -> ExperimentResult:
    """Simulate every run of the plan and write the output contract under ``p.out_dir``.

    With ``resume``, runs already finished in ``p.out_dir`` (listed in its summary.csv,
    with their trace and meta) are kept and not simulated again. Ctrl-C raises
    :class:`RunInterrupted` after the finished runs are saved.
    """
    out = p.out_dir
    rows: dict[str, dict] = finished_rows(p) if resume else {}
    new: list[RunSummary] = []
    order = {s.run_id: i for i, s in enumerate(p.runs)}
    todo = [spec for spec in p.runs if spec.run_id not in rows]
    try:
        for spec, res in run_ordered(_Job(p.sweep), todo, workers):
            write_run(out, spec, res, p.sweep)
            rows[spec.run_id] = res.summary.as_row()
            new.append(res.summary)
            write_summary(out, rows, order)
            if on_done is not None:
                on_done(res.summary)
    except (KeyboardInterrupt, BrokenProcessPool):
        raise RunInterrupted(len(rows), len(p.runs), out) from None
    if not todo and rows:
        write_summary(out, rows, order)
    write_json(
        out / "experiment.json",
        {
            "experiment": p.experiment,
            "sweep": p.sweep,
            "runs": [s.run_id for s in p.runs],
            "versions": package_versions(),
            "git_commit": git_commit(),
        },
    )
    return ExperimentResult(
        p,
        tuple(sorted(new, key=lambda s: order[s.run_id])),
        tuple(rows[k] for k in sorted(rows, key=order.__getitem__)),
    )
