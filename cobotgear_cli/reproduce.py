"""``cobotgear reproduce`` (``make reproduce-figures``): every experiment, figures, claims.

Writes under OUT (default ``results/``):

- ``sweep-theta_obs/`` and ``sweep-d_at/``: experiments 1 and 2 on the paper's two hand
  placements (summary, traces, Figs. 5 and 6 equivalents);
- ``family/theta_obs`` and ``family/d_at``: the same sweeps on hand placements within 3 cm
  of the start-goal segment, so that the claims are not checked on one point only;
- ``claims.csv`` and ``README.md``: the table of the paper's claims as measured.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from cobotgear_cli.calibration.placements import placement_family
from cobotgear_cli.claims import ClaimResult, check_all
from cobotgear_cli.config import ExperimentConfig, experiment_path, load_config
from cobotgear_cli.experiment import Plan, execute, plan
from cobotgear_cli.figures import draw_all
from cobotgear_cli.outputs import atomic_write_csv, atomic_write_text, git_commit

PAPER_TYPE1 = {"in_path"}
#: Episodes per controller of the small evaluation in ``make reproduce-figures``.
EVAL_EPISODES = 10
CLAIM_TEXT = {
    "C1": "bigger theta_OBS, larger security distance",
    "C2": "small d_AT (0.1 m) does not permit a proper evasion",
    "C3": "big d_AT (0.3 m) costs delay and displacement",
    "C4": "goal within 1 cm, no hand contact, <= 6 mode switches",
}
README_START = "<!-- claims:start (written by `cobotgear reproduce`) -->"
README_END = "<!-- claims:end -->"


TASK_CLAIMS = {
    "T1": "no collision between the robot and the human, or the scene",
    "T2": "the robot avoids the hand and then returns to its path (task completed)",
    "T3": "the task takes longer with the human than without",
    "T4": "free drive is entered and left",
    "T5": "each side puts its four objects into its box",
}


def task_claims(summary: pd.DataFrame, free_drive: bool = True) -> list[ClaimResult]:
    """The section IV/V claims on one task's summary rows (T4 only where asked)."""
    out: list[ClaimResult] = []
    for _, r in summary.iterrows():
        sc = str(r["run_id"])
        avoid = float(r["time_avoid_type1_s"] + r["time_avoid_type2_s"])
        done = bool(r["reached_goal"]) and r["task_time_s"] == r["task_time_s"]
        hits, env = int(r["collisions"]), int(r["env_collisions"])
        extra = float(r["task_time_s"] - r["baseline_task_time_s"])
        out.append(
            ClaimResult(
                "T1",
                sc,
                hits == 0 and env == 0,
                f"{hits} human, {env} scene contact events; "
                f"min clearance {r['min_clearance_m'] * 1000:.0f} mm",
                float(r["min_clearance_m"]),
            )
        )
        out.append(
            ClaimResult(
                "T2",
                sc,
                avoid > 0 and done,
                f"{avoid:.1f} s in avoidance, task completed: {done}",
                avoid,
            )
        )
        out.append(
            ClaimResult(
                "T3",
                sc,
                extra > 0,
                f"{r['task_time_s']:.1f} s with, {r['baseline_task_time_s']:.1f} s without",
                extra,
            )
        )
        if free_drive:
            entries = int(r["free_drive_entries"])
            out.append(
                ClaimResult(
                    "T4",
                    sc,
                    entries >= 1 and done,
                    f"{entries} entries, {r['time_free_drive_s']:.1f} s in free drive, "
                    f"{'then resumed' if done else 'not resumed'}",
                    float(r["time_free_drive_s"]),
                )
            )
        if r["experiment"] == "pick-and-place":
            n_r, n_h = float(r["objects_placed"]), float(r["human_objects_placed"])
            out.append(
                ClaimResult(
                    "T5",
                    sc,
                    n_r == 4 and n_h == 4,
                    f"robot {n_r:.0f}/4, person {n_h:.0f}/4 objects in their boxes",
                    n_r,
                )
            )
    return out


def task_markdown(claims: list[ClaimResult]) -> str:
    lines = ["| claim | statement | run | holds | measured |", "|---|---|---|---|---|"]
    for c in claims:
        lines.append(
            f"| {c.claim} | {TASK_CLAIMS[c.claim]} | {c.scenario} | "
            f"{'yes' if c.holds else '**NO**'} | {c.measured} |"
        )
    return "\n".join(lines)


@dataclass(frozen=True, slots=True)
class ReproduceResult:
    claims: tuple[ClaimResult, ...]
    wall_s: float
    out_dir: Path
    task_claims: tuple[ClaimResult, ...] = ()

    @property
    def all_hold(self) -> bool:
        return all(c.holds for c in self.claims + self.task_claims)


