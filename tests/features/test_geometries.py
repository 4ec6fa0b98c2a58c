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
