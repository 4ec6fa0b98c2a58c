"""Whose results a folder holds, and what of it is stale."""

import json

import pytest

from cobotgear_cli.study.outdir import (
    OutputConflict,
    check_owner,
    move_stale,
    stale_dest,
    stale_figures,
    stale_runs,
)


def test_a_folder_belongs_to_one_command(tmp_path):
    check_owner(tmp_path, "point-to-point", "d_at")  # a new folder: anyone
    (tmp_path / "experiment.json").write_text(
        json.dumps({"experiment": "point-to-point", "sweep": "d_at"})
    )
    check_owner(tmp_path, "point-to-point", "d_at")  # control: the same command again
    with pytest.raises(OutputConflict, match=r"sweep d_at.*sweep theta_obs"):
        check_owner(tmp_path, "point-to-point", "theta_obs")
    with pytest.raises(OutputConflict, match="'evaluate'"):
        check_owner(tmp_path, None)
    ev = tmp_path / "ev"
    ev.mkdir()
    (ev / "evaluation.json").write_text("{}")
    check_owner(ev, None)
    with pytest.raises(OutputConflict, match="holds the results of 'evaluate'"):
        check_owner(ev, "triangle")


def test_the_root_of_a_reproduce_output_belongs_to_reproduce(tmp_path):
    check_owner(tmp_path, "triangle")  # control: an empty folder
    (tmp_path / "claims.csv").write_text("claim,holds\n")
    for experiment in ("triangle", None):
        with pytest.raises(OutputConflict, match="holds the results of 'reproduce'"):
            check_owner(tmp_path, experiment)


def test_stale_entries_move_with_their_relative_paths(tmp_path):
    for name in ("keep", "old", ".tmp-x.1"):
        (tmp_path / "runs" / name).mkdir(parents=True)
    (tmp_path / "figures").mkdir()
    drawn = tmp_path / "figures" / "fig6_d_at.png"
    for f in (drawn, tmp_path / "figures" / "scene.png", tmp_path / "figures" / "other.png"):
        f.write_bytes(b"x")
    runs = stale_runs(tmp_path, ["keep"])
    figs = stale_figures(tmp_path, [drawn], ("scene.png",))
    assert [p.name for p in runs] == ["old"] and [p.name for p in figs] == ["other.png"]
    dest = stale_dest(tmp_path)
    moved = move_stale(tmp_path, runs + figs, dest)
    assert [p.relative_to(dest).as_posix() for p in moved] == ["runs/old", "figures/other.png"]
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == [".tmp-x.1", "keep"]
