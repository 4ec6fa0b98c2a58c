"""The ``cobotgear`` command line: thin Typer commands over plain functions."""

from __future__ import annotations

import json
import os
import sys
import time
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Annotated

import typer

from cobotgear_cli import __version__
from cobotgear_cli.errors import CobotGearError

app = typer.Typer(
    name="cobotgear",
    help="Reproduce and study CobotGear potential-field collision avoidance (UR10, PyBullet).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
run_app = typer.Typer(help="Run one experiment.", no_args_is_help=True)
config_app = typer.Typer(help="Inspect experiment configurations.", no_args_is_help=True)
app.add_typer(run_app, name="run")
app.add_typer(config_app, name="config")

ConfigOpt = Annotated[
    Path | None, typer.Option("--config", help="experiment TOML (default: experiments/<name>.toml)")
]
SetOpt = Annotated[
    list[str] | None,
    typer.Option("--set", help="override KEY=VALUE, dotted key and TOML value; repeatable"),
]
SeedOpt = Annotated[int | None, typer.Option("--seed", help="seed (default: the config's)")]
OutOpt = Annotated[Path | None, typer.Option("--out", help="output directory")]
ControllerOpt = Annotated[
    str | None,
    typer.Option("--controller", help="none, apf, cobotgear, cobotgear-velocity or ssm"),
]
ResumeOpt = Annotated[
    bool, typer.Option("--resume", help="keep the runs already finished in --out, do the rest")
]
RenderOpt = Annotated[
    bool,
    typer.Option("--render", help="write runs/<id>/animation.gif (TinyRenderer, 4 frames/s)"),
]
WorkersOpt = Annotated[
    int, typer.Option("--workers", min=1, help="parallel processes (default: all cores)")
]


def _fail(exc: CobotGearError) -> None:
    typer.secho(f"error: {exc}", fg=typer.colors.RED, err=True)
    raise typer.Exit(2)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"cobotgear {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="print version")
    ] = False,
) -> None:
    """CobotGear: the paper's controller, its experiments and figures, headless."""


DEFAULT_WORKERS = max(1, min(os.cpu_count() or 1, 8))


def _run_experiment(
    name: str,
    config: Path | None,
    sets: list[str] | None,
    seed: int | None,
    out: Path | None,
    sweep: str | None,
    values: list[float] | None,
    workers: int,
    resume: bool = False,
) -> None:
    from cobotgear_cli.config import load_config
    from cobotgear_cli.experiment import RunInterrupted, execute, finished_rows, plan
    from cobotgear_cli.figures import draw_all

    t0 = time.perf_counter()
    try:
        cfg = load_config(config or name, sets or [])
        if cfg.experiment.name != name:
            raise CobotGearError(
                f"{config}: it is the '{cfg.experiment.name}' experiment; run it with "
                f"`cobotgear run {cfg.experiment.name} --config {config}`"
            )
        default_out = Path("results") / (f"sweep-{sweep}" if sweep else cfg.experiment.name)
        p = plan(cfg, out or default_out, seed=seed, sweep=sweep, values=values)
    except CobotGearError as exc:
        _fail(exc)
    label = f"{p.experiment} {'sweep ' + sweep if sweep else 'run'}"
    todo = len(p.runs) - (len(finished_rows(p)) if resume else 0)
    try:
        with typer.progressbar(length=todo, label=label, file=sys.stderr) as bar:
            result = execute(p, workers=workers, on_done=lambda _s: bar.update(1), resume=resume)
    except CobotGearError as exc:
        _fail(exc)
    except RunInterrupted as exc:
        typer.secho(
            f"{exc}; summary.csv lists them. Re-run the same command with --resume to finish.",
            fg=typer.colors.YELLOW,
            err=True,
        )
        raise typer.Exit(130) from None
    figs = draw_all(p.out_dir)
    df = result.summary
    cols = [
        "run_id",
        "reached_goal",
        "duration_s",
        "min_d_ro_m",
        "min_clearance_m",
        "max_path_deviation_m",
        "mode_switches",
    ]
    if p.runs and p.runs[0].config.task.kind != "point_to_point":
        cols = [
            "run_id",
            "laps",
            "objects_placed",
            "task_time_s",
            "baseline_task_time_s",
            "collisions",
            "env_collisions",
            "free_drive_entries",
            "min_clearance_m",
        ]
    typer.echo(df[cols].to_string(index=False, float_format=lambda v: f"{v:.4f}"))
    typer.echo(
        f"wrote {p.out_dir}/summary.csv, {len(p.runs)} traces, "
        f"{', '.join(str(f) for f in figs if f.suffix == '.png')} "
        f"in {time.perf_counter() - t0:.1f} s"
    )


