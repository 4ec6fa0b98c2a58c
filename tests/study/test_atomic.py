"""A failed write leaves the old run or the new one, never a mixture."""

import errno
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.study import writing
from cobotgear_cli.study.atomic import recover, staged_dir
from cobotgear_cli.study.manifest import MANIFEST, verified
from cobotgear_cli.study.runs import execute, plan

ROOT = Path(__file__).resolve().parents[2]
FAST = ["task.timeout_s=6"]


def _plan(out, controller="cobotgear"):
    cfg = load_config("point-to-point", FAST, {"controller.kind": controller})
    return plan(cfg, out, sweep="d_at", values=[0.2])


def _state(out: Path) -> dict[str, bytes]:
    return {
        str(f.relative_to(out)): f.read_bytes()
        for f in sorted(out.rglob("*"))
        if f.is_file() and f.name != ".cobotgear.lock"
    }


def test_a_write_failing_mid_run_leaves_the_old_run(tmp_path, monkeypatch):
    out = tmp_path / "x"
    old = _plan(out)
    execute(old, workers=1)
    before = _state(out)
    real = writing.atomic_write_csv

    def full_disk(path, df):
        if path.name == "baseline_trace.csv" or path.name == "trace.csv":
            real(path, df)  # the trace lands, then the disk is full
            raise OSError(errno.EFBIG, "File too large")
        real(path, df)

    monkeypatch.setattr(writing, "atomic_write_csv", full_disk)
    with pytest.raises(OSError):
        execute(_plan(out, "none"), workers=1)
    assert _state(out) == before  # trace, meta, manifest and summary all the old ones
    assert not list((out / "runs").glob(".*"))  # no temporary folder left
    monkeypatch.setattr(writing, "atomic_write_csv", real)
    new = _plan(out, "none")
    execute(new, workers=1)  # control: without the failure the new run replaces the old
    rid = new.runs[0].run_id
    meta = json.loads((out / "runs" / rid / "meta.json").read_text())
    assert meta["config_hash"] == new.runs[0].config_hash != old.runs[0].config_hash
    assert verified(out / "runs" / rid / MANIFEST, ("trace.csv", "meta.json"))


def test_a_real_file_size_limit_leaves_the_old_runs(tmp_path):
    out = tmp_path / "x"
    execute(_plan(out), workers=1)
    before = _state(out)
    cmd = (
        f"ulimit -f 12; exec {sys.executable} -m cobotgear_cli sweep --param d_at --values 0.2 "
        f"--set task.timeout_s=6 --controller none --workers 1 --out {out}"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    r = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, env=env, timeout=120)
    assert (
        r.returncode != 0
    )  # the ~20 kB trace (6-decimal CSV) cannot be written under a 12 kB limit
    assert _state(out) == before
    assert not list((out / "runs").glob(".*"))


def test_recover_puts_back_an_old_run_whose_replacement_never_arrived(tmp_path):
    runs = tmp_path / "runs"
    (runs / ".old-a.123").mkdir(parents=True)
    (runs / ".old-a.123" / "meta.json").write_text("old")
    (runs / ".tmp-b.xyz").mkdir()
    (runs / "c").mkdir()
    (runs / ".old-c.9").mkdir()  # c is in place: the old copy is garbage
    recover(runs)
    assert sorted(p.name for p in runs.iterdir()) == ["a", "c"]
    assert (runs / "a" / "meta.json").read_text() == "old"


def test_staged_dir_replaces_whole_folders(tmp_path):
    final = tmp_path / "run"
    final.mkdir()
    (final / "animation.gif").write_text("old gif")
    with staged_dir(final) as d:
        (d / "trace.csv").write_text("new")
    assert sorted(p.name for p in final.iterdir()) == ["trace.csv"]  # no old gif beside it
    with pytest.raises(RuntimeError), staged_dir(final) as d:
        (d / "trace.csv").write_text("half")
        raise RuntimeError
    assert (final / "trace.csv").read_text() == "new"
    assert [p.name for p in tmp_path.iterdir()] == ["run"]
