"""An evaluation's events.csv is read with the checks of every CSV the figures read."""

import pytest

from cobotgear_cli.errors import InputFileError
from cobotgear_cli.report.evaluation import read_events

HEADER = "episode,controller,robot_speed_normal_mps\n"


def test_no_file_no_rows_and_a_bad_speed(tmp_path):
    path = tmp_path / "events.csv"
    assert read_events(path) is None
    path.write_text(HEADER)
    assert read_events(path).empty  # no contact at all is fine
    path.write_text(HEADER + "0,none,0.2\n")
    assert len(read_events(path)) == 1
    path.write_text(HEADER + "0,none,abc\n")  # the negative control
    with pytest.raises(InputFileError, match="robot_speed_normal_mps must be a finite number"):
        read_events(path)
    path.write_text("episode,controller\n0,none\n")
    with pytest.raises(InputFileError, match="missing column"):
        read_events(path)
