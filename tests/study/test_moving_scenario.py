"""A moving hand on point-to-point is one run under the motion's own name, not two
identical runs labelled with the static placements' names, and its hand columns are blank
(docs/results.md, "What the hand columns mean")."""

import math

from cobotgear_cli.config import load_config
from cobotgear_cli.study.road import simulate_run
from cobotgear_cli.study.runs import plan

#: the issue's side approach: the hand reaches across the path and dwells there
REACHES = [
    "human.motion=reaches",
    "human.rest=[0.05,1.1,0.6]",
    "human.reaches=[{start_s=1.0,target=[0.0,0.80,0.6],duration_s=0.4,dwell_s=3.0}]",
    "task.start=[-0.3,0.75,0.6]",
    "task.goal=[0.3,0.75,0.6]",
]


def test_a_static_hand_keeps_the_placements():
    names = [p.name for p in load_config("point-to-point").human.scenarios()]
    assert names == ["in_path", "beside_path"]  # control: placements name static hands


def test_a_moving_hand_is_one_scenario_named_after_its_motion(tmp_path):
    cfg = load_config("point-to-point", REACHES)
    assert [p.name for p in cfg.human.scenarios()] == ["reaches"]
    runs = plan(cfg, tmp_path, sweep="d_at", values=[0.1, 0.2]).runs
    assert [r.scenario.name for r in runs] == ["reaches", "reaches"]
    assert not any("in_path" in r.run_id or "beside_path" in r.run_id for r in runs)


def test_the_moving_run_has_blank_hand_columns_and_its_motion_named(tmp_path):
    cfg = load_config("point-to-point", [*REACHES, "task.timeout_s=3.0"])
    s = simulate_run(plan(cfg, tmp_path).runs[0]).summary
    assert s.scenario == "reaches" and s.human_motion == "reaches"
    assert all(math.isnan(v) for v in (s.hand_x, s.hand_y, s.hand_z))
