"""The stall detector: a trapped run ends early as stalled; a free run is never stalled."""

from cobotgear_cli.config import load_config
from cobotgear_cli.study.road import simulate_run
from cobotgear_cli.study.runs import plan

TRAP = {  # a hand between the robot and its goal, on the side away from the base, and the
    # printed c rule (the default's latched sense passes it: tests/features/test_geometries)
    "task.start": [0.0, 0.55, 0.6],
    "task.goal": [0.0, 1.05, 0.6],
    "human.position": [0.02, 0.8, 0.6],
    "controller.c_rule": "per_tick",
}


def _run(tmp_path, values):
    cfg = load_config("point-to-point", values=values)
    return simulate_run(plan(cfg, tmp_path).runs[0]).summary


def test_a_trapped_run_is_reported_stalled_before_the_timeout(tmp_path):
    s = _run(tmp_path, TRAP)
    cfg = load_config("point-to-point")
    assert s.stalled and not s.reached_goal
    assert s.duration_s < cfg.task.timeout_s  # it did not run to the timeout
    assert s.duration_s >= cfg.task.stall_time_s


def test_the_default_controller_is_not_trapped_there(tmp_path):
    s = _run(tmp_path, {**TRAP, "controller.c_rule": "latched"})
    assert s.reached_goal and not s.stalled


def test_an_unobstructed_run_is_not_stalled(tmp_path):
    s = _run(tmp_path, {**TRAP, "human.position": [0.0, -1.5, 0.6]})
    assert s.reached_goal and not s.stalled
