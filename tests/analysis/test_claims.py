"""Integration: the paper's sweeps in PyBullet, the claims C1-C4 asserted, C5 measured.

C5 (soft avoidance) is reported, not asserted: no gains of the printed law searched so
far meet it with C1-C4 holding (docs/calibration.md); its negative control is
``test_current_gains_fail_c5``.

On the paper's two placements and on placements drawn at random (fixed seed) within
3 cm of the middle of the start-goal segment, so that the gains are not tuned to a point.
"""

import numpy as np
import pytest

from cobotgear_cli.analysis.claims import check_all
from cobotgear_cli.config import ExperimentConfig, load_config
from cobotgear_cli.study.runs import execute, plan


def _random_placements(n: int, seed: int) -> list[dict]:
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        x = rng.uniform(-0.05, 0.05)
        direction = rng.normal(size=2)
        r = 0.03 * np.sqrt(rng.uniform())  # uniform in the 3 cm disc normal to the path
        dy, dz = r * direction / np.linalg.norm(direction)
        out.append(
            {"name": f"rand{i}", "position": [round(x, 4), round(0.8 + dy, 4), round(0.7 + dz, 4)]}
        )
    return out


@pytest.fixture(scope="module")
def sweeps(tmp_path_factory):
    base = load_config("point-to-point")
    data = base.model_dump(mode="json", exclude_none=True)
    data["human"]["placements"] = data["human"]["placements"] + _random_placements(3, 2026)
    cfg = ExperimentConfig.model_validate(data)
    out = tmp_path_factory.mktemp("claims")
    theta = execute(plan(cfg, out / "theta", sweep="theta_obs"), workers=2).summary
    dat = execute(plan(cfg, out / "dat", sweep="d_at"), workers=2).summary
    return cfg, theta, dat


def test_claims_hold(sweeps):
    cfg, theta, dat = sweeps
    names = {p.name for p in cfg.human.placements}
    type1 = names - {"beside_path"}
    claims = check_all(theta, dat, type1, {"in_path", "beside_path"})
    failed = [
        f"{c.claim} {c.scenario}: {c.measured}" for c in claims if not c.holds and c.claim != "C5"
    ]
    assert not failed, failed
    assert {c.claim for c in claims} == {"C1", "C2", "C3", "C4", "C5"}


def test_current_gains_fail_c5(sweeps):
    """Negative control of C5: the calibrated gains before C5 turn in a V on in_path (the
    audit measured a 28 mm radius and 1.19 m/s^2)."""
    cfg, theta, dat = sweeps
    claims = check_all(theta, dat, {"in_path"}, {"in_path", "beside_path"})
    c5 = next(c for c in claims if c.claim == "C5" and c.scenario == "in_path")
    if cfg.controller.k_ca2 == 0.09813:  # today's gains; a new search may change them
        assert not c5.holds, c5.measured


def test_every_run_reaches_goal_without_contact(sweeps):
    _, theta, dat = sweeps
    for df in (theta, dat):
        assert df["reached_goal"].all()
        assert (df["contact_steps"] == 0).all()
        assert (df["min_clearance_m"] > 0).all()
        assert (df["final_error_m"] < 0.01).all()


def test_avoidance_happens_on_type1_placement(sweeps):
    _, theta, _ = sweeps
    row = theta[(theta["scenario"] == "in_path") & (theta["theta_obs_deg"] == 45)].iloc[0]
    assert row["time_avoid_type1_s"] > 0 and row["max_path_deviation_m"] > 0.02
