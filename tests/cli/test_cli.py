"""The CLI as a user runs it (Typer's CliRunner), bad input included."""

import json

import pandas as pd
import pytest
from typer.testing import CliRunner

from cobotgear_cli import __version__
from cobotgear_cli.cli import app

runner = CliRunner()


def test_version():
    r = runner.invoke(app, ["--version"])
    assert r.exit_code == 0 and __version__ in r.stdout


def test_config_show_prints_effective_toml():
    r = runner.invoke(app, ["config", "show", "point-to-point", "--set", "controller.d_at=0.25"])
    assert r.exit_code == 0
    assert "d_at = 0.25" in r.stdout and "theta_obs_deg = 45.0" in r.stdout


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--set", "controller.d_att=0.2"], "controller.d_at"),
        (["--set", "controller.d_dct=0.01"], "d_dct"),
        (["--set", "controller.theta_obs_deg=200"], "theta_obs_deg"),
        (["--set", "controller.d_at=-1"], "controller.d_at"),
        (["--set", "controller.kind=foo"], "controller.kind 'foo' is not a controller"),
        (
            ["--controller", "foo"],
            "choose from none, apf, cobotgear, cobotgear-velocity, cobotgear-arm, cobotgear-ssm, "
            "ssm, ssm-iso13855, cbf",
        ),
        (["--set", "task.goal=[3.0,0.0,0.7]"], "not reachable"),
        (["--set", 'task.start="x"'], "task.start"),
        (["--config", "nope.toml"], "nope.toml"),
    ],
)
def test_bad_input_exit_2_one_line_nothing_written(tmp_path, args, needle):
    out = tmp_path / "out"
    r = runner.invoke(app, ["run", "point-to-point", "--out", str(out), *args])
    assert r.exit_code == 2, r.output
    assert needle in r.output
    assert "Traceback" not in r.output
    assert len([ln for ln in r.output.strip().splitlines() if ln.strip()]) == 1
    assert not out.exists()


def test_sweep_bad_param_and_values(tmp_path):
    r = runner.invoke(app, ["sweep", "--param", "tau", "--out", str(tmp_path / "a")])
    assert r.exit_code == 2 and "theta_obs" in r.output
    r = runner.invoke(
        app, ["sweep", "--param", "d_at", "--values", "0.1,x", "--out", str(tmp_path / "b")]
    )
    assert r.exit_code == 2 and "--values" in r.output
    r = runner.invoke(
        app, ["sweep", "--param", "d_at", "--values", "0.01", "--out", str(tmp_path / "c")]
    )
    assert r.exit_code == 2 and "d_at" in r.output
    assert not any((tmp_path / d).exists() for d in "abc")


def test_run_writes_contract_and_figures_redraw(tmp_path):
    out = tmp_path / "p2p"
    r = runner.invoke(
        app,
        [
            "run",
            "point-to-point",
            "--out",
            str(out),
            "--workers",
            "1",
            "--set",
            "human.position=[0.0,0.95,0.7]",
            "--seed",
            "3",
        ],
    )
    assert r.exit_code == 0, r.output
    s = pd.read_csv(out / "summary.csv")
    for col in [
        "run_id",
        "experiment",
        "scenario",
        "theta_obs_deg",
        "d_at_m",
        "d_act_m",
        "d_dct_m",
        "seed",
        "reached_goal",
        "duration_s",
        "path_length_m",
        "min_d_ro_m",
        "min_clearance_m",
        "contact_steps",
        "max_path_deviation_m",
        "time_position_s",
        "time_avoid_type1_s",
        "time_avoid_type2_s",
        "time_free_drive_s",
        "mode_switches",
    ]:
        assert col in s.columns, col
    assert list(s["scenario"]) == ["custom"] and int(s["seed"].iloc[0]) == 3
    rid = s["run_id"].iloc[0]
    tr = pd.read_csv(out / "runs" / rid / "trace.csv")
    for col in [
        "t",
        "mode",
        *[f"q{i}" for i in range(1, 7)],
        *[f"dq{i}" for i in range(1, 7)],
        "tcp_x",
        "tcp_y",
        "tcp_z",
        "goal_x",
        "goal_y",
        "goal_z",
        "hand_x",
        "hand_y",
        "hand_z",
        "d_ro",
        "clearance",
    ]:
        assert col in tr.columns, col
    assert set(tr["mode"]) <= {
        "position",
        "avoid_type1",
        "avoid_type2",
        "free_drive",
        "protective_stop",
    }
    meta = json.loads((out / "runs" / rid / "meta.json").read_text())
    assert meta["seed"] == 3 and meta["tcp_offset"] == [0.0, 0.0, 0.1]
    assert meta["config"]["controller"]["d_at"] == 0.2 and "pybullet" in meta["versions"]
    assert "git_commit" in meta
    png = out / "figures" / "xy_paths.png"
    assert png.is_file() and (out / "figures" / "xy_paths.pdf").is_file()
    png.unlink()
    r = runner.invoke(app, ["figures", str(out)])
    assert r.exit_code == 0 and png.is_file()


