"""The grid's recommendation and figure from a synthetic grid table."""

import pandas as pd

from cobotgear_cli.analysis.pareto import mark_front
from cobotgear_cli.report.pareto import draw_pareto, grid_markdown, recommendation_markdown

KEYS = ("controller.d_at",)


def _table():
    t = pd.DataFrame(
        {
            "cell": ["c0", "c0", "c1"],
            "controller.d_at": [0.15, 0.15, 0.3],
            "controller": ["none", "cobotgear", "cobotgear"],
            "episodes": [10, 10, 10],
            "collision_rate": [0.4, 0.1, 0.2],
            "collision_ci_low": [0.17, 0.02, 0.06],
            "collision_ci_high": [0.69, 0.40, 0.51],
            "overhead_median_s": [0.0, 1.5, 3.0],
            "completed_rate": [1.0, 0.9, 1.0],
            "clearance_p5_m": [0.01, 0.03, 0.05],
        }
    )
    return mark_front(t)


def test_recommendation_lists_the_front_safest_first_and_its_cost():
    md = recommendation_markdown(_table(), KEYS)
    assert md.index("**cobotgear, d_at=0.15**") < md.index("**none, d_at=0.15**")
    assert "+1.50 s over the fastest" in md
    assert "d_at=0.3" not in md  # dominated by cobotgear at 0.15
    assert "2 of the other 2 eligible settings" in md  # their intervals overlap the safest's
    apart = _table().assign(collision_ci_low=[0.5, 0.0, 0.45], collision_ci_high=[0.6, 0.2, 0.5])
    assert "not distinguishable" not in recommendation_markdown(mark_front(apart), KEYS)


def test_grid_table_marks_the_front_and_figure_is_written(tmp_path):
    md = grid_markdown(_table(), KEYS)
    rows = md.strip().splitlines()[2:]
    assert len(rows) == 3 and [r.endswith("**yes** |") for r in rows] == [True, True, False]
    paths = draw_pareto(_table(), KEYS, tmp_path)
    assert [p.name for p in paths] == ["pareto.png", "pareto.pdf"]
    assert all(p.stat().st_size > 1000 for p in paths)


def test_no_eligible_setting_says_so():
    t = _table().assign(completed_rate=0.1)
    assert "No setting is eligible" in recommendation_markdown(mark_front(t), KEYS)
