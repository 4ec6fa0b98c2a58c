"""``cobotgear evaluate``: randomized, paired episodes per controller (a Monte Carlo safety
evaluation).

Episode i draws one human behaviour from the run seed (``episode_seed``): reach targets,
timing, hand speed (a fifth of the episodes are ISO 13855 worst-case approaches at up to
2.0 m/s), tracker noise and occlusion rates. Every controller faces exactly that episode
(paired). The rows are written in (episode, controller) order whatever the worker count
or backend, so a seed gives one ``evaluation.csv``; an interrupted evaluation resumes
without redoing finished rows.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from cobotgear_cli.config import ExperimentConfig, load_config
from cobotgear_cli.errors import ConfigError
from cobotgear_cli.outputs import atomic_write_csv, atomic_write_text, write_json

CONTROLLER_NAMES = ("none", "apf", "cobotgear", "cobotgear-velocity", "ssm")
MODES = ("position", "avoid_type1", "avoid_type2", "free_drive", "protective_stop", "ssm_slow")
EVAL_COLUMNS = [
    "episode",
    "controller",
    "seed",
    "collisions",
    "min_clearance_m",
    "task_time_s",
    "overhead_s",
    "completed",
    "path_length_m",
    "rms_jerk_mps3",
    "free_drive_entries",
    "protective_stops",
    *[f"time_{m}_s" for m in MODES],
    "worst_case",
]


def episode_seed(seed: int, episode: int) -> int:
    """The seed of one episode: the same for every controller (pairing)."""
    return (seed * 1_000_003 + episode * 7919 + 1) % (2**31 - 1)


@dataclass(frozen=True, slots=True)
class Episode:
    task: str
    episode: int
    controller: str
    seed: int
    sets: tuple[str, ...]
    worst_case: bool


def episode_sets(task: str, seed: int) -> tuple[tuple[str, ...], bool]:
    """The documented distributions of one episode, as config overrides."""
    rng = np.random.default_rng(seed)
    worst = bool(rng.uniform() < 0.2)
    sets = [
        f"tracker.htc_vive.noise_sd_xy_m={rng.uniform(0.0005, 0.003):.6f}",
        f"tracker.htc_vive.glitch_rate_per_s={rng.uniform(0.0, 0.2):.4f}",
        f"tracker.antilatency.occlusion_rate_per_s={rng.uniform(0.0, 0.2):.4f}",
    ]
    if task == "triangle":
        sets += [
            "human.motion=random",
            f"human.random.mean_interval_s={rng.uniform(3.0, 8.0):.3f}",
            "human.random.box_min=[-0.3, 0.85, 0.5]",
            "human.random.box_max=[0.3, 1.05, 0.75]",
            "human.random.horizon_s=60.0",
        ]
        if worst:
            sets += [
                "human.max_speed_mps=2.0",
                "human.random.duration_min_s=0.3",
                "human.random.duration_max_s=0.45",
            ]
    else:
        sets += [
            f"scene.human_start_s={rng.uniform(2.0, 14.0):.3f}",
            f"scene.human_reach_s={rng.uniform(0.5, 1.5) if not worst else 0.55:.3f}",
            f"scene.human_grasp_s={rng.uniform(0.5, 4.0):.3f}",
        ]
        if worst:
            sets += ["human.max_speed_mps=2.0"]
    return tuple(sets), worst


def _rms_jerk(trace: pd.DataFrame) -> float:
    t = trace["t"].to_numpy()
    if len(t) < 5:
        return float("nan")
    p = trace[["tcp_x", "tcp_y", "tcp_z"]].to_numpy()
    dt = float(np.median(np.diff(t)))
    jerk = np.diff(p, n=3, axis=0) / dt**3
    return float(np.sqrt(np.mean(np.sum(jerk**2, axis=1))))


def run_episode(ep: Episode) -> dict[str, object]:
    """Simulate one (episode, controller) pair and return its evaluation row."""
    from cobotgear_cli.metrics import summarize
    from cobotgear_cli.sim.runner import RunSpec, simulate

    cfg = load_config(ep.task, [*ep.sets, f"controller.kind={ep.controller}"])
    spec = RunSpec(f"ep{ep.episode}", ep.task, cfg.human.scenarios()[0], cfg, ep.seed)
    out = simulate(spec)
    s = summarize(out, "evaluate")
    modes = pd.Series(out.tick_modes).value_counts()
    period = cfg.sim.steps_per_tick / cfg.sim.physics_hz
    row: dict[str, object] = {
        "episode": ep.episode,
        "controller": ep.controller,
        "seed": ep.seed,
        "collisions": s.collisions,
        "min_clearance_m": s.min_clearance_m,
        "task_time_s": s.task_time_s,
        "overhead_s": float("nan"),
        "completed": bool(s.task_time_s == s.task_time_s),
        "path_length_m": s.path_length_m,
        "rms_jerk_mps3": _rms_jerk(out.trace),
        "free_drive_entries": s.free_drive_entries,
        "protective_stops": s.protective_stops,
    }
    for m in MODES:
        row[f"time_{m}_s"] = round(float(modes.get(m, 0)) * period, 6)
    row["worst_case"] = ep.worst_case
    return row


def baseline_time(task: str) -> float:
    """Task time of ``none`` without the human (the overhead reference)."""
    from cobotgear_cli.metrics import summarize
    from cobotgear_cli.sim.runner import RunSpec, simulate

    cfg = load_config(task, ["controller.kind=none"])
    spec = RunSpec("baseline", task, cfg.human.scenarios()[0], cfg, 0)
    return summarize(simulate(spec, human_present=False), "evaluate").task_time_s


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score 95 % interval of a binomial proportion k / n."""
    if n == 0:
        return float("nan"), float("nan")
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def comparison(df: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for name, g in df.groupby("controller", sort=False):
        n = len(g)
        k = int((g["collisions"] > 0).sum())
        lo, hi = wilson(k, n)
        row = {
            "controller": name,
            "episodes": n,
            "collision_rate": k / n,
            "collision_ci_low": lo,
            "collision_ci_high": hi,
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
    return pd.DataFrame(rows)


def comparison_markdown(cmp: pd.DataFrame) -> str:
    cols = [
        "controller",
        "episodes",
        "collision rate [95% CI]",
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
            f"{r['clearance_p5_m'] * 1000:.0f} / {r['clearance_median_m'] * 1000:.0f} | "
            f"{r['completed_rate']:.2f} | {r['overhead_median_s']:.1f} | "
            f"{r['path_length_mean_m']:.2f} | {r['rms_jerk_mean_mps3']:.1f} | "
            f"{r['free_drive_entries_mean']:.2f} |"
        )
    return "\n".join(lines) + "\n"


def draw(df: pd.DataFrame, cmp: pd.DataFrame, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from cobotgear_cli.figures import _save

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
    rate = cmp["collision_rate"].to_numpy()
    err = np.vstack(
        [rate - cmp["collision_ci_low"].to_numpy(), cmp["collision_ci_high"].to_numpy() - rate]
    )
    axes[2].bar(names, rate, yerr=err, capsize=4, color="tab:red", alpha=0.7)
    axes[2].set_ylim(0, 1)
    axes[2].set_ylabel("collision rate (95 % Wilson CI)")
    axes[2].set_title("episodes with robot-human contact", fontsize=9)
    for ax in axes:
        ax.tick_params(axis="x", labelrotation=20, labelsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(
        f"Monte Carlo evaluation: {len(df) // max(len(names), 1)} paired episodes "
        "(drawn by cobotgear from evaluation.csv)",
        fontsize=10,
    )
    return _save(fig, out / "figures", "evaluation")


def evaluate(
    task: str,
    episodes: int,
    controllers: tuple[str, ...],
    out: Path,
    seed: int = 0,
    workers: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Callable[[int], None] | None = None,
    report: bool = True,
) -> pd.DataFrame:
    """Run the paired episodes and write evaluation.csv, comparison.csv/.md and (with
    ``report``) the figures under ``out``; returns the evaluation table."""
    if task not in ("triangle", "pick-and-place"):
        raise ConfigError(f"--task {task!r}: choose triangle or pick-and-place")
    bad = [c for c in controllers if c not in CONTROLLER_NAMES]
    if bad or not controllers:
        raise ConfigError(
            f"--controllers: unknown {bad}; choose from {', '.join(CONTROLLER_NAMES)}"
        )
    if episodes < 1:
        raise ConfigError("--episodes must be at least 1")
    jobs = []
    for i in range(episodes):
        es = episode_seed(seed, i)
        sets, worst = episode_sets(task, es)
        for c in controllers:
            jobs.append(Episode(task, i, c, es, sets, worst))
    for job in jobs[: len(controllers)]:  # validate the episode configs before writing
        _validate(task, job)
    done: dict[tuple[int, str], dict] = {}
    path = out / "evaluation.csv"
    if resume and path.is_file():
        for row in pd.read_csv(path).to_dict("records"):
            done[(int(row["episode"]), str(row["controller"]))] = row
    todo = [j for j in jobs if (j.episode, j.controller) not in done]
    order = {(j.episode, j.controller): k for k, j in enumerate(jobs)}

    def store(row: dict) -> None:
        done[(int(row["episode"]), str(row["controller"]))] = row
        rows = [done[k] for k in sorted(done, key=order.__getitem__) if k in order]
        atomic_write_csv(path, pd.DataFrame(rows, columns=EVAL_COLUMNS))
        if progress:
            progress(1)

    if scheduler:
        _run_dask(todo, scheduler, store)
        base = baseline_time(task)
    elif workers <= 1:
        for j in todo:
            store(run_episode(j))
        base = baseline_time(task)
    else:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=workers) as ex:
            base_future = ex.submit(baseline_time, task)  # in parallel with the episodes
            for row in ex.map(run_episode, todo, chunksize=1):
                store(row)
            base = base_future.result()
    ordered = [done[k] for k in sorted(done, key=order.__getitem__) if k in order]
    df = pd.DataFrame(ordered, columns=EVAL_COLUMNS)
    df["overhead_s"] = df["task_time_s"].astype(float) - base
    atomic_write_csv(path, df)
    cmp = comparison(df)
    atomic_write_csv(out / "comparison.csv", cmp)
    atomic_write_text(out / "comparison.md", comparison_markdown(cmp))
    write_json(
        out / "evaluation.json",
        {
            "task": task,
            "episodes": episodes,
            "controllers": list(controllers),
            "seed": seed,
            "baseline_task_time_s": base,
        },
    )
    if report:
        draw(df, cmp, out)
    return df


def _validate(task: str, job: Episode) -> ExperimentConfig:
    from cobotgear_cli.sim.runner import human_motion

    cfg = load_config(task, [*job.sets, f"controller.kind={job.controller}"])
    human_motion(cfg, cfg.human.scenarios()[0], job.seed)
    return cfg


def _run_dask(todo: list[Episode], scheduler: str, store: Callable[[dict], None]) -> None:
    try:
        from dask.distributed import Client
    except ImportError:
        raise ConfigError("--scheduler needs dask.distributed: pip install 'distributed'") from None
    with Client(scheduler) as client:
        futures = client.map(run_episode, todo, pure=False)
        for fut in futures:  # in submission order: deterministic rows
            store(fut.result())
