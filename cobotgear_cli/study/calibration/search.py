"""Gain search on the surrogate: random search over the uncalibrated gains, scored by
the claims C1 to C5 on the paper's placements and the placement family, and by the
geometry suite's pass rule (``suite.py``)."""

from __future__ import annotations

import math
from collections.abc import Iterable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np
import pandas as pd

from cobotgear_cli.analysis.claims import ClaimResult, check_all
from cobotgear_cli.controller import ControllerParams
from cobotgear_cli.study.calibration.placements import CalibrationPlacement
from cobotgear_cli.study.calibration.suite import suite_failures
from cobotgear_cli.study.calibration.surrogate import run_surrogate

THETAS = (35.0, 40.0, 45.0, 50.0)
D_ATS = (0.1, 0.2, 0.3)


@dataclass(frozen=True, slots=True)
class Candidate:
    """A gain set and its surrogate score: failed checks (claims plus geometry cases),
    the sum of the negative claim margins, and the failed geometry cases."""

    gains: dict[str, float | str]
    failures: int
    score: float
    geometry_failures: int = 0


def surrogate_summaries(
    base: ControllerParams,
    gains: dict[str, float | str],
    placements: Iterable[CalibrationPlacement],
    start: tuple[float, float, float],
    goal: tuple[float, float, float],
    period_s: float,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    rows_t: list[dict[str, object]] = []
    rows_d: list[dict[str, object]] = []
    s, g = np.array(start), np.array(goal)
    for pl in placements:
        hand = np.array(pl.position)
        for sweep, values, key in (("theta_obs", THETAS, "theta_obs_deg"), ("d_at", D_ATS, "d_at")):
            for v in values:
                upd = {**gains, key: v}
                upd.setdefault("d_at", 0.2)
                upd.setdefault("theta_obs_deg", 45.0)
                p = base.model_copy(update=upd)
                r = run_surrogate(
                    ControllerParams.model_validate(p.model_dump()), s, g, hand, period_s
                )
                row = {
                    "scenario": pl.name,
                    "theta_obs_deg": p.theta_obs_deg,
                    "d_at_m": p.d_at,
                    "min_d_ro_m": r.min_d_ro_m,
                    "duration_s": r.duration_s,
                    "max_path_deviation_m": r.max_deviation_m,
                    "reached_goal": r.reached_goal and not r.free_drive,
                    "stalled": r.stalled,
                    "contact_steps": 0,
                    "mode_switches": r.mode_switches,
                    "min_turn_radius_m": r.min_turn_radius_m,
                    "max_avoid_accel_mps2": r.max_avoid_accel_mps2,
                    "mean_radial_mps": r.mean_radial_mps,
                    "mean_rotational_mps": r.mean_rotational_mps,
                }
                (rows_t if sweep == "theta_obs" else rows_d).append(row)
    return pd.DataFrame(rows_t), pd.DataFrame(rows_d)


def evaluate(
    base: ControllerParams,
    gains: dict[str, float | str],
    placements: list[CalibrationPlacement],
    start: tuple[float, float, float],
    goal: tuple[float, float, float],
    period_s: float = 0.1,
) -> list[ClaimResult]:
    th, da = surrogate_summaries(base, gains, placements, start, goal, period_s)
    type1 = {p.name for p in placements if p.type1}
    paper = {p.name for p in placements if p.paper}
    return check_all(th, da, type1, paper)


def score(results: list[ClaimResult], geometry_fails: int = 0) -> tuple[int, float]:
    """(failed checks, penalty): failed claims plus failed geometry cases, and the sum of
    the claims' negative margins (m; C5's is in metres of radius)."""
    fails = sum(not r.holds for r in results) + geometry_fails
    penalty = sum(min(0.0, r.margin) for r in results if not math.isnan(r.margin))
    return fails, -penalty


def sample_gains(rng: np.random.Generator) -> dict[str, float | str]:
    def logu(lo: float, hi: float) -> float:
        return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))

    return {
        "type_hysteresis_deg": round(rng.uniform(0.0, 8.0), 1),
        "k_ca1": round(logu(3e-5, 5e-3), 7),
        "k_ca2": round(logu(1e-3, 0.05), 7),
        "k_ca3": round(logu(1e-4, 0.02), 7),
        "k_pc2": round(logu(5.0, 40.0), 3),
        "blend_length_m": round(rng.uniform(0.1, 0.4), 3),
        "blend": str(rng.choice(["exp_length", "exp_rate", "exp_rate_shifted"])),
        "tau_per_m": round(rng.uniform(5.0, 40.0), 2),
        "tanh_form": str(rng.choice(["elementwise", "norm"])),
        "blend_taper_m": round(rng.uniform(0.0, 0.1), 3),
    }


def perturb(gains: dict[str, float | str], rng: np.random.Generator) -> dict[str, float | str]:
    """A log-normal (about 30 %) perturbation of the numeric gains of a candidate."""
    out: dict[str, float | str] = {}
    for k, v in gains.items():
        if isinstance(v, str):
            out[k] = v
        elif k == "type_hysteresis_deg":
            out[k] = round(float(np.clip(v + rng.normal(0.0, 1.5), 0.0, 10.0)), 1)
        elif k == "blend_taper_m":
            out[k] = round(float(np.clip(v + rng.normal(0.0, 0.01), 0.0, 0.1)), 3)
        else:
            out[k] = float(f"{v * math.exp(rng.normal(0.0, 0.3)):.4g}")
    return out


def _job(args: tuple) -> Candidate:
    base, gains, placements, start, goal, period = args
    geo = len(
        suite_failures(ControllerParams.model_validate({**base.model_dump(), **gains}), period)
    )
    fails, pen = score(evaluate(base, gains, placements, start, goal, period), geo)
    return Candidate(gains, fails, pen, geo)


def random_search(
    base: ControllerParams,
    placements: list[CalibrationPlacement],
    start: tuple[float, float, float],
    goal: tuple[float, float, float],
    n: int,
    seed: int,
    *,
    workers: int = 2,
    period_s: float = 0.1,
    starts: tuple[dict[str, float | str], ...] = (),
) -> list[Candidate]:
    """Random search (n candidates plus ``starts``), then n // 2 perturbations of the 5 best."""
    rng = np.random.default_rng(seed)
    gains = [*starts, *(sample_gains(rng) for _ in range(n))]
    jobs = [(base, g, placements, start, goal, period_s) for g in gains]
    with ProcessPoolExecutor(workers) as ex:
        cands = sorted(ex.map(_job, jobs, chunksize=4), key=lambda c: (c.failures, c.score))
        best = cands[:5]
        jobs = [
            (base, perturb(best[i % len(best)].gains, rng), placements, start, goal, period_s)
            for i in range(n // 2)
        ]
        cands += list(ex.map(_job, jobs, chunksize=4))
    return sorted(cands, key=lambda c: (c.failures, c.score))
