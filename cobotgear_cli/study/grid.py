"""``cobotgear evaluate --grid KEY=V1,V2,...``: the same paired episodes in every cell of
a parameter grid (the cartesian product of the value lists), for every controller.

Writes under OUT:

- ``cells/<cell id>/``: each cell's evaluation (evaluation.csv, comparison.csv/.md,
  evaluation.json with the cell's values), as ``cobotgear evaluate`` writes it;
- ``grid.csv``: one row per cell and controller, the grid keys' values in columns named by
  the key (``controller.d_at``), then every comparison column, ``eligible`` and
  ``pareto_front`` (analysis/pareto.py);
- ``figures/pareto.png|pdf`` and ``recommendation.md`` (report/pareto.py).

Every cell runs the same episodes (same seed), so the cells are paired as the controllers
are. A cell's values are applied after the episode's own draws (a grid key that the
episode distribution also draws is fixed to the grid's value).
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd
from pydantic import BaseModel

from cobotgear_cli.analysis.comparison import comparison
from cobotgear_cli.analysis.pareto import mark_front, rate_columns
from cobotgear_cli.config import ExperimentConfig, load_config
from cobotgear_cli.config.loading import parse_set, with_values
from cobotgear_cli.errors import ConfigError, Interrupted
from cobotgear_cli.outputs import atomic_write_csv, atomic_write_text, write_json
from cobotgear_cli.study.episodes import DEFAULT_DISTRIBUTION, DEFAULT_TRACKED
from cobotgear_cli.study.evaluate import check_request, evaluate_cells

#: The largest grid accepted (cells, before the controllers and episodes multiply it).
MAX_CELLS = 10_000
#: Keys a grid may not vary: the controller is the other axis (``--controllers``).
RESERVED = {"controller.kind": "the controllers are chosen with --controllers"}


def grid_keys(model: type[BaseModel] = ExperimentConfig, prefix: str = "") -> list[str]:
    """Every dotted key of a config value (not of a table) that a grid can vary."""
    keys: list[str] = []
    for name, field in model.model_fields.items():
        ann = field.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            keys.extend(grid_keys(ann, f"{prefix}{name}."))
        elif f"{prefix}{name}" not in RESERVED:
            keys.append(f"{prefix}{name}")
    return keys


@dataclass(frozen=True, slots=True)
class Cell:
    """One cell of the grid: its position, readable id and (key, value) overrides."""

    index: int
    cell_id: str
    values: tuple[tuple[str, Any], ...]


@dataclass(frozen=True, slots=True)
class Grid:
    """The grid's keys and each key's values, in the order given."""

    keys: tuple[str, ...]
    values: tuple[tuple[Any, ...], ...]

    def __post_init__(self) -> None:
        if not self.keys or len(self.keys) != len(self.values):
            raise ConfigError("--grid: give at least one KEY=V1,V2,...")
        n = math.prod(len(v) for v in self.values)
        if n > MAX_CELLS:
            sizes = " x ".join(str(len(v)) for v in self.values)
            raise ConfigError(f"--grid: {sizes} = {n} cells, more than the {MAX_CELLS} allowed")

    @property
    def size(self) -> int:
        return math.prod(len(v) for v in self.values)

    def cells(self) -> list[Cell]:
        """The cartesian product, the last key varying fastest."""
        width = len(str(self.size - 1))
        short = _short_names(self.keys)
        out = []
        for i, combo in enumerate(itertools.product(*self.values)):
            label = "__".join(f"{s}={_slug(v)}" for s, v in zip(short, combo, strict=True))
            pairs = tuple(zip(self.keys, combo, strict=True))
            out.append(Cell(i, f"c{i:0{width}d}_{label}"[:150], pairs))
        return out


def _short_names(keys: tuple[str, ...]) -> list[str]:
    """Each key's last part, or the whole key where two keys share their last part."""
    last = [k.rsplit(".", 1)[-1] for k in keys]
    return [s if last.count(s) == 1 else k for s, k in zip(last, keys, strict=True)]


def _slug(value: Any) -> str:
    """A value as text that is safe in a directory name."""
    if isinstance(value, list):
        return "_".join(_slug(v) for v in value)
    if isinstance(value, float):
        return f"{value:g}"  # 35.0 -> 35; the cell's index keeps the ids unique
    return re.sub(r"[^A-Za-z0-9.+-]", "-", str(value).lower())


