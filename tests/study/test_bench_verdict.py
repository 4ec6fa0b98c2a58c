"""The bench's parallel verdict: no pass or fail when the runs did not get the cores."""

from cobotgear_cli.study.bench import BUSY_CPU_SHARE, speedup_verdict


def test_a_busy_machine_gets_no_verdict_even_with_a_good_speedup():
    assert speedup_verdict(1.9, BUSY_CPU_SHARE - 0.1).startswith("NOT MEASURED")
    assert speedup_verdict(1.2, float("nan")).startswith("NOT MEASURED")


def test_a_quiet_machine_gets_ok_or_below():
    assert speedup_verdict(1.8, 0.97) == "ok"
    assert speedup_verdict(1.5, 0.97) == "BELOW"  # the negative control
