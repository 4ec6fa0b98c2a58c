"""One writer per output folder, checked with real processes."""

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from cobotgear_cli.study.lock import LOCK_NAME, OutputBusy, output_lock

ROOT = Path(__file__).resolve().parents[2]
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}
HOLD = (
    "import sys, time; from pathlib import Path; "
    "from cobotgear_cli.study.lock import output_lock\n"
    "with output_lock(Path(sys.argv[1])):\n"
    "    print('held', flush=True); time.sleep(60)\n"
)


def start_holder(out: Path) -> subprocess.Popen:
    proc = subprocess.Popen(
        [sys.executable, "-c", HOLD, str(out)], stdout=subprocess.PIPE, text=True, env=ENV
    )
    assert proc.stdout is not None and proc.stdout.readline().strip() == "held"
    return proc


def test_a_second_command_is_refused_at_once_naming_the_holder(tmp_path):
    out = tmp_path / "x"
    holder = start_holder(out)
    try:
        with pytest.raises(OutputBusy, match=f"PID {holder.pid}"), output_lock(out):
            pass
        cli = subprocess.run(
            [sys.executable, "-m", "cobotgear_cli", "sweep", "--param", "d_at", "--values",
             "0.2", "--out", str(out), "--workers", "1"],
            capture_output=True, text=True, env=ENV, timeout=120,
        )  # fmt: skip
        assert cli.returncode == 2, cli.stderr
        assert f"PID {holder.pid}" in cli.stderr and "Traceback" not in cli.stderr
        assert not (out / "runs").exists() and not (out / "summary.csv").exists()
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    with output_lock(out):  # control: the kernel dropped the lock of the killed holder
        assert (out / LOCK_NAME).read_text().strip() == str(os.getpid())


def test_the_lock_is_per_folder(tmp_path):
    holder = start_holder(tmp_path / "a")
    try:
        with output_lock(tmp_path / "b"):  # another folder is free
            pass
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
