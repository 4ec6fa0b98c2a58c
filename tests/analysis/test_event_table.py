"""The evaluation's event table: the per-episode aggregates and their check, and the
robot-moving contact rate by threshold, from constructed events."""

import pandas as pd
import pytest

from cobotgear_cli.analysis.comparison import MODES, comparison, moving_rates, threshold_column
from cobotgear_cli.analysis.event_table import disagreements, episode_aggregates
from cobotgear_cli.report.evaluation import comparison_markdown, draw_thresholds
from cobotgear_cli.safety.pfl import contact_event
from cobotgear_cli.study.episode_run import EVENT_COLUMNS


def events_of(spec):
    """events.csv rows: (episode, controller, region, robot speed toward the person, the
    person's speed toward the robot)."""
    rows = []
    for ep, ctl, region, v_r, v_h in spec:
        e = contact_event(region, v_r, v_h, robot_mass_urdf_kg=0.25, robot_mass_annex_a_kg=14.35)
        rows.append({"episode": ep, "controller": ctl, **e.as_row()})
    return pd.DataFrame(rows, columns=EVENT_COLUMNS)


EVENTS = events_of(
    [
        (0, "a", "hand", 0.03, 0.0),  # robot_moving above 0.02, not above 0.05
        (0, "a", "forearm", 0.0, 0.1),  # guiding
        (1, "a", "hand", 0.0, 3.0),  # a punch into a still robot
        (0, "b", "head", 0.2, 0.0),  # robot_moving into the head
    ]
)


def evaluation():
    keys = [(0, "a"), (1, "a"), (2, "a"), (0, "b"), (1, "b")]
    agg = episode_aggregates(EVENTS, keys)
    rows = []
    for (ep, ctl), (_, a) in zip(keys, agg.iterrows(), strict=True):
        rows.append({"episode": ep, "controller": ctl, **a.to_dict()})
    return pd.DataFrame(rows)


def test_aggregates_of_the_events():
    df = evaluation().set_index(["episode", "controller"])
    assert df.loc[(0, "a"), "collisions"] == 1 and df.loc[(0, "a"), "guiding_contacts"] == 1
    assert df.loc[(1, "a"), "human_into_still_robot_contacts"] == 1
    assert df.loc[(1, "a"), "pfl_exceeded"] and not df.loc[(1, "a"), "pfl_exceeded_robot_share"]
    assert df.loc[(0, "b"), "pfl_exceeded_robot_share"]  # the head rule
    assert df.loc[(2, "a"), "collisions"] == 0 and not df.loc[(2, "a"), "pfl_exceeded"]
    assert df.loc[(1, "a"), "max_contact_speed_mps"] == 3.0


def test_a_column_that_disagrees_with_the_events_is_named():
    df = evaluation()
    assert disagreements(df, EVENTS) == []
    df.loc[2, "robot_moving_contacts"] = 1  # negative control: an episode without events
    df.loc[3, "pfl_exceeded_robot_share"] = False
    found = disagreements(df, EVENTS)
    assert len(found) == 2 and "episode 2 a: robot_moving_contacts" in found[0]
    assert "episode 0 b: pfl_exceeded_robot_share" in found[1]


def test_moving_rate_by_threshold_counts_episodes_over_the_controllers_episodes():
    df = evaluation()
    rates = moving_rates(df, EVENTS).set_index(["controller", "threshold_mps"])
    # a: 3 episodes, episode 0 moving at 0.03 m/s; b: 2 episodes, episode 0 at 0.2 m/s
    assert rates.loc[("a", 0.02), "rate"] == pytest.approx(1 / 3)
    assert rates.loc[("a", 0.05), "rate"] == 0.0
    assert rates.loc[("b", 0.1), "rate"] == 0.5 and rates.loc[("b", 0.1), "episodes"] == 2


def test_the_comparison_reports_the_thresholds_as_a_table_and_a_curve(tmp_path):
    df = evaluation()
    for col, value in {"min_clearance_m": 0.1, "completed": True, "overhead_s": 1.0}.items():
        df[col] = value
    for col in ("path_length_m", "rms_jerk_mps3", "ssm_violation_s"):
        df[col] = 1.0
    df["free_drive_entries"] = 0
    for m in MODES:
        df[f"time_{m}_s"] = 0.0
    cmp = comparison(df, EVENTS).set_index("controller")
    assert cmp.loc["a", threshold_column(0.01)] == cmp.loc["a", "moving_contact_rate"]
    assert cmp.loc["a", threshold_column(0.005)] == pytest.approx(1 / 3)
    assert cmp.loc["a", "pfl_exceeded_robot_share_rate"] == 0.0
    assert cmp.loc["b", "pfl_exceeded_robot_share_rate"] == 0.5
    md = comparison_markdown(cmp.reset_index())
    assert "| a | 0.33 | 0.33 | 0.33 | 0.00 | 0.00 |" in md and "robot's share" in md
    assert [p.name for p in draw_thresholds(cmp.reset_index(), tmp_path)] == [
        "moving_threshold.png",
        "moving_threshold.pdf",
    ]
    assert threshold_column(0.1) not in comparison(df).columns  # without events: none
