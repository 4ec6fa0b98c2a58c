"""The written URDFs live in a per-user folder (issue 22, item 12): a shared, predictable
folder that another user created first must never be used, and the run still loads."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

_LOAD = """
import pybullet as p
from cobotgear_cli.robot.urdf import cache_dir, ur10_with_tool_urdf
path = ur10_with_tool_urdf((0.0, 0.0, 0.1), 0.02)
client = p.connect(p.DIRECT)
p.loadURDF(str(path), physicsClientId=client)
print(cache_dir())
"""


def _run(tmp: Path) -> Path:
    env = {**os.environ, "TMPDIR": str(tmp), "PYTHONPATH": str(ROOT)}
    r = subprocess.run(
        [sys.executable, "-c", _LOAD], capture_output=True, text=True, env=env, check=False
    )
    assert r.returncode == 0, r.stderr[-2000:]
    return Path(r.stdout.strip().splitlines()[-1])


def test_the_cache_is_this_users_and_private(tmp_path):
    used = _run(tmp_path)
    assert used == tmp_path / f"cobotgear-urdf-{os.getuid()}"
    assert stat.S_IMODE(used.stat().st_mode) == 0o700
    assert _run(tmp_path) == used  # the negative control: our own folder is reused


def test_a_folder_another_user_made_first_is_not_used(tmp_path):
    theirs = tmp_path / f"cobotgear-urdf-{os.getuid()}"
    theirs.mkdir(mode=0o700)
    os.chown(theirs, 65534, 65534)  # as if another user had created it first
    used = _run(tmp_path)
    assert used != theirs
    assert used.parent == tmp_path and used.stat().st_uid == os.getuid()
