"""The one output precision (cobotgear_cli/precision.py): 6 decimals, same bytes for last-digit
differences, exact values only where asked."""

import math

import pandas as pd

from cobotgear_cli.precision import CSV_DECIMALS, csv_text, quantize, quantize_frame


def test_six_decimals_keep_1_um_and_1_us():
    assert CSV_DECIMALS >= 6
    assert quantize(0.0740251439412) == 0.074025
    assert quantize(3.5637534) == 3.563753
    assert quantize(1e-6) == 1e-6  # 1 um / 1 us survives


def test_last_digit_differences_give_the_same_bytes():
    a = pd.DataFrame({"d_m": [0.07402514394122506], "t_s": [3.1]})
    b = pd.DataFrame({"d_m": [0.07402514394122506 + 3e-16], "t_s": [3.1000000000000005]})
    assert csv_text(a) == csv_text(b) == "d_m,t_s\n0.074025,3.100000\n"
    # the negative control: without rounding the two frames differ
    assert csv_text(a, None) != csv_text(b, None)


def test_negative_zero_nan_and_non_floats():
    df = pd.DataFrame({"x": [-1e-9, float("nan")], "n": [3, 4], "s": ["a", "b"]})
    assert csv_text(df) == "x,n,s\n0.000000,3,a\n,4,b\n"
    assert math.isnan(quantize(float("nan")))


def test_object_columns_with_floats_are_rounded():
    df = pd.DataFrame({"hand_x": [0.1234567891, None, "n/a"]}, dtype=object)
    assert quantize_frame(df)["hand_x"].tolist() == [0.123457, None, "n/a"]


def test_every_float_has_exactly_six_decimals():
    """README promises 6 decimals: no exponent (``9e-06``) and no short form (``45.0``)."""
    df = pd.DataFrame({"t_s": [9e-6, 45.0, 1e-7], "o": pd.Series([2.5, "x", None], dtype=object)})
    assert csv_text(df) == "t_s,o\n0.000009,2.500000\n45.000000,x\n0.000000,\n"
    # the negative control: the shortest form (decimals=None) writes what the issue saw
    assert "9e-06" in csv_text(df, None) and "45.0," in csv_text(df, None)