def test_figures_bad_dirs(tmp_path):
    r = runner.invoke(app, ["figures", str(tmp_path / "missing")])
    assert r.exit_code == 2 and "missing" in r.output
    (tmp_path / "summary.csv").write_text("a,b\n1,2\n")
    r = runner.invoke(app, ["figures", str(tmp_path)])
    assert r.exit_code == 2 and "summary.csv" in r.output and "missing column" in r.output
    assert "Traceback" not in r.output


def test_bad_replay_file_names_file_and_line(tmp_path):
    bad = tmp_path / "walk.csv"
    bad.write_text("t,x,y,z\n0,0,1.3,0.55\n0.5,0,x,0.55\n")
    out = tmp_path / "o"
    r = runner.invoke(
        app,
        [
            "run",
            "triangle",
            "--set",
            "human.motion=replay",
            "--set",
            f'human.replay_csv="{bad}"',
            "--out",
            str(out),
        ],
    )
    assert r.exit_code == 2 and "walk.csv:3" in r.output and "Traceback" not in r.output
    assert not out.exists()


def test_too_fast_reach_exit_2(tmp_path):
    r = runner.invoke(
        app,
        [
            "run",
            "triangle",
            "--out",
            str(tmp_path / "o"),
            "--set",
            "human.reaches=[{start_s=1.0, target=[0.0,0.8,0.55], duration_s=0.2, dwell_s=0.0}]",
        ],
    )
    assert r.exit_code == 2 and "peak hand speed" in r.output


def test_no_avoidance_through_the_hand_records_the_contact_on_the_tool(tmp_path):
    """Negative control of the contact counter: without avoidance the tool (the 0.1 m
    body that carries the TCP) runs through the in-path hand, and that must be seen."""
    out = tmp_path / "none"
    r = runner.invoke(
        app,
        ["run", "point-to-point", "--controller", "none", "--out", str(out), "--workers", "1"],
    )
    assert r.exit_code == 0, r.output
    s = pd.read_csv(out / "summary.csv").set_index("scenario")
    assert s.loc["in_path", "contact_steps"] > 0 and s.loc["in_path", "collisions"] >= 1
    assert s.loc["in_path", "min_clearance_m"] <= 0.0
    assert s.loc["beside_path", "contact_steps"] == 0  # and a miss is not a contact


def test_a_hand_overlapping_the_start_pose_is_refused(tmp_path):
    out = tmp_path / "overlap"
    r = runner.invoke(
        app,
        ["run", "point-to-point", "--set", "human.position=[-0.3, 0.8, 0.72]", "--out", str(out)],
    )
    assert r.exit_code == 2, r.output
    assert "human.position" in r.output and "overlaps the robot" in r.output
    assert not out.exists()
