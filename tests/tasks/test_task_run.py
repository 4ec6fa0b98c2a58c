"""TaskRun's arrival and stall rules (tasks/run.py, docs/interpretation.md I25a/I25b), fed
TCP samples directly at the control period: no physics. Each rule has a case that must
trigger it and one that must not."""

import numpy as np

from cobotgear_cli.config import load_config
from cobotgear_cli.tasks.goals import task_plan
from cobotgear_cli.tasks.run import TaskRun

PERIOD_S = 0.1


def _task(name="point-to-point", values=None):
    cfg = load_config(name, values=values or {})
    return cfg.task, TaskRun(cfg.task, task_plan(cfg))


def _off(task, dx, dy, dz):
    """The task's goal moved by (dx, dy, dz) m."""
    return np.array(task.goal) + np.array([dx, dy, dz])


def _feed(run, points, speeds, t0=0.0):
    """Advance ``run`` at the control period through TCP ``points`` at ``speeds`` (m/s,
    along x); return the time of the tick after the last."""
    t = t0
    for p, v in zip(points, speeds, strict=True):
        run.advance(t, np.asarray(p, dtype=float), np.array([v, 0.0, 0.0]))
        t += PERIOD_S
    return t


def test_at_rest_within_the_tolerance_is_reached_at_that_tick():
    task, run = _task()
    near = _off(task, 0.006, 0.0, 0.0)  # 6 mm short: outside the old 2 mm settle tolerance
    _feed(run, [near] * 3, [0.05, 0.02, 0.001])
    assert run.done and run.succeeded() and not run.stalled
    assert run.reached_s == [2 * PERIOD_S]  # the first tick within 1 cm and at rest


def test_moving_through_the_goal_is_not_reached():
    task, run = _task()
    goal = np.array(task.goal)
    _feed(run, [goal] * 50, [task.rest_speed_mps * 1.01] * 50)  # never at rest
    assert not run.done and not run.succeeded() and run.reached_s == []


def test_at_rest_outside_the_tolerance_is_not_reached():
    task, run = _task()
    far = _off(task, task.goal_tolerance_m * 1.01, 0.0, 0.0)
    _feed(run, [far] * 5, [0.0] * 5)
    assert not run.done and not run.succeeded()


def test_a_run_without_progress_stalls_and_holds_its_pose():
    task, run = _task()
    stuck = _off(task, 0.1, 0.0, 0.0)
    n = round(task.stall_time_s / PERIOD_S) + 3
    _feed(run, [stuck] * n, [0.0] * n)
    assert run.stalled and not run.done and not run.succeeded()
    assert task.stall_time_s < run.stalled_s <= task.stall_time_s + 2 * PERIOD_S
    assert np.allclose(run.goal, stuck) and not np.any(run.goal_velocity)  # the hold
    # even if it then comes to rest at the real goal, a stalled run has not reached it
    _feed(run, [task.goal] * 5, [0.0] * 5, t0=n * PERIOD_S)
    assert np.allclose(run.goal, stuck) and not run.done and not run.succeeded()


def test_slow_progress_is_not_a_stall():
    task, run = _task()
    n = round(2 * task.stall_time_s / PERIOD_S)
    start = _off(task, 0.3, 0.0, 0.0)
    step = 1.5 * task.stall_progress_m / (task.stall_time_s / PERIOD_S)  # 1.5 cm per 8 s
    _feed(run, [start - np.array([i * step, 0.0, 0.0]) for i in range(n)], [0.002] * n)
    assert not run.stalled


def test_at_rest_within_the_tolerance_is_never_a_stall():
    task, run = _task(values={"task.rest_speed_mps": 1e-9})  # it can never come to rest
    near = _off(task, 0.006, 0.0, 0.0)
    n = round(2 * task.stall_time_s / PERIOD_S)
    _feed(run, [near] * n, [1e-6] * n)
    assert not run.stalled and not run.done  # it ends at the timeout: timed out


def test_triangle_waypoints_are_passed_without_rest_and_the_last_needs_it():
    _, run = _task("triangle")
    goals = run.goals
    for g in goals[:-1]:  # every intermediate goal at full speed
        _feed(run, [g], [0.2], t0=len(run.reached_s) * PERIOD_S)
    assert run.index == len(goals) - 1 and len(run.reached_s) == len(goals) - 1
    _feed(run, [goals[-1]], [0.2], t0=1.0)
    assert not run.done  # the last one at full speed: not yet
    _feed(run, [goals[-1]], [0.0], t0=1.1)
    assert run.done and run.succeeded() and len(run.reached_s) == len(goals)


def test_a_person_still_at_work_keeps_the_run_going():
    cfg = load_config("point-to-point")
    run = TaskRun(cfg.task, task_plan(cfg), human_end_s=5.0)
    goal = np.array(cfg.task.goal)
    _feed(run, [goal] * 3, [0.0] * 3)
    assert run.reached_s == [0.0] and not run.done  # arrived, the person is not done
    _feed(run, [goal], [0.0], t0=5.0)
    assert run.done and run.reached_s == [0.0]
