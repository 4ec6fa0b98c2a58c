"""The evaluation's walk past (the ``walk_past`` episodes of ``study/crossing.py``): the
DeepMimic walk, played by the ``mocap`` kind, timed to pass the TCP's nominal position
(``sim/intercept.py``) at a time uniform in the task."""

from __future__ import annotations

from typing import Any

import numpy as np

from cobotgear_cli.sim.intercept import NominalPath
from cobotgear_cli.sim.motions.base import rounded

#: The DeepMimic walk's speed at speed scale 1: 1.24 m per 1.27 s cycle (measured from the
#: clip's root displacement, docs/trackers.md).
WALK_SPEED_MPS = 0.976


def draw_walk(rng: np.random.Generator, path: NominalPath) -> list[tuple[str, Any]]:
    """The overrides of one walk past: speed, direction, line and start."""
    scale = rounded(rng.uniform(0.8, 1.3), 3)
    t_cross = float(rng.uniform(1.5, max(2.0, path.end_s - 1.0)))
    direction = 1.0 if rng.uniform() < 0.5 else -1.0
    tcp = path.at("tcp", t_cross)
    y_line = tcp[1] + float(rng.uniform(-0.05, 0.25))
    x0 = tcp[0] - direction * scale * WALK_SPEED_MPS * t_cross
    return [
        ("human.motion", "mocap"),
        ("human.mocap.clip", "walk"),
        ("human.mocap.speed_scale", scale),
        ("human.mocap.placement.position", [rounded(x0, 4), rounded(y_line, 4)]),
        ("human.mocap.placement.facing_deg", 0.0 if direction > 0 else 180.0),
    ]
