"""The output contract of a run or sweep directory, written atomically:

- ``DIR/runs/<run_id>/trace.csv`` (and ``baseline_trace.csv`` for the tasks),
  ``contacts.csv`` (one row per robot-human contact event, ``safety/pfl.py``),
  ``animation.gif`` with ``--render``, ``meta.json`` (effective config, seed, versions,
  commit, ``config_hash``, the summary row) and ``manifest.json`` (sizes and SHA-256 of
  the others) written last, all in a temporary folder renamed into place when complete
  (``study/atomic.py``);
- ``DIR/figures/scene.png`` for the tasks;
- ``DIR/summary.csv``: one row per finished run, in plan order.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from cobotgear_cli.outputs import atomic_write_csv, git_commit, package_versions, write_json
from cobotgear_cli.safety.pfl import CONTACT_COLUMNS
from cobotgear_cli.study.atomic import staged_dir
from cobotgear_cli.study.identity import code_sha256, input_files
from cobotgear_cli.study.manifest import write_folder_manifest
from cobotgear_cli.study.road import RunResult, RunSpec


def run_meta(spec: RunSpec, sweep: str, tcp_offset: tuple[float, float, float]) -> dict:
    """``meta.json`` of one run: what it was and what made it."""
    return {
        "run_id": spec.run_id,
        "experiment": spec.experiment,
        "scenario": spec.scenario.model_dump(mode="json"),
        "sweep": sweep,
        "seed": spec.seed,
        "config": spec.config.model_dump(mode="json"),
        "tcp_offset": list(tcp_offset),
        "frames": "positions in UR base frame (URDF link 'base'), m; tcp_offset in flange frame",
        "versions": package_versions(),
        "git_commit": git_commit(),
        "config_hash": spec.config_hash,
        "code_sha256": code_sha256(),
        "inputs": input_files(spec.config),
    }


def write_run(out: Path, spec: RunSpec, res: RunResult, sweep: str) -> None:
    """Write one run's folder (and the task's scene picture) under ``out``: all of it or,
    on a failure, nothing (the previous folder of that run stays)."""
    with staged_dir(out / "runs" / spec.run_id) as run_dir:
        _write_files(out, run_dir, spec, res, sweep)


def _write_files(out: Path, run_dir: Path, spec: RunSpec, res: RunResult, sweep: str) -> None:
    outcome = res.outcome
    atomic_write_csv(run_dir / "trace.csv", outcome.trace)
    events = [e.as_row() for e in outcome.contact_events]
    atomic_write_csv(run_dir / "contacts.csv", pd.DataFrame(events, columns=CONTACT_COLUMNS))
    if res.baseline is not None:
        atomic_write_csv(run_dir / "baseline_trace.csv", res.baseline.trace)
    media = outcome.media
    if media.frames or media.snapshot is not None:
        from cobotgear_cli.sim.render import save_gif, save_png

        if media.frames:
            save_gif(run_dir / "animation.gif", list(media.frames), spec.config.sim.render_fps)
        if media.snapshot is not None:
            save_png(out / "figures" / "scene.png", media.snapshot)
    meta = run_meta(spec, sweep, outcome.tcp_offset)
    row = {k: None if v != v else v for k, v in res.summary.as_row().items()}  # NaN: null
    write_json(run_dir / "meta.json", {**meta, "summary": row})
    write_folder_manifest(run_dir, spec.config_hash)


def write_summary(out: Path, rows: dict[str, dict], order: dict[str, int]) -> None:
    """``summary.csv``: the rows in plan order."""
    ordered = [rows[k] for k in sorted(rows, key=order.__getitem__)]
    atomic_write_csv(out / "summary.csv", pd.DataFrame(ordered))
