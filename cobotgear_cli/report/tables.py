"""Markdown tables and CSV tables of the claims and the fault matrix."""

from __future__ import annotations

import pandas as pd

from cobotgear_cli.analysis.claims import CLAIM_TEXT, ClaimResult
from cobotgear_cli.analysis.task_claims import TASK_CLAIMS

#: The columns of the fault matrix (faults.csv and faults.md).
FAULT_COLUMNS = [
    "fault",
    "injected",
    "protective_stops",
    "max_tcp_speed_lost_mps",
    "min_clearance_m",
    "collisions",
    "reached_goal",
    "time_protective_stop_s",
]


def claims_table(claims: list[ClaimResult]) -> pd.DataFrame:
    return pd.DataFrame(
        [
            {
                "claim": c.claim,
                "statement": CLAIM_TEXT[c.claim],
                "placement": c.scenario,
                "holds": c.holds,
                "measured": c.measured,
                "margin": round(c.margin, 6),
            }
            for c in claims
        ]
    )


def claims_markdown(claims: list[ClaimResult]) -> str:
    paper = [c for c in claims if not c.scenario.startswith("fam_")]
    fam = [c for c in claims if c.scenario.startswith("fam_")]
    lines = ["| claim | statement | placement | holds | measured |", "|---|---|---|---|---|"]
    for c in paper:
        lines.append(
            f"| {c.claim} | {CLAIM_TEXT[c.claim]} | {c.scenario} | "
            f"{'yes' if c.holds else '**NO**'} | {c.measured} |"
        )
    for name in CLAIM_TEXT:
        group = [c for c in fam if c.claim == name]
        if group:
            ok = sum(c.holds for c in group)
            worst = min(group, key=lambda c: (c.holds, c.margin))
            lines.append(
                f"| {name} | {CLAIM_TEXT[name]} | {len(group)} family placements "
                f"| {ok}/{len(group)} | worst: {worst.scenario}: {worst.measured} |"
            )
    return "\n".join(lines)


def task_markdown(claims: list[ClaimResult]) -> str:
    lines = ["| claim | statement | run | holds | measured |", "|---|---|---|---|---|"]
    for c in claims:
        lines.append(
            f"| {c.claim} | {TASK_CLAIMS[c.claim]} | {c.scenario} | "
            f"{'yes' if c.holds else '**NO**'} | {c.measured} |"
        )
    return "\n".join(lines)


def task_claims_table(claims: list[ClaimResult]) -> pd.DataFrame:
    """``task_claims.csv``."""
    return pd.DataFrame(
        [
            {
                "claim": c.claim,
                "statement": TASK_CLAIMS[c.claim],
                "run": c.scenario,
                "holds": c.holds,
                "measured": c.measured,
            }
            for c in claims
        ]
    )


def faults_markdown(df: pd.DataFrame) -> str:
    head = "| " + " | ".join(FAULT_COLUMNS) + " |"
    lines = [head, "|" + "---|" * len(FAULT_COLUMNS)]
    for _, r in df.iterrows():
        cells = []
        for c in FAULT_COLUMNS:
            v = r[c]
            if isinstance(v, float):
                cells.append("" if v != v else f"{v:.4f}")
            else:
                cells.append(str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
