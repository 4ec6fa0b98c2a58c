"""``cobotgear reproduce`` (``make reproduce-figures``): every experiment, figures, claims.

Writes under OUT (default ``results/``):

- ``sweep-theta_obs/`` and ``sweep-d_at/``: experiments 1 and 2 on the paper's two hand
  placements (summary, traces, Figs. 5 and 6 equivalents);
- ``family/theta_obs`` and ``family/d_at``: the same sweeps on hand placements within 3 cm
  of the start-goal segment, so that the claims are not checked on one point only;
- ``triangle/``, ``pick-and-place/``, ``faults/``, ``evaluation/``: the human-in-the-loop
  tasks, the fault matrix and a small evaluation;
- ``claims.csv``, ``task_claims.csv`` and ``README.md``: the claims as measured.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from cobotgear_cli.analysis.claims import ClaimResult, check_all
from cobotgear_cli.analysis.comparison import comparison
from cobotgear_cli.analysis.task_claims import task_claims
from cobotgear_cli.config import ExperimentConfig, experiment_path, load_config
from cobotgear_cli.controller.registry import CONTROLLER_NAMES
from cobotgear_cli.outputs import atomic_write_csv, atomic_write_text
from cobotgear_cli.report.evaluation import comparison_markdown
from cobotgear_cli.report.figures import draw_all
from cobotgear_cli.report.readme import (
    ReportParts,
    claims_block,
    gains_text,
    results_readme,
    update_block,
)
from cobotgear_cli.report.tables import (
    claims_markdown,
    claims_table,
    faults_markdown,
    task_claims_table,
    task_markdown,
)
from cobotgear_cli.study.calibration.placements import placement_family
from cobotgear_cli.study.evaluate import evaluate
from cobotgear_cli.study.faults import run_faults
from cobotgear_cli.study.runs import Plan, execute, plan

PAPER_TYPE1 = {"in_path"}
#: Episodes per controller of the small evaluation in ``make reproduce-figures``.
EVAL_EPISODES = 10
TASKS = ("triangle", "pick-and-place")

Progress = Callable[[str, int, int], None]


@dataclass(frozen=True, slots=True)
class ReproduceResult:
    claims: tuple[ClaimResult, ...]
    wall_s: float
    out_dir: Path
    task_claims: tuple[ClaimResult, ...] = ()

    @property
    def all_hold(self) -> bool:
        return all(c.holds for c in self.claims + self.task_claims)


def family_config(cfg: ExperimentConfig) -> ExperimentConfig:
    """The point-to-point config on the family of placements around the segment."""
    fam = placement_family(cfg.task.start, cfg.task.goal, xs=(-0.05, 0.0, 0.05), directions=4)
    data = cfg.model_dump(mode="json", exclude_none=True)
    data["human"]["placements"] = [{"name": p.name, "position": list(p.position)} for p in fam]
    return ExperimentConfig.model_validate(data)


def _run(label: str, p: Plan, workers: int, progress: Progress | None) -> pd.DataFrame:
    done = 0

    def tick(_summary: object) -> None:
        nonlocal done
        done += 1
        if progress:
            progress(label, done, len(p.runs))

    return execute(p, workers=workers, on_done=tick).summary


def _section3(out: Path, workers: int, progress: Progress | None):
    cfg = load_config("point-to-point")
    fam_cfg = family_config(cfg)
    jobs = [
        ("sweep theta_obs", plan(cfg, out / "sweep-theta_obs", sweep="theta_obs")),
        ("sweep d_at", plan(cfg, out / "sweep-d_at", sweep="d_at")),
        ("family theta_obs", plan(fam_cfg, out / "family" / "theta_obs", sweep="theta_obs")),
        ("family d_at", plan(fam_cfg, out / "family" / "d_at", sweep="d_at")),
    ]
    s = {label: _run(label, p, workers, progress) for label, p in jobs}
    theta = pd.concat([s["sweep theta_obs"], s["family theta_obs"]])
    dat = pd.concat([s["sweep d_at"], s["family d_at"]])
    type1 = PAPER_TYPE1 | {p.name for p in fam_cfg.human.placements}
    paper = {p.name for p in cfg.human.placements}
    return cfg, check_all(theta, dat, type1, paper)


def repository_readme(out: Path) -> Path | None:
    """The checkout's README.md when ``out`` is the checkout's own ``results/`` (what
    ``make reproduce-figures`` writes), else None: ``reproduce --out DIR`` writes only
    under DIR."""
    root = Path(__file__).resolve().parents[2]
    readme = root / "README.md"
    if readme.is_file() and out.resolve() == (root / "results").resolve():
        return readme
    return None


def run_reproduce(
    out: Path,
    workers: int,
    progress: Progress | None = None,
    readme: Path | None = None,
) -> ReproduceResult:
    """Everything under ``out``; the claims block of ``readme`` (default: the checkout's
    README.md, only when ``out`` is the checkout's ``results/``) is updated last."""
    t0 = time.perf_counter()
    cfg, claims = _section3(out, workers, progress)
    tasks = [name for name in TASKS if experiment_path(name).is_file()]
    summaries = {
        name: _run(name, plan(load_config(name), out / name), workers, progress) for name in tasks
    }
    fault_md = eval_md = ""
    if "triangle" in tasks:
        if progress:
            progress("faults", 0, 1)
        fault_md = faults_markdown(run_faults(out / "faults", workers))
        if progress:
            progress("evaluation", 0, 1)
        df_eval = evaluate(
            "triangle", EVAL_EPISODES, CONTROLLER_NAMES, out / "evaluation", seed=0, workers=workers
        )
        eval_md = comparison_markdown(comparison(df_eval))
    for d in ("sweep-theta_obs", "sweep-d_at", *tasks):
        draw_all(out / d)
    t_claims = [
        c for name in tasks for c in task_claims(summaries[name], free_drive=name == "triangle")
    ]
    atomic_write_csv(out / "task_claims.csv", task_claims_table(t_claims))
    atomic_write_csv(out / "claims.csv", claims_table(claims))
    wall = time.perf_counter() - t0

    def first_run(name: str) -> str:
        return str(summaries[name]["run_id"].iloc[0]) if name in summaries else ""

    parts = ReportParts(
        out=out,
        gains=gains_text(cfg.controller),
        claims_md=claims_markdown(claims),
        task_claims_md=task_markdown(t_claims) if t_claims else "",
        triangle_run=first_run("triangle"),
        pick_place_run=first_run("pick-and-place"),
        eval_md=eval_md,
        eval_episodes=EVAL_EPISODES,
        fault_md=fault_md,
    )
    atomic_write_text(out / "README.md", results_readme(parts))
    target = readme or repository_readme(out)
    if target is not None:
        update_block(target, claims_block(parts))
    return ReproduceResult(tuple(claims), wall, out, tuple(t_claims))
