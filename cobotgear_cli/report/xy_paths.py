"""The equivalents of the paper's Figs. 5 and 6, redrawn from a results directory's CSVs
alone (no simulation): TCP paths in the XY plane of the base frame, one line per
parameter value, the hand as a circle with its d_AT zone, start and goal marked, equal
axes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.patches import Circle

from cobotgear_cli.errors import InputFileError
from cobotgear_cli.report.common import (
    SUMMARY_COLUMNS,
    SUMMARY_FINITE,
    SUMMARY_NUMERIC,
    plt,
    read_csv,
    save_figure,
)
from cobotgear_cli.report.traces import RUN_END_COLUMNS, read_trace, recorded_end_s

_TITLES = {
    "theta_obs": ("Fig. 5 equivalent: path vs theta_OBS", "theta_obs_deg", "θ_OBS = {:g}°"),
    "d_at": ("Fig. 6 equivalent: path vs d_AT", "d_at_m", "d_AT = {:g} m"),
    "none": ("TCP paths", "theta_obs_deg", "θ_OBS = {:g}°"),
}
FIGURE_NAMES = {"theta_obs": "fig5_theta_obs", "d_at": "fig6_d_at", "none": "xy_paths"}


def load_results(results_dir: Path) -> tuple[pd.DataFrame, dict[str, pd.DataFrame]]:
    if not results_dir.is_dir():
        raise InputFileError(f"{results_dir}: not a results directory")
    summary = read_csv(
        results_dir / "summary.csv", SUMMARY_COLUMNS, SUMMARY_FINITE, SUMMARY_NUMERIC
    )
    traces = {
        row["run_id"]: read_trace(
            results_dir / "runs" / str(row["run_id"]) / "trace.csv",
            recorded_end_s(row, RUN_END_COLUMNS),
        )
        for _, row in summary.iterrows()
    }
    return summary, traces


def draw_xy_paths(results_dir: Path, hand_radius_m: float | None = None) -> list[Path]:
    """Draw the XY-path figure of a run or sweep directory; returns the files written."""
    summary, traces = load_results(results_dir)
    sweep = str(summary["sweep"].iloc[0])
    title, col, fmt = _TITLES.get(sweep, _TITLES["none"])
    radius = hand_radius_m
    if radius is None:
        radius = float(summary["hand_radius_m"].iloc[0]) if "hand_radius_m" in summary else 0.04
    scenarios = list(dict.fromkeys(summary["scenario"]))
    n_sc = len(scenarios)
    fig, axes = plt.subplots(1, n_sc, figsize=(5.2 * n_sc + 1.8, 4.3), squeeze=False)
    cmap = plt.get_cmap("viridis")
    for ax, sc in zip(axes[0, :], scenarios, strict=True):
        rows = summary[summary["scenario"] == sc].sort_values(col)
        n = len(rows)
        hand = (float(rows["hand_x"].iloc[0]), float(rows["hand_y"].iloc[0]))
        static = np.isfinite(hand).all()  # a moving hand (human_motion) has no one place
        if static:
            ax.add_patch(Circle(hand, radius, color="tab:red", alpha=0.6, label="hand"))
        for i, (_, r) in enumerate(rows.iterrows()):
            colour = cmap(i / max(n - 1, 1) * 0.9)
            tr = traces[r["run_id"]]
            ax.plot(tr["tcp_x"], tr["tcp_y"], color=colour, lw=1.6, label=fmt.format(r[col]))
            if static and (sweep == "d_at" or i == 0):
                ax.add_patch(
                    Circle(
                        hand,
                        float(r["d_at_m"]),
                        fill=False,
                        ls="--",
                        lw=0.9,
                        color=colour if sweep == "d_at" else "tab:red",
                        label=None if sweep == "d_at" else f"d_AT zone ({r['d_at_m']:g} m)",
                    )
                )
            free = tr[tr["mode"] == "free_drive"]
            if len(free):
                ax.plot(free["tcp_x"], free["tcp_y"], "x", color=colour, ms=4)
        tr0 = traces[rows["run_id"].iloc[0]]
        ax.plot(tr0["tcp_x"].iloc[0], tr0["tcp_y"].iloc[0], "ks", ms=6, label="start")
        ax.plot(tr0["goal_x"].iloc[0], tr0["goal_y"].iloc[0], "k*", ms=10, label="goal")
        xs = [tr0["goal_x"].iloc[0], hand[0] - radius, hand[0] + radius]
        ys = [tr0["goal_y"].iloc[0], hand[1] - radius, hand[1] + radius]
        for rid in rows["run_id"]:
            xs += [traces[rid]["tcp_x"].min(), traces[rid]["tcp_x"].max()]
            ys += [traces[rid]["tcp_y"].min(), traces[rid]["tcp_y"].max()]
        zone = float(rows["d_at_m"].max())
        xs += [hand[0] - zone, hand[0] + zone]
        ys += [hand[1] - zone, hand[1] + zone]
        pad = 0.03
        ax.set_xlim(min(xs) - pad, max(xs) + pad)
        ax.set_ylim(min(ys) - pad, max(ys) + pad)
        ax.set_aspect("equal", adjustable="box")
        ax.set_ylabel("y (m, base frame)")
        ax.set_xlabel("x (m, base frame)")
        ax.set_title(f"{sc}: hand at ({hand[0]:.2f}, {hand[1]:.2f}) m", fontsize=9)
        ax.grid(alpha=0.3)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="center right")
    fig.subplots_adjust(right=0.82)
    fig.suptitle(f"{title} (XY plane, drawn by cobotgear from {results_dir.name}/)", fontsize=10)
    return save_figure(fig, results_dir / "figures", FIGURE_NAMES.get(sweep, "xy_paths"))
