import pytest

from cobotgear_cli.controller import Mode, ModeSelector

COS_HEAD_ON = 1.0
COS_SIDE = 0.0  # 90 degrees


def sel(h=0.0):
    return ModeSelector(
        d_at_m=0.2, d_act_m=0.05, d_dct_m=0.15, theta_obs_deg=45.0, hysteresis_deg=h
    )


def test_position_outside_d_at():
    assert sel().select(0.25, COS_HEAD_ON) is Mode.POSITION


def test_avoidance_types_by_angle():
    s = sel()
    assert s.select(0.15, COS_HEAD_ON) is Mode.AVOID_TYPE1
    s.reset()
    assert s.select(0.15, COS_SIDE) is Mode.AVOID_TYPE2
    s.reset()
    import math

    assert s.select(0.15, math.cos(math.radians(44.0))) is Mode.AVOID_TYPE1
    s.reset()
    assert s.select(0.15, math.cos(math.radians(46.0))) is Mode.AVOID_TYPE2


def test_free_drive_hysteresis():
    s = sel()
    assert s.select(0.04, COS_SIDE) is Mode.FREE_DRIVE
    # between d_ACT and d_DCT: still free drive (latched)
    assert s.select(0.10, COS_SIDE) is Mode.FREE_DRIVE
    assert s.select(0.149, COS_SIDE) is Mode.FREE_DRIVE
    # above d_DCT: released, and since d_DCT < d_AT here, back to avoidance
    assert s.select(0.16, COS_HEAD_ON) is Mode.AVOID_TYPE1
    # without the latch, 0.10 m is avoidance
    assert s.select(0.10, COS_HEAD_ON) is Mode.AVOID_TYPE1


def test_thresholds_take_the_protective_branch():
    s = sel()
    assert s.select(0.2, COS_HEAD_ON) is Mode.AVOID_TYPE1  # d_RO == d_AT
    assert s.select(0.05, COS_HEAD_ON) is Mode.FREE_DRIVE  # d_RO == d_ACT


def test_missing_hand_is_protective_stop():
    assert sel().select(None, 0.0) is Mode.PROTECTIVE_STOP


def test_type_hysteresis():
    import math

    s = sel(h=5.0)
    c = lambda deg: math.cos(math.radians(deg))  # noqa: E731
    assert s.select(0.15, c(40)) is Mode.AVOID_TYPE1
    assert s.select(0.15, c(48)) is Mode.AVOID_TYPE1  # within theta + h
    assert s.select(0.15, c(51)) is Mode.AVOID_TYPE2
    assert s.select(0.15, c(42)) is Mode.AVOID_TYPE2  # within theta - h
    assert s.select(0.15, c(39)) is Mode.AVOID_TYPE1
    # leaving the zone forgets the type
    assert s.select(0.3, c(39)) is Mode.POSITION
    assert s.select(0.15, c(44)) is Mode.AVOID_TYPE1


@pytest.mark.parametrize(
    "args",
    [
        (0.2, 0.05, 0.05, 45.0),
        (0.2, 0.05, 0.04, 45.0),
        (0.2, 0.05, 0.2, 0.0),
        (0.2, 0.05, 0.2, 180.0),
        (0.04, 0.05, 0.2, 45.0),
    ],
)
def test_invalid_thresholds_rejected(args):
    with pytest.raises(ValueError):
        ModeSelector(*args)
