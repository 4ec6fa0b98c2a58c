"""Claim C5's measures on synthetic paths: a circle gives its radius, a V a small one,
and the period-averaged acceleration of a circle at v is v^2 / r."""

import math

import numpy as np
import pytest

from cobotgear_cli.analysis.smoothness import (
    ARC_WINDOW_M,
    RADIUS_CAP_M,
    period_acceleration,
    radius_of_curvature_xy,
    smoothness,
)

V = 0.2  # m/s, v_max of section III
T = 0.1  # s, the control period


def _circle(r_m: float, dt_s: float = 0.05, turns: float = 0.5):
    t = np.arange(0.0, turns * 2 * math.pi * r_m / V, dt_s)
    phi = V * t / r_m
    pts = np.column_stack([r_m * np.cos(phi), r_m * np.sin(phi), np.full_like(t, 0.7)])
    return t, pts


def _v_path(turn_deg: float, dt_s: float = 0.05):
    """Straight at v_max, a corner turning by ``turn_deg``, straight again."""
    n = 30
    d1 = np.array([1.0, 0.0, 0.0])
    a = math.radians(turn_deg)
    d2 = np.array([math.cos(a), math.sin(a), 0.0])
    step = V * dt_s
    first = [i * step * d1 for i in range(n)]
    corner = first[-1]
    second = [corner + (i + 1) * step * d2 for i in range(n)]
    pts = np.array(first + second)
    return np.arange(len(pts)) * dt_s, pts


@pytest.mark.parametrize("r_m", [0.05, 0.08, 0.15, 0.4])
def test_circle_gives_its_radius(r_m):
    _, pts = _circle(r_m)
    radius = radius_of_curvature_xy(pts)
    # three points of a circle span exactly that circle, whatever the sampling
    assert np.nanmin(radius) == pytest.approx(r_m, rel=1e-9)
    assert np.nanmax(radius) == pytest.approx(r_m, rel=1e-9)


def test_circle_acceleration_is_v2_over_r():
    r_m = 0.08
    t, pts = _circle(r_m)
    acc = period_acceleration(t, pts, T)
    theta = V * T / r_m  # the exact second difference: 2 r (1 - cos theta) / T^2
    exact = 2 * r_m * (1 - math.cos(theta)) / T**2
    assert np.nanmax(acc) == pytest.approx(exact, rel=1e-6)
    assert exact == pytest.approx(V**2 / r_m, rel=theta**2 / 12 + 1e-6)


@pytest.mark.parametrize("turn_deg", [30.0, 60.0, 90.0])
def test_v_gives_a_small_radius(turn_deg):
    """Negative control: a corner reads at most a / (2 sin(turn / 2)) with a the half
    window plus one sample step (the window is at least the arc, up to a step more on
    each side), below C5's 80 mm for every turn of 30 deg or more."""
    _, pts = _v_path(turn_deg)
    r = float(np.nanmin(radius_of_curvature_xy(pts)))
    a = ARC_WINDOW_M / 2 + V * 0.05
    assert r <= a / (2 * math.sin(math.radians(turn_deg) / 2)) * (1 + 1e-9)
    assert r < 0.08


def test_v_acceleration_is_the_velocity_jump_over_the_period():
    t, pts = _v_path(60.0)
    # a 60 deg turn at v is a velocity jump of v: averaged over T, v / T at least / 2
    assert np.nanmax(period_acceleration(t, pts, T)) > 0.5 * V / T


def test_straight_path_is_capped_and_sampling_jitter_does_not_make_a_radius():
    rng = np.random.default_rng(0)
    t = np.arange(0.0, 3.0, 0.05)
    pts = np.column_stack([V * t, np.zeros_like(t), np.zeros_like(t)])
    assert np.nanmin(radius_of_curvature_xy(pts)) == RADIUS_CAP_M
    # a robot at rest jittering by 0.1 mm: the arc window is never filled, no radius
    still = rng.normal(0.0, 1e-4, size=(60, 3))
    assert np.isnan(radius_of_curvature_xy(still)).all()


def test_smoothness_reads_only_avoiding_samples():
    t, pts = _v_path(90.0)
    avoiding = np.zeros(len(t), dtype=bool)
    assert math.isnan(smoothness(t, pts, avoiding, T).min_radius_m)
    avoiding[:10] = True  # only the straight part before the corner
    s = smoothness(t, pts, avoiding, T)
    assert s.min_radius_m == RADIUS_CAP_M and s.max_accel_mps2 == pytest.approx(0.0, abs=1e-9)
    avoiding[:] = True
    s = smoothness(t, pts, avoiding, T)
    assert s.min_radius_m < 0.02 and s.max_accel_mps2 > 1.0