RUN_COMMANDS = {
    "point-to-point": "Section III: the TCP moves from start to goal past each hand placement.",
    "triangle": "Section IV: the TCP loops A-B-C while a tracked hand reaches into the "
    "shared area.",
    "pick-and-place": "Section V: robot and person each move their four objects from a "
    "shared rack to their box.",
}


def _register_run(name: str, doc: str) -> None:
    def command(
        config: ConfigOpt = None,
        set_: SetOpt = None,
        seed: SeedOpt = None,
        out: OutOpt = None,
        workers: WorkersOpt = DEFAULT_WORKERS,
        render: RenderOpt = False,
        resume: ResumeOpt = False,
        controller: ControllerOpt = None,
    ) -> None:
        sets = _overrides(set_, render, controller)
        _run_experiment(name, config, sets, seed, out, None, None, workers, resume)

    command.__doc__ = doc
    run_app.command(name)(command)


for _name, _doc in RUN_COMMANDS.items():
    _register_run(_name, _doc)


def _overrides(sets: list[str] | None, render: bool, controller: str | None) -> list[str]:
    """The --set items plus those that --render and --controller stand for."""
    return [
        *(sets or []),
        *(["sim.render_fps=4"] if render else []),
        *([f"controller.kind={controller}"] if controller else []),
    ]


def _parse_values(text: str | None) -> list[float] | None:
    if text is None:
        return None
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise CobotGearError(f"--values {text!r}: expected numbers separated by commas") from None


@app.command()
def sweep(
    param: Annotated[str, typer.Option("--param", help="theta_obs or d_at")],
    values: Annotated[
        str | None, typer.Option("--values", help="comma-separated, e.g. 35,40,45,50")
    ] = None,
    config: ConfigOpt = None,
    set_: SetOpt = None,
    seed: SeedOpt = None,
    out: OutOpt = None,
    workers: WorkersOpt = DEFAULT_WORKERS,
    resume: ResumeOpt = False,
    controller: ControllerOpt = None,
) -> None:
    """Experiments 1 and 2: sweep theta_OBS (deg) or d_AT (m) over both hand placements."""
    try:
        vals = _parse_values(values)
    except CobotGearError as exc:
        _fail(exc)
    sets = _overrides(set_, False, controller)
    _run_experiment("point-to-point", config, sets, seed, out, param, vals, workers, resume)


@app.command()
def figures(results_dir: Annotated[Path, typer.Argument(help="a run or sweep output dir")]) -> None:
    """Redraw the figures of RESULTS_DIR from its CSVs, without simulating."""
    from cobotgear_cli.figures import draw_all

    try:
        paths = draw_all(results_dir)
    except CobotGearError as exc:
        _fail(exc)
    for p in paths:
        typer.echo(f"wrote {p}")


@config_app.command("show")
def config_show(
    experiment: Annotated[str, typer.Argument(help="experiment name or TOML path")],
    set_: SetOpt = None,
) -> None:
    """Print the effective configuration of EXPERIMENT as TOML."""
    from cobotgear_cli.config import load_config

    try:
        cfg = load_config(experiment, set_ or [])
    except CobotGearError as exc:
        _fail(exc)
    typer.echo(cfg.to_toml())


@app.command()
def reproduce(
    out: Annotated[Path, typer.Option("--out", help="results directory")] = Path("results"),
    workers: WorkersOpt = DEFAULT_WORKERS,
) -> None:
    """Run every experiment, draw every figure, and write the claims table (results/README.md)."""
    from cobotgear_cli.reproduce import run_reproduce

    state: dict[str, object] = {}

    def progress(label: str, done: int, total: int) -> None:
        if state.get("label") != label:
            if state.get("bar") is not None:
                state["bar"].__exit__(None, None, None)  # type: ignore[union-attr]
            bar = typer.progressbar(length=total, label=f"{label:<17}", file=sys.stderr)
            bar.__enter__()
            state.update(label=label, bar=bar)
        state["bar"].update(1)  # type: ignore[union-attr]

    try:
        res = run_reproduce(out, workers, progress)
    except CobotGearError as exc:
        _fail(exc)
    if state.get("bar") is not None:
        state["bar"].__exit__(None, None, None)  # type: ignore[union-attr]
    held = sum(c.holds for c in res.claims)
    typer.echo(f"claims: {held}/{len(res.claims)} hold (see {out}/README.md, {out}/claims.csv)")
    held_t = sum(c.holds for c in res.task_claims)
    typer.echo(f"task claims: {held_t}/{len(res.task_claims)} hold ({out}/task_claims.csv)")
    for c in res.claims + res.task_claims:
        if not c.holds:
            typer.echo(f"  does not hold: {c.claim} {c.scenario}: {c.measured}")
    typer.echo(f"reproduce-figures: {res.wall_s:.1f} s wall time, results in {out}/")


