"""The one rule for output folders (study/folder.py, issue 22): where a folder may be,
the incomplete mark, and a reuse that puts the old results back when it fails."""

from __future__ import annotations

from pathlib import Path

import pytest

from cobotgear_cli.errors import InputFileError, Interrupted
from cobotgear_cli.study.folder import (
    INCOMPLETE_MARK,
    FolderIncomplete,
    check_complete,
    check_location,
    foreign_entries,
    incomplete_owner,
    rewriting,
)


def _owned(path: Path) -> Path:
    path.mkdir(parents=True)
    (path / "experiment.json").write_text("{}")
    (path / "summary.csv").write_text("old\n")
    (path / "runs" / "a").mkdir(parents=True)
    (path / "runs" / "a" / "trace.csv").write_text("old a\n")
    return path


def test_a_good_location_passes(tmp_path):
    check_location(tmp_path / "new")  # the negative control of the refusals
    sweep = _owned(tmp_path / "sweep")
    check_location(sweep)  # the folder itself may be reused
    check_location(tmp_path / "sweep-d_at")  # a sibling, as under a reproduce root


@pytest.mark.parametrize(
    ("where", "needle"),
    [
        (Path("/"), "the filesystem root"),
        (Path(__file__).resolve().parents[2] / "cobotgear_cli" / "x", "inside the installed"),
    ],
)
def test_root_and_package_are_refused(where, needle):
    with pytest.raises(InputFileError, match=needle):
        check_location(where)


@pytest.mark.parametrize("inner", ["runs/a", "runs/a/deeper", "figures", "figures/x"])
def test_inside_another_commands_run_or_figures_is_refused(tmp_path, inner):
    sweep = _owned(tmp_path / "sweep")
    with pytest.raises(InputFileError, match=r"inside .*(runs|figures)"):
        check_location(sweep / inner)


def test_a_finished_rewrite_clears_the_mark_and_keeps_the_old_aside(tmp_path):
    out = _owned(tmp_path / "o")
    (out / "runs" / "gone").mkdir()
    with rewriting(out, "run", [out / "runs" / "gone"], [out / "summary.csv"]) as rw:
        assert incomplete_owner(out) == "run"
        assert not (out / "summary.csv").exists()
        with pytest.raises(FolderIncomplete, match="'run' did not finish"):
            check_complete(out)
        (out / "summary.csv").write_text("new\n")
    check_complete(out)
    assert not (out / INCOMPLETE_MARK).exists()
    assert (out / "summary.csv").read_text() == "new\n"
    assert rw.moved == [rw.dest / "runs" / "gone"] and rw.dest.parent == out / "stale"
    assert [p.name for p in (out / "stale").iterdir()] == [rw.dest.name]  # replaced: dropped


def test_a_failed_rewrite_puts_the_old_results_back(tmp_path):
    out = _owned(tmp_path / "o")
    with (
        pytest.raises(OSError, match="File too large"),
        rewriting(out, "sweep", [out / "runs" / "a"], [out / "summary.csv"]),
    ):
        (out / "summary.csv").write_text("half\n")
        (out / "runs" / "b").mkdir()
        raise OSError(27, "File too large")
    assert (out / "summary.csv").read_text() == "old\n"
    assert (out / "runs" / "a" / "trace.csv").read_text() == "old a\n"
    assert not (out / "runs" / "b").exists() and incomplete_owner(out) is None
    failed = next((out / "stale").glob("*-failed"))
    assert (failed / "summary.csv").read_text() == "half\n"


def test_an_interrupted_rewrite_stays_marked(tmp_path):
    out = _owned(tmp_path / "o")
    with pytest.raises(Interrupted), rewriting(out, "evaluate", replaced=[out / "summary.csv"]):
        raise Interrupted("stop")
    assert incomplete_owner(out) == "evaluate"


def test_a_users_own_files_are_moved_aside_not_overwritten(tmp_path):
    out = tmp_path / "mine"
    (out / "figures").mkdir(parents=True)
    (out / "summary.csv").write_text("my data\n")
    (out / "figures" / "my_plot.png").write_text("png")
    assert {p.name for p in foreign_entries(out)} == {"summary.csv", "figures"}
    assert foreign_entries(_owned(tmp_path / "o")) == []  # the negative control
    with rewriting(out, "point-to-point run"):
        (out / "summary.csv").write_text("tool\n")
    kept = next((out / "stale").iterdir())
    assert (kept / "summary.csv").read_text() == "my data\n"
    assert (kept / "figures" / "my_plot.png").is_file()
