"""How long an evaluation will take, said before it starts: its runs (episodes x
controllers x cells, plus the baselines it simulates) at a measured cost per run.

The cost is one constant, :data:`SECONDS_PER_RUN`: the wall time of one (episode,
controller) run on one worker, measured on 2 cores with ``--workers 2`` (the default
``evaluate --episodes 20``, 180 runs in about 7 minutes: 420 s x 2 workers / 180 runs).
Runs differ (a run that ends early costs less, a busy machine more), so it is a rough
figure, not a promise."""

from __future__ import annotations

import os
from dataclasses import dataclass

from cobotgear_cli.study.evaluate import baseline_runs
from cobotgear_cli.study.request import EvaluationRequest

#: Seconds of wall time per (episode, controller) run and worker, measured on 2 cores.
SECONDS_PER_RUN = 4.7


@dataclass(frozen=True, slots=True)
class Estimate:
    """The runs an evaluation will simulate and its expected wall time (s)."""

    runs: int
    baselines: int
    kept: int
    parallel: int
    seconds: float


def estimate(req: EvaluationRequest, kept: int = 0, cores: int | None = None) -> Estimate:
    """The runs of ``req`` still to do (``kept`` rows of a resume are not) and their
    wall time with ``req.workers`` processes on ``cores`` (default: this machine's)."""
    todo = req.runs - kept + baseline_runs(req)
    parallel = max(1, min(req.workers, cores or os.cpu_count() or 1, max(1, todo)))
    seconds = todo * SECONDS_PER_RUN / parallel
    return Estimate(req.runs - kept, baseline_runs(req), kept, parallel, seconds)
