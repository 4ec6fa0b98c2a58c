"""A relative file path in a config file is the file's own (resolved against its folder),
one given with --set is the working directory's (issue 22, first hour)."""

from __future__ import annotations

import shutil
from pathlib import Path

from cobotgear_cli.config import experiment_path, load_config

ROOT = Path(__file__).resolve().parents[2]
SETS = ["human.motion=replay"]


def test_a_relative_path_in_a_config_file_is_read_from_its_folder(tmp_path, monkeypatch):
    folder = tmp_path / "mine"
    folder.mkdir()
    shutil.copy(ROOT / "docs" / "replay-example.csv", folder / "hand.csv")
    toml = experiment_path("triangle").read_text(encoding="utf-8")
    toml = toml.replace("[human]", '[human]\nreplay_csv = "hand.csv"', 1)
    assert 'replay_csv = "hand.csv"' in toml
    (folder / "exp.toml").write_text(toml, encoding="utf-8")
    monkeypatch.chdir(tmp_path)  # another working directory
    cfg = load_config(folder / "exp.toml", SETS)
    assert Path(cfg.human.replay_csv) == folder / "hand.csv"


def test_a_relative_path_given_with_set_is_the_working_directorys(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    cfg = load_config("triangle", [*SETS, 'human.replay_csv="docs/replay-example.csv"'])
    assert Path(cfg.human.replay_csv) == ROOT / "docs" / "replay-example.csv"
    cfg = load_config("triangle", [*SETS, f'human.replay_csv="{tmp_path}/x.csv"'])
    assert cfg.human.replay_csv == f"{tmp_path}/x.csv"  # an absolute path stays as given
