"""Ctrl-C, once or twice in quick succession, ends a parallel sweep cleanly (issue 22,
items 1 and 17): exit 130 within seconds, the interrupt message, no worker left behind
and no "Exception ignored" noise from the pool's exit handlers. Real processes and real
signals: the SIGINT goes to the whole process group, as a terminal's Ctrl-C does."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

from tests.study.test_executor import ROOT, alive, children_of, wait_until

VALUES = "0.1,0.12,0.14,0.16,0.18,0.2,0.22,0.24,0.26,0.28,0.3"


def _default_ctrl_c() -> None:
    """A shell's background job (and so a test runner started as one) inherits SIGINT
    ignored; the command must see Ctrl-C as a terminal user's does."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _interrupted_sweep(tmp_path, presses: int) -> tuple[int | None, str, list[int]]:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    cmd = [sys.executable, "-m", "cobotgear_cli", "sweep", "--param", "d_at", "--values"]
    parent = subprocess.Popen(
        [*cmd, VALUES, "--workers", "2", "--out", str(tmp_path / "o")],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        cwd=ROOT,
        start_new_session=True,  # its own process group, like a shell job
        preexec_fn=_default_ctrl_c,
    )
    workers: list[int] = []
    try:
        assert wait_until(lambda: len(children_of(parent.pid)) >= 2, 60.0), "no workers started"
        workers = children_of(parent.pid)
        time.sleep(1.0)
        for _ in range(presses):
            os.killpg(parent.pid, signal.SIGINT)
            time.sleep(0.2)
        try:
            _, err = parent.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            err = "(still running 30 s after the interrupt)"
        code = parent.poll()
    finally:
        if parent.poll() is None:
            os.killpg(parent.pid, signal.SIGKILL)
            parent.wait()
    wait_until(lambda: not any(alive(p) for p in workers), 5.0)
    left = [p for p in workers if alive(p)]
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    return code, err, left


def _assert_clean(code, err, left) -> None:
    assert code == 130, (code, err[-3000:])
    assert "interrupted" in err, err[-3000:]
    assert "Exception ignored" not in err and "Traceback" not in err, err[-3000:]
    assert left == [], left


def test_one_ctrl_c_ends_a_parallel_sweep_cleanly(tmp_path):
    _assert_clean(*_interrupted_sweep(tmp_path, 1))


def test_two_quick_ctrl_c_end_a_parallel_sweep_cleanly(tmp_path):
    _assert_clean(*_interrupted_sweep(tmp_path, 2))
