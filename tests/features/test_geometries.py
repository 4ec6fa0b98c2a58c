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


def _run(tmp_path: Path, **controller):
    values = dict(ONE_CASE)
    values.update({f"controller.{k}": v for k, v in controller.items()})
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


def test_printed_c_rule_is_trapped_and_the_stall_detector_ends_it(tmp_path):
    row = _run(tmp_path, c_rule="per_tick")  # negative control: the trap of the issue
    assert not row["passes"] and row["stalled"]
    assert row["duration_s"] < 15.0  # ended by the stall detector, not the 30 s timeout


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
