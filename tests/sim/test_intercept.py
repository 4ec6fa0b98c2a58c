"""Reaches planned against a nominal robot path: they arrive where the point will be."""

import numpy as np
import pytest

from cobotgear_cli.sim.human import SegmentMotion, reach_segments
from cobotgear_cli.sim.intercept import NominalPath
from cobotgear_cli.sim.motions.intercept import min_duration_s, plan_reach

REST = np.array([0.0, 1.35, 0.55])


def _line_path() -> NominalPath:
    """A TCP moving at 0.2 m/s along x for 20 s (the triangle's speed)."""
    t = np.arange(0.0, 20.0001, 0.05)
    tcp = np.stack([-0.3 + 0.2 * (t % 3.0), np.full_like(t, 0.8), np.full_like(t, 0.6)], axis=1)
    return NominalPath(t, {"tcp": tcp, "wrist": tcp + np.array([0.0, -0.1, 0.2])}, 20.0)


def _hand(reach):
    segs = reach_segments(tuple(REST), [(reach.start_s, reach.target, reach.duration_s, 0.0)])
    return SegmentMotion(tuple(REST), segs, (0.0, 0.25, -0.1))


@pytest.mark.parametrize("point", ["tcp", "wrist"])
@pytest.mark.parametrize("lead", [0.3, 0.6, 1.0])
def test_reach_arrives_at_the_points_nominal_position(point, lead):
    path = _line_path()
    r = plan_reach(
        path, point, REST, (2.0, 2.0 + lead), duration_s=lead, dwell_s=0.5, max_speed_mps=1.6
    )
    hand = _hand(r)
    assert r.start_s >= 2.0
    gap = np.linalg.norm(hand.position_at(r.arrive_s) - path.at(point, r.arrive_s))
    assert gap < 0.01  # within 1 cm (rounding only), far inside the 10 cm asked for
    # the peak speed respects the limit; the lead is kept unless the limit needs longer
    assert hand.peak_speed() <= 1.6 + 1e-9
    need = min_duration_s(REST, np.array(r.target), 1.6)
    assert r.duration_s == pytest.approx(max(lead, need), abs=0.002)
    # negative control: the same reach one second late misses the moving TCP
    late = np.linalg.norm(hand.position_at(r.arrive_s) - path.at(point, r.arrive_s + 1.0))
    assert late > 0.1


def test_a_reach_that_would_start_too_early_is_moved_later():
    path = _line_path()
    r = plan_reach(
        path, "tcp", REST, (5.0, 5.1), duration_s=0.1, dwell_s=0.0, max_speed_mps=1.6
    )  # too fast
    assert r.start_s >= 5.0
    assert r.duration_s >= min_duration_s(REST, np.array(r.target), 1.6) - 1e-9
    gap = np.linalg.norm(_hand(r).position_at(r.arrive_s) - path.at("tcp", r.arrive_s))
    assert gap < 0.01


def test_unknown_robot_point_is_named():
    with pytest.raises(KeyError, match="forearm"):
        _line_path().at("forearm", 1.0)
