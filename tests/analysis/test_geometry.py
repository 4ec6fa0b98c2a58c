"""The geometry suite's verdicts: each criterion must be able to fail on its own."""

import pandas as pd
import pytest

from cobotgear_cli.analysis.geometry import geometry_checks

CASES = {"c": ((0.0, 0.55, 0.6), (0.0, 1.05, 0.6), "reach")}
BLOCKED = {"c": ((0.0, 0.55, 0.6), (0.0, 1.05, 0.6), "blocked")}


def _row(**over):
    row = {
        "scenario": "c",
        "hand_x": 0.0,
        "hand_y": 0.8,
        "hand_z": 0.6,
        "reached_goal": True,
        "final_error_m": 0.001,
        "contact_steps": 0,
        "min_clearance_m": 0.05,
        "duration_s": 3.0,
        "baseline_duration_s": 2.7,
        "stalled": False,
        "d_at_m": 0.2,
    }
    row.update(over)
    return pd.DataFrame([row])


def test_a_clean_case_passes():
    t = geometry_checks(_row(), CASES)
    assert t["passes"].iloc[0] and t["time_ratio"].iloc[0] == pytest.approx(3.0 / 2.7)


@pytest.mark.parametrize(
    ("over", "criterion"),
    [
        ({"reached_goal": False, "final_error_m": 0.3}, "reached"),
        ({"final_error_m": 0.011}, "reached"),
        ({"contact_steps": 1}, "no_contact"),
        ({"duration_s": 8.2}, "in_time"),
        ({"stalled": True}, "passes"),
    ],
)
def test_each_criterion_fails_the_case(over, criterion):
    t = geometry_checks(_row(**over), CASES)
    assert not t[criterion].iloc[0]
    assert not t["passes"].iloc[0]


def test_contact_is_excused_only_below_the_issue_d_at():
    assert geometry_checks(_row(contact_steps=5, d_at_m=0.1), CASES)["no_contact"].iloc[0]
    assert not geometry_checks(_row(contact_steps=5, d_at_m=0.2), CASES)["no_contact"].iloc[0]


def test_a_blocked_case_passes_held_without_contact_though_it_never_arrives():
    row = _row(reached_goal=False, final_error_m=0.1, stalled=True, goal_blocked_s=8.3)
    t = geometry_checks(row, BLOCKED)
    assert t["passes"].iloc[0] and t["held"].iloc[0]
    assert not geometry_checks(row, CASES)["passes"].iloc[0]  # as a reach case it fails


@pytest.mark.parametrize(
    "over",
    [
        {"goal_blocked_s": 0.0},  # never held: the guard switched off (I26's control)
        {"goal_blocked_s": 8.3, "contact_steps": 1},  # held, but touched
    ],
)
def test_the_blocked_check_fires(over):
    assert not geometry_checks(_row(**over), BLOCKED)["passes"].iloc[0]