@app.command()
def evaluate(
    task: Annotated[str, typer.Option("--task", help="triangle or pick-and-place")] = "triangle",
    episodes: Annotated[
        int, typer.Option("--episodes", min=1, help="episodes per controller")
    ] = 20,
    controllers: Annotated[
        str, typer.Option("--controllers", help="comma-separated controller names")
    ] = "none,apf,cobotgear,cobotgear-velocity,ssm",
    workers: WorkersOpt = DEFAULT_WORKERS,
    seed: Annotated[int, typer.Option("--seed")] = 0,
    out: Annotated[Path, typer.Option("--out")] = Path("results/evaluation"),
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="Dask scheduler, tcp://HOST:PORT")
    ] = None,
    resume: ResumeOpt = False,
) -> None:
    """Randomized, paired episodes per controller: collision rates, clearance, overhead."""
    from cobotgear_cli.evaluation import evaluate as run_eval

    names = tuple(c.strip() for c in controllers.split(",") if c.strip())
    t0 = time.perf_counter()
    total = episodes * len(names)
    try:
        with typer.progressbar(
            length=total, label="episodes", file=sys.stderr, show_eta=True
        ) as bar:
            df = run_eval(
                task,
                episodes,
                names,
                out,
                seed,
                workers,
                scheduler,
                resume,
                progress=bar.update,
            )
    except CobotGearError as exc:
        _fail(exc)
    except (KeyboardInterrupt, BrokenProcessPool):
        typer.secho(
            f"interrupted: the finished rows are in {out}/evaluation.csv; re-run the "
            "same command with --resume to finish",
            fg=typer.colors.YELLOW,
            err=True,
        )
        raise typer.Exit(130) from None
    wall = time.perf_counter() - t0
    typer.echo((out / "comparison.md").read_text())
    typer.echo(
        f"{len(df)} rows in {out}/evaluation.csv, {wall:.1f} s "
        f"({len(df) / wall:.2f} episodes/s with {workers} workers)"
    )


@app.command()
def faults(
    out: Annotated[Path, typer.Option("--out", help="output directory")] = Path("results/faults"),
    workers: WorkersOpt = DEFAULT_WORKERS,
) -> None:
    """Run every tracking-fault type on the triangle task and tabulate the safe stops."""
    from cobotgear_cli.fault_matrix import run_faults

    try:
        df = run_faults(out, workers)
    except CobotGearError as exc:
        _fail(exc)
    typer.echo(df.to_string(index=False, float_format=lambda v: f"{v:.4f}"))
    typer.echo(f"wrote {out}/faults.csv and {out}/faults.md")


@app.command()
def bench(
    as_json: Annotated[bool, typer.Option("--json", help="print one JSON object")] = False,
    repeats: Annotated[int, typer.Option("--repeats", min=100, help="timed samples")] = 2000,
) -> None:
    """Measure controller and loop cost as ratios against their bare floors."""
    from cobotgear_cli.bench import run_bench

    res = run_bench(repeats)
    if as_json:
        typer.echo(json.dumps(res.as_dict(), indent=2))
    else:
        typer.echo(res.report())


@app.command()
def calibrate(
    candidates: Annotated[int, typer.Option("--candidates", min=1)] = 200,
    seed: Annotated[int, typer.Option("--seed")] = 0,
    out: Annotated[Path, typer.Option("--out")] = Path("results/calibration"),
    workers: WorkersOpt = DEFAULT_WORKERS,
) -> None:
    """Search the uncalibrated gains against claims C1-C4 (see docs/calibration.md)."""
    from cobotgear_cli.calibration.run import run_calibration

    try:
        run_calibration(candidates, seed, out, workers)
    except CobotGearError as exc:
        _fail(exc)


def main() -> None:
    """Entry point: usage errors (a bad option value, an unknown command) are one line and
    exit code 2, like every other bad input; Ctrl-C exits with 130."""
    try:
        rv = app(standalone_mode=False)
    except KeyboardInterrupt:
        typer.secho("interrupted", fg=typer.colors.YELLOW, err=True)
        sys.exit(130)
    except Exception as exc:  # click's usage errors (Typer vendors its own click)
        name = type(exc).__name__
        if name == "Abort":
            typer.secho("interrupted", fg=typer.colors.YELLOW, err=True)
            sys.exit(130)
        if not hasattr(exc, "format_message") or not hasattr(exc, "exit_code"):
            raise
        ctx = getattr(exc, "ctx", None)
        if name == "NoArgsIsHelpError" and ctx is not None:
            typer.echo(ctx.get_help())
            sys.exit(0)
        typer.secho(f"error: {exc.format_message()}", fg=typer.colors.RED, err=True)
        sys.exit(2)
    sys.exit(rv if isinstance(rv, int) else 0)
