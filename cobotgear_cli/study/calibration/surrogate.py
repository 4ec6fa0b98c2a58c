"""A kinematic point-TCP surrogate of the simulation, for fast gain searches.

The TCP is an ideal integrator of the controller's linear velocity, held for one control
period, with the orientation assumed held (J = I). It runs the real controller code on a
6x6 identity Jacobian, so every controller equation is exercised; it ignores the arm's
joint limits and links. The calibration searches gains on it, then checks the winners in
PyBullet (``cobotgear calibrate``).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from cobotgear_cli.analysis.arrival import arrival_time
from cobotgear_cli.controller import (
    CobotGearController,
    ControllerParams,
    ControlState,
    HandEstimate,
    JointLimits,
    RobotState,
)
from cobotgear_cli.controller.state import TWIST_DIM

_I3 = np.eye(3)
_LIMITS = JointLimits(np.full(TWIST_DIM, 1e3), np.full(TWIST_DIM, -1e3), np.full(TWIST_DIM, 1e3))


@dataclass(frozen=True, slots=True)
class SurrogateRun:
    """Outcome of one surrogate run (distances in m, time in s)."""

    min_d_ro_m: float
    duration_s: float
    max_deviation_m: float
    reached_goal: bool
    mode_switches: int
    free_drive: bool
    path: np.ndarray


def _segment_min_distance(a: np.ndarray, b: np.ndarray, p: np.ndarray) -> float:
    ab = b - a
    denom = float(ab @ ab)
    s = 0.0 if denom < 1e-18 else min(1.0, max(0.0, float((p - a) @ ab) / denom))
    return float(np.linalg.norm(a + s * ab - p))


def run_surrogate(
    params: ControllerParams,
    start: np.ndarray,
    goal: np.ndarray,
    hand: np.ndarray,
    period_s: float = 0.1,
    timeout_s: float = 30.0,
    settle_m: float = 0.002,
) -> SurrogateRun:
    ctrl = CobotGearController(params, _LIMITS)
    x = np.array(start, dtype=float)
    v = np.zeros(3)
    path = [x.copy()]
    modes: list[str] = []
    min_d = float(np.linalg.norm(hand - x))
    seg = goal - start
    seg_len2 = float(seg @ seg)
    max_dev = 0.0
    t = 0.0
    reached = False
    while t <= timeout_s:
        if float(np.linalg.norm(x - goal)) < settle_m and float(np.linalg.norm(v)) < 0.005:
            reached = True
            break
        state = ControlState(
            t,
            RobotState.point_mass(x, v),
            HandEstimate(hand, t),
            goal,
            _I3,
            np.zeros(3),
        )
        out = ctrl.step(state)
        modes.append(out.mode.value)
        v = out.dq_radps[:3].copy()
        x_new = x + v * period_s
        min_d = min(min_d, _segment_min_distance(x, x_new, hand))
        x = x_new
        s = min(1.0, max(0.0, float((x - start) @ seg) / seg_len2))
        max_dev = max(max_dev, float(np.linalg.norm(x - (start + s * seg))))
        path.append(x.copy())
        t += period_s
    switches = sum(a != b for a, b in pairwise(modes))
    pts = np.array(path)
    arrival = arrival_time(np.arange(len(pts)) * period_s, pts, goal, 0.01)
    return SurrogateRun(
        min_d_ro_m=min_d,
        duration_s=arrival if arrival == arrival else timeout_s,
        max_deviation_m=max_dev,
        reached_goal=reached or float(np.linalg.norm(x - goal)) < 0.01,
        mode_switches=switches,
        free_drive="free_drive" in modes,
        path=pts,
    )
