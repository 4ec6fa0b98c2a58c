"""The paper's qualitative claims of section III, as checks on sweep summaries.

Every check reads summary rows (the columns of ``summary.csv``), so the same code judges
PyBullet sweeps, the calibration surrogate and the README table.

- C1 "the bigger theta_OBS, the larger the human-robot security distance": on type-1
  placements min d_RO does not decrease from 35 to 50 deg (1 mm tolerance) and grows by
  at least 5 mm on the paper's placement, 2 mm on the others.
- C2 "a small d_AT (10 cm) does not permit a proper evasion": min d_RO ordered
  0.1 < 0.2 < 0.3 m with gaps of at least 5 mm.
- C3 "a big d_AT (30 cm) generates an unnecessary delay and displacement": duration and
  maximum path deviation larger at 0.3 m than at 0.2 m.
- C4 every run reaches the goal within 1 cm, without hand contact, with <= 6 mode switches.
- C5 "the robot avoids the obstacle with a soft circular trajectory" (section II): on
  every run at d_AT >= 0.2 m, the XY path's smallest radius of curvature while avoiding
  is at least 80 mm and the TCP acceleration while avoiding, averaged over a control
  period, at most 0.6 m/s^2 (``analysis/smoothness.py``; thresholds derived in
  docs/calibration.md).

C1-C3 compare runs; a comparison holds only when every run in it finished: it did not
stall, it reached the goal, and (columns read when a summary has them) it did not time
out and came to rest. Ordered numbers from a run that stopped short say nothing about
the avoidance (a stalled run's "delay" is the stall detector's timing).
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

MONOTONE_TOL_M = 0.001
C1_GAIN_PAPER_M = 0.005
C1_GAIN_OTHER_M = 0.002
C2_GAP_M = 0.005
MAX_SWITCHES = 6
#: C5: the smallest radius of curvature of a soft arc (m) and the largest acceleration
#: (m/s^2); a circle of radius r at v_max = 0.2 m/s needs 0.04 / r m/s^2, 0.5 at 80 mm.
C5_MIN_RADIUS_M = 0.08
C5_MAX_ACCEL_MPS2 = 0.6
#: C5 applies to runs with d_AT at least this (m): at 0.1 m the paper says there is no
#: proper evasion (C2), so no soft one is asked for.
C5_MIN_D_AT_M = 0.2
#: The claims' statements, as the tables print them.
CLAIM_TEXT = {
    "C1": "bigger theta_OBS, larger security distance",
    "C2": "small d_AT (0.1 m) does not permit a proper evasion",
    "C3": "big d_AT (0.3 m) costs delay and displacement",
    "C4": "goal within 1 cm, no hand contact, <= 6 mode switches",
    "C5": "soft avoidance: radius >= 80 mm, acceleration <= 0.6 m/s^2 (d_AT >= 0.2 m)",
}


@dataclass(frozen=True, slots=True)
class ClaimResult:
    """One claim on one placement: whether it holds and the measured numbers."""

    claim: str
    scenario: str
    holds: bool
    measured: str
    margin: float


def _by(df: pd.DataFrame, col: str) -> pd.DataFrame:
    return df.sort_values(col).drop_duplicates(col, keep="last")


def _flag(rows: pd.DataFrame, col: str, default: bool) -> pd.Series:
    if col not in rows.columns:
        return pd.Series(default, index=rows.index)
    return rows[col].fillna(default).astype(bool)


def unfinished(rows: pd.DataFrame, key: str) -> str:
    """The runs of ``rows`` that did not finish, as text naming them by ``key`` (empty
    when all did): stalled, not reached, and, when the summary has the columns, timed
    out or never at rest."""
    bad = (
        _flag(rows, "stalled", False)
        | ~_flag(rows, "reached_goal", False)
        | _flag(rows, "timed_out", False)
        | ~_flag(rows, "came_to_rest", True)
    )
    if not bad.any():
        return ""
    keys = ", ".join(f"{v:g}" for v in rows.loc[bad, key])
    return f"; unfinished (stalled or not reached) at {key} {keys}"


def check_c1(theta_rows: pd.DataFrame, scenario: str, paper: bool) -> ClaimResult:
    rows = _by(theta_rows, "theta_obs_deg")
    d = rows["min_d_ro_m"].to_numpy()
    steps = d[1:] - d[:-1]
    need = C1_GAIN_PAPER_M if paper else C1_GAIN_OTHER_M
    gain = float(d[-1] - d[0]) if len(d) else float("nan")
    worst_step = float(steps.min()) if len(steps) else 0.0
    margin = min(worst_step + MONOTONE_TOL_M, gain - need)
    text = ", ".join(f"{t:g}:{v * 1000:.1f}" for t, v in zip(rows["theta_obs_deg"], d, strict=True))
    bad = unfinished(rows, "theta_obs_deg")
    holds = margin >= 0.0 and not bad
    return ClaimResult("C1", scenario, holds, f"min d_RO mm by theta {text}{bad}", margin)


def check_c2(dat_rows: pd.DataFrame, scenario: str) -> ClaimResult:
    rows = _by(dat_rows, "d_at_m")
    d = rows["min_d_ro_m"].to_numpy()
    gaps = d[1:] - d[:-1]
    margin = float(gaps.min() - C2_GAP_M) if len(gaps) else float("nan")
    text = ", ".join(f"{a:g}:{v * 1000:.1f}" for a, v in zip(rows["d_at_m"], d, strict=True))
    bad = unfinished(rows, "d_at_m")
    holds = margin >= 0.0 and not bad
    return ClaimResult("C2", scenario, holds, f"min d_RO mm by d_AT {text}{bad}", margin)


def check_c3(dat_rows: pd.DataFrame, scenario: str) -> ClaimResult:
    by_dat = _by(dat_rows, "d_at_m")
    rows = by_dat.set_index("d_at_m")
    try:
        a, b = rows.loc[0.2], rows.loc[0.3]
    except KeyError:
        return ClaimResult("C3", scenario, False, "needs d_AT 0.2 and 0.3", float("nan"))
    bad = unfinished(by_dat[by_dat["d_at_m"].isin([0.2, 0.3])], "d_at_m")
    dt = float(b["duration_s"] - a["duration_s"])
    dd = float(b["max_path_deviation_m"] - a["max_path_deviation_m"])
    margin = min(dt, dd)
    text = (
        f"duration {a['duration_s']:.2f}->{b['duration_s']:.2f} s, deviation "
        f"{a['max_path_deviation_m'] * 1000:.1f}->{b['max_path_deviation_m'] * 1000:.1f} mm"
        f"{bad}"
    )
    return ClaimResult("C3", scenario, dt > 0.0 and dd > 0.0 and not bad, text, margin)


def check_c4(rows: pd.DataFrame, scenario: str) -> ClaimResult:
    reached = bool(rows["reached_goal"].astype(bool).all())
    contacts = int(rows["contact_steps"].sum())
    switches = int(rows["mode_switches"].max())
    holds = reached and contacts == 0 and switches <= MAX_SWITCHES
    text = (
        f"{int(rows['reached_goal'].astype(bool).sum())}/{len(rows)} reached, "
        f"{contacts} contact steps, max {switches} switches"
    )
    return ClaimResult("C4", scenario, holds, text, float(MAX_SWITCHES - switches))


def check_c5(rows: pd.DataFrame, scenario: str) -> ClaimResult:
    """C5 on the runs of one placement at d_AT >= 0.2 m (both sweeps). A run that never
    avoids (NaN) asks nothing. The margin is in metres of radius: the radius's shortfall,
    or the acceleration's relative excess times 80 mm, whichever is worse."""
    cols = ("min_turn_radius_m", "max_avoid_accel_mps2")
    if any(c not in rows.columns for c in cols):
        return ClaimResult("C5", scenario, False, "needs " + ", ".join(cols), float("nan"))
    sel = rows[rows["d_at_m"] >= C5_MIN_D_AT_M - 1e-9]
    radius = sel["min_turn_radius_m"].dropna()
    accel = sel["max_avoid_accel_mps2"].dropna()
    if radius.empty and accel.empty:
        return ClaimResult("C5", scenario, True, "no avoidance at d_AT >= 0.2 m", 0.0)
    r = float(radius.min()) if len(radius) else float("inf")
    a = float(accel.max()) if len(accel) else 0.0
    margin = min(r - C5_MIN_RADIUS_M, C5_MIN_RADIUS_M * (1.0 - a / C5_MAX_ACCEL_MPS2))
    text = f"min radius {r * 1000:.0f} mm, max acceleration {a:.2f} m/s^2 over {len(sel)} runs"
    return ClaimResult("C5", scenario, margin >= 0.0, text, margin)


def check_all(
    theta_df: pd.DataFrame, dat_df: pd.DataFrame, type1: set[str], paper: set[str]
) -> list[ClaimResult]:
    """All claims over every scenario of the two sweeps' summaries."""
    out: list[ClaimResult] = []
    scenarios = sorted(set(theta_df["scenario"]) | set(dat_df["scenario"]))
    for sc in scenarios:
        th = theta_df[theta_df["scenario"] == sc]
        da = dat_df[dat_df["scenario"] == sc]
        if sc in type1 and len(th):
            out.append(check_c1(th, sc, sc in paper))
        if len(da):
            out.append(check_c2(da, sc))
            out.append(check_c3(da, sc))
        both = pd.concat([th, da])
        out.append(check_c4(both, sc))
        out.append(check_c5(both, sc))
    return out
