"""The geometry suite's pass criteria (``experiments/geometries.toml``, issue "no traps").

A case is a start, a goal and a hand, static or moving (the placement's ``human`` keys),
and states what it expects (the placement's ``expect``). A ``reach`` case passes when, with
the human present,

- the goal is reached within ``GOAL_TOLERANCE_M`` (``reached_goal`` and ``final_error_m``);
- there is no contact at all (``contact_steps == 0``), since every case runs at
  d_AT >= ``NO_CONTACT_D_AT_M``;
- the time to reach the goal is at most ``MAX_TIME_RATIO`` times the time without the
  human (``duration_s / baseline_duration_s``);
- and the run did not stall (``stalled``).

A ``blocked`` case (a hand on or at the goal, I26) passes when there is no contact and
the robot held at the standoff (``goal_blocked_s > 0``); whether it then reaches the goal
or stalls is reported, not checked.
"""

from __future__ import annotations

import pandas as pd

GOAL_TOLERANCE_M = 0.01
NO_CONTACT_D_AT_M = 0.2
MAX_TIME_RATIO = 3.0

GEOMETRY_COLUMNS = (
    "case",
    "expect",
    "start",
    "goal",
    "hand",
    "final_error_m",
    "contact_steps",
    "min_clearance_m",
    "duration_s",
    "baseline_duration_s",
    "time_ratio",
    "stalled",
    "goal_blocked_s",
    "reached",
    "no_contact",
    "held",
    "in_time",
    "passes",
)


def _vec(row: pd.Series, prefix: str) -> str:
    return "(" + ", ".join(f"{float(row[f'{prefix}_{a}']):g}" for a in "xyz") + ")"


def geometry_checks(
    summary: pd.DataFrame, cases: dict[str, tuple[tuple, tuple, str]]
) -> pd.DataFrame:
    """One row per case of ``summary`` (a geometry run's summary.csv) with each criterion
    and the verdict. ``cases`` maps a case name to its (start, goal) in m and its
    expectation (``reach`` or ``blocked``)."""
    rows = []
    for _, r in summary.iterrows():
        start, goal, expect = cases[str(r["scenario"])]
        base = float(r["baseline_duration_s"])
        ratio = float(r["duration_s"]) / base if base > 0 else float("inf")
        stalled = bool(r["stalled"])
        reached = bool(r["reached_goal"]) and float(r["final_error_m"]) <= GOAL_TOLERANCE_M
        applies = float(r["d_at_m"]) >= NO_CONTACT_D_AT_M - 1e-12
        no_contact = int(r["contact_steps"]) == 0 or not applies
        in_time = ratio <= MAX_TIME_RATIO
        blocked_s = float(r.get("goal_blocked_s", 0.0))
        held = blocked_s > 0.0
        if expect == "blocked":
            passes = int(r["contact_steps"]) == 0 and held
        else:
            passes = reached and no_contact and in_time and not stalled
        rows.append(
            {
                "case": str(r["scenario"]),
                "expect": expect,
                "start": "(" + ", ".join(f"{v:g}" for v in start) + ")",
                "goal": "(" + ", ".join(f"{v:g}" for v in goal) + ")",
                "hand": _vec(r, "hand"),
                "final_error_m": float(r["final_error_m"]),
                "contact_steps": int(r["contact_steps"]),
                "min_clearance_m": float(r["min_clearance_m"]),
                "duration_s": float(r["duration_s"]),
                "baseline_duration_s": base,
                "time_ratio": ratio,
                "stalled": stalled,
                "goal_blocked_s": blocked_s,
                "reached": reached,
                "no_contact": no_contact,
                "held": held,
                "in_time": in_time,
                "passes": passes,
            }
        )
    return pd.DataFrame(rows, columns=list(GEOMETRY_COLUMNS))
