"""Progress outside a terminal: a line at least every 10 s; the --workers cap."""

import time

import pytest

from cobotgear_cli.cli import options, progress


def test_outside_a_terminal_lines_come_periodically(capsys, monkeypatch):
    monkeypatch.setattr(progress, "_is_terminal", lambda: False)
    with progress.progress("job", 3, period_s=0.05) as bar:
        time.sleep(0.5)
        bar.update(1)
    err = capsys.readouterr().err.splitlines()
    assert progress.HEARTBEAT_S <= 10.0
    assert err[0].startswith("job: 0/3") and err[-1].startswith("job: 1/3")
    assert len(err) >= 5  # 0.5 s at one line per 0.05 s, with slack for a busy machine


def test_in_a_terminal_no_lines_are_printed_without_a_count(capsys, monkeypatch):
    monkeypatch.setattr(progress, "_is_terminal", lambda: True)
    with progress.progress("job", None, period_s=0.01):
        time.sleep(0.1)
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize(
    "workers,workers_max,jobs,expected,note",
    [
        (1000, 8, None, 8, "capped at 8"),
        (1000, 2000, 6, 6, "only 6 run(s)"),
        (3, 8, 6, 3, None),
        (1000, 8, 0, 1, "only 0 run(s)"),
    ],
)
def test_workers_are_capped_with_a_note(capsys, workers, workers_max, jobs, expected, note):
    assert options.cap_workers(workers, workers_max, jobs) == expected
    err = capsys.readouterr().err
    assert (note in err) if note else err == ""


def test_the_default_count_is_lowered_quietly(capsys):
    assert options.cap_workers(options.DEFAULT_WORKERS, 1000, 1) == 1
    assert capsys.readouterr().err == ""
