"""Yielding human bodies: held to their poses without sagging, trailing a moving pose by
LAG_STEPS physics steps, and yielding to a push beyond the bounded hold force (while a
kinematic body does not yield at all: the negative control)."""

import numpy as np
import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.safety.limits import REGION_LIMITS
from cobotgear_cli.sim.bullet import pb
from cobotgear_cli.sim.human_bodies import LAG_STEPS
from cobotgear_cli.sim.setup import forget_worlds, world_for

HAND = np.array([0.0, 1.3, 0.6])  # base frame, m: well away from the robot below
Q_AWAY = np.array([0.0, -1.5, 0.0, 0.0, 0.0, 0.0])


@pytest.fixture(scope="module", autouse=True)
def fresh_world_after():
    """These tests configure and push the shared world's bodies by hand: later tests in
    this process get a new world."""
    yield
    forget_worlds()


def world(yielding: bool, hold_n: float = 320.0):
    w = world_for(load_config("triangle"))
    w.human.configure(yielding, hold_n, 0.5, 0.1)
    w.reset(Q_AWAY, HAND, 0.04, (HAND + np.array([0.0, 0.25, -0.1]), 0.035, 0.25))
    return w


def where(w, body) -> np.ndarray:
    return np.array(pb.getBasePositionAndOrientation(body, physicsClientId=w.client)[0])


def test_the_default_hold_force_is_twice_the_largest_quasi_static_limit():
    largest = max(r.force_quasi_static_n for r in REGION_LIMITS.values())
    assert load_config("triangle").human.hold_force_n == pytest.approx(2.0 * largest)


def test_a_held_body_does_not_sag():
    """Gravity is cancelled: 2 s held by the constraints alone moves no body by a um."""
    w = world(True)
    before = [where(w, b) for b in (w.human.hand, w.human.forearm)]
    for _ in range(480):
        w.step()
    for b, p0 in zip((w.human.hand, w.human.forearm), before, strict=True):
        assert np.linalg.norm(where(w, b) - p0) < 1e-6


def test_a_driven_body_trails_a_constant_speed_pose_by_lag_steps():
    w = world(True)
    dt, v = w.human.dt_s, 1.0
    for k in range(120):
        w.human.steer(k * dt, True)
        w.human.move_hand(HAND + np.array([v * k * dt, 0.0, 0.0]))
        w.step()
    lag_m = HAND[0] + v * 119 * dt - w.world_to_base(where(w, w.human.hand))[0]
    assert lag_m == pytest.approx(LAG_STEPS * v * dt, abs=1e-4)


@pytest.mark.parametrize("push_factor, yields", [(0.5, False), (2.0, True)])
def test_a_push_beyond_the_hold_force_moves_the_body(push_factor, yields):
    """A push of half the hold force (per axis) moves the hand by well under a mm; one of
    twice the hold force carries it off (the bounded force is reached)."""
    w = world(True, 320.0)
    hand = w.human.hand
    p0 = where(w, hand)
    for _ in range(48):  # 0.2 s
        pb.applyExternalForce(
            hand,
            -1,
            [push_factor * 320.0, 0.0, 0.0],
            where(w, hand).tolist(),
            pb.WORLD_FRAME,
            physicsClientId=w.client,
        )
        w.step()
    moved = float(np.linalg.norm(where(w, hand) - p0))
    # (2 - 1) * 320 N on 0.6 kg for 0.2 s: 0.5 a t^2 = 10.7 m; a held hand: under 1 mm
    assert (moved > 1.0) if yields else (moved < 1e-3)


def test_a_kinematic_body_does_not_yield_to_any_push():
    """The negative control: ``human.yielding = false`` bodies are static (mass 0)."""
    w = world(False)
    hand = w.human.hand
    p0 = where(w, hand)
    for _ in range(48):
        pb.applyExternalForce(
            hand, -1, [1e4, 0.0, 0.0], p0.tolist(), pb.WORLD_FRAME, physicsClientId=w.client
        )
        w.step()
    assert np.array_equal(where(w, hand), p0)
