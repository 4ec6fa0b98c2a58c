"""Trackers: what the controller sees of the hand. The metrics use the ground truth.

This is the one seam through which the controller reads the hand; the HTC Vive and
AntiLatency models plug in here as other :class:`Tracker` classes.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from cobotgear_cli.controller.state import HandEstimate


class Tracker(Protocol):
    def reset(self, seed: int) -> None: ...

    def measure(self, t_s: float, true_position_in_base: np.ndarray) -> HandEstimate: ...


class IdealTracker:
    """Reports the true hand centre with no latency or noise."""

    name = "ideal"

    def reset(self, seed: int) -> None:
        return None

    def measure(self, t_s: float, true_position_in_base: np.ndarray) -> HandEstimate:
        return HandEstimate(np.array(true_position_in_base, dtype=float), t_s, True)
