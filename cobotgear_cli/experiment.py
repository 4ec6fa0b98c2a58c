"""Plain functions behind ``cobotgear run`` and ``cobotgear sweep``: plan, simulate, write.

``plan`` validates everything (config, sweep values, reachability) before anything is
written; ``execute`` runs the plan in worker processes and writes
``DIR/runs/<run_id>/trace.csv``, ``meta.json`` and ``DIR/summary.csv`` atomically, the
summary after every finished run so that an interrupted sweep leaves it consistent.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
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
    """What ``execute`` produced."""

    plan: Plan
    summaries: tuple[RunSummary, ...]

    @property
    def summary(self) -> pd.DataFrame:
        return pd.DataFrame([s.as_row() for s in self.summaries])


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


def execute(
    p: Plan, workers: int = 1, on_done: Callable[[RunSummary], None] | None = None
) -> ExperimentResult:
    """Simulate every run of the plan and write the output contract under ``p.out_dir``."""
    out = p.out_dir
    done: dict[str, RunSummary] = {}
    order = {s.run_id: i for i, s in enumerate(p.runs)}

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
        done[spec.run_id] = summary
        rows = sorted(done.values(), key=lambda s: order[s.run_id])
        atomic_write_csv(out / "summary.csv", pd.DataFrame([r.as_row() for r in rows]))
        if on_done is not None:
            on_done(summary)

    if workers <= 1 or len(p.runs) <= 1:
        for spec in p.runs:
            write(spec, *_simulate_one(spec))
    else:
        with ProcessPoolExecutor(max_workers=workers) as ex:
            for spec, res in zip(p.runs, ex.map(_simulate_one, p.runs), strict=True):
                write(spec, *res)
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
    rows = tuple(sorted(done.values(), key=lambda s: order[s.run_id]))
    return ExperimentResult(p, rows)


def _with_sweep(s: RunSummary, sweep: str) -> RunSummary:
    from dataclasses import replace

    return replace(s, sweep=sweep)
