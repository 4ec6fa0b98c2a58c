"""Honest stalls and arrivals, simulated (tasks/run.py; docs/interpretation.md I25a/I25b):
a trapped run is reported stalled, holds its pose and is simulated to the timeout; a free
run arrives at rest and ends there; a run that never comes to rest times out; a run held
at rest a few mm short of its goal arrives instead of waiting for the timeout."""

import numpy as np

from cobotgear_cli.config import load_config
from cobotgear_cli.study.road import simulate_run
from cobotgear_cli.study.runs import plan

TRAP = {  # a hand between the robot and its goal, on the side away from the base, and the
    # printed c rule (the default's latched sense passes it: tests/features/test_geometries)
    "task.start": [0.0, 0.55, 0.6],
    "task.goal": [0.0, 1.05, 0.6],
    "human.position": [0.02, 0.8, 0.6],
    "controller.c_rule": "per_tick",
    "task.timeout_s": 12.0,  # the stall comes at about 8.8 s; 3 s of hold are simulated
}

#: the down_far case of the geometry suite: the hand beside the goal holds the TCP at
#: rest 2.4 mm short, which the old 2 mm settle rule never accepted (it ran to 30 s)
HELD_SHORT = {
    "task.start": [0.1, 0.8, 0.9],
    "task.goal": [0.1, 0.8, 0.4],
    "human.position": [0.1, 0.9, 0.65],
}


def _run(tmp_path, values, name="point-to-point"):
    cfg = load_config(name, values=values)
    return simulate_run(plan(cfg, tmp_path).runs[0])


def test_a_trapped_run_stalls_and_holds_its_pose_to_the_timeout(tmp_path):
    res = _run(tmp_path, TRAP)
    s, task = res.summary, load_config("point-to-point", values=TRAP).task
    assert s.stalled and not s.reached_goal and s.timed_out
    assert s.duration_s == task.timeout_s  # simulated to the end, not stopped at the stall
    tr = res.outcome.trace
    assert tr["t"].iloc[-1] == task.timeout_s
    held = tr[tr["t"] >= task.stall_time_s + 1.0]  # from after the stall (about 8.8 s)
    tcp = held[["tcp_x", "tcp_y", "tcp_z"]].to_numpy()
    assert np.linalg.norm(tcp - tcp[0], axis=1).max() < 0.005  # it holds (within 5 mm)
    assert (
        np.linalg.norm(held[["goal_x", "goal_y", "goal_z"]].to_numpy() - task.goal, axis=1).min()
        > 0.1
    )


def test_an_unobstructed_run_arrives_at_rest_and_ends_there(tmp_path):
    res = _run(tmp_path, {**TRAP, "human.position": [0.0, -1.5, 0.6]})
    s, task = res.summary, load_config("point-to-point", values=TRAP).task
    assert s.reached_goal and not s.stalled and not s.timed_out
    assert s.final_error_m < task.goal_tolerance_m
    assert s.duration_s == res.outcome.trace["t"].iloc[-1] < 5.0  # ended on arrival
    assert res.outcome.trace["tcp_speed"].iloc[-1] < task.rest_speed_mps


def test_negative_control_a_run_that_never_comes_to_rest_times_out(tmp_path):
    values = {**TRAP, "human.position": [0.0, -1.5, 0.6], "task.timeout_s": 5.0}
    s = _run(tmp_path, {**values, "task.rest_speed_mps": 1e-12}).summary  # never at rest
    assert not s.reached_goal and s.timed_out and not s.stalled
    assert s.duration_s == 5.0 and s.final_error_m < 0.01  # at the goal, yet not arrived


def test_a_run_held_at_rest_a_few_mm_short_arrives_without_the_timeout(tmp_path):
    s = _run(tmp_path, HELD_SHORT, "geometries").summary
    assert s.reached_goal and not s.timed_out and not s.stalled
    assert 0.002 < s.final_error_m < 0.01  # short of the old 2 mm settle tolerance
    assert s.duration_s < 15.0  # not the 30 s timeout
