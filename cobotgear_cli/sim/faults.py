"""Tracking faults injected between the tracker and the controller (``[faults]``).

Every fault is a list of time windows [start_s, end_s) in simulation time:

- ``dropouts``: the tracker reports no pose (``valid = False``);
- ``frozen``: the tracker keeps delivering its last sample, same value and same stamp;
- ``nonfinite``: the samples are NaN (odd ticks) or +inf (even ticks);
- ``outliers``: the samples jump by ``offset`` (m, base frame);
- ``latency_spikes``: the samples arrive ``extra_s`` later than usual (older stamps).

The controller sees only the result; the metrics use the true hand.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from cobotgear_cli.controller.state import HandEstimate
from cobotgear_cli.sim.human import HandMotion
from cobotgear_cli.sim.tracker import Tracker


class _F(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Window(_F):
    start_s: float = Field(ge=0.0, le=3600.0)
    end_s: float = Field(ge=0.0, le=3600.0)

    @model_validator(mode="after")
    def _order(self) -> Window:
        if self.end_s <= self.start_s:
            raise ValueError(f"end_s ({self.end_s}) must be after start_s ({self.start_s})")
        return self

    def active(self, t_s: float) -> bool:
        return self.start_s <= t_s < self.end_s


class Outlier(Window):
    offset: tuple[float, float, float] = (0.0, -0.3, 0.0)


class LatencySpike(Window):
    extra_s: float = Field(0.3, gt=0.0, le=60.0)


class FaultsConfig(_F):
    """``[faults]``: tracking faults, as time windows (s). Empty by default."""

    dropouts: tuple[Window, ...] = ()
    frozen: tuple[Window, ...] = ()
    nonfinite: tuple[Window, ...] = ()
    outliers: tuple[Outlier, ...] = ()
    latency_spikes: tuple[LatencySpike, ...] = ()

    @property
    def any(self) -> bool:
        return bool(
            self.dropouts or self.frozen or self.nonfinite or self.outliers or self.latency_spikes
        )


class FaultyTracker:
    """Wraps a tracker and applies the configured faults to what it delivers."""

    def __init__(self, inner: Tracker, faults: FaultsConfig):
        self.inner = inner
        self.faults = faults
        self.name = inner.name
        self.injected_ticks = 0
        self._last: HandEstimate | None = None
        self._tick = 0

    def reset(self, seed: int) -> None:
        self.inner.reset(seed)
        self.injected_ticks = 0
        self._last = None
        self._tick = 0

    def active(self, t_s: float) -> bool:
        f = self.faults
        return any(
            w.active(t_s)
            for group in (f.dropouts, f.frozen, f.nonfinite, f.outliers, f.latency_spikes)
            for w in group
        )

    def measure(self, t_s: float, motion: HandMotion) -> HandEstimate:
        f = self.faults
        self._tick += 1
        faulty = self.active(t_s)
        if faulty:
            self.injected_ticks += 1
        if self._last is not None and any(w.active(t_s) for w in f.frozen):
            return self._last
        extra = sum(w.extra_s for w in f.latency_spikes if w.active(t_s))
        est = self.inner.measure(t_s - extra, motion) if extra else self.inner.measure(t_s, motion)
        p = est.position_in_base
        for w in f.outliers:
            if w.active(t_s):
                p = p + np.array(w.offset)
        if any(w.active(t_s) for w in f.nonfinite):
            bad = math.nan if self._tick % 2 else math.inf
            p = np.full(3, bad)
        valid = not any(w.active(t_s) for w in f.dropouts)
        out = HandEstimate(p, est.stamp_s, valid)
        self._last = out
        return out
