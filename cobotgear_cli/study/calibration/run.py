"""``cobotgear calibrate``: the documented gain search (see docs/calibration.md).

1. Random search plus local refinement on the kinematic surrogate (fast), scored by the
   claims C1-C5 on the paper's placements and a family of placements within 3 cm of the
   start-goal segment, and by the geometry suite's pass rule.
2. The best ``pybullet_top`` candidates are re-checked in PyBullet on the placements
   that ``cobotgear reproduce`` uses (the paper's two and 15 family placements), claims
   C1-C5; the one with the fewest failed claims there wins.
3. Everything is written to OUT: ``candidates.csv`` (every candidate and its score),
   ``best.toml`` (the winner, ready to paste into ``[controller]``), ``pybullet.csv``,
   ``split.csv`` (the winner's radial and rotational avoidance speeds on the surrogate).
"""

from __future__ import annotations

import time
from pathlib import Path

import pandas as pd
import tomli_w

from cobotgear_cli.analysis.claims import check_all
from cobotgear_cli.config import ExperimentConfig, load_config
from cobotgear_cli.outputs import atomic_write_csv, atomic_write_text
from cobotgear_cli.study.calibration.placements import CalibrationPlacement, placement_family
from cobotgear_cli.study.calibration.search import random_search, surrogate_summaries
from cobotgear_cli.study.runs import execute, plan
from cobotgear_cli.study.section3 import PAPER_TYPE1, family_config

FAMILY_XS = (-0.05, -0.025, 0.0, 0.025, 0.05)
#: How many surrogate winners are re-checked in PyBullet.
PYBULLET_TOP = 3
#: The gains of the previous search (docs/calibration-result.toml before C5), always a
#: candidate: the search's own negative control for C5.
CURRENT_GAINS: dict[str, float | str] = {
    "type_hysteresis_deg": 1.1,
    "k_ca1": 0.0001182,
    "k_ca2": 0.09813,
    "k_ca3": 0.00193,
    "k_pc2": 23.26,
    "blend_length_m": 0.2082,
    "blend": "exp_length",
    "tau_per_m": 35.25,
    "tanh_form": "norm",
    "blend_taper_m": 0.05,
}


def search_placements(cfg: ExperimentConfig) -> list[CalibrationPlacement]:
    paper = [
        CalibrationPlacement(p.name, p.position, p.name == "in_path", True)
        for p in cfg.human.placements
    ]
    return paper + placement_family(cfg.task.start, cfg.task.goal, xs=FAMILY_XS, directions=8)


def _pybullet_check(cfg: ExperimentConfig, gains: dict, out: Path, workers: int):
    """Claims C1-C5 in PyBullet with ``gains`` on the placements of ``cobotgear
    reproduce`` (section3.py): the paper's two and the 15 family placements."""
    data = cfg.model_dump(mode="json", exclude_none=True)
    data["controller"].update(gains)
    c = ExperimentConfig.model_validate(data)
    fam = family_config(c)
    summaries = {}
    for sweep in ("theta_obs", "d_at"):
        parts = [
            execute(plan(c, out / sweep, sweep=sweep), workers=workers).summary,
            execute(plan(fam, out / "family" / sweep, sweep=sweep), workers=workers).summary,
        ]
        summaries[sweep] = pd.concat(parts)
    type1 = PAPER_TYPE1 | {p.name for p in fam.human.placements}
    paper = {p.name for p in c.human.placements}
    return check_all(summaries["theta_obs"], summaries["d_at"], type1, paper)


def avoidance_split(cfg: ExperimentConfig, gains: dict, placements) -> pd.DataFrame:
    """Per surrogate run of ``placements``: the mean radial (k_CA1, eq. 4) and rotational
    (k_CA2, k_CA3, eqs. 7 and 10) avoidance speeds while avoiding (m/s, blend-weighted)
    and the run's C5 numbers."""
    th, da = surrogate_summaries(
        cfg.controller,
        gains,
        placements,
        cfg.task.start,
        cfg.task.goal,
        cfg.sim.control_period_s,
    )
    cols = [
        "scenario",
        "theta_obs_deg",
        "d_at_m",
        "min_d_ro_m",
        "mean_radial_mps",
        "mean_rotational_mps",
        "min_turn_radius_m",
        "max_avoid_accel_mps2",
    ]
    return pd.concat([th, da])[cols]


def run_calibration(
    candidates: int,
    seed: int,
    out: Path,
    workers: int,
    command: str = "",
    pybullet_top: int = PYBULLET_TOP,
) -> None:
    """Search, re-check the best in PyBullet and write the tables and ``best.toml`` under
    ``out``; ``command`` is the command line that ``best.toml`` records."""
    t0 = time.perf_counter()
    cfg = load_config("point-to-point")
    placements = search_placements(cfg)
    ranked = random_search(
        cfg.controller,
        placements,
        cfg.task.start,
        cfg.task.goal,
        candidates,
        seed,
        workers=workers,
        period_s=cfg.sim.control_period_s,
        starts=(CURRENT_GAINS,),
    )
    rows = [
        {
            "failures": c.failures,
            "geometry_failures": c.geometry_failures,
            "penalty": c.score,
            **c.gains,
        }
        for c in ranked
    ]
    # the gains are the search's inputs: written exactly, not at the 1e-6 of measurements
    atomic_write_csv(out / "candidates.csv", pd.DataFrame(rows), decimals=None)
    # The surrogate has no links and an ideal arm: re-check the best few in PyBullet and
    # keep the one with the fewest failed claims there (ties: the surrogate's order).
    checked = []
    for i, cand in enumerate(ranked[:pybullet_top]):
        claims = _pybullet_check(cfg, cand.gains, out / f"pybullet{i}", workers)
        checked.append((sum(not c.holds for c in claims), i, cand, claims))
    _, _, best, claims = min(checked, key=lambda x: (x[0], x[1]))
    atomic_write_csv(
        out / "pybullet.csv",
        pd.DataFrame(
            [
                {
                    "claim": c.claim,
                    "placement": c.scenario,
                    "holds": c.holds,
                    "measured": c.measured,
                }
                for c in claims
            ]
        ),
    )
    paper_pl = [p for p in placements if p.paper]
    atomic_write_csv(out / "split.csv", avoidance_split(cfg, best.gains, paper_pl))
    record = {
        "command": command,
        "search": {
            "candidates": candidates,
            "refined": candidates // 2,
            "seed": seed,
            "placements": len(placements),
            "surrogate_failures": best.failures,
            "surrogate_geometry_failures": best.geometry_failures,
            "pybullet_failures": sum(not c.holds for c in claims),
            "claims_checked": len(claims),
            "wall_s": round(time.perf_counter() - t0, 1),
        },
        "controller": best.gains,
    }
    atomic_write_text(out / "best.toml", tomli_w.dumps(record))
    print(tomli_w.dumps(record))
