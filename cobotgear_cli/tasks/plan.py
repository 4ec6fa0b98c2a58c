"""A task as data: the TCP's goals in order, the action to take on reaching each, and what
the person does and carries (pick and place). Built by ``tasks/goals.py`` and
``tasks/pick_place.py``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True)
class Segment:
    """One minimum-jerk move of the hand from ``p0`` to ``p1`` (base frame, m) starting at
    ``t0_s`` for ``duration_s`` (the motion that plays it: ``sim/human.py``)."""

    t0_s: float
    duration_s: float
    p0: np.ndarray
    p1: np.ndarray


@dataclass(frozen=True, slots=True)
class Attach:
    """Switch the suction on and hold the object ``name``."""

    name: str


@dataclass(frozen=True, slots=True)
class Release:
    """Switch the suction off."""


#: What the robot does on reaching a goal (None: nothing).
Action = Attach | Release | None


@dataclass(frozen=True, slots=True)
class Carry:
    """The human carries ``name`` from ``t0_s`` to ``t1_s``; it ends at ``drop_at`` (base
    frame, m) in the human's box."""

    name: str
    t0_s: float
    t1_s: float
    drop_at: tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class TaskPlan:
    """The TCP's goals (base frame, m), the action on reaching each, and what the human
    carries."""

    goals: tuple[np.ndarray, ...]
    actions: tuple[Action, ...]
    carries: tuple[Carry, ...] = ()

    def __post_init__(self) -> None:
        if not self.goals or len(self.goals) != len(self.actions):
            raise ValueError("a task plan needs one action per goal and at least one goal")
