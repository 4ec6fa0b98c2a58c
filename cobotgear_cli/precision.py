"""The one precision of every number the tool writes to a CSV: 6 decimal places.

That is 1 um for lengths in m, 1 us for times in s, 1 urad for angles in rad, and 1e-6
of any ratio: finer than every claim needs (the claims tables print 0.1 mm and 0.01 s),
and much coarser than the last-digit differences between two x86_64 machines (about
1e-15 relative), so that two machines write the same bytes. It is also no finer than
the simulation resolves: its clock ticks in physics steps of 1/240 s (4.2 ms) and the trace
samples every 50 ms, so 1 us already exceeds it; a distance's sub-micrometre digits depend
on the order of floating-point operations, not on the physics.

A value is rounded to 6 decimals with NumPy (``np.round``) and written with exactly 6
decimals (``0.074025``, ``45.000000``, ``0.000009``, never ``9e-06``); ``-0.0`` becomes
``0.000000``; NaN is an empty field. Integers stay integers (``3``). ``decimals=None``
keeps the exact value in its shortest round-trip form (only for inputs, e.g. the gains of
``calibrate``'s candidates).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

#: Decimal places of every float in a CSV the tool writes.
CSV_DECIMALS = 6


def quantize(value: float, decimals: int = CSV_DECIMALS) -> float:
    """One float rounded to ``decimals`` places (NaN and infinities unchanged)."""
    if not math.isfinite(value):
        return value
    return float(np.round(value, decimals)) + 0.0


def quantize_frame(df: pd.DataFrame, decimals: int | None = CSV_DECIMALS) -> pd.DataFrame:
    """A copy of ``df`` with every float rounded to ``decimals`` places."""
    if decimals is None:
        return df
    out = df.copy()
    for col in out.columns:
        s = out[col]
        if pd.api.types.is_float_dtype(s.dtype):
            out[col] = np.round(s.to_numpy(dtype=float), decimals) + 0.0
        elif s.dtype == object:
            out[col] = [quantize(v, decimals) if isinstance(v, float) else v for v in s.tolist()]
    return out


def _fixed(value: object, decimals: int) -> object:
    """A float of an object column as its fixed-decimal text (NaN as an empty field)."""
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.{decimals}f}"
    return value


def csv_text(df: pd.DataFrame, decimals: int | None = CSV_DECIMALS) -> str:
    """The CSV text of ``df`` at the tool's precision (no index, ``\\n`` line ends): every
    float with exactly ``decimals`` places, or its shortest form when ``decimals`` is None."""
    if decimals is None:
        return df.to_csv(index=False, lineterminator="\n")
    out = quantize_frame(df, decimals)
    for col in out.columns:
        if out[col].dtype == object:
            out[col] = [_fixed(v, decimals) for v in out[col].tolist()]
    return out.to_csv(index=False, lineterminator="\n", float_format=f"%.{decimals}f")
