"""Reading a run's trace for a figure, refusing one whose rows stop before the run's
recorded end (a trace cut short by a crash, a full disk or an edit): a figure of it would
look like a complete run."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from cobotgear_cli.errors import InputFileError
from cobotgear_cli.report.common import TRACE_COLUMNS, read_csv

#: summary.csv columns that record how long a run lasted, s (the trace reaches each).
RUN_END_COLUMNS = ("duration_s", "task_time_s")
BASELINE_END_COLUMNS = ("baseline_task_time_s",)


def recorded_end_s(row: Mapping[str, object], columns: tuple[str, ...]) -> float:
    """The latest finite time of ``columns`` in a summary row (NaN when none is)."""
    ends = []
    for c in columns:
        try:
            v = float(row.get(c, math.nan))  # type: ignore[arg-type]
        except (TypeError, ValueError):
            continue
        if math.isfinite(v):
            ends.append(v)
    return max(ends, default=math.nan)


def check_complete(trace: pd.DataFrame, path: Path, end_s: float) -> None:
    """InputFileError naming ``path`` when its last row is more than one sample period
    before ``end_s``."""
    if not math.isfinite(end_s):
        return
    t = pd.to_numeric(trace["t"], errors="coerce").to_numpy(dtype=float)
    if not np.isfinite(t).all():
        raise InputFileError(f"{path}: column t has a value that is not a number")
    period = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    if t[-1] + period + 1e-6 < end_s:
        raise InputFileError(
            f"{path}: rows stop at t = {t[-1]:g} s, before the run's recorded end "
            f"{end_s:g} s (summary.csv): a truncated trace"
        )


def read_trace(path: Path, end_s: float) -> pd.DataFrame:
    """A trace CSV, complete up to ``end_s`` (s)."""
    df = read_csv(path, TRACE_COLUMNS)
    check_complete(df, path, end_s)
    return df
