"""A human farther than the contact margin is placed at the trace samples only, not every
physics step (``sim/loop.py``), and contacts are queried only near the robot: both must
leave a run's row unchanged to the bit. Checked on a crossing episode with contacts by
widening the margin so that everything runs every step; the negative control shrinks it
below zero, so that the human moves only at the samples and no contact is watched, and
the row must change.

Exact for kinematic human bodies (``human.yielding = false``), which this test uses. A
yielding body (I30) is driven by its constraint near the robot, four steps behind its pose,
and put at its pose when far: there the choice of "near" is part of the model, not an
optimization, and the trace's clearance moves with it."""

from __future__ import annotations

import math

import pytest

from cobotgear_cli.sim import loop
from cobotgear_cli.study.episode_run import run_episode
from cobotgear_cli.study.episodes import episode_jobs
from cobotgear_cli.study.request import EvaluationRequest

#: an intercept aimed at the TCP with robot-moving contacts
EPISODE = 2
#: free drive on the printed distance (I27): with the surface gap this intercept meets free
#: drive before the tool and has no contact left to watch
PRINTED_FREE_DRIVE = ("controller.free_drive_distance=centre", "human.yielding=false")


@pytest.fixture(scope="module")
def job():
    req = EvaluationRequest("triangle", EPISODE + 1, ("cobotgear",), sets=PRINTED_FREE_DRIVE)
    return list(episode_jobs(req))[EPISODE]


def _row(job, monkeypatch, margin_m: float | None):
    if margin_m is not None:
        monkeypatch.setattr(loop, "contact_margin_m", lambda cfg, hand: margin_m)
    row = run_episode(job)
    monkeypatch.undo()
    return row


def _same(a: dict, b: dict) -> bool:
    def eq(x, y):
        nan = isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y)
        return nan or x == y

    return a.keys() == b.keys() and all(eq(a[k], b[k]) for k in a)


def test_placing_the_far_human_at_the_samples_only_changes_nothing(job, monkeypatch):
    lazy = _row(job, monkeypatch, None)
    assert lazy["collisions"] > 0 and lazy["robot_moving_contacts"] > 0
    every_step = _row(job, monkeypatch, 10.0)  # always "near": moved and watched each step
    assert _same(lazy, every_step)


def test_negative_control_a_human_never_near_changes_the_row(job, monkeypatch):
    lazy = _row(job, monkeypatch, None)
    never = _row(job, monkeypatch, -1.0)
    assert not _same(lazy, never)
