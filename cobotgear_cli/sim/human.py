"""The human: where the hand really is (ground truth), over time.

Issue 2 needs a static hand; moving hands plug in as other :class:`HandMotion` classes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np


class HandMotion(Protocol):
    """Ground-truth hand centre (m, base frame) as a function of time (s)."""

    def position_at(self, t_s: float) -> np.ndarray: ...


@dataclass(frozen=True, slots=True)
class StaticHand:
    """A hand that stays at one position (the paper's section III placements)."""

    position_in_base: tuple[float, float, float]

    def position_at(self, t_s: float) -> np.ndarray:
        return np.array(self.position_in_base, dtype=float)
