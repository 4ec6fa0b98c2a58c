"""The ablation table (``cobotgear ablate``) as markdown, from ``ablation.csv``."""

from __future__ import annotations

import pandas as pd


def ablation_markdown(table: pd.DataFrame) -> str:
    head = (
        "| variant | reading | default | printed | claims held | section III | tasks | "
        "geometry cases | section III runs changed | defect the default repairs |\n"
        "|---|---|---|---|---:|---:|---:|---:|---:|---|\n"
    )
    lines = []
    for r in table.itertuples():
        label = f"{r.ref} {r.reading}".strip() or "-"
        lines.append(
            f"| {r.variant} | {label} | {r.default or '-'} | {r.printed or '-'} | "
            f"{r.claims_held}/{r.claims_total} | {r.section3_held} | {r.task_held} | "
            f"{r.geometry_passed}/{r.geometry_total} | {r.changed_runs}/{r.section3_runs} | "
            f"{r.defect or '-'} |"
        )
    return head + "\n".join(lines) + "\n"
