"""The geometry suite's table and figure, from ``geometry.csv`` and the traces alone.

The figure has one panel per case: the TCP path with the human (blue) and without it
(grey, the unobstructed reference), projected on the plane of the two base axes along
which the case's start, goal, hand and path spread most; a static hand as a red circle,
a moving hand as its path (red, from the trace) and a circle where it came nearest.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.patches import Circle

from cobotgear_cli.analysis.geometry import GEOMETRY_COLUMNS, MAX_TIME_RATIO
from cobotgear_cli.report.common import plt, read_csv, save_figure

_AXES = "xyz"


def geometry_markdown(table: pd.DataFrame) -> str:
    """The pass/fail table of the suite as markdown."""
    head = (
        "| case | expects | start (m) | goal (m) | hand (m) | final error (mm) | contact steps "
        "| min clearance (mm) | time (s) | unobstructed (s) | ratio | stalled | held (s) "
        "| passes |\n"
        "|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---|---:|---|\n"
    )
    lines = [
        f"| {r.case} | {r.expect} | {r.start} | {r.goal} | "
        f"{r.hand if 'nan' not in r.hand else 'moving'} | {r.final_error_m * 1000:.1f} | "
        f"{r.contact_steps} | {r.min_clearance_m * 1000:.0f} | {r.duration_s:.2f} | "
        f"{r.baseline_duration_s:.2f} | {r.time_ratio:.2f} | {'yes' if r.stalled else 'no'} "
        f"| {r.goal_blocked_s:.1f} | {'**yes**' if r.passes else '**no**'} |"
        for r in table.itertuples()
    ]
    passed = int(table["passes"].sum())
    foot = (
        f"\n{passed} of {len(table)} cases pass. `reach`: goal within 1 cm, no contact, time "
        f"at most {MAX_TIME_RATIO:g}x the unobstructed run, not stalled; `blocked` (an "
        "occupied goal): no contact and a hold at the standoff (held > 0 s).\n"
    )
    return head + "\n".join(lines) + "\n" + foot


def _plane(points: np.ndarray) -> tuple[int, int]:
    spread = np.ptp(points, axis=0)
    a, b = sorted(np.argsort(spread)[-2:])
    return int(a), int(b)


def _parse(text: str) -> np.ndarray:
    return np.array([float(v) for v in text.strip("()").split(",")])


def draw_geometry(results_dir: Path) -> list[Path]:
    """One panel per case of ``results_dir/geometry.csv``; returns the files written."""
    table = read_csv(results_dir / "geometry.csv", GEOMETRY_COLUMNS)
    summary = read_csv(results_dir / "summary.csv", ("run_id", "scenario", "hand_radius_m"))
    run_of = dict(zip(summary["scenario"], summary["run_id"], strict=True))
    n = len(table)
    cols = 6
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(2.6 * cols, 2.7 * rows), squeeze=False)
    radius = float(summary["hand_radius_m"].iloc[0])
    for ax, r in zip(axes.flat, table.itertuples(), strict=False):
        start, goal, hand = _parse(r.start), _parse(r.goal), _parse(r.hand)
        run = results_dir / "runs" / str(run_of[r.case])
        paths = {
            name: pd.read_csv(run / name, usecols=["tcp_x", "tcp_y", "tcp_z"]).to_numpy()
            for name in ("baseline_trace.csv", "trace.csv")
            if (run / name).is_file()
        }
        moving = None
        if not np.isfinite(hand).all() and (run / "trace.csv").is_file():
            tr = pd.read_csv(run / "trace.csv", usecols=["hand_x", "hand_y", "hand_z", "d_ro"])
            moving = tr[["hand_x", "hand_y", "hand_z"]].to_numpy()
            hand = moving[int(np.argmin(tr["d_ro"].to_numpy()))]
        extra = [] if moving is None else [moving]
        i, j = _plane(np.vstack([start, goal, hand, *paths.values(), *extra]))
        if moving is not None:
            ax.plot(moving[:, i], moving[:, j], color="tab:red", lw=0.8, alpha=0.7)
        for name, colour, label in (
            ("baseline_trace.csv", "0.6", "no human"),
            ("trace.csv", "tab:blue", "with hand"),
        ):
            if name in paths:
                xy = paths[name]
                ax.plot(xy[:, i], xy[:, j], color=colour, lw=1.3, label=label)
        ax.add_patch(Circle((hand[i], hand[j]), radius, color="tab:red", alpha=0.6))
        ax.plot(*start[[i, j]], "ko", ms=3)
        ax.plot(*goal[[i, j]], "k*", ms=6)
        verdict = ("pass" if r.passes else "FAIL") + (" (blocked)" if r.expect == "blocked" else "")
        ax.set_title(f"{r.case}: {verdict}", fontsize=8, color="k" if r.passes else "tab:red")
        ax.set_xlabel(f"{_AXES[i]} (m)", fontsize=7)
        ax.set_ylabel(f"{_AXES[j]} (m)", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.set_aspect("equal", adjustable="datalim")
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=6, loc="best")
    fig.suptitle("Geometry suite: TCP paths past a hand (base frame)", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, results_dir / "figures", "geometry")
