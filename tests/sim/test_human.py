"""Human motion: minimum-jerk reaches, random reaches, replay parsing."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from cobotgear_cli.config import RandomReaches, load_config
from cobotgear_cli.errors import ConfigError, InputFileError
from cobotgear_cli.sim.human import (
    SegmentMotion,
    min_jerk,
    min_jerk_peak_speed,
    random_reaches,
    reach_segments,
)
from cobotgear_cli.sim.replay import load_replay
from cobotgear_cli.sim.setup import human_motion


def test_min_jerk_boundary_conditions():
    h = 1e-5
    assert min_jerk(0.0) == 0.0 and min_jerk(1.0) == 1.0
    for s in (0.0, 1.0):  # zero velocity and acceleration at both ends
        v = (min_jerk(s + h) - min_jerk(s - h)) / (2 * h)
        a = (min_jerk(s + h) - 2 * min_jerk(s) + min_jerk(s - h)) / h**2
        assert abs(v) < 1e-4 and abs(a) < 1e-2


@given(st.floats(0.05, 1.0), st.floats(0.2, 3.0))
def test_min_jerk_peak_speed_is_1_875_d_over_t(distance, duration):
    seg = reach_segments((0.0, 0.0, 0.0), [(0.0, (distance, 0.0, 0.0), duration, 0.0)])
    m = SegmentMotion((0.0, 0.0, 0.0), seg, (0.0, 0.2, 0.0))
    t = np.linspace(0.0, duration, 2001)
    x = np.array([m.position_at(ti)[0] for ti in t])
    v = np.gradient(x, t)
    assert np.isclose(v.max(), 1.875 * distance / duration, rtol=2e-3)
    assert np.isclose(t[np.argmax(v)], duration / 2, atol=duration / 500)
    assert np.isclose(min_jerk_peak_speed(distance, duration), 1.875 * distance / duration)


def test_reach_goes_out_dwells_and_returns():
    seg = reach_segments((0.0, 1.0, 0.5), [(1.0, (0.0, 0.8, 0.5), 0.5, 2.0)])
    m = SegmentMotion((0.0, 1.0, 0.5), seg, (0.0, 0.25, -0.1))
    assert np.allclose(m.position_at(0.5), (0.0, 1.0, 0.5))
    assert np.allclose(m.position_at(2.0), (0.0, 0.8, 0.5))
    assert np.allclose(m.position_at(10.0), (0.0, 1.0, 0.5))
    assert np.allclose(m.elbow_at(2.0), (0.0, 1.05, 0.4))


def test_too_fast_reach_is_refused():
    with pytest.raises(ConfigError, match="peak hand speed"):
        cfg = load_config(
            "triangle",
            ["human.reaches=[{start_s=1.0, target=[0.0,0.8,0.55], duration_s=0.2, dwell_s=0.0}]"],
        )
        human_motion(cfg, cfg.human.scenarios()[0], 0)


def test_random_reaches_reproducible_from_seed():
    box = RandomReaches(box_min=(-0.3, 0.6, 0.5), box_max=(0.3, 0.9, 0.8), horizon_s=60.0)
    args = ((0.0, 1.3, 0.6), box)
    a, b, c = random_reaches(1, *args), random_reaches(1, *args), random_reaches(2, *args)
    assert a == b and a != c and len(a) > 3
    for _start, target, dur, dwell in a:
        assert -0.3 <= target[0] <= 0.3 and 0.6 <= target[1] <= 0.9
        assert 0.6 <= dur <= 1.2 and 0.5 <= dwell <= 2.0


def test_replay_interpolates_and_reads_elbow(tmp_path):
    f = tmp_path / "r.csv"
    f.write_text("t,x,y,z,elbow_x,elbow_y,elbow_z\n0,0,1,0.5,0,1.2,0.4\n1,0.2,0.8,0.5,0,1.1,0.4\n")
    m = load_replay(f)
    assert np.allclose(m.position_at(0.5), (0.1, 0.9, 0.5))
    assert np.allclose(m.elbow_at(0.5), (0.0, 1.15, 0.4))
    assert np.allclose(m.position_at(5.0), (0.2, 0.8, 0.5))  # held after the end


@pytest.mark.parametrize(
    "text,needle",
    [
        ("", "empty file"),
        ("t,x,y\n0,1,2\n", ":1: missing column(s) z"),
        ("t,x,y,z\n0,0,0,0\n1,0,a,0\n", ":3: not a number"),
        ("t,x,y,z\n0,0,0,0\n0,1,1,1\n", ":3: time 0.0 s does not increase"),
        ("t,x,y,z\n0,0,0,0\n1,0,0\n", ":3: expected 4 fields"),
        ("t,x,y,z\n0,0,0,0\n1,nan,0,0\n", ":3: non-finite"),
        ("t,x,y,z\n0,0,0,0\n", "at least two samples"),
    ],
)
def test_replay_bad_files_name_file_and_line(tmp_path, text, needle):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(InputFileError) as exc:
        load_replay(f)
    assert "bad.csv" in str(exc.value) and needle in str(exc.value)


def test_replay_missing_file(tmp_path):
    with pytest.raises(InputFileError, match="not found"):
        load_replay(tmp_path / "nope.csv")
