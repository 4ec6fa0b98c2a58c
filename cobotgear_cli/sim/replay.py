"""Reading a recorded hand trajectory (``human.motion = "replay"``) into a ReplayMotion.

The file is read as a stream, one row at a time, after a size check against
``human.replay_max_mb`` (default 50 MB, about 1.2 million samples of ``t,x,y,z``); a read
taking more than ``PROGRESS_S`` seconds prints a progress line on stderr. Every problem
is an InputFileError naming the file and the line. Format: docs/trackers.md.
"""

from __future__ import annotations

import csv
import math
import sys
import time
from array import array
from collections.abc import Callable
from pathlib import Path

import numpy as np

from cobotgear_cli.config.vectors import WORKSPACE_RADIUS_M
from cobotgear_cli.errors import InputFileError
from cobotgear_cli.sim.human import ReplayMotion
from cobotgear_cli.sim.pose import DEFAULT_OFFSETS, BodyOffsets

Vec3 = tuple[float, float, float]
REPLAY_REQUIRED = ("t", "x", "y", "z")
REPLAY_ELBOW = ("elbow_x", "elbow_y", "elbow_z")
#: Default size limit of a replay file (``human.replay_max_mb``), MB.
REPLAY_MAX_MB = 50.0
#: Seconds between two progress lines while a replay file is read.
PROGRESS_S = 5.0
_CHECK_EVERY = 20000  # rows between two looks at the clock


def _stderr(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def _check_size(path: Path, max_mb: float) -> int:
    if not path.is_file():
        raise InputFileError(f"{path}: replay file not found")
    size = path.stat().st_size
    if size > max_mb * 1e6:
        raise InputFileError(
            f"{path}: {size / 1e6:.1f} MB, over the replay size limit of {max_mb:g} MB "
            "(human.replay_max_mb)"
        )
    return size


def _columns(path: Path, header: list[str]) -> tuple[list[int], bool]:
    missing = [c for c in REPLAY_REQUIRED if c not in header]
    if missing:
        raise InputFileError(f"{path}:1: missing column(s) {', '.join(missing)}")
    elbow = [c for c in REPLAY_ELBOW if c in header]
    if elbow and len(elbow) < len(REPLAY_ELBOW):
        absent = [c for c in REPLAY_ELBOW if c not in header]
        raise InputFileError(
            f"{path}:1: elbow columns need all three; {', '.join(elbow)} without "
            f"{', '.join(absent)}"
        )
    cols = list(REPLAY_REQUIRED) + (list(REPLAY_ELBOW) if elbow else [])
    return [header.index(c) for c in cols], bool(elbow)


def _row(path: Path, line_no: int, row: list[str], idx: list[int], width: int) -> list[float]:
    if len(row) != width:
        raise InputFileError(f"{path}:{line_no}: expected {width} fields, got {len(row)}")
    try:
        vals = [float(row[i]) for i in idx]
    except ValueError:
        raise InputFileError(f"{path}:{line_no}: not a number in {row}") from None
    if not all(math.isfinite(v) for v in vals):
        raise InputFileError(f"{path}:{line_no}: non-finite value in {row}")
    if math.hypot(*vals[1:4]) > WORKSPACE_RADIUS_M:
        raise InputFileError(
            f"{path}:{line_no}: hand {vals[1:4]} is farther than {WORKSPACE_RADIUS_M} m "
            "from the robot base"
        )
    return vals


def load_replay(
    path: Path,
    elbow_offset: Vec3 = (0.0, 0.25, -0.1),
    body_offsets: BodyOffsets = DEFAULT_OFFSETS,
    max_mb: float = REPLAY_MAX_MB,
    progress: Callable[[str], None] | None = _stderr,
) -> ReplayMotion:
    """Parse a replay CSV; InputFileError names the file and the line of any problem."""
    size = _check_size(path, max_mb)
    t0 = last = time.monotonic()
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            reader = csv.reader(fh)
            try:
                header = [h.strip() for h in next(reader)]
            except StopIteration:
                raise InputFileError(f"{path}: empty file (expected a header t,x,y,z)") from None
            idx, has_elbow = _columns(path, header)
            flat = array("d")  # 8 bytes a number: a 50 MB file needs about 50 MB here
            prev_t = -math.inf
            for line_no, row in enumerate(reader, start=2):
                if not row or all(not c.strip() for c in row):
                    continue
                vals = _row(path, line_no, row, idx, len(header))
                if vals[0] <= prev_t:
                    raise InputFileError(f"{path}:{line_no}: time {vals[0]} s does not increase")
                prev_t = vals[0]
                flat.extend(vals)
                if (
                    progress
                    and line_no % _CHECK_EVERY == 0
                    and time.monotonic() - last > PROGRESS_S
                ):
                    last = time.monotonic()
                    progress(
                        f"reading {path}: {line_no} lines of {size / 1e6:.1f} MB, {last - t0:.0f} s"
                    )
    except UnicodeDecodeError:
        raise InputFileError(f"{path}: not a UTF-8 text file") from None
    width = len(idx)
    if len(flat) < 2 * width:
        raise InputFileError(f"{path}: needs at least two samples")
    a = np.frombuffer(flat, dtype=float).reshape(-1, width)
    hand = a[:, 1:4]
    elbow = a[:, 4:7] if has_elbow else hand + np.array(elbow_offset)
    return ReplayMotion(a[:, 0], hand, elbow, body_offsets)
