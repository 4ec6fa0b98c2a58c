"""Per-controller statistics of an evaluation table: rates with Wilson intervals, clearance
quantiles, task-time overhead, path length and smoothness; with the evaluation's event
table (``events.csv``), the robot-moving contact rate at each of ``MOVING_THRESHOLDS_MPS``
(the episodes with an event whose robot point moved toward the person faster than the
threshold at first touch, over the controller's episodes in ``evaluation.csv``)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from cobotgear_cli.controller import Mode
from cobotgear_cli.safety.limits import MOVING_THRESHOLDS_MPS

#: The controller modes whose time is reported per episode, in the ``Mode`` enum's order.
MODES = tuple(m.value for m in Mode)


def rms_jerk(trace: pd.DataFrame) -> float:
    """RMS of the TCP jerk (m/s^3), third finite difference of the traced positions."""
    t = trace["t"].to_numpy()
    if len(t) < 5:
        return float("nan")
    p = trace[["tcp_x", "tcp_y", "tcp_z"]].to_numpy()
    dt = float(np.median(np.diff(t)))
    jerk = np.diff(p, n=3, axis=0) / dt**3
    return float(np.sqrt(np.mean(np.sum(jerk**2, axis=1))))


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score 95 % interval of a binomial proportion k / n."""
    if n == 0:
        return float("nan"), float("nan")
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def threshold_column(threshold_mps: float) -> str:
    """The comparison's column of the robot-moving contact rate at ``threshold_mps``."""
    return f"moving_contact_rate_at_{round(threshold_mps * 1000):d}mmps"


def moving_rates(df: pd.DataFrame, events: pd.DataFrame) -> pd.DataFrame:
    """Per controller (in the table's order) and threshold: the episodes, those with an
    event whose ``robot_speed_normal_mps`` exceeds the threshold, their rate and its
    Wilson interval. ``df`` is the evaluation table (the episodes), ``events`` its events."""
    rows = []
    for name, g in df.groupby("controller", sort=False):
        n = len(g)
        mine = events[events["controller"] == name]
        speed = pd.to_numeric(mine["robot_speed_normal_mps"], errors="raise")
        for th in MOVING_THRESHOLDS_MPS:
            k = int(mine.loc[speed > th, "episode"].nunique())
            lo, hi = wilson(k, n)
            rows.append(
                {
                    "controller": name,
                    "threshold_mps": th,
                    "episodes": n,
                    "moving_episodes": k,
                    "rate": k / n if n else float("nan"),
                    "ci_low": lo,
                    "ci_high": hi,
                }
            )
    return pd.DataFrame(rows)


def comparison(df: pd.DataFrame, events: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per controller; with ``events`` also the robot-moving contact rate at each
    threshold (:func:`threshold_column`)."""
    rows = []
    for name, g in df.groupby("controller", sort=False):
        n = len(g)
        k = int((g["collisions"] > 0).sum())
        lo, hi = wilson(k, n)
        row: dict[str, object] = {
            "controller": name,
            "episodes": n,
            "collision_rate": k / n,
            "collision_ci_low": lo,
            "collision_ci_high": hi,
            **_pfl_columns(g, n),
            "clearance_p5_m": float(g["min_clearance_m"].quantile(0.05)),
            "clearance_median_m": float(g["min_clearance_m"].median()),
            "completed_rate": float(g["completed"].mean()),
            "overhead_median_s": float(g["overhead_s"].median()),
            "overhead_mean_s": float(g["overhead_s"].mean()),
            "path_length_mean_m": float(g["path_length_m"].mean()),
            "rms_jerk_mean_mps3": float(g["rms_jerk_mps3"].mean()),
            "free_drive_entries_mean": float(g["free_drive_entries"].mean()),
        }
        for m in MODES:
            row[f"time_{m}_mean_s"] = float(g[f"time_{m}_s"].mean())
        rows.append(row)
    out = pd.DataFrame(rows)
    if events is not None:
        rates = moving_rates(df, events)
        for th in MOVING_THRESHOLDS_MPS:
            at = rates[rates["threshold_mps"] == th].set_index("controller")["rate"]
            out[threshold_column(th)] = out["controller"].map(at).astype(float)
    return out


def _pfl_columns(g: pd.DataFrame, n: int) -> dict[str, float]:
    """Robot-moving contacts (rate, Wilson interval), PFL-exceeded rate, SSM violation time;
    NaN for an evaluation.csv written before these columns existed."""
    if not {"robot_moving_contacts", "pfl_exceeded", "ssm_violation_s"} <= set(g.columns):
        nan = float("nan")
        keys = ("moving_contact_rate", "moving_contact_ci_low", "moving_contact_ci_high")
        rates = (f"{c}_rate" for c in ("pfl_exceeded", *PFL_VERDICTS))
        return dict.fromkeys((*keys, *rates, "ssm_violation_mean_s"), nan)
    k = int((g["robot_moving_contacts"] > 0).sum())
    lo, hi = wilson(k, n)
    out = {
        "moving_contact_rate": k / n,
        "moving_contact_ci_low": lo,
        "moving_contact_ci_high": hi,
        "pfl_exceeded_rate": _true_rate(g["pfl_exceeded"]),
        "ssm_violation_mean_s": float(g["ssm_violation_s"].mean()),
    }
    for col in PFL_VERDICTS:  # NaN for a table written before the verdicts existed
        out[f"{col}_rate"] = _true_rate(g[col]) if col in g else float("nan")
    return out


#: The per-episode PFL verdicts beside the conservative ``pfl_exceeded``.
PFL_VERDICTS = ("pfl_exceeded_urdf", "pfl_exceeded_annex_a", "pfl_exceeded_robot_share")


def _true_rate(col: pd.Series) -> float:
    return float(col.astype(str).str.lower().isin(("true", "1")).mean())


def by_kind(df: pd.DataFrame) -> pd.DataFrame:
    """Per episode kind (``episode_kind``, sorted) and controller (in the table's order): the
    episodes, the robot-moving contact rate with its Wilson interval, the PFL-exceeded and
    completed rates."""
    rows = []
    for (kind, name), g in df.groupby(["episode_kind", "controller"], sort=False):
        n = len(g)
        pfl = _pfl_columns(g, n)
        rows.append(
            {
                "episode_kind": kind,
                "controller": name,
                "episodes": n,
                "moving_contact_rate": pfl["moving_contact_rate"],
                "moving_contact_ci_low": pfl["moving_contact_ci_low"],
                "moving_contact_ci_high": pfl["moving_contact_ci_high"],
                "pfl_exceeded_rate": pfl["pfl_exceeded_rate"],
                "completed_rate": float(g["completed"].mean()),
            }
        )
    return pd.DataFrame(rows).sort_values("episode_kind", kind="stable", ignore_index=True)
