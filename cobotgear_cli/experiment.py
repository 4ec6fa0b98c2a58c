"""Plain functions behind ``cobotgear run`` and ``cobotgear sweep``: plan, simulate, write.

``plan`` validates everything (config, sweep values, reachability) before anything is
written; ``execute`` runs the plan in worker processes and writes
``DIR/runs/<run_id>/trace.csv``, ``meta.json`` and ``DIR/summary.csv`` atomically, the
summary after every finished run so that an interrupted sweep leaves it consistent.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from cobotgear_cli.config import SWEEP_KEYS, ExperimentConfig, with_value
from cobotgear_cli.errors import ConfigError
from cobotgear_cli.metrics import RunSummary, summarize
from cobotgear_cli.outputs import atomic_write_csv, git_commit, package_versions, write_json
from cobotgear_cli.sim.runner import (
    RunSpec,
    human_motion,
    robot_model,
    simulate,
    start_configuration,
)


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


def _run_id(cfg: ExperimentConfig, scenario: str, seed: int) -> str:
    c = cfg.controller
    if cfg.task.kind == "point_to_point":
        return f"{scenario}__theta{c.theta_obs_deg:g}__dat{c.d_at:g}"
    return f"{cfg.experiment.name}__{scenario}__seed{seed}"


def plan(
    config: ExperimentConfig,
    out_dir: Path,
    seed: int | None = None,
    sweep: str | None = None,
    values: Sequence[float] | None = None,
) -> Plan:
    """Resolve the runs of a single run (``sweep=None``) or a sweep; raise ConfigError."""
    seed = config.experiment.seed if seed is None else seed
    configs: list[ExperimentConfig] = []
    if sweep is None:
        configs.append(config)
    else:
        if sweep not in SWEEP_KEYS:
            raise ConfigError(f"--param {sweep!r}: choose one of {', '.join(SWEEP_KEYS)}")
        vals = list(values) if values else list(getattr(config.sweeps, sweep).values)
        if not vals:
            raise ConfigError(f"--values: no values for sweep {sweep}")
        if len(set(vals)) != len(vals):
            raise ConfigError(f"--values: repeated values {vals}")
        configs.extend(with_value(config, SWEEP_KEYS[sweep], v) for v in vals)
    model = robot_model(tuple(config.robot.tool_offset))
    start_configuration(model, config)  # raises UnreachableError (a ConfigError)
    runs = []
    for cfg in configs:
        for sc in cfg.human.scenarios():
            human_motion(cfg, sc, seed)  # validates reaches and replay files before any write
            rid = _run_id(cfg, sc.name, seed)
            runs.append(RunSpec(rid, cfg.experiment.name, sc, cfg, seed))
    return Plan(config.experiment.name, sweep or "none", tuple(runs), out_dir)


def _simulate_one(spec: RunSpec) -> tuple[RunSummary, pd.DataFrame, dict]:
    is_task = spec.config.task.kind != "point_to_point"
    outcome = simulate(spec, snapshot=is_task)
    extra: dict = {"tcp_offset": list(outcome.tcp_offset)}
    if outcome.frames:
        extra["frames"] = outcome.frames
    if outcome.snapshot is not None:
        extra["snapshot"] = outcome.snapshot
    baseline = None
    if spec.config.task.kind != "point_to_point":  # the same task without the human
        baseline = simulate(spec, human_present=False, animate=False)
        extra["baseline_trace"] = baseline.trace
    return summarize(outcome, "", baseline), outcome.trace, extra


def _meta(spec: RunSpec, sweep: str, extra: dict) -> dict:
    return {
        "run_id": spec.run_id,
        "experiment": spec.experiment,
        "scenario": spec.scenario.model_dump(mode="json"),
        "sweep": sweep,
        "seed": spec.seed,
        "config": spec.config.model_dump(mode="json"),
        "tcp_offset": extra["tcp_offset"],
        "frames": "positions in UR base frame (URDF link 'base'), m; tcp_offset in flange frame",
        "versions": package_versions(),
        "git_commit": git_commit(),
    }


class RunInterrupted(Exception):
    """Ctrl-C during ``execute``: the finished runs and ``summary.csv`` are on disk."""

    def __init__(self, finished: int, total: int, out_dir: Path):
        super().__init__(f"interrupted: {finished} of {total} runs finished in {out_dir}")
        self.finished, self.total, self.out_dir = finished, total, out_dir


def finished_rows(p: Plan) -> dict[str, dict]:
    """Rows of ``summary.csv`` for runs of this plan whose trace and meta are on disk."""
    path = p.out_dir / "summary.csv"
    if not path.is_file():
        return {}
    try:
        df = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError):
        return {}
    if "run_id" not in df.columns:
        return {}
    wanted = {s.run_id for s in p.runs}
    rows = {}
    for row in df.to_dict("records"):
        rid = str(row["run_id"])
        run = p.out_dir / "runs" / rid
        if rid in wanted and (run / "trace.csv").is_file() and (run / "meta.json").is_file():
            rows[rid] = row
    return rows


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

    def write(spec: RunSpec, summary: RunSummary, trace: pd.DataFrame, extra: dict) -> None:
        summary = _with_sweep(summary, p.sweep)
        run_dir = out / "runs" / spec.run_id
        atomic_write_csv(run_dir / "trace.csv", trace)
        if "baseline_trace" in extra:
            atomic_write_csv(run_dir / "baseline_trace.csv", extra["baseline_trace"])
        if "frames" in extra or "snapshot" in extra:
            from cobotgear_cli.sim.render import save_gif, save_png

            if "frames" in extra:
                save_gif(
                    run_dir / "animation.gif", list(extra["frames"]), spec.config.sim.render_fps
                )
            if "snapshot" in extra:
                save_png(out / "figures" / "scene.png", extra["snapshot"])
        write_json(run_dir / "meta.json", _meta(spec, p.sweep, extra))
        rows[spec.run_id] = summary.as_row()
        new.append(summary)
        _write_summary(out, rows, order)
        if on_done is not None:
            on_done(summary)

    try:
        if workers <= 1 or len(todo) <= 1:
            for spec in todo:
                write(spec, *_simulate_one(spec))
        else:
            ex = ProcessPoolExecutor(max_workers=workers)
            try:
                for spec, res in zip(todo, ex.map(_simulate_one, todo), strict=True):
                    write(spec, *res)
            finally:
                ex.shutdown(wait=False, cancel_futures=True)
    except (KeyboardInterrupt, BrokenProcessPool):
        raise RunInterrupted(len(rows), len(p.runs), out) from None
    if not todo and rows:
        _write_summary(out, rows, order)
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


def _write_summary(out: Path, rows: dict[str, dict], order: dict[str, int]) -> None:
    ordered = [rows[k] for k in sorted(rows, key=order.__getitem__)]
    atomic_write_csv(out / "summary.csv", pd.DataFrame(ordered))


def _with_sweep(s: RunSummary, sweep: str) -> RunSummary:
    from dataclasses import replace

    return replace(s, sweep=sweep)
