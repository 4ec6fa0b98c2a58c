"""The non-dominated front of a grid: synthetic points with known dominance."""

import numpy as np
import pandas as pd

from cobotgear_cli.analysis.pareto import (
    ANY_CONTACT,
    MIN_COMPLETED_RATE,
    MOVING,
    mark_front,
    non_dominated,
    rate_columns,
)


def test_front_keeps_the_trade_off_and_drops_the_dominated():
    #            A     B     C (dominated by A)  D (safest)  A' (equal to A)
    rate = np.array([0.10, 0.20, 0.30, 0.00, 0.10])
    cost = np.array([5.0, 2.0, 6.0, 10.0, 5.0])
    front = non_dominated(rate, cost, np.ones(5, bool))
    assert front.tolist() == [True, True, False, True, True]
    # better in one objective, equal in the other, dominates
    assert non_dominated(np.array([0.1, 0.1]), np.array([1.0, 2.0]), np.ones(2, bool)).tolist() == [
        True,
        False,
    ]


def test_ineligible_and_unfinished_points_neither_join_nor_dominate():
    rate = np.array([0.0, 0.1, 0.0])
    cost = np.array([0.0, 3.0, np.nan])
    # the first point would dominate the second, but it is not eligible
    assert non_dominated(rate, cost, np.array([False, True, True])).tolist() == [False, True, False]
    assert non_dominated(rate, cost, np.ones(3, bool)).tolist() == [True, False, False]


def _table(**extra):
    base = {
        "controller": ["a", "b", "c"],
        "collision_rate": [0.5, 0.1, 0.0],
        "overhead_median_s": [1.0, 2.0, 0.5],
        "completed_rate": [1.0, 1.0, MIN_COMPLETED_RATE - 0.01],
    }
    return pd.DataFrame({**base, **extra})


def test_mark_front_uses_moving_contacts_when_the_comparison_has_them():
    t = mark_front(_table())
    assert rate_columns(t.columns) == ANY_CONTACT
    assert t["eligible"].tolist() == [True, True, False]  # c completes too few episodes
    assert t["pareto_front"].tolist() == [True, True, False]
    m = mark_front(_table(moving_contact_rate=[0.0, 0.1, 0.0]))
    assert rate_columns(m.columns) == MOVING
    assert m["pareto_front"].tolist() == [True, False, False]  # a now dominates b
