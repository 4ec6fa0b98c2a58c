"""The executor: worker counts, the Dask address check, and workers that die with their
parent (real processes, SIGKILL)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from cobotgear_cli.errors import ConfigError
from cobotgear_cli.study.executor import check_scheduler, run_ordered

ROOT = Path(__file__).resolve().parents[2]


def alive(pid: int) -> bool:
    """Running (a zombie, reparented to a PID 1 that does not reap, counts as dead)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return False
    return state not in ("Z", "X")


def children_of(pid: int) -> list[int]:
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except FileNotFoundError:
        return []
    return [int(p) for p in text.split()]


def wait_until(pred, timeout_s: float) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(0.1)
    return pred()


def _kill_and_watch(parent: subprocess.Popen, workers: list[int]) -> list[int]:
    """SIGKILL ``parent``; the workers still running 5 s later."""
    parent.send_signal(signal.SIGKILL)
    parent.wait(timeout=10)
    wait_until(lambda: not any(alive(p) for p in workers), 5.0)
    return [p for p in workers if alive(p)]


POOL_SCRIPT = textwrap.dedent(
    """
    import os, sys, time
    from concurrent.futures import ProcessPoolExecutor
    from cobotgear_cli.study.executor import die_with_parent
    kw = dict(initializer=die_with_parent, initargs=(os.getpid(),)) if sys.argv[1] == "1" else {}
    ex = ProcessPoolExecutor(max_workers=2, **kw)
    futs = [ex.submit(time.sleep, 60) for _ in range(2)]
    print("ready", flush=True)
    time.sleep(60)
    """
)


@pytest.mark.parametrize("with_initializer", [True, False])
def test_pool_workers_die_with_a_killed_parent(with_initializer):
    """With the initializer no worker outlives SIGKILL of its parent; without it (the
    negative control) they do, so the check can see a survivor."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    flag = "1" if with_initializer else "0"
    parent = subprocess.Popen(
        [sys.executable, "-c", POOL_SCRIPT, flag], stdout=subprocess.PIPE, text=True, env=env
    )
    try:
        assert parent.stdout is not None and parent.stdout.readline().strip() == "ready"
        assert wait_until(lambda: len(children_of(parent.pid)) >= 2, 10.0)
        workers = children_of(parent.pid)
        survivors = _kill_and_watch(parent, workers)
    finally:
        if parent.poll() is None:
            parent.kill()
    for pid in survivors:  # clean up the negative control's orphans, by their id
        os.kill(pid, signal.SIGKILL)
    assert (survivors == []) is with_initializer, survivors


def test_a_killed_sweep_leaves_no_worker_behind(tmp_path):
    """The real command: SIGKILL of ``cobotgear sweep`` while its 2 workers simulate."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    values = ",".join(str(v) for v in range(30, 52))
    cmd = [sys.executable, "-m", "cobotgear_cli", "sweep", "--param", "theta_obs"]
    parent = subprocess.Popen(
        [*cmd, "--values", values, "--workers", "2", "--out", str(tmp_path / "o")],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
        cwd=ROOT,
    )
    try:
        assert wait_until(lambda: len(children_of(parent.pid)) >= 2, 60.0), "no workers started"
        workers = children_of(parent.pid)
        survivors = _kill_and_watch(parent, workers)
    finally:
        if parent.poll() is None:
            parent.kill()
    for pid in survivors:
        os.kill(pid, signal.SIGKILL)
    assert survivors == []


def test_never_more_workers_than_jobs():
    """Two jobs with 1000 workers: both done, in order (the pool is capped at 2)."""
    assert list(run_ordered(abs, [-1, -2], workers=1000)) == [(-1, 1), (-2, 2)]


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:8786", "tls://scheduler.lan:1"])
def test_a_dask_address_is_accepted(address):
    check_scheduler(address)


@pytest.mark.parametrize("address", ["notaurl", "tcp://host", "tcp://h:0", "tcp://h:70000"])
def test_a_malformed_dask_address_is_refused(address):
    with pytest.raises(ConfigError, match="tcp://HOST:PORT"):
        check_scheduler(address)
