"""``--resume`` keeps a run only when its identity and its files check out."""

import json

import pandas as pd

from cobotgear_cli.config import load_config
from cobotgear_cli.precision import quantize
from cobotgear_cli.study.runs import execute, finished_rows, plan

FAST = ["task.timeout_s=6"]


def _plan(out, controller="cobotgear"):
    cfg = load_config("point-to-point", FAST, {"controller.kind": controller})
    return plan(cfg, out, sweep="d_at", values=[0.2])


def test_same_command_keeps_everything_another_controller_reruns(tmp_path):
    out = tmp_path / "x"
    first = execute(_plan(out), workers=1)
    again = execute(_plan(out), workers=1, resume=True)
    assert again.kept == 2 and again.summaries == ()  # nothing simulated
    assert [r["min_d_ro_m"] for r in again.rows] == [r["min_d_ro_m"] for r in first.rows]
    other = execute(_plan(out, "none"), workers=1, resume=True)
    assert other.kept == 0 and len(other.summaries) == 2  # the case: rerun
    fresh = execute(_plan(tmp_path / "fresh", "none"), workers=1)
    s = pd.read_csv(out / "summary.csv")
    assert list(s["controller"]) == ["none", "none"]
    # summary.csv has the tool's 6 decimals (precision.py); the rows are exact
    assert list(s["min_d_ro_m"]) == [quantize(r["min_d_ro_m"]) for r in fresh.rows]
    assert list(s["min_d_ro_m"]) != [quantize(r["min_d_ro_m"]) for r in first.rows]


def test_tampered_files_are_rerun_and_an_edited_summary_row_is_not_kept(tmp_path):
    out = tmp_path / "x"
    p = _plan(out)
    execute(p, workers=1)
    good = (out / "summary.csv").read_bytes()
    a, b = (s.run_id for s in p.runs)
    assert set(finished_rows(p)) == {a, b}  # control: intact folders are kept
    trace = out / "runs" / a / "trace.csv"
    trace.write_bytes(trace.read_bytes()[:-200])  # truncated
    assert set(finished_rows(p)) == {b}
    (out / "runs" / b / "meta.json").write_text("")  # emptied
    assert finished_rows(p) == {}
    res = execute(p, workers=1, resume=True)
    assert res.kept == 0 and {s.run_id for s in res.summaries} == {a, b}
    assert (out / "summary.csv").read_bytes() == good
    # an edited summary row: the kept row comes from the verified run folder
    s = pd.read_csv(out / "summary.csv")
    s.loc[0, "min_d_ro_m"] = 9.99
    s.to_csv(out / "summary.csv", index=False)
    res = execute(p, workers=1, resume=True)
    assert res.kept == 2 and (out / "summary.csv").read_bytes() == good


def test_a_run_folder_of_another_identity_is_not_kept(tmp_path):
    out = tmp_path / "x"
    p = _plan(out)
    execute(p, workers=1)
    rid = p.runs[0].run_id
    meta = json.loads((out / "runs" / rid / "meta.json").read_text())
    assert meta["config_hash"] == p.runs[0].config_hash == meta["summary"]["config_hash"]
    seeded = plan(load_config("point-to-point", FAST), out, seed=7, sweep="d_at", values=[0.2])
    assert finished_rows(seeded) == {}  # same run IDs, another seed


def test_a_run_written_by_other_code_is_not_kept(tmp_path, monkeypatch):
    from cobotgear_cli.study import resume

    out = tmp_path / "x"
    p = _plan(out)
    execute(p, workers=1)
    assert len(finished_rows(p)) == 2  # control
    monkeypatch.setattr(resume, "code_sha256", lambda: "0" * 64)  # the code changed
    assert finished_rows(p) == {}
