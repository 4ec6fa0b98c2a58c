"""A single run shows its simulated time against its timeout: the run loop tells a plain
callable (in-process only) through the road and the experiment to the CLI's progress."""

from __future__ import annotations

from cobotgear_cli.cli import progress
from cobotgear_cli.study.experiment import ExperimentRequest, plan_request, run_experiment


def test_the_line_shows_the_simulated_time_against_the_timeout(capsys, monkeypatch):
    monkeypatch.setattr(progress, "_is_terminal", lambda: False)
    bar = progress.StartedProgress("triangle run", 1)
    bar.update(0)
    assert "sim" not in bar.line()  # the control: before the loop reports
    bar.sim_time("sim", 12.34, 60.0)
    assert bar.line().startswith("triangle run: 0/1, sim 12.3 of 60 s, ")
    bar.update(1)  # the run is done: its time is no longer shown
    assert "sim" not in bar.line()
    bar.close()
    assert capsys.readouterr().err.startswith("triangle run: 0/1, 0 s")


def test_an_in_process_run_reports_its_simulated_time(tmp_path):
    req = ExperimentRequest("triangle", sets=("task.timeout_s=3",), out=tmp_path / "t")
    seen: list[tuple[str, float, float]] = []
    run_experiment(plan_request(req), workers=1, on_time=lambda *a: seen.append(a))
    sims = [t for what, t, _ in seen if what == "sim"]
    assert sims and sims == sorted(sims) and 2.9 <= sims[-1] <= 3.0  # up to the timeout
    assert {timeout for *_, timeout in seen} == {3.0}
    assert any(what == "baseline sim" for what, *_ in seen)  # the task without the human too


def test_runs_in_worker_processes_are_not_reported(tmp_path):
    """The control: two runs on two workers simulate elsewhere; nothing is told (and the
    callable is not sent to them)."""
    req = ExperimentRequest(
        "point-to-point", sets=("task.timeout_s=1",), out=tmp_path / "p", sweep="d_at"
    )
    p = plan_request(req)
    assert len(p.runs) >= 2
    seen: list[tuple] = []
    run_experiment(p, workers=2, on_time=lambda *a: seen.append(a))
    assert seen == []
