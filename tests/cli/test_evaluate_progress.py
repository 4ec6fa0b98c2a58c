"""What ``evaluate`` says before it starts (its runs and an estimate of the wall time),
and progress that counts the rows and runs a ``--resume`` keeps."""

from __future__ import annotations

from cobotgear_cli.study.estimate import SECONDS_PER_RUN, estimate
from cobotgear_cli.study.grid_spec import parse_grid
from cobotgear_cli.study.request import EvaluationRequest
from tests.cli.test_failures import cli

FIVE = ("none", "cobotgear", "cobotgear-arm", "cobotgear-ssm", "ssm")


def test_the_estimate_counts_episodes_controllers_cells_and_baselines():
    req = EvaluationRequest("triangle", 20, FIVE, workers=2)
    e = estimate(req, cores=2)
    assert (e.runs, e.baselines, e.parallel) == (100, 0, 2)  # crossing: no own baseline
    assert e.seconds == 100 * SECONDS_PER_RUN / 2
    assert estimate(req, kept=40, cores=2).runs == 60  # a resume does not redo kept rows
    # more workers than cores are no faster; a changed base and each cell add a baseline
    assert estimate(EvaluationRequest("triangle", 20, FIVE, workers=8), cores=2).parallel == 2
    sets = EvaluationRequest("triangle", 2, ("none",), sets=("task.timeout_s=20",))
    assert estimate(sets).baselines == 1
    grid = EvaluationRequest(
        "triangle", 2, ("cobotgear",), grid=parse_grid(["controller.d_at=0.15,0.25"])
    )
    assert (estimate(grid).runs, estimate(grid).baselines) == (4, 2)


def test_a_started_progress_counts_from_the_kept_items_and_announces_a_phase(capsys, monkeypatch):
    from cobotgear_cli.cli import progress

    monkeypatch.setattr(progress, "_is_terminal", lambda: False)
    said = []
    bar = progress.StartedProgress("job", 5, said.append)
    bar.update(3)  # started, keeping 3 items
    bar.update(2)
    bar.phase("drawing figures")
    bar.close()
    err = capsys.readouterr().err.splitlines()
    assert said == [3] and err[0].startswith("job: 3/5, 0 s")
    assert err[-1].startswith("job: 5/5, drawing figures")
    assert "drawing" not in err[0]


def _progress_lines(stderr: str, label: str) -> list[str]:
    return [ln for ln in stderr.splitlines() if ln.startswith(label)]


def test_evaluate_announces_its_runs_and_a_resume_counts_kept_rows(tmp_path):
    args = ("evaluate", "--episodes", "1", "--controllers", "none", "--workers", "1")
    first = cli(*args, "--out", str(tmp_path / "e"))
    assert first.returncode == 0, first.stderr[-2000:]
    err = first.stderr.splitlines()
    assert err[0].startswith("evaluate: 1 run (1 episode x 1 controller) + 0 baseline runs")
    assert "s per run per worker, measured on 2 cores" in err[0]
    lines = _progress_lines(first.stderr, "episodes:")
    assert lines[0].startswith("episodes: 0/1")  # the control: nothing kept
    assert "drawing figures" in lines[-1] and "drawing" not in lines[0]  # announced
    again = cli(*args, "--out", str(tmp_path / "e"), "--resume")
    assert again.returncode == 0, again.stderr[-2000:]
    assert "1 kept by --resume" in again.stderr.splitlines()[0]
    lines = _progress_lines(again.stderr, "episodes:")
    assert lines and all(ln.startswith("episodes: 1/1") for ln in lines), again.stderr


def test_run_resume_starts_at_the_kept_runs(tmp_path):
    out = str(tmp_path / "p")
    first = cli("run", "point-to-point", "--workers", "1", "--out", out)
    assert first.returncode == 0, first.stderr[-2000:]
    lines = _progress_lines(first.stderr, "point-to-point run:")
    total = lines[-1].split(":")[1].split(",")[0].strip().split("/")[1]
    assert lines[0].startswith("point-to-point run: 0/")  # the control: nothing kept
    assert "drawing figures" in lines[-1] and "drawing" not in lines[0]
    again = cli("run", "point-to-point", "--workers", "1", "--out", out, "--resume")
    assert again.returncode == 0, again.stderr[-2000:]
    lines = _progress_lines(again.stderr, "point-to-point run:")
    assert lines and all(ln.startswith(f"point-to-point run: {total}/{total}") for ln in lines)
