"""The geometry suite end to end on its hardest case (a hand on the far side of the TCP,
on the base-hand line), against the printed rules that trapped the robot there."""

from pathlib import Path

import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.errors import ConfigError
from cobotgear_cli.study.experiment import ExperimentRequest, plan_request, run_experiment

ONE_CASE = {
    "human.placements": [
        {
            "name": "out_path",
            "position": [0.0, 0.8, 0.6],
            "start": [0.0, 0.55, 0.6],
            "goal": [0.0, 1.05, 0.6],
        }
    ]
}


def _run(tmp_path: Path, timeout_s: float | None = None, **controller):
    values = dict(ONE_CASE)
    values.update({f"controller.{k}": v for k, v in controller.items()})
    if timeout_s is not None:
        values["task.timeout_s"] = timeout_s
    req = ExperimentRequest(name="geometries", values=values, out=tmp_path)
    done = run_experiment(plan_request(req))
    assert done.geometry is not None and (tmp_path / "geometry.md").is_file()
    return done.geometry.iloc[0]


def test_the_suite_file_has_at_least_16_cases_in_every_direction():
    cfg = load_config("geometries")
    cases = cfg.human.placements
    assert len(cases) >= 16
    moves = {tuple(round(g - s, 3) for s, g in zip(c.start, c.goal, strict=True)) for c in cases}
    axes = {max(range(3), key=lambda i: abs(m[i])) for m in moves}
    assert axes == {0, 1, 2}  # sideways, outward/inward and vertical moves
    assert any(m[1] > 0 for m in moves) and any(m[1] < 0 for m in moves)


def test_default_controller_passes_the_trap_case(tmp_path):
    row = _run(tmp_path)
    assert row["passes"], row.to_dict()


def test_printed_c_rule_is_trapped_and_the_stall_detector_reports_it(tmp_path):
    # negative control: the trap of the issue. A stalled run now holds its pose and is
    # simulated to the timeout (issue 18, item 5; tests/features/test_stall.py), so the
    # timeout is cut to 12 s (the stall comes at about 8.8 s) to keep the test short; it
    # used to assert that the stall detector ended the run before 15 s.
    row = _run(tmp_path, timeout_s=12.0, c_rule="per_tick")
    assert not row["passes"] and row["stalled"]
    assert row["duration_s"] == 12.0  # held to the end, not reached


def test_a_goal_inside_the_hand_is_refused(tmp_path):
    values = {
        "human.placements": [
            {
                "name": "blocked",
                "position": [0.1, 0.7, 0.65],
                "start": [0.1, 0.8, 0.9],
                "goal": [0.1, 0.8, 0.4],
            }
        ]
    }
    with pytest.raises(ConfigError, match="goal pose"):
        plan_request(ExperimentRequest(name="geometries", values=values, out=tmp_path))


AUDIT_GOAL = {
    "human.placements": [
        {
            "name": "goal_beyond",
            "position": [0.21, 0.7, 0.6],
            "start": [-0.25, 0.7, 0.6],
            "goal": [0.15, 0.7, 0.6],
            "expect": "blocked",
        }
    ]
}


def _run_case(tmp_path: Path, case: dict, **controller):
    values = dict(case)
    values.update({f"controller.{k}": v for k, v in controller.items()})
    done = run_experiment(
        plan_request(ExperimentRequest(name="geometries", values=values, out=tmp_path))
    )
    assert done.geometry is not None
    return done.geometry.iloc[0]


def test_the_audits_occupied_goal_is_held_off_without_contact(tmp_path):
    row = _run_case(tmp_path, AUDIT_GOAL)
    assert row["passes"] and row["contact_steps"] == 0 and row["goal_blocked_s"] > 0.0
    # held at the standoff: 12 cm from the hand's surface, so at least 5 cm from the goal
    assert row["final_error_m"] > 0.05


def test_without_the_guard_and_the_surface_gap_the_occupied_goal_is_touched(tmp_path):
    """Negative control (I26 with I27 also printed: free drive on the surface gap would
    stop the robot first): the printed law drives the tool into the hand."""
    row = _run_case(tmp_path, AUDIT_GOAL, goal_guard=False, free_drive_distance="centre")
    assert row["contact_steps"] > 0 and row["goal_blocked_s"] == 0.0
    assert not row["passes"]  # the suite's blocked check fires


def _side_approach(peak_duration_s: float) -> dict:
    """The issue's side approach: a hand from (0.05, 1.1, 0.6) to (0, 0.8, 0.6) beside the
    path at 1.0 s (0.4 s: peak 1.4 m/s, minimum jerk; 1.14 s: peak 0.5 m/s)."""
    reach = {"start_s": 1.0, "target": [0.0, 0.8, 0.6], "duration_s": peak_duration_s}
    return {
        "human.placements": [
            {
                "name": "side_reach",
                "position": [0.05, 1.1, 0.6],
                "start": [-0.3, 0.75, 0.6],
                "goal": [0.3, 0.75, 0.6],
                "human": {
                    "motion": "reaches",
                    "rest": [0.05, 1.1, 0.6],
                    "reaches": [reach | {"dwell_s": 3.0}],
                },
            }
        ]
    }


def test_free_drive_on_the_surface_gap_comes_before_the_side_contact(tmp_path):
    """I27 on the issue's own (1.4 m/s) reach; the printed distance touches (control)."""
    # the geometries experiment keeps the printed distance (section III); the case asks
    surface = _run_case(tmp_path / "surface", _side_approach(0.4), free_drive_distance="surface")
    printed = _run_case(tmp_path / "centre", _side_approach(0.4), free_drive_distance="centre")
    assert surface["contact_steps"] == 0 and surface["passes"]
    assert printed["contact_steps"] > 0  # negative control: no free drive before contact
