"""``cobotgear calibrate``: the documented gain search (see docs/calibration.md).

1. Random search plus local refinement on the kinematic surrogate (fast), scored by the
   claims C1-C4 on the paper's placements and a family of placements within 3 cm of the
   start-goal segment.
2. The five best candidates are re-checked in PyBullet on the same placements; the one
   with the fewest failed claims there wins.
3. Everything is written to OUT: ``candidates.csv`` (every candidate and its score),
   ``best.toml`` (the winner, ready to paste into ``[controller]``), ``pybullet.csv``.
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
from cobotgear_cli.study.calibration.search import random_search
from cobotgear_cli.study.runs import execute, plan

FAMILY_XS = (-0.05, -0.025, 0.0, 0.025, 0.05)
#: How many surrogate winners are re-checked in PyBullet.
PYBULLET_TOP = 5


def search_placements(cfg: ExperimentConfig) -> list[CalibrationPlacement]:
    paper = [
        CalibrationPlacement(p.name, p.position, p.name == "in_path", True)
        for p in cfg.human.placements
    ]
    return paper + placement_family(cfg.task.start, cfg.task.goal, xs=FAMILY_XS, directions=8)


def _pybullet_check(cfg: ExperimentConfig, gains: dict, placements, out: Path, workers: int):
    data = cfg.model_dump(mode="json", exclude_none=True)
    data["controller"].update(gains)
    data["human"]["placements"] = [
        {"name": p.name, "position": list(p.position)} for p in placements
    ]
    c = ExperimentConfig.model_validate(data)
    th = execute(plan(c, out / "theta_obs", sweep="theta_obs"), workers=workers).summary
    da = execute(plan(c, out / "d_at", sweep="d_at"), workers=workers).summary
    type1 = {p.name for p in placements if p.type1}
    paper = {p.name for p in placements if p.paper}
    return check_all(th, da, type1, paper)


def run_calibration(candidates: int, seed: int, out: Path, workers: int, command: str = "") -> None:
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
    )
    rows = [{"failures": c.failures, "penalty": c.score, **c.gains} for c in ranked]
    # the gains are the search's inputs: written exactly, not at the 1e-6 of measurements
    atomic_write_csv(out / "candidates.csv", pd.DataFrame(rows), decimals=None)
    # The surrogate has no links and an ideal arm: re-check the best few in PyBullet and
    # keep the one with the fewest failed claims there (ties: the surrogate's order).
    checked = []
    for i, cand in enumerate(ranked[:PYBULLET_TOP]):
        claims = _pybullet_check(cfg, cand.gains, placements, out / f"pybullet{i}", workers)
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
    record = {
        "command": command,
        "search": {
            "candidates": candidates,
            "refined": candidates // 2,
            "seed": seed,
            "placements": len(placements),
            "surrogate_failures": best.failures,
            "pybullet_failures": sum(not c.holds for c in claims),
            "claims_checked": len(claims),
            "wall_s": round(time.perf_counter() - t0, 1),
        },
        "controller": best.gains,
    }
    atomic_write_text(out / "best.toml", tomli_w.dumps(record))
    print(tomli_w.dumps(record))
