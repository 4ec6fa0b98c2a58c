"""The evaluation's tables (markdown) and figures, from evaluation.csv, its events.csv
(the robot-moving contact rate by threshold) and comparison.csv."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from cobotgear_cli.analysis.comparison import (
    MODES,
    by_kind,
    comparison,
    threshold_column,
)
from cobotgear_cli.errors import InputFileError
from cobotgear_cli.outputs import atomic_write_csv, atomic_write_text
from cobotgear_cli.report.common import plt, read_csv, save_figure
from cobotgear_cli.safety.limits import MOVING_SPEED_MPS, MOVING_THRESHOLDS_MPS

#: the evaluation.csv columns the redraw needs
REDRAW_COLUMNS = (
    "controller",
    "episode_kind",
    "collisions",
    "min_clearance_m",
    "completed",
    "overhead_s",
    "path_length_m",
    "rms_jerk_mps3",
    "free_drive_entries",
    *(f"time_{m}_s" for m in MODES),
)


def comparison_markdown(cmp: pd.DataFrame) -> str:
    cols = [
        "controller",
        "episodes",
        "collision rate [95% CI]",
        "robot-moving contact rate [95% CI]",
        "PFL exceeded",
        "SSM violation / episode (s)",
        "clearance p5 / median (mm)",
        "completed",
        "overhead median (s)",
        "path (m)",
        "RMS jerk (m/s^3)",
        "free drive / episode",
    ]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in cmp.iterrows():
        lines.append(
            f"| {r['controller']} | {r['episodes']} | {r['collision_rate']:.2f} "
            f"[{r['collision_ci_low']:.2f}, {r['collision_ci_high']:.2f}] | "
            f"{r['moving_contact_rate']:.2f} "
            f"[{r['moving_contact_ci_low']:.2f}, {r['moving_contact_ci_high']:.2f}] | "
            f"{r['pfl_exceeded_rate']:.2f} | {r['ssm_violation_mean_s']:.2f} | "
            f"{r['clearance_p5_m'] * 1000:.0f} / {r['clearance_median_m'] * 1000:.0f} | "
            f"{r['completed_rate']:.2f} | {r['overhead_median_s']:.1f} | "
            f"{r['path_length_mean_m']:.2f} | {r['rms_jerk_mean_mps3']:.1f} | "
            f"{r['free_drive_entries_mean']:.2f} |"
        )
    note = (
        "\nPFL exceeded: the conservative verdict, the episodes with a contact over a limit "
        "under either robot mass (URDF or ISO/TS 15066 Annex A); docs/safety.md.\n"
    )
    return "\n".join(lines) + "\n" + note + _verdicts_markdown(cmp) + _thresholds_markdown(cmp)


def _verdicts_markdown(cmp: pd.DataFrame) -> str:
    """The episode rates of each PFL verdict (when the table has them)."""
    cols = ("pfl_exceeded_rate", "pfl_exceeded_urdf_rate", "pfl_exceeded_annex_a_rate")
    cols += ("pfl_exceeded_robot_share_rate",)
    if not set(cols) <= set(cmp.columns) or cmp[list(cols)].isna().all().all():
        return ""
    head = "| controller | either mass (headline) | URDF mass | Annex A mass | robot's share |"
    lines = ["", "PFL-exceeded episode rate by verdict:", "", head, "|---|---|---|---|---|"]
    for _, r in cmp.iterrows():
        lines.append(f"| {r['controller']} | " + " | ".join(f"{r[c]:.2f}" for c in cols) + " |")
    return "\n".join(lines) + "\n"


def _thresholds_markdown(cmp: pd.DataFrame) -> str:
    """The robot-moving contact rate at each threshold (when the table has them)."""
    cols = [threshold_column(th) for th in MOVING_THRESHOLDS_MPS]
    if not set(cols) <= set(cmp.columns):
        return ""
    head = " | ".join(f"{th:g} m/s" for th in MOVING_THRESHOLDS_MPS)
    lines = [
        "",
        "Robot-moving contact rate by threshold (the robot point's speed toward the person "
        f"at first touch; the label uses {MOVING_SPEED_MPS:g} m/s):",
        "",
        f"| controller | {head} |",
        "|---|" + "---|" * len(cols),
    ]
    for _, r in cmp.iterrows():
        lines.append(f"| {r['controller']} | " + " | ".join(f"{r[c]:.2f}" for c in cols) + " |")
    return "\n".join(lines) + "\n"


#: the columns that are labels or True/False, not numbers
LABEL_COLUMNS = ("controller", "episode_kind")
BOOL_COLUMNS = ("completed", "pfl_exceeded")
#: columns that evaluations before the contact classification did not have (their rates
#: are then NaN); all three or none
NEWER_COLUMNS = ("robot_moving_contacts", "pfl_exceeded", "ssm_violation_s")


def kinds_markdown(kinds: pd.DataFrame) -> str:
    """One row per episode kind, one column per controller: the robot-moving contact rate,
    then the PFL-exceeded rate."""
    names = list(dict.fromkeys(kinds["controller"]))
    head = ["episode kind", "episodes", *names]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for kind, g in kinds.groupby("episode_kind", sort=False):
        by = {r["controller"]: r for _, r in g.iterrows()}
        cells = [
            f"{by[c]['moving_contact_rate']:.2f} / {by[c]['pfl_exceeded_rate']:.2f}"
            if c in by
            else "-"
            for c in names
        ]
        lines.append(f"| {kind} | {int(g['episodes'].max())} | " + " | ".join(cells) + " |")
    note = "\nEach cell: robot-moving contact rate / PFL-exceeded rate of that kind.\n"
    return "\n".join(lines) + "\n" + note


def write_kinds(out: Path, df: pd.DataFrame) -> pd.DataFrame:
    """``kinds.csv`` and ``kinds.md``: the rates per episode kind and controller."""
    kinds = by_kind(df)
    atomic_write_csv(out / "kinds.csv", kinds)
    atomic_write_text(out / "kinds.md", kinds_markdown(kinds))
    return kinds


#: the events.csv columns the threshold table and figure need
EVENT_REDRAW_COLUMNS = ("episode", "controller", "robot_speed_normal_mps")


def read_events(path: Path) -> pd.DataFrame | None:
    """An evaluation's events.csv (None when there is none; no rows is fine: no
    contact); InputFileError names the file and what is wrong."""
    if not path.is_file():
        return None
    return read_csv(path, EVENT_REDRAW_COLUMNS, finite=("robot_speed_normal_mps",), empty_ok=True)


def redraw_evaluation(results_dir: Path) -> list[Path]:
    """The figures, the comparison and the per-kind tables of an evaluation directory from
    its evaluation.csv and (for the threshold curve, when there is one) events.csv
    (``cobotgear figures DIR``): the same bytes as the evaluation wrote, since both compute
    them from the written (6-decimal) rows."""
    path = results_dir / "evaluation.csv"
    df = read_csv(path, REDRAW_COLUMNS)
    for col in (*REDRAW_COLUMNS, *NEWER_COLUMNS):
        if col in df and col not in (*LABEL_COLUMNS, *BOOL_COLUMNS):
            bad = pd.to_numeric(df[col], errors="coerce").isna() & df[col].notna()
            if bad.any():
                raise InputFileError(
                    f"{path}: column {col} has a non-number in row {bad.idxmax() + 2}"
                )
    present = [c for c in NEWER_COLUMNS if c in df]
    if 0 < len(present) < len(NEWER_COLUMNS):
        missing = ", ".join(c for c in NEWER_COLUMNS if c not in df)
        raise InputFileError(f"{path}: missing column(s) {missing}")
    for col in (c for c in BOOL_COLUMNS if c in df):
        if not df[col].astype(str).str.lower().isin(("true", "false", "1", "0")).all():
            raise InputFileError(f"{path}: column {col} must be True or False")
    write_kinds(results_dir, df)
    events = read_events(results_dir / "events.csv")
    cmp = comparison(df, events)
    atomic_write_csv(results_dir / "comparison.csv", cmp)
    atomic_write_text(results_dir / "comparison.md", comparison_markdown(cmp))
    drawn = draw_evaluation(df, cmp, results_dir)
    tables = ("kinds.csv", "kinds.md", "comparison.csv", "comparison.md")
    return [*drawn, *(results_dir / name for name in tables)]


def draw_evaluation(df: pd.DataFrame, cmp: pd.DataFrame, out: Path) -> list[Path]:
    names = list(cmp["controller"])
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    data_c = [df[df["controller"] == n]["min_clearance_m"].to_numpy() * 1000 for n in names]
    axes[0].boxplot(data_c, tick_labels=names)
    axes[0].set_ylabel("min clearance (mm)")
    axes[0].set_title("clearance per episode", fontsize=9)
    data_o = [df[df["controller"] == n]["overhead_s"].dropna().to_numpy() for n in names]
    axes[1].boxplot(data_o, tick_labels=names)
    axes[1].set_ylabel("task-time overhead vs none without human (s)")
    axes[1].set_title("overhead (completed episodes)", fontsize=9)
    x = np.arange(len(names))
    for offset, key, label, color in (
        (-0.2, "collision", "any contact", "tab:red"),
        (0.2, "moving_contact", "robot moving", "tab:purple"),
    ):
        rate = cmp[f"{key}_rate"].to_numpy(dtype=float)
        err = np.vstack(
            [
                rate - cmp[f"{key}_ci_low"].to_numpy(float),
                cmp[f"{key}_ci_high"].to_numpy(float) - rate,
            ]
        )
        axes[2].bar(x + offset, rate, 0.4, yerr=err, capsize=3, color=color, alpha=0.7, label=label)
    axes[2].set_xticks(x, names)
    axes[2].legend(fontsize=8)
    axes[2].set_ylim(0, 1)
    axes[2].set_ylabel("episode rate (95 % Wilson CI)")
    axes[2].set_title("episodes with robot-human contact", fontsize=9)
    for ax in axes:
        ax.tick_params(axis="x", labelrotation=20, labelsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(
        f"Monte Carlo evaluation: {len(df) // max(len(names), 1)} paired episodes "
        "(drawn by cobotgear from evaluation.csv)",
        fontsize=10,
    )
    drawn = save_figure(fig, out / "figures", "evaluation")
    return drawn + draw_thresholds(cmp, out)


def draw_thresholds(cmp: pd.DataFrame, out: Path) -> list[Path]:
    """``figures/moving_threshold``: the robot-moving contact rate against the threshold,
    one curve per controller (nothing when the comparison has no threshold columns)."""
    cols = [threshold_column(th) for th in MOVING_THRESHOLDS_MPS]
    if not set(cols) <= set(cmp.columns):
        return []
    fig, ax = plt.subplots(figsize=(6, 4))
    for _, r in cmp.iterrows():
        ax.plot(MOVING_THRESHOLDS_MPS, [r[c] for c in cols], marker="o", label=r["controller"])
    ax.axvline(MOVING_SPEED_MPS, color="grey", linestyle=":", label="label threshold")
    ax.set_xscale("log")
    ax.set_xticks(MOVING_THRESHOLDS_MPS, [f"{th:g}" for th in MOVING_THRESHOLDS_MPS])
    ax.set_ylim(0, 1)
    ax.set_xlabel("robot point's speed toward the person at first touch, threshold (m/s)")
    ax.set_ylabel("episodes with a robot-moving contact")
    ax.set_title("how the robot-moving contact rate depends on the threshold", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return save_figure(fig, out / "figures", "moving_threshold")
