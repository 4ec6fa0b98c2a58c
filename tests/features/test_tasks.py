"""The human-in-the-loop tasks end to end (shortened where possible), over several seeds."""

import numpy as np
import pytest

from cobotgear_cli.analysis.metrics import summarize
from cobotgear_cli.config import load_config
from cobotgear_cli.sim.loop import simulate
from cobotgear_cli.sim.outcome import RunSpec, SimOptions
from cobotgear_cli.study.runs import execute, plan


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_triangle_one_lap_completes_without_collision(seed):
    cfg = load_config("triangle", ["task.laps=1"])
    spec = RunSpec("t", "triangle", cfg.human.scenarios()[0], cfg, seed)
    out = simulate(spec)
    base = simulate(spec, SimOptions(human_present=False))
    s = summarize(out, "none", base)
    assert s.laps == 1 and s.reached_goal
    assert s.collisions == 0 and s.env_collisions == 0 and s.min_clearance_m > 0
    # the hand came into the zone: avoidance, or (I27: d_ACT = 0.1 m on the surface gap,
    # d_AT = 0.2 m on d_RO leave a band of 4 cm on the tool side) free drive
    assert s.time_avoid_type1_s + s.time_avoid_type2_s + s.time_free_drive_s > 0
    assert s.task_time_s > s.baseline_task_time_s  # the human costs time
    assert s.tracker == "htc_vive"
    # the tracker's output differs from the truth (latency, noise), the metrics use truth
    tr = out.trace
    meas = tr[["hand_meas_x", "hand_meas_y", "hand_meas_z"]].to_numpy()
    true = tr[["hand_x", "hand_y", "hand_z"]].to_numpy()
    assert 0 < np.abs(meas - true).max() < 0.5


def test_triangle_free_drive_entered_left_and_compliant(tmp_path):
    cfg = load_config("triangle")
    res = execute(plan(cfg, tmp_path / "tri"), workers=1)
    s = res.summaries[0]
    assert s.free_drive_entries >= 1 and s.time_free_drive_s > 0
    assert s.laps == 3 and s.reached_goal  # left free drive and finished the task
    import pandas as pd

    # the reach at the TCP meets the tool in free drive: the hand closes slower than the
    # guiding speed, but the admittance moves the tool 2.3 cm/s toward it at first touch,
    # so the label from the motion (1 cm/s threshold) is robot_moving, not guiding; it
    # would be guiding at 5 cm/s, and it is within every PFL limit (docs/safety.md)
    events = pd.read_csv(tmp_path / "tri" / "runs" / s.run_id / "contacts.csv")
    assert s.collisions == s.robot_moving_contacts == len(events) <= 1
    assert events["free_drive"].all() and (events["closing_speed_mps"] < 0.25).all()
    assert (events["robot_speed_normal_mps"] < 0.05).all() and not s.pfl_exceeded
    tr = pd.read_csv(tmp_path / "tri" / "runs" / s.run_id / "trace.csv")
    free = tr[tr["mode"] == "free_drive"]
    moved = np.linalg.norm(
        free[["tcp_x", "tcp_y", "tcp_z"]].to_numpy()[-1]
        - free[["tcp_x", "tcp_y", "tcp_z"]].to_numpy()[0]
    )
    # the hand pushed the compliant robot away: an admittance with damping D moves the TCP
    # by about (push impulse) / D in all (less what the virtual mass still carries)
    impulse = s.free_drive_push_impulse_ns
    assert impulse > 0.0
    assert moved > 0.5 * impulse / cfg.sim.free_drive_damping_nspm
    speeds = tr[[f"dq{i}" for i in range(1, 7)]].abs().to_numpy()
    assert (speeds <= np.array([2.0944, 2.0944, 3.1416, 3.1416, 3.1416, 3.1416]) * 1.02).all()
    assert (tmp_path / "tri" / "runs" / s.run_id / "baseline_trace.csv").is_file()
    from cobotgear_cli.report.figures import draw_all

    names = {p.name for p in draw_all(tmp_path / "tri")}
    assert any(n.startswith("fig8_timeline") for n in names)
    assert any(n.startswith("fig7_paths") for n in names)
