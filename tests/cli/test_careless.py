"""Careless input that used to be taken silently (issue 22): each is now one line and exit
2, and nothing is written."""

from __future__ import annotations

import pytest

from tests.cli.test_failures import assert_clean_failure, cli


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["run", "point-to-point", "--controller", ""], "controller.kind '' is not a controller"),
        (["run", "point-to-point", "--set", "controller.d_at=true"], "expected a number"),
        (["run", "point-to-point", "--set", "controller.d_at=0.25\ntask.timeout_s=1"], "one KEY"),
    ],
)
def test_careless_input_is_refused(tmp_path, args, needle):
    r = cli(*args, "--out", str(tmp_path / "out"))
    assert_clean_failure(r, needle)
    assert not (tmp_path / "out").exists()


def test_a_non_default_controller_is_named_in_the_run_id_and_the_table(tmp_path):
    r = cli("run", "point-to-point", "--controller", "none", "--out", str(tmp_path / "o"))
    assert r.returncode == 0, r.stderr[-2000:]
    runs = sorted(p.name for p in (tmp_path / "o" / "runs").iterdir())
    assert runs == ["beside_path__theta45__dat0.2__none", "in_path__theta45__dat0.2__none"]
    assert "controller" in r.stdout and " none " in r.stdout and "NaN" not in r.stdout
    assert "2 traces" in r.stdout
