"""The calibration surrogate measures claim C5 on its own path, splits the avoidance into
its radial and rotational terms, and runs the geometry suite by the suite's pass rule."""

import numpy as np

from cobotgear_cli.analysis.claims import C5_MAX_ACCEL_MPS2, C5_MIN_RADIUS_M
from cobotgear_cli.config import load_config
from cobotgear_cli.study.calibration.run import CURRENT_GAINS
from cobotgear_cli.study.calibration.suite import geometry_cases, suite_failures
from cobotgear_cli.study.calibration.surrogate import run_surrogate


def _params(**kw):
    cfg = load_config("point-to-point")
    return cfg, cfg.controller.model_copy(update={**CURRENT_GAINS, **kw})


def test_current_gains_turn_in_a_v_on_the_surrogate():
    """Negative control: the gains of the previous search fail C5 on in_path."""
    cfg, p = _params()
    r = run_surrogate(p, np.array(cfg.task.start), np.array(cfg.task.goal), np.array([0, 0.8, 0.7]))
    assert r.reached_goal and not r.stalled
    assert r.min_turn_radius_m < C5_MIN_RADIUS_M and r.max_avoid_accel_mps2 > C5_MAX_ACCEL_MPS2
    # the rotational terms do the avoiding: k_CA1 is weak at these distances
    assert r.mean_rotational_mps > 10 * r.mean_radial_mps


def test_no_avoidance_no_c5_numbers():
    cfg, p = _params()
    far = np.array([0.0, 5.0, 0.7])
    r = run_surrogate(p, np.array(cfg.task.start), np.array(cfg.task.goal), far)
    assert np.isnan(r.min_turn_radius_m) and np.isnan(r.mean_radial_mps)


def test_surrogate_geometry_suite_by_its_pass_rule():
    _, p = _params()
    assert len(geometry_cases()) >= 20
    assert suite_failures(p) == []
    # negative control: no avoidance at all drives through the hands
    failing = suite_failures(p.model_copy(update={"k_ca1": 0.0, "k_ca2": 0.0, "k_ca3": 0.0}))
    assert "side_path" in failing and "in_path" in failing


def test_avoidance_split_on_the_paper_placements():
    """split.csv's numbers: on in_path the rotational terms dominate the radial one."""
    from cobotgear_cli.study.calibration.run import avoidance_split, search_placements

    cfg = load_config("point-to-point")
    paper = [p for p in search_placements(cfg) if p.paper]
    split = avoidance_split(cfg, CURRENT_GAINS, paper)
    assert len(split) == 14
    row = split[(split["scenario"] == "in_path") & (split["d_at_m"] == 0.2)].iloc[0]
    assert row["mean_rotational_mps"] > 10 * row["mean_radial_mps"] > 0.0
