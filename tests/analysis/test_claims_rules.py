"""Claims C1-C3 refuse unfinished runs, and C5 judges the smoothness columns: unit tests
on hand-made summary rows (no simulation)."""

import math

import pandas as pd
import pytest

from cobotgear_cli.analysis.claims import (
    C5_MAX_ACCEL_MPS2,
    C5_MIN_RADIUS_M,
    check_all,
    check_c1,
    check_c2,
    check_c3,
    check_c5,
)


def _row(**kw):
    base = {
        "scenario": "p",
        "theta_obs_deg": 45.0,
        "d_at_m": 0.2,
        "min_d_ro_m": 0.14,
        "duration_s": 3.8,
        "max_path_deviation_m": 0.16,
        "reached_goal": True,
        "stalled": False,
        "contact_steps": 0,
        "mode_switches": 3,
        "min_turn_radius_m": 0.12,
        "max_avoid_accel_mps2": 0.3,
    }
    return {**base, **kw}


def _theta(**overrides_at_40):
    rows = [
        _row(theta_obs_deg=t, min_d_ro_m=0.12 + 0.01 * i) for i, t in enumerate((35, 40, 45, 50))
    ]
    rows[1].update(overrides_at_40)
    return pd.DataFrame(rows)


def _dat(**overrides_at_03):
    rows = [
        _row(d_at_m=0.1, min_d_ro_m=0.08, duration_s=3.2, max_path_deviation_m=0.05),
        _row(d_at_m=0.2, min_d_ro_m=0.14, duration_s=3.8, max_path_deviation_m=0.16),
        _row(d_at_m=0.3, min_d_ro_m=0.18, duration_s=4.0, max_path_deviation_m=0.21),
    ]
    rows[2].update(overrides_at_03)
    return pd.DataFrame(rows)


def test_ordered_finished_runs_hold():
    assert check_c1(_theta(), "p", True).holds
    assert check_c2(_dat(), "p").holds
    assert check_c3(_dat(), "p").holds


@pytest.mark.parametrize(
    "bad",
    [{"stalled": True}, {"reached_goal": False}, {"timed_out": True}, {"came_to_rest": False}],
)
def test_one_unfinished_run_breaks_an_ordered_comparison(bad):
    """Negative control: the numbers stay ordered, one run stopped short."""
    c1 = check_c1(_theta(**bad), "p", True)
    c2 = check_c2(_dat(**bad), "p")
    c3 = check_c3(_dat(**bad), "p")
    assert c1.margin > 0 and c2.margin > 0 and c3.margin > 0  # the numbers alone would pass
    assert not c1.holds and not c2.holds and not c3.holds
    assert "unfinished" in c1.measured and "0.3" in c3.measured


def test_absent_optional_columns_are_not_failures():
    dat = _dat().drop(columns=["stalled"])
    assert check_c2(dat, "p").holds and check_c3(dat, "p").holds


def test_c3_ignores_an_unfinished_run_it_does_not_compare():
    assert check_c3(_dat().assign(stalled=[True, False, False]), "p").holds


def test_c5_thresholds_and_their_negative_controls():
    rows = pd.concat([_theta(), _dat()])
    assert check_c5(rows, "p").holds
    sharp = rows.assign(min_turn_radius_m=0.028)  # the audit's V: 28 mm
    res = check_c5(sharp, "p")
    assert not res.holds and res.margin == pytest.approx(0.028 - C5_MIN_RADIUS_M)
    hard = rows.assign(max_avoid_accel_mps2=1.19)  # the audit's 1.19 m/s^2
    assert not check_c5(hard, "p").holds
    edge = rows.assign(min_turn_radius_m=C5_MIN_RADIUS_M, max_avoid_accel_mps2=C5_MAX_ACCEL_MPS2)
    assert check_c5(edge, "p").holds


def test_c5_asks_nothing_at_small_d_at_or_without_avoidance():
    rows = pd.concat([_theta(), _dat()])
    tight_at_01 = rows.copy()
    tight_at_01.loc[tight_at_01["d_at_m"] == 0.1, "min_turn_radius_m"] = 0.01
    assert check_c5(tight_at_01, "p").holds
    never = rows.assign(min_turn_radius_m=math.nan, max_avoid_accel_mps2=math.nan)
    assert check_c5(never, "p").holds
    assert not check_c5(rows.drop(columns=["min_turn_radius_m"]), "p").holds


def test_check_all_has_c5_per_placement():
    claims = check_all(_theta(), _dat(), {"p"}, {"p"})
    assert [c.claim for c in claims] == ["C1", "C2", "C3", "C4", "C5"]
