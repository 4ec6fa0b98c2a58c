"""A run's result does not depend on the runs its process simulated before it.

Every worker reuses one PyBullet world (building one costs about 0.3 s), and the
whole-arm bodies are added and removed per episode. With PyBullet's unsorted overlapping
pairs the contact solve order followed the pair cache's history, so a mocap episode in
which the body throws its arm into the robot gave another path after another episode
(113 m fresh, 171 m after episode 100). The world sorts the pairs (``sim/world.py``);
the negative control switches the sorting off and must see the history leak in.
"""

from __future__ import annotations

import math

import pybullet as pb
import pytest

from cobotgear_cli.sim import setup
from cobotgear_cli.study.episode_run import episode_config, run_episode
from cobotgear_cli.study.episodes import episode_jobs
from cobotgear_cli.study.request import EvaluationRequest

#: a mocap episode whose contacts are chaotic enough to show a different solve order
PROBE, BEFORE = 101, 100


@pytest.fixture(scope="module")
def jobs():
    want = {PROBE, BEFORE}
    return {
        j.episode: j
        for j in episode_jobs(EvaluationRequest("triangle", PROBE + 1, ("none",)))
        if j.episode in want
    }


def _fresh_world(job, sorted_pairs: bool) -> None:
    """Drop the process's cached worlds, so the next run builds a new one (the old clients
    stay connected: their shape ids stay valid for nothing else)."""
    setup.forget_worlds()
    world = setup.world_for(episode_config(job))
    pb.setPhysicsEngineParameter(
        deterministicOverlappingPairs=int(sorted_pairs), physicsClientId=world.client
    )


def _fresh_then_after(jobs, sorted_pairs: bool):
    _fresh_world(jobs[PROBE], sorted_pairs)
    fresh = run_episode(jobs[PROBE])
    run_episode(jobs[BEFORE])
    after = run_episode(jobs[PROBE])
    setup.forget_worlds()
    return fresh, after


def _same(a: dict, b: dict) -> bool:
    """Equal rows, NaN equal to NaN (an unfinished task has no task time)."""

    def eq(x, y):
        both_nan = isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y)
        return both_nan or x == y

    return a.keys() == b.keys() and all(eq(a[k], b[k]) for k in a)


def test_the_probe_is_a_mocap_episode_with_contacts(jobs):
    assert jobs[PROBE].kind == "mocap"


def test_an_episode_gives_the_same_row_after_another(jobs):
    fresh, after = _fresh_then_after(jobs, sorted_pairs=True)
    assert fresh["collisions"] > 0
    assert _same(after, fresh)


def test_negative_control_unsorted_pairs_leak_the_history(jobs):
    fresh, after = _fresh_then_after(jobs, sorted_pairs=False)
    assert not _same(after, fresh)
