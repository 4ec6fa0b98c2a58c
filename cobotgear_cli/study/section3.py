"""Section III of the paper as the claims see it: experiments 1 and 2 on the paper's two
placements and on the placement family, claims C1-C5 (``reproduce`` and ``ablate``)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from cobotgear_cli.analysis.claims import ClaimResult, check_all
from cobotgear_cli.config import ExperimentConfig, load_config
from cobotgear_cli.study.calibration.placements import placement_family
from cobotgear_cli.study.runs import Plan, execute, plan

PAPER_TYPE1 = {"in_path"}
TASKS = ("triangle", "pick-and-place")

Progress = Callable[[str, int, int], None]


def family_config(cfg: ExperimentConfig) -> ExperimentConfig:
    """The point-to-point config on the family of placements around the segment."""
    fam = placement_family(cfg.task.start, cfg.task.goal, xs=(-0.05, 0.0, 0.05), directions=4)
    data = cfg.model_dump(mode="json", exclude_none=True)
    data["human"]["placements"] = [{"name": p.name, "position": list(p.position)} for p in fam]
    return ExperimentConfig.model_validate(data)


def run_plan(label: str, p: Plan, workers: int, progress: Progress | None) -> pd.DataFrame:
    done = 0

    def tick(_summary: object) -> None:
        nonlocal done
        done += 1
        if progress:
            progress(label, done, len(p.runs))

    return execute(p, workers=workers, on_done=tick).summary


def section3_claims(
    out: Path,
    workers: int,
    progress: Progress | None,
    values: Mapping[str, Any] | None = None,
) -> tuple[ExperimentConfig, list[ClaimResult]]:
    """Experiments 1 and 2 on the paper's placements and the family, and claims C1-C5;
    ``values`` overrides config keys (the ablation's readings)."""
    cfg = load_config("point-to-point", values=values)
    fam_cfg = family_config(cfg)
    jobs = [
        ("sweep theta_obs", plan(cfg, out / "sweep-theta_obs", sweep="theta_obs")),
        ("sweep d_at", plan(cfg, out / "sweep-d_at", sweep="d_at")),
        ("family theta_obs", plan(fam_cfg, out / "family" / "theta_obs", sweep="theta_obs")),
        ("family d_at", plan(fam_cfg, out / "family" / "d_at", sweep="d_at")),
    ]
    s = {label: run_plan(label, p, workers, progress) for label, p in jobs}
    theta = pd.concat([s["sweep theta_obs"], s["family theta_obs"]])
    dat = pd.concat([s["sweep d_at"], s["family d_at"]])
    type1 = PAPER_TYPE1 | {p.name for p in fam_cfg.human.placements}
    paper = {p.name for p in cfg.human.placements}
    return cfg, check_all(theta, dat, type1, paper)
