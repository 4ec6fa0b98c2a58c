"""``figures`` refuses a trace that stops before the run's recorded end, naming the file."""

import math
from pathlib import Path

import pandas as pd
import pytest

from cobotgear_cli.errors import InputFileError
from cobotgear_cli.report.traces import RUN_END_COLUMNS, check_complete, recorded_end_s


def _trace(end_s: float) -> pd.DataFrame:
    n = round(end_s / 0.05) + 1
    return pd.DataFrame({"t": [i * 0.05 for i in range(n)]})


def test_a_complete_trace_passes():
    check_complete(_trace(4.3), Path("trace.csv"), 4.3)
    check_complete(_trace(4.3), Path("trace.csv"), 4.33)  # the end between two samples


def test_a_truncated_trace_is_refused_naming_the_file():
    with pytest.raises(InputFileError, match=r"runs/a/trace\.csv: rows stop at t = 2"):
        check_complete(_trace(2.0), Path("runs/a/trace.csv"), 4.3)


def test_the_recorded_end_is_the_latest_time_in_the_row():
    assert recorded_end_s({"duration_s": 3.88, "task_time_s": 4.3}, RUN_END_COLUMNS) == 4.3
    assert recorded_end_s({"duration_s": 3.88, "task_time_s": "nan"}, RUN_END_COLUMNS) == 3.88
    assert math.isnan(recorded_end_s({}, RUN_END_COLUMNS))
