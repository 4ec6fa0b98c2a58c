"""``cobotgear run geometries``: the geometry suite's verdicts, from the summary just
written (criteria: ``analysis/geometry.py``); ``geometry.csv`` and ``geometry.md``."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from cobotgear_cli.analysis.geometry import geometry_checks
from cobotgear_cli.outputs import atomic_write_csv, atomic_write_text
from cobotgear_cli.report.geometry import geometry_markdown
from cobotgear_cli.study.runs import Plan


def write_geometry(p: Plan, summary: pd.DataFrame) -> pd.DataFrame:
    """Check every case of the executed plan ``p`` and write the table into its folder."""
    cases = {
        s.scenario.name: (s.config.task.start, s.config.task.goal, s.scenario.expect)
        for s in p.runs
    }
    table = geometry_checks(summary, cases)
    out: Path = p.out_dir
    atomic_write_csv(out / "geometry.csv", table)
    atomic_write_text(out / "geometry.md", geometry_markdown(table))
    return table
