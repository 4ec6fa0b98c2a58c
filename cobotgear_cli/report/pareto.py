"""The parameter grid's Pareto figure, its table and the recommendation, from grid.csv
(the rows of ``study/grid.py``, with ``eligible`` and ``pareto_front``)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from cobotgear_cli.analysis.pareto import MIN_COMPLETED_RATE, rate_columns
from cobotgear_cli.errors import InputFileError
from cobotgear_cli.report.common import plt, read_csv, save_figure

#: One marker per controller (coinciding points of two controllers stay visible).
MARKERS = ("o", "s", "^", "D", "v", "P", "X")
GRID_COLUMNS = ("controller", "episodes", "overhead_median_s", "completed_rate", "pareto_front")


def value_text(value: object) -> str:
    """A grid value as text: floats without a trailing ``.0`` (35.0 -> 35)."""
    return f"{value:g}" if isinstance(value, float) else str(value)


def setting(row: pd.Series, keys: Sequence[str]) -> str:
    """``controller, d_at=0.1, theta_obs_deg=30``: a row's controller and cell values."""
    values = ", ".join(f"{k.rsplit('.', 1)[-1]}={value_text(row[k])}" for k in keys)
    return f"{row['controller']}, {values}"


def draw_pareto(table: pd.DataFrame, keys: Sequence[str], out: Path) -> list[Path]:
    """``figures/pareto.png|pdf``: contact rate (Wilson 95 %) against median overhead."""
    cols = rate_columns(table.columns)
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (name, g) in enumerate(table.groupby("controller", sort=False)):
        x = g["overhead_median_s"].to_numpy(dtype=float)
        y = g[cols.rate].to_numpy(dtype=float)
        err = np.vstack([y - g[cols.ci_low].to_numpy(), g[cols.ci_high].to_numpy() - y])
        ok = g["eligible"].to_numpy(dtype=bool)
        c, m = colors[k % len(colors)], MARKERS[k % len(MARKERS)]
        ax.errorbar(x[ok], y[ok], yerr=err[:, ok], fmt=m, ms=9 - k, color=c, capsize=3, label=name)
        if (~ok).any():
            ax.errorbar(
                x[~ok], y[~ok], yerr=err[:, ~ok], fmt=m, mfc="none", color=c, capsize=3, alpha=0.5
            )
    front = table[table["pareto_front"]].sort_values("overhead_median_s")
    if len(front):
        ax.step(
            front["overhead_median_s"],
            front[cols.rate],
            where="post",
            color="black",
            lw=1,
            ls="--",
            label="non-dominated front",
        )
        ax.scatter(
            front["overhead_median_s"], front[cols.rate], s=160, facecolors="none", edgecolors="k"
        )
        _label_front(ax, front, keys, cols.rate)
    ax.set_xlabel("median task-time overhead vs none without human (s)")
    ax.set_ylabel(f"{cols.label} (95 % Wilson CI)")
    ax.set_ylim(bottom=-0.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    n = int(table["episodes"].max()) if len(table) else 0
    ax.set_title(
        f"parameter grid over {', '.join(keys)}: {n} paired episodes per point; hollow: "
        f"completes < {MIN_COMPLETED_RATE:.0%} (not eligible)",
        fontsize=8,
    )
    return save_figure(fig, out / "figures", "pareto")


def _label_front(ax: plt.Axes, front: pd.DataFrame, keys: Sequence[str], rate: str) -> None:
    """One label per front point (coinciding points share it: at most three, then a count)."""
    for (x, y), g in front.groupby(["overhead_median_s", rate], sort=False):
        names = [
            f"{r['controller']}: " + "/".join(value_text(r[k]) for k in keys)
            for _, r in g.iterrows()
        ]
        more = f" +{len(names) - 3} more" if len(names) > 3 else ""
        ax.annotate("; ".join(names[:3]) + more, (x, y), fontsize=7, xytext=(6, 6),
                    textcoords="offset points")  # fmt: skip


def grid_markdown(table: pd.DataFrame, keys: Sequence[str]) -> str:
    """The grid table: one row per cell and controller, front rows in bold."""
    cols = rate_columns(table.columns)
    head = ["controller", *keys, f"{cols.rate} [95% CI]", "overhead median (s)", "completed"]
    lines = ["| " + " | ".join([*head, "front"]) + " |", "|" + "---|" * (len(head) + 1)]
    for _, r in table.iterrows():
        cells = [
            str(r["controller"]),
            *(value_text(r[k]) for k in keys),
            f"{r[cols.rate]:.2f} [{r[cols.ci_low]:.2f}, {r[cols.ci_high]:.2f}]",
            f"{r['overhead_median_s']:.2f}",
            f"{r['completed_rate']:.2f}",
        ]
        lines.append("| " + " | ".join([*cells, "**yes**" if r["pareto_front"] else ""]) + " |")
    return "\n".join(lines) + "\n"


def recommendation_markdown(table: pd.DataFrame, keys: Sequence[str]) -> str:
    """``recommendation.md``: the non-dominated settings, safest first, and their cost."""
    cols = rate_columns(table.columns)
    front = table[table["pareto_front"]].sort_values([cols.rate, "overhead_median_s"])
    n = int(table["episodes"].max()) if len(table) else 0
    lines = [
        "# Recommended settings",
        "",
        f"Grid over {', '.join(f'`{k}`' for k in keys)}, {n} paired episodes per cell and "
        f"controller ({len(table)} settings). A setting is non-dominated when no other is at "
        f"least as good in both the {cols.label} and the median task-time overhead, and "
        "better in one; settings that complete fewer than "
        f"{MIN_COMPLETED_RATE:.0%} of their episodes are left out.",
        "",
    ]
    if front.empty:
        lines.append("No setting is eligible: none completes enough of its episodes.")
        return "\n".join(lines) + "\n"
    cheapest = float(front["overhead_median_s"].min())
    for _, r in front.iterrows():
        extra = float(r["overhead_median_s"]) - cheapest
        lines.append(
            f"- **{setting(r, keys)}**: {cols.rate} {r[cols.rate]:.3f} "
            f"[{r[cols.ci_low]:.3f}, {r[cols.ci_high]:.3f}], median overhead "
            f"{r['overhead_median_s']:.2f} s (+{extra:.2f} s over the fastest non-dominated "
            f"setting), completed {r['completed_rate']:.0%}, clearance p5 "
            f"{r['clearance_p5_m'] * 1000:.0f} mm."
        )
    lines.append("")
    safest = front.iloc[0]
    eligible = table[table["eligible"]]
    overlap = int((eligible[cols.ci_low] <= safest[cols.ci_high]).sum()) - 1
    if overlap > 0:
        lines.append(
            f"{overlap} of the other {len(eligible) - 1} eligible settings have a 95 % interval "
            f"that overlaps the safest one's: at this episode count their rates are not "
            "distinguishable; run more episodes (`--episodes`) before choosing on the rate."
        )
        lines.append("")
    lines.append("Dominated settings and every number: `grid.csv`; per cell: `cells/<cell id>/`.")
    return "\n".join(lines) + "\n"


def redraw_grid(grid_dir: Path) -> list[Path]:
    """``figures/pareto.png|pdf`` of a grid directory from its grid.csv and grid.json."""
    meta_path = grid_dir / "grid.json"
    try:
        keys = tuple(json.loads(meta_path.read_text(encoding="utf-8"))["grid"])
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise InputFileError(f"{meta_path}: not a grid description ({exc})") from None
    table = read_csv(grid_dir / "grid.csv", (*GRID_COLUMNS, "eligible", *keys))
    return draw_pareto(table, keys, grid_dir)