def split_values(text: str) -> list[str]:
    """``V1,V2,...`` split at the commas outside brackets and quotes."""
    parts, depth, quote, cur = [], 0, "", ""
    for ch in text:
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(cur.strip())
            cur = ""
            continue
        cur += ch
    parts.append(cur.strip())
    return parts


def _unknown_key(key: str) -> ConfigError:
    import difflib

    valid = grid_keys()
    close = difflib.get_close_matches(key, valid, n=1, cutoff=0.6)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    section = key.split(".", 1)[0]
    same = [k for k in valid if k.startswith(section + ".")] or valid
    return ConfigError(f"--grid {key}: unknown key{hint}; valid keys: {', '.join(same)}")


def parse_grid(items: Sequence[str]) -> Grid:
    """``--grid`` items as a :class:`Grid`; ConfigError names the bad item."""
    keys: list[str] = []
    values: list[tuple[Any, ...]] = []
    valid = set(grid_keys())
    for item in items:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ConfigError(
                f"--grid {item!r}: expected KEY=V1,V2,..., e.g. controller.d_at=0.1,0.3"
            )
        if key in RESERVED:
            raise ConfigError(f"--grid {key}: not a grid key; {RESERVED[key]}")
        if key not in valid:
            raise _unknown_key(key)
        if key in keys:
            raise ConfigError(f"--grid {key}: given twice; put all its values in one --grid")
        texts = split_values(raw) if raw.strip() else []
        if not texts or any(not t for t in texts):
            raise ConfigError(f"--grid {key}: empty value in {raw!r}; give V1,V2,...")
        vals = tuple(parse_set(f"{key}={t}")[1] for t in texts)
        dup = [t for t, v in zip(texts, vals, strict=True) if vals.count(v) > 1]
        if dup:
            raise ConfigError(f"--grid {key}: value {dup[0]} given twice")
        keys.append(key)
        values.append(vals)
    return Grid(tuple(keys), tuple(values))


def check_grid(task: str, episodes: int, controllers: tuple[str, ...], grid: Grid) -> None:
    """Validate the request and every cell's config before any simulation (ConfigError
    names the cell)."""
    check_request(task, episodes, controllers)
    base = load_config(task)
    for cell in grid.cells():
        try:
            with_values(base, dict(cell.values))
        except ConfigError as exc:
            raise ConfigError(f"--grid cell {cell.cell_id}: {exc}") from None


def run_grid(
    task: str,
    episodes: int,
    controllers: tuple[str, ...],
    grid: Grid,
    out: Path,
    seed: int = 0,
    workers: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Callable[[int], None] | None = None,
    distribution: str = DEFAULT_DISTRIBUTION,
    tracked: tuple[str, ...] = DEFAULT_TRACKED,
) -> pd.DataFrame:
    """Evaluate every cell (paired episodes of ``distribution``, every controller) and
    write the grid table, the Pareto figure and the recommendation; returns the grid
    table."""
    from cobotgear_cli.report.pareto import draw_pareto, recommendation_markdown

    check_grid(task, episodes, controllers, grid)
    cells = grid.cells()
    batch = [(out / "cells" / c.cell_id, c.values) for c in cells]
    try:
        frames = evaluate_cells(
            task,
            episodes,
            controllers,
            batch,
            seed,
            workers,
            scheduler,
            resume,
            progress,
            False,
            distribution=distribution,
            tracked=tracked,
        )
    except Interrupted as exc:
        raise Interrupted(
            f"interrupted: the finished cells and rows are in {out}/cells", exc.finished, exc.total
        ) from None
    rows = []
    for cell, df in zip(cells, frames, strict=True):
        cmp = comparison(df)
        cmp.insert(0, "cell", cell.cell_id)
        for k, (key, value) in enumerate(cell.values):
            cmp.insert(1 + k, key, str(value) if isinstance(value, list) else value)
        rows.append(cmp)
    table = mark_front(pd.concat(rows, ignore_index=True))
    atomic_write_csv(out / "grid.csv", table)
    write_json(
        out / "grid.json",
        {
            "task": task,
            "episodes": episodes,
            "controllers": list(controllers),
            "seed": seed,
            "distribution": distribution,
            "tracked_points": list(tracked),
            "grid": {k: list(v) for k, v in zip(grid.keys, grid.values, strict=True)},
            "rate": rate_columns(table.columns).rate,
        },
    )
    draw_pareto(table, grid.keys, out)
    atomic_write_text(out / "recommendation.md", recommendation_markdown(table, grid.keys))
    return table
