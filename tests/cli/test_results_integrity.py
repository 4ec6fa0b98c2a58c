"""Results a user can trust, through the CLI: resume counts, refusals, stale files."""

import pandas as pd
from typer.testing import CliRunner

from cobotgear_cli.cli import app

runner = CliRunner()
SWEEP = ["sweep", "--param", "d_at", "--set", "task.timeout_s=6", "--workers", "1"]


def _one_error_line(r, *needles):
    assert r.exit_code == 2, r.output
    lines = [ln for ln in r.output.strip().splitlines() if ln.strip()]
    assert lines[-1].startswith("error:") and "Traceback" not in r.output
    for n in needles:
        assert n in lines[-1], (n, lines[-1])


def test_resume_says_what_it_kept_and_reran(tmp_path):
    out = str(tmp_path / "x")
    r = runner.invoke(app, [*SWEEP, "--values", "0.2", "--out", out])
    assert r.exit_code == 0, r.output
    s = pd.read_csv(tmp_path / "x" / "summary.csv", dtype={"config_hash": str})
    assert list(s["controller"]) == ["cobotgear"] * 2 and s["config_hash"].str.len().eq(16).all()
    r = runner.invoke(app, [*SWEEP, "--values", "0.2", "--out", out, "--resume"])
    assert r.exit_code == 0 and "kept 2 finished run(s)" in r.output and "reran 0" in r.output
    r = runner.invoke(app, [*SWEEP, "--values", "0.2", "--out", out, "--resume", "--controller",
                            "none"])  # fmt: skip
    assert r.exit_code == 0 and "kept 0 finished run(s)" in r.output and "reran 2" in r.output
    s2 = pd.read_csv(tmp_path / "x" / "summary.csv", dtype={"config_hash": str})
    assert list(s2["controller"]) == ["none"] * 2
    assert set(s2["config_hash"]).isdisjoint(s["config_hash"])


def test_another_sweep_into_the_same_folder_is_refused(tmp_path):
    out = tmp_path / "x"
    assert runner.invoke(app, [*SWEEP, "--values", "0.2", "--out", str(out)]).exit_code == 0
    before = (out / "summary.csv").read_bytes()
    r = runner.invoke(app, ["sweep", "--param", "theta_obs", "--values", "40", "--out", str(out)])
    _one_error_line(r, "point-to-point sweep d_at", "point-to-point sweep theta_obs")
    assert (out / "summary.csv").read_bytes() == before
    r = runner.invoke(app, ["run", "point-to-point", "--out", str(out)])
    _one_error_line(r, "point-to-point run")


def test_stale_runs_and_figures_are_moved_aside_and_reported(tmp_path):
    out = tmp_path / "x"
    assert runner.invoke(app, [*SWEEP, "--values", "0.2", "--out", str(out)]).exit_code == 0
    (out / "figures" / "fig6_other_seed.png").write_bytes(b"old")
    r = runner.invoke(app, [*SWEEP, "--values", "0.3", "--out", str(out)])
    assert r.exit_code == 0 and "moved aside what this command does not produce" in r.output
    runs = sorted(p.name for p in (out / "runs").iterdir())
    assert runs == ["beside_path__theta45__dat0.3", "in_path__theta45__dat0.3"]
    stale = list((out / "stale").glob("*/runs/*"))
    assert sorted(p.name for p in stale) == [
        "beside_path__theta45__dat0.2",
        "in_path__theta45__dat0.2",
    ]
    assert list((out / "stale").glob("*/figures/fig6_other_seed.png"))
    assert list(pd.read_csv(out / "summary.csv")["d_at_m"]) == [0.3, 0.3]
    assert (out / "figures" / "fig6_d_at.png").is_file()  # control: what it drew stays
    r = runner.invoke(app, [*SWEEP, "--values", "0.3", "--out", str(out)])
    assert r.exit_code == 0 and "moved aside" not in r.output  # nothing stale the 2nd time


def test_values_that_share_a_label_and_ignored_positions_are_refused(tmp_path):
    r = runner.invoke(app, [*SWEEP, "--values", "0.12,0.1200004", "--out", str(tmp_path / "a")])
    _one_error_line(r, "0.12", "0.1200004", "same run ID")
    r = runner.invoke(
        app, ["run", "triangle", "--set", "human.position=[0,0.9,0.6]", "--out", str(tmp_path)]
    )
    _one_error_line(r, "human.position", "human.motion")
    assert not (tmp_path / "a").exists() and not (tmp_path / "runs").exists()
