"""The one rule for output folders, as a user meets it (issue 22, items 2, 4-7 and 16):
real processes, real signals, a real file-size limit."""

from __future__ import annotations

import os
import resource
import signal
import subprocess
import sys
import time

import pandas as pd

from tests.cli.test_failures import ROOT, assert_clean_failure, cli
from tests.study.test_lock import start_holder

RUN = ("run", "point-to-point")


def test_a_reuse_keeps_the_users_files_and_a_failed_rerun_puts_the_old_results_back(tmp_path):
    out = tmp_path / "F"
    (out / "figures").mkdir(parents=True)
    (out / "runs" / "mydata").mkdir(parents=True)
    (out / "summary.csv").write_text("my,own\n1,2\n")
    (out / "figures" / "my_plot.png").write_bytes(b"png")
    r = cli(*RUN, "--out", str(out))
    assert r.returncode == 0, r.stderr[-2000:]
    (aside,) = (out / "stale").iterdir()  # the user's files, moved aside untouched
    assert (aside / "summary.csv").read_text() == "my,own\n1,2\n"
    assert (aside / "figures" / "my_plot.png").read_bytes() == b"png"
    assert (aside / "runs" / "mydata").is_dir()
    summary = (out / "summary.csv").read_bytes()
    assert len(pd.read_csv(out / "summary.csv")) == 2
    assert cli("figures", str(out)).returncode == 0  # complete: figures draws

    def small_files() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (20_000, 20_000))

    again = (*RUN, "--set", "controller.theta_obs_deg=40", "--out", str(out))
    assert_clean_failure(cli(*again, preexec=small_files), "File too large")
    assert (out / "summary.csv").read_bytes() == summary  # the old results are back
    assert sorted(p.name for p in (out / "runs").iterdir()) == [
        "beside_path__theta45__dat0.2",
        "in_path__theta45__dat0.2",
    ]
    assert not (out / ".incomplete").exists()
    assert cli("figures", str(out)).returncode == 0

    for bad, needle in [
        (out / "runs" / "in_path__theta45__dat0.2", "inside"),
        (out / "figures", "inside"),
        ("/", "the filesystem root"),
    ]:
        assert_clean_failure(cli(*RUN, "--out", str(bad)), needle)
    assert sorted(p.name for p in (out / "runs").iterdir())[0] == "beside_path__theta45__dat0.2"


def test_figures_refuses_a_sweep_killed_midway(tmp_path):
    out = tmp_path / "X"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    cmd = [sys.executable, "-m", "cobotgear_cli", "sweep", "--param", "d_at", "--values"]
    proc = subprocess.Popen(
        [*cmd, "0.1,0.15,0.2,0.25,0.3", "--workers", "1", "--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
        cwd=ROOT,
    )
    try:
        end = time.monotonic() + 120
        while not (out / "summary.csv").is_file() and time.monotonic() < end:
            time.sleep(0.2)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert (out / "summary.csv").is_file(), "no run finished within 120 s"
    assert_clean_failure(cli("figures", str(out)), "incomplete")
    # another command may not take the unfinished folder over
    assert_clean_failure(cli(*RUN, "--out", str(out)), "unfinished")


def test_figures_takes_the_folders_lock(tmp_path):
    out = tmp_path / "busy"
    holder = start_holder(out)
    try:
        assert_clean_failure(cli("figures", str(out)), f"PID {holder.pid}")
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()


def test_an_interrupted_evaluation_stays_an_evaluation_and_resumes(tmp_path):
    out = tmp_path / "E"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    args = ["evaluate", "--episodes", "3", "--controllers", "none", "--workers", "1"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "cobotgear_cli", *args, "--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
        cwd=ROOT,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        end = time.monotonic() + 120
        while not (out / "evaluation.csv").is_file() and time.monotonic() < end:
            time.sleep(0.1)
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=60) == 130
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert (out / ".incomplete").read_text().strip() == "evaluate"
    assert_clean_failure(cli("figures", str(out)), "incomplete")
    taken = cli("sweep", "--param", "d_at", "--values", "0.2", "--out", str(out))
    assert_clean_failure(taken, "'evaluate' (unfinished")
    r = cli(*args, "--out", str(out), "--resume")
    assert r.returncode == 0, r.stderr[-2000:]
    assert not (out / ".incomplete").exists() and (out / "evaluation.json").is_file()
    assert len(pd.read_csv(out / "evaluation.csv")) == 3