def family_config(cfg: ExperimentConfig) -> ExperimentConfig:
    fam = placement_family(cfg.task.start, cfg.task.goal, xs=(-0.05, 0.0, 0.05), directions=4)
    data = cfg.model_dump(mode="json", exclude_none=True)
    data["human"]["placements"] = [{"name": p.name, "position": list(p.position)} for p in fam]
    return ExperimentConfig.model_validate(data)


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
    for name in ("C1", "C2", "C3", "C4"):
        group = [c for c in fam if c.claim == name]
        if group:
            ok = sum(c.holds for c in group)
            worst = min(group, key=lambda c: c.margin)
            lines.append(
                f"| {name} | {CLAIM_TEXT[name]} | {len(group)} family placements "
                f"| {ok}/{len(group)} | worst: {worst.scenario}: {worst.measured} |"
            )
    return "\n".join(lines)


def _update_block(path: Path, block: str) -> None:
    if not path.is_file():
        return
    text = path.read_text(encoding="utf-8")
    if README_START not in text or README_END not in text:
        return
    head, rest = text.split(README_START, 1)
    _, tail = rest.split(README_END, 1)
    atomic_write_text(path, f"{head}{README_START}\n{block}\n{README_END}{tail}")


def run_reproduce(
    out: Path,
    workers: int,
    progress: Callable[[str, int, int], None] | None = None,
    readme: Path | None = None,
) -> ReproduceResult:
    t0 = time.perf_counter()
    cfg = load_config("point-to-point")
    fam_cfg = family_config(cfg)
    jobs = [
        ("sweep theta_obs", plan(cfg, out / "sweep-theta_obs", sweep="theta_obs")),
        ("sweep d_at", plan(cfg, out / "sweep-d_at", sweep="d_at")),
        ("family theta_obs", plan(fam_cfg, out / "family" / "theta_obs", sweep="theta_obs")),
        ("family d_at", plan(fam_cfg, out / "family" / "d_at", sweep="d_at")),
    ]

    def run(label: str, p: Plan) -> pd.DataFrame:
        done = 0

        def tick(_summary: object) -> None:
            nonlocal done
            done += 1
            if progress:
                progress(label, done, len(p.runs))

        return execute(p, workers=workers, on_done=tick).summary

    summaries = {label: run(label, p) for label, p in jobs}
    tasks = [name for name in ("triangle", "pick-and-place") if experiment_path(name).is_file()]
    for name in tasks:
        summaries[name] = run(name, plan(load_config(name), out / name))
    fault_md = ""
    if "triangle" in tasks:
        from cobotgear_cli.fault_matrix import faults_markdown, run_faults

        if progress:
            progress("faults", 0, 1)
        fault_md = faults_markdown(run_faults(out / "faults", workers))
    eval_md = ""
    if "triangle" in tasks:
        from cobotgear_cli.evaluation import CONTROLLER_NAMES, comparison_markdown, evaluate

        if progress:
            progress("evaluation", 0, 1)
        df_eval = evaluate(
            "triangle", EVAL_EPISODES, CONTROLLER_NAMES, out / "evaluation", seed=0, workers=workers
        )
        from cobotgear_cli.evaluation import comparison

        eval_md = comparison_markdown(comparison(df_eval))
    for d in ("sweep-theta_obs", "sweep-d_at", *tasks):
        draw_all(out / d)
    t_claims = [
        c for name in tasks for c in task_claims(summaries[name], free_drive=name == "triangle")
    ]
    atomic_write_csv(
        out / "task_claims.csv",
        pd.DataFrame(
            [
                {
                    "claim": c.claim,
                    "statement": TASK_CLAIMS[c.claim],
                    "run": c.scenario,
                    "holds": c.holds,
                    "measured": c.measured,
                }
                for c in t_claims
            ]
        ),
    )
    theta = pd.concat([summaries["sweep theta_obs"], summaries["family theta_obs"]])
    dat = pd.concat([summaries["sweep d_at"], summaries["family d_at"]])
    type1 = PAPER_TYPE1 | {p.name for p in fam_cfg.human.placements}
    paper = {p.name for p in cfg.human.placements}
    claims = check_all(theta, dat, type1, paper)
    atomic_write_csv(out / "claims.csv", claims_table(claims))
    wall = time.perf_counter() - t0
    table = claims_markdown(claims)
    c = cfg.controller
    gains = (
        f"k_PC1 = {c.k_pc1} m/s, k_PC2 = {c.k_pc2} 1/m, k_CA1 = {c.k_ca1}, "
        f"k_CA2 = {c.k_ca2}, k_CA3 = {c.k_ca3} m^3/s^2, k_rep = {c.k_rep} s, "
        f"blend = {c.blend} (tau = {c.tau_per_m} 1/m, lambda = {c.blend_length_m} m), "
        f"angle_velocity = {c.angle_velocity}, type_hysteresis = {c.type_hysteresis_deg} deg"
    )
    task_section = ""
    if "triangle" in tasks:
        rid = str(summaries["triangle"]["run_id"].iloc[0])
        task_section += f"""
## Triangle task (paper section IV, Figs. 7 and 8)

The TCP loops A -> B -> C -> A three times while the hand (HTC Vive model) reaches into the
B-C and C-A sections and once straight at the TCP. Orange: the path without the human;
green: with the human; red dots: avoidance active; blue: free drive.

![Triangle scene](triangle/figures/scene.png)

![Fig. 7 equivalent](triangle/figures/fig7_paths_{rid}.png)

![Fig. 8 equivalent](triangle/figures/fig8_timeline_{rid}.png)
"""
    if "pick-and-place" in tasks:
        rid = str(summaries["pick-and-place"]["run_id"].iloc[0])
        task_section += f"""
## Pick and place (paper section V, Fig. 10)

The robot (suction tool) puts the green cubes and red cylinders into its box (blue) while
the person (AntiLatency model) puts the brown cubes and black cylinders into theirs (grey).

![Pick-and-place scene](pick-and-place/figures/scene.png)

![Fig. 10 equivalent](pick-and-place/figures/fig10_tcp_xyz_{rid}.png)
"""
    if t_claims:
        task_section += f"""
### The claims of sections IV and V, as measured

{task_markdown(t_claims)}
"""
    if eval_md:
        task_section += f"""
## Monte Carlo evaluation (`cobotgear evaluate`): five controllers, paired episodes

{EVAL_EPISODES} randomized triangle episodes (random reaches into the shared area, a fifth
at ISO 13855 worst-case speeds, random tracker noise and glitches), each faced by every
controller. Collision rate: episodes with any robot-human contact, with its 95 % Wilson
interval; overhead: task time against `none` without the human. A small run, sized for
`make reproduce-figures`; run `cobotgear evaluate --episodes 100` for tighter intervals.

![evaluation](evaluation/figures/evaluation.png)

{eval_md}"""
    if fault_md:
        task_section += f"""
## Fault matrix (`cobotgear faults`): tracking faults on the triangle task

Each fault is injected from 3.5 s to 5.0 s of lap 1 while the hand reaches into the B-C
section. On lost tracking the controller ramps its joint command to zero within
`controller.stop_ramp_s` = 0.2 s (mode `protective_stop`) and stays stopped until fresh,
plausible data arrives; `max_tcp_speed_lost_mps` is measured from 0.3 s after each stop
began (ramp plus one control period). Details: `faults/faults.csv`, docs/safety.md.

{fault_md}"""
    readme_text = f"""# Results

Everything in this directory was written by `cobotgear reproduce --out {out}`
(`make reproduce-figures`) in {wall:.1f} s of wall time, at commit `{git_commit() or "n/a"}`.
Positions are in UR's base frame (m). Redraw any figure from its CSVs with
`cobotgear figures <dir>`.

## Experiment 1: theta_OBS sweep (paper Fig. 5), d_AT = 0.2 m

![Fig. 5 equivalent](sweep-theta_obs/figures/fig5_theta_obs.png)

## Experiment 2: d_AT sweep (paper Fig. 6), theta_OBS = 45 deg

![Fig. 6 equivalent](sweep-d_at/figures/fig6_d_at.png)

## The paper's claims, as measured

Gains: {gains}.
Paper placements: `in_path` (Fig. 4b, type 1) and `beside_path` (Fig. 4c); family
placements: centres at x in {{-0.05, 0, 0.05}} m on the segment and 3 cm off it in four
directions (`family/`).

{table}

Per-placement numbers: `claims.csv`; per-run numbers: `*/summary.csv`.
{task_section}"""
    atomic_write_text(out / "README.md", readme_text)
    block = f"{table}\n\nGains: {gains}. Measured by `make reproduce-figures` ({wall:.1f} s)."
    if t_claims:
        block += f"\n\nSections IV and V (human in the loop):\n\n{task_markdown(t_claims)}"
    if fault_md:
        block += f"\n\nTracking faults on the triangle task (`cobotgear faults`):\n\n{fault_md}"
    _update_block(readme or Path("README.md"), block)
    return ReproduceResult(tuple(claims), wall, out, tuple(t_claims))
