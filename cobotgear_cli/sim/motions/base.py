"""What every motion module of ``sim/motions/`` implements: ``build(section, context)``,
the motion from its kind's config section (``config/motions.py``) and the run's context.
The motion it returns is a ``HandMotion`` (``sim/human.py``): the pose of every body at
time t, whether it is static, the scene objects it carries, its own peak speed and
forearm length."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from cobotgear_cli.config import ExperimentConfig, Placement
from cobotgear_cli.sim.human import HandMotion
from cobotgear_cli.sim.pose import BodyOffsets


@dataclass(frozen=True, slots=True)
class MotionContext:
    """The run a motion is built for: its config, hand placement and seed, and where the
    whole-arm bodies sit relative to the elbow (``[human.whole_arm]``)."""

    config: ExperimentConfig
    scenario: Placement
    seed: int
    offsets: BodyOffsets


#: ``build(section, context)`` of one motion kind.
Build = Callable[[Any, MotionContext], HandMotion]


def rounded(x: float, digits: int) -> float:
    """``x`` to ``digits`` decimals, as the overrides of a drawn episode carry it."""
    return float(f"{x:.{digits}f}")


def choice(rng: np.random.Generator, table: tuple[tuple[str, float], ...]) -> str:
    """One name of ``table`` ((name, share), ...) drawn by its shares."""
    names = [n for n, _ in table]
    return names[int(rng.choice(len(names), p=[w for _, w in table]))]
