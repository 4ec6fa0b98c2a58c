"""How soft an avoidance is: the XY path's radius of curvature and the TCP acceleration
while avoiding (claim C5, docs/calibration.md).

The paper says the robot "avoids the obstacle with a soft circular trajectory" (section II)
and generates "smooth collision-free trajectories" (abstract). Two numbers per run:

- **Radius of curvature** of the XY path, over an arc window: at each sample i, the
  circle through the samples j < i < k that are the nearest ones at least ``window_m / 2``
  of path length before and after it (the circumradius of the three points). A circle
  gives its radius exactly, whatever the sampling; a corner with turning angle phi gives
  about (window / 2) / (2 sin(phi / 2)): 14 mm for a 90 deg corner with the 40 mm window.
  The window is in path length, not in time, so that a slow robot's sub-millimetre
  jitter does not make a tiny radius; 40 mm is two control periods at v_max (2 x 0.1 s x
  0.2 m/s), the finest turn the 10 Hz command can shape.
- **Acceleration** averaged over the control period T: |x(t + T) - 2 x(t) + x(t - T)| / T^2,
  the acceleration weighted by a triangle of half-width T around t (the speedj ramp makes
  the instantaneous value meaningless). On a circle of radius r at speed v it is
  v^2 / r (1 - (vT / r)^2 / 12): 0.5 % below v^2 / r at r = 80 mm.

Both are taken at the samples of the avoidance modes only (``avoiding``); NaN when the run
never avoids.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: The arc window of the radius of curvature: two control periods at v_max (m).
ARC_WINDOW_M = 0.04
#: Radii are reported up to this (m): a straight stretch reads as this, not inf.
RADIUS_CAP_M = 10.0


@dataclass(frozen=True, slots=True)
class Smoothness:
    """The smallest XY radius of curvature (m) and the peak period-averaged TCP
    acceleration (m/s^2) while avoiding; NaN when there is no avoidance sample."""

    min_radius_m: float
    max_accel_mps2: float


def circumradius(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Radius of the circle through three 2-D points per row (N x 2 each): inf for
    collinear points, 0 when two of them coincide and the third does not."""
    ab = np.linalg.norm(b - a, axis=-1)
    bc = np.linalg.norm(c - b, axis=-1)
    ca = np.linalg.norm(a - c, axis=-1)
    cross = np.abs((b - a)[..., 0] * (c - a)[..., 1] - (b - a)[..., 1] * (c - a)[..., 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        r = ab * bc * ca / (2.0 * cross)
    return np.where(cross > 0.0, r, np.inf)


def radius_of_curvature_xy(points: np.ndarray, window_m: float = ARC_WINDOW_M) -> np.ndarray:
    """Radius of curvature (m) of the XY path at each sample of ``points`` (N x 2 or 3),
    over an arc window of at least ``window_m``, capped at :data:`RADIUS_CAP_M`; NaN at
    samples with less than half a window of path before or after them."""
    xy = np.asarray(points, dtype=float)[:, :2]
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    half = 0.5 * window_m
    # j: the last sample at least half a window before; k: the first at least half after
    j = np.searchsorted(s, s - half, side="right") - 1
    k = np.searchsorted(s, s + half, side="left")
    ok = (j >= 0) & (k < len(s)) & (s - half >= 0.0) & (s + half <= s[-1])
    out = np.full(len(s), np.nan)
    if ok.any():
        i = np.nonzero(ok)[0]
        out[i] = np.minimum(circumradius(xy[j[i]], xy[i], xy[k[i]]), RADIUS_CAP_M)
    return out


def period_acceleration(t_s: np.ndarray, points: np.ndarray, period_s: float) -> np.ndarray:
    """|x(t + T) - 2 x(t) + x(t - T)| / T^2 at each sample (m/s^2), positions at t +- T
    interpolated linearly in time; NaN where t +- T leaves the samples."""
    t = np.asarray(t_s, dtype=float)
    x = np.asarray(points, dtype=float)
    out = np.full(len(t), np.nan)
    ok = (t - period_s >= t[0] - 1e-9) & (t + period_s <= t[-1] + 1e-9)
    if not ok.any():
        return out
    ti = t[ok]
    before = np.column_stack([np.interp(ti - period_s, t, x[:, d]) for d in range(x.shape[1])])
    after = np.column_stack([np.interp(ti + period_s, t, x[:, d]) for d in range(x.shape[1])])
    out[ok] = np.linalg.norm(after - 2.0 * x[ok] + before, axis=1) / period_s**2
    return out


def smoothness(
    t_s: np.ndarray,
    points: np.ndarray,
    avoiding: np.ndarray,
    period_s: float,
    window_m: float = ARC_WINDOW_M,
) -> Smoothness:
    """C5's two numbers for one path: ``points`` (N x 3, m) at times ``t_s`` (N, s),
    ``avoiding`` (N, bool) the samples in an avoidance mode, ``period_s`` the control
    period the acceleration is averaged over."""
    mask = np.asarray(avoiding, dtype=bool)
    if not mask.any():
        return Smoothness(float("nan"), float("nan"))
    radius = radius_of_curvature_xy(points, window_m)[mask]
    accel = period_acceleration(t_s, points, period_s)[mask]
    r = radius[~np.isnan(radius)]
    a = accel[~np.isnan(accel)]
    return Smoothness(
        float(r.min()) if len(r) else float("nan"),
        float(a.max()) if len(a) else float("nan"),
    )
