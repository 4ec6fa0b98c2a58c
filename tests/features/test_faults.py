"""Fail safe: every tracking-fault type end to end, resume after an interruption."""

import math
import shutil

import pandas as pd
import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.study.faults import FAULTS, run_faults
from cobotgear_cli.study.runs import execute, finished_rows, plan


@pytest.fixture(scope="module")
def matrix(tmp_path_factory):
    return run_faults(tmp_path_factory.mktemp("faults"), workers=2).set_index("fault")


#: A persistent 0.3 m tracker offset is accepted after ``gate_reacquire_s`` (the gate takes
#: it for a real move) and then the robot avoids a hand that is not there: with the tool
#: as a collision body this touches the real hand (docs/safety.md, "known limits").
UNSAFE_BY_DESIGN = {"outlier"}


@pytest.mark.parametrize("fault", [f for f in FAULTS if f != "none"])
def test_each_fault_is_injected_and_handled_safely(matrix, fault):
    r = matrix.loc[fault]
    assert r["injected"] > 0
    assert r["protective_stops"] >= 1  # the controller stopped on it
    if fault in UNSAFE_BY_DESIGN:  # the contact is seen and counted, not hidden
        assert (r["collisions"] > 0) == (r["min_clearance_m"] <= 0)
    else:
        assert r["collisions"] == 0 and r["min_clearance_m"] > 0
    assert bool(r["reached_goal"])  # and resumed when the data came back
    if not math.isnan(r["max_tcp_speed_lost_mps"]):
        assert r["max_tcp_speed_lost_mps"] < 0.005  # held still after the ramp


def test_no_fault_no_stop(matrix):
    r = matrix.loc["none"]
    assert r["injected"] == 0 and r["protective_stops"] == 0


def test_dropout_stops_within_the_documented_time(tmp_path):
    cfg = load_config("triangle", ["task.laps=1", "faults.dropouts=[{start_s=3.5, end_s=5.0}]"])
    execute(plan(cfg, tmp_path / "d"), workers=1)
    rid = pd.read_csv(tmp_path / "d" / "summary.csv")["run_id"].iloc[0]
    tr = pd.read_csv(tmp_path / "d" / "runs" / rid / "trace.csv")
    stop = tr[tr["mode"] == "protective_stop"]
    t0 = stop["t"].iloc[0]
    assert 3.5 <= t0 <= 3.5 + cfg.sim.control_period_s + 1e-9  # detected at the next tick
    bound = cfg.controller.stop_ramp_s + cfg.sim.control_period_s
    late = stop[stop["t"] >= t0 + bound]
    assert len(late) > 0 and late["tcp_speed"].max() < 0.005
    assert (tr[tr["t"] > 5.2]["mode"] != "protective_stop").all()  # resumed


def test_resume_completes_an_interrupted_sweep_identically(tmp_path):
    cfg = load_config("point-to-point")
    full = plan(cfg, tmp_path / "full", sweep="d_at")
    execute(full, workers=1)
    part = plan(cfg, tmp_path / "part", sweep="d_at")
    execute(part, workers=1)
    # simulate an interruption: the last run never finished, the one before lost a file
    s = pd.read_csv(tmp_path / "part" / "summary.csv")
    lost = list(s["run_id"].iloc[-2:])
    s.iloc[:-2].to_csv(tmp_path / "part" / "summary.csv", index=False)
    shutil.rmtree(tmp_path / "part" / "runs" / lost[1])
    (tmp_path / "part" / "runs" / lost[0] / "meta.json").unlink()
    assert set(finished_rows(part)) == set(s["run_id"].iloc[:-2])
    res = execute(part, workers=1, resume=True)
    assert {r.run_id for r in res.summaries} == set(lost)  # only those were simulated
    a = (tmp_path / "full" / "summary.csv").read_bytes()
    b = (tmp_path / "part" / "summary.csv").read_bytes()
    assert a == b
