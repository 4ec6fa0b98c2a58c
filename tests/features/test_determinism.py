"""Same config and seed give identical CSVs, whatever the order or the worker count."""

from cobotgear_cli.config import load_config
from cobotgear_cli.study.runs import execute, plan


def _read_all(d):
    return {p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*.csv"))}


def test_identical_csvs_across_worker_counts_and_order(tmp_path):
    cfg = load_config("point-to-point")
    a = plan(cfg, tmp_path / "a", sweep="d_at", values=[0.2, 0.3])
    execute(a, workers=1)
    b = plan(cfg, tmp_path / "b", sweep="d_at", values=[0.2, 0.3])
    execute(b, workers=2)
    # a fresh single run after others in the same process: no state carried over
    c = plan(cfg, tmp_path / "c", sweep="d_at", values=[0.2, 0.3])
    execute(c, workers=1)
    fa, fb, fc = _read_all(tmp_path / "a"), _read_all(tmp_path / "b"), _read_all(tmp_path / "c")
    # 4 runs x (trace.csv, contacts.csv) + summary.csv
    assert fa.keys() == fb.keys() == fc.keys() and len(fa) == 9
    assert fa == fb == fc
