"""A task's progress in one episode: the current goal, the goals reached, stall detection.

The loop (``sim/loop.py``) feeds it the TCP at every control tick and applies the action
of each goal reached (suction on or off) to the scene; this module knows no physics.
"""

from __future__ import annotations

import numpy as np

from cobotgear_cli.config import TaskConfig
from cobotgear_cli.tasks.plan import Action, TaskPlan

#: Below this TCP speed (m/s) the TCP counts as settled on the last goal.
SETTLED_SPEED_MPS = 0.005


class TaskRun:
    """Goals in order: an intermediate goal is reached within ``task.goal_tolerance_m``,
    the last one once settled within ``task.settle_tolerance_m``; the run is done when the
    last is reached and ``human_end_s`` has passed (a pick-and-place person finishing
    their own objects), or stalled: the distance to the current goal has not shrunk by
    ``task.stall_progress_m`` for ``task.stall_time_s`` (while not at the goal)."""

    def __init__(self, task: TaskConfig, plan: TaskPlan, human_end_s: float = 0.0):
        self.task, self.plan = task, plan
        self.goals = list(plan.goals)
        self.human_end_s = human_end_s
        self.index = 0
        self.goal = self.goals[0]
        self.goal_velocity = np.zeros(3)
        self.reached_s: list[float] = []
        self.reached = False
        self.stalled = False
        self._best_err = float("inf")
        self._progress_t = 0.0

    @property
    def done(self) -> bool:
        return self.reached or self.stalled

    @property
    def action(self) -> Action:
        """The action on reaching the current goal."""
        return self.plan.actions[self.index]

    def advance(self, t: float, tcp: np.ndarray, v_tcp: np.ndarray) -> Action:
        """One control tick at TCP ``tcp`` moving at ``v_tcp``: mark the goal reached (the
        last one once settled) and take the next one. Returns the action of the
        intermediate goal just reached (None when none was, or it has none)."""
        task = self.task
        done: Action = None
        err = float(np.linalg.norm(tcp - self.goal))
        if self.index == len(self.goals) - 1:
            if err < task.settle_tolerance_m and float(np.linalg.norm(v_tcp)) < SETTLED_SPEED_MPS:
                if len(self.reached_s) < len(self.goals):
                    self.reached_s.append(t)
                self.reached = t >= self.human_end_s
        elif err < task.goal_tolerance_m:
            self.reached_s.append(t)
            done = self.plan.actions[self.index]
            self.index += 1
            self.goal = self.goals[self.index]
            self._best_err, self._progress_t = float("inf"), t
        self._watch_progress(t, err)
        return done

    def _watch_progress(self, t: float, err: float) -> None:
        task = self.task
        if err < self._best_err - task.stall_progress_m or err < task.goal_tolerance_m:
            self._best_err = min(err, self._best_err)
            self._progress_t = t
        elif t - self._progress_t > task.stall_time_s:
            self.stalled = True

    def final_error_m(self, tcp: np.ndarray) -> float:
        """Distance (m) from ``tcp`` to the last goal."""
        return float(np.linalg.norm(tcp - self.goals[-1]))

    def succeeded(self, final_error_m: float) -> bool:
        """Reached (or, with one goal, ended within its tolerance) and not stalled."""
        single = len(self.goals) == 1 and final_error_m < self.task.goal_tolerance_m
        return (self.reached or single) and not self.stalled
