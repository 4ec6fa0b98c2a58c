"""``cobotgear run`` and ``cobotgear sweep`` as one plain function: load the config, plan,
execute, draw the figures."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from cobotgear_cli.analysis.metrics import RunSummary
from cobotgear_cli.config import load_config
from cobotgear_cli.errors import ConfigError
from cobotgear_cli.report.figures import draw_all
from cobotgear_cli.study.geometry import write_geometry
from cobotgear_cli.study.road import RunClock
from cobotgear_cli.study.runs import ExperimentResult, Plan, execute, finished_rows, plan


@dataclass(frozen=True, slots=True)
class ExperimentRequest:
    """What the user asked for: an experiment by name (optionally from another TOML file),
    overrides, and a sweep over one parameter when ``sweep`` is set."""

    name: str
    config_path: Path | None = None
    sets: tuple[str, ...] = ()
    values: Mapping[str, Any] | None = None
    seed: int | None = None
    out: Path | None = None
    sweep: str | None = None
    sweep_values: Sequence[float] | None = None
    workers: int = 1
    resume: bool = False


@dataclass(frozen=True, slots=True)
class ExperimentRun:
    """The result of one request: the executed plan and the figures drawn."""

    result: ExperimentResult
    figures: tuple[Path, ...]
    geometry: pd.DataFrame | None = None


def plan_request(req: ExperimentRequest) -> Plan:
    """Validate the request and resolve its runs (nothing is written)."""
    cfg = load_config(req.config_path or req.name, list(req.sets), req.values)
    if cfg.experiment.name != req.name:
        raise ConfigError(
            f"{req.config_path}: it is the '{cfg.experiment.name}' experiment, not '{req.name}'"
        )
    default_out = Path("results") / (f"sweep-{req.sweep}" if req.sweep else cfg.experiment.name)
    return plan(
        cfg, req.out or default_out, seed=req.seed, sweep=req.sweep, values=req.sweep_values
    )


def runs_to_do(p: Plan, resume: bool) -> int:
    """How many runs of ``p`` will be simulated."""
    return len(p.runs) - (len(finished_rows(p)) if resume else 0)


def run_experiment(
    p: Plan,
    workers: int = 1,
    resume: bool = False,
    on_done: Callable[[RunSummary], None] | None = None,
    on_start: Callable[[int], None] | None = None,
    on_draw: Callable[[], None] | None = None,
    on_time: RunClock | None = None,
) -> ExperimentRun:
    """Execute the plan and draw its figures from the CSVs just written (under the
    folder's lock, so that figures it no longer draws are moved aside); a geometry suite
    (``experiment.checks = "geometry"``) also writes its verdicts before the figures.
    ``on_start`` is called once the folder is locked and checked, with the number of
    runs a resume keeps (``runs.execute``); ``on_draw`` once the runs are done, before
    the figures are drawn; ``on_time`` the simulated time of an in-process run
    (``study/road.py`` ``RunClock``)."""
    tables: list[pd.DataFrame] = []
    suite = bool(p.runs) and p.runs[0].config.experiment.checks == "geometry"

    def draw(out: Path) -> list[Path]:
        if on_draw is not None:
            on_draw()
        if suite:
            tables.append(write_geometry(p, pd.read_csv(out / "summary.csv")))
        return draw_all(out)

    result = execute(
        p,
        workers=workers,
        on_done=on_done,
        resume=resume,
        draw=draw,
        on_start=on_start,
        on_time=on_time,
    )
    return ExperimentRun(result, result.figures, tables[0] if tables else None)
