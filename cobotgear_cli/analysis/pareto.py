"""The non-dominated settings of a parameter grid: contact rate against task-time overhead.

Both objectives are minimized: the episode rate of contacts (``moving_contact_rate`` when
the comparison has it, else ``collision_rate``) and the median task-time overhead. A row
is on the front when it is eligible and no other eligible row is at least as good in both
and better in one. A row is eligible when it completes at least
:data:`MIN_COMPLETED_RATE` of its episodes and has a finite median overhead: a setting
that leaves most tasks unfinished is no choice, whatever its rate (docs/interpretation.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

#: Share of completed episodes below which a setting is not eligible for the front.
MIN_COMPLETED_RATE = 0.5


@dataclass(frozen=True, slots=True)
class RateColumns:
    """The comparison columns of the contact rate the front is built on."""

    rate: str
    ci_low: str
    ci_high: str
    label: str


MOVING = RateColumns(
    "moving_contact_rate",
    "moving_contact_ci_low",
    "moving_contact_ci_high",
    "robot-moving contact rate",
)
ANY_CONTACT = RateColumns(
    "collision_rate", "collision_ci_low", "collision_ci_high", "collision rate (any contact)"
)


def rate_columns(columns: pd.Index | list[str]) -> RateColumns:
    """``moving_contact_rate`` and its interval if present, else ``collision_rate``."""
    return MOVING if MOVING.rate in columns else ANY_CONTACT


def non_dominated(rate: np.ndarray, overhead_s: np.ndarray, eligible: np.ndarray) -> np.ndarray:
    """Boolean mask of the eligible points that no other eligible point dominates (both
    objectives minimized; equal points do not dominate each other)."""
    rate = np.asarray(rate, dtype=float)
    cost = np.asarray(overhead_s, dtype=float)
    ok = np.asarray(eligible, dtype=bool) & np.isfinite(rate) & np.isfinite(cost)
    front = ok.copy()
    for i in np.flatnonzero(ok):
        no_worse = ok & (rate <= rate[i]) & (cost <= cost[i])
        better = (rate < rate[i]) | (cost < cost[i])
        front[i] = not np.any(no_worse & better)
    return front


def mark_front(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` (comparison rows) with ``eligible`` and ``pareto_front`` columns."""
    cols = rate_columns(table.columns)
    out = table.copy()
    out["eligible"] = (out["completed_rate"] >= MIN_COMPLETED_RATE) & np.isfinite(
        out["overhead_median_s"].astype(float)
    )
    out["pareto_front"] = non_dominated(
        out[cols.rate].to_numpy(), out["overhead_median_s"].to_numpy(), out["eligible"].to_numpy()
    )
    return out
