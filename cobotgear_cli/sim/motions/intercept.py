"""The evaluation's reaching people (the ``intercept``, ``handover`` and ``worst_case``
episodes of ``study/crossing.py``): minimum-jerk reaches from the rest position planned
against the robot's nominal path (``sim/intercept.py``), played by the ``reaches`` kind.

:func:`plan_reach` plans one reach that arrives at a robot point's nominal position at a
chosen time, no faster than the human's peak speed allows (peak 1.875 D / T, Flash &
Hogan 1985); :func:`draw_reaches` draws an episode's reaches from its generator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cobotgear_cli.sim.intercept import NominalPath
from cobotgear_cli.sim.motions.base import choice

#: Minimum-jerk peak speed = PEAK_FACTOR * distance / duration.
PEAK_FACTOR = 1.875
#: Aim points of the intercept reaches and their shares.
INTERCEPT_POINTS = (("tcp", 0.60), ("wrist", 0.25), ("forearm", 0.15))
#: ISO 13855 approach speeds (m/s): 1.6 (walking), 2.0 (arm within 500 mm).
ISO_13855_SPEEDS = (1.6, 2.0)
#: Reaches per intercept, handover or worst-case episode: 1 to this many (uniform), so that
#: an episode's contact is not a near-certainty for every controller.
MAX_REACHES = 3
#: Longest hand travel from the rest position, m: a step in and a full arm (the scripted
#: body translates with the hand, so a farther target would carry the torso in with it);
#: farther targets are skipped.
MAX_REACH_M = 1.1
#: Peak speed of the ordinary reaches, m/s (ISO 13855's walking speed, the config default).
REACH_SPEED_MPS = 1.6


def min_duration_s(rest: np.ndarray, target: np.ndarray, max_speed_mps: float) -> float:
    """The shortest minimum-jerk reach from ``rest`` to ``target`` within the speed."""
    return PEAK_FACTOR * float(np.linalg.norm(target - rest)) / max_speed_mps


def _up(x: float, digits: int = 3) -> float:
    """``x`` rounded up to ``digits`` decimals."""
    f = 10.0**digits
    return math.ceil(x * f - 1e-6) / f


@dataclass(frozen=True, slots=True)
class PlannedReach:
    """A reach as ``[[human.reaches]]`` takes it, and the time the hand arrives (s)."""

    start_s: float
    target: tuple[float, float, float]
    duration_s: float
    dwell_s: float

    @property
    def arrive_s(self) -> float:
        return self.start_s + self.duration_s

    @property
    def end_s(self) -> float:
        """When the hand is back at rest."""
        return self.start_s + 2.0 * self.duration_s + self.dwell_s

    def as_override(self) -> dict[str, object]:
        return {
            "start_s": self.start_s,
            "target": list(self.target),
            "duration_s": self.duration_s,
            "dwell_s": self.dwell_s,
        }


def plan_reach(
    path: NominalPath,
    point: str,
    rest: np.ndarray,
    window_s: tuple[float, float],
    *,
    duration_s: float,
    dwell_s: float,
    max_speed_mps: float,
    offset: np.ndarray | None = None,
) -> PlannedReach:
    """A reach that starts no earlier than ``not_before_s`` and arrives at ``point``'s
    nominal position (plus ``offset``) at its arrival time, lasting ``duration_s`` or,
    when that would exceed ``max_speed_mps``, as long as the speed needs. The arrival
    is ``arrive_s`` unless the reach would then start too early; it is then moved
    later until the reach fits; ``window_s`` = (``not_before_s``, ``arrive_s``). Times are
    rounded to ms, the target to 0.1 mm."""
    not_before_s, arrive_s = window_s
    off = np.zeros(3) if offset is None else offset
    ta = max(arrive_s, not_before_s + duration_s)
    for _ in range(100):
        target = np.round(path.at(point, ta) + off, 4)
        dur = _up(max(duration_s, min_duration_s(rest, target, max_speed_mps)))
        if ta - dur >= not_before_s - 1e-9:
            start = round(ta - dur, 3)
            if start < not_before_s:
                start = _up(not_before_s)
            target = np.round(path.at(point, start + dur) + off, 4)
            dur = _up(max(dur, min_duration_s(rest, target, max_speed_mps)))
            return PlannedReach(start, tuple(float(v) for v in target), dur, round(dwell_s, 3))  # type: ignore[arg-type]
        ta = not_before_s + dur
    raise ValueError(f"no reach to {point} fits after {not_before_s:g} s")  # pragma: no cover


def draw_reaches(
    kind: str, rng: np.random.Generator, path: NominalPath, rest: np.ndarray
) -> tuple[list[PlannedReach], float]:
    """The reaches of an intercept, handover or worst-case episode from ``rest``, and
    their peak speed (m/s)."""
    speed = float(rng.choice(ISO_13855_SPEEDS)) if kind == "worst_case" else REACH_SPEED_MPS
    out: list[PlannedReach] = []
    count = int(rng.integers(1, MAX_REACHES + 1))
    cursor = float(rng.uniform(0.5, 6.0))
    while len(out) < count:
        if kind == "handover":
            t_pass = cursor + float(rng.uniform(1.5, 4.0))
            early = float(rng.uniform(0.5, 2.0))
            dur = float(rng.uniform(1.0, 1.6))
            dwell = early + float(rng.uniform(1.0, 3.0))
            window = (cursor, t_pass - early)
            r = plan_reach(
                path, "tcp", rest, window, duration_s=dur, dwell_s=dwell, max_speed_mps=speed
            )
        elif kind == "intercept":
            point = choice(rng, INTERCEPT_POINTS)
            lead = float(rng.uniform(0.3, 1.0))
            dwell = float(rng.uniform(0.2, 0.8))
            window = (cursor, cursor + lead)
            r = plan_reach(
                path, point, rest, window, duration_s=lead, dwell_s=dwell, max_speed_mps=speed
            )
        else:  # worst case: as fast as the approach speed allows
            point = "tcp" if rng.uniform() < 0.6 else "wrist"
            dwell = float(rng.uniform(0.2, 0.8))
            window = (cursor, cursor + 0.06)
            r = plan_reach(
                path, point, rest, window, duration_s=0.06, dwell_s=dwell, max_speed_mps=speed
            )
        if r.arrive_s > path.end_s:
            break
        if float(np.linalg.norm(np.subtract(r.target, rest))) > MAX_REACH_M:
            cursor += 0.5  # out of the person's reach from where they stand: a bit later
            continue
        out.append(r)
        cursor = r.end_s + float(rng.uniform(1.0, 6.0))
    return out, speed
