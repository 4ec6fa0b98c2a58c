"""The replay reader's limits: size, partial elbow columns, the workspace, progress lines;
and the example file that ships in docs/."""

from pathlib import Path

import numpy as np
import pytest

from cobotgear_cli.errors import InputFileError
from cobotgear_cli.sim import replay
from cobotgear_cli.sim.replay import REPLAY_MAX_MB, load_replay

EXAMPLE = Path(__file__).resolve().parents[2] / "docs" / "replay-example.csv"


def _write(path: Path, rows: int) -> Path:
    lines = ["t,x,y,z"] + [f"{i * 0.01:.2f},0.0,1.25,0.6" for i in range(rows)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_the_size_limit_is_50_mb_and_refuses_before_reading(tmp_path):
    assert REPLAY_MAX_MB == 50.0
    f = _write(tmp_path / "r.csv", 1000)  # about 20 kB
    load_replay(f, max_mb=1.0)  # the negative control: under the limit
    with pytest.raises(InputFileError, match=r"r\.csv: 0\.0 MB, over the replay size limit"):
        load_replay(f, max_mb=0.01)


@pytest.mark.parametrize(
    "header", ["t,x,y,z,elbow_x", "t,x,y,z,elbow_x,elbow_z", "t,x,y,z,elbow_y,elbow_z"]
)
def test_a_partial_set_of_elbow_columns_is_refused(tmp_path, header):
    f = tmp_path / "e.csv"
    extra = header.count("elbow")
    f.write_text(header + "\n" + ("0,0,1.25,0.6" + ",0" * extra + "\n") * 1)
    with pytest.raises(InputFileError, match=r"e\.csv:1: elbow columns need all three"):
        load_replay(f)


def test_a_hand_beyond_3_m_is_refused_with_its_line(tmp_path):
    f = tmp_path / "far.csv"
    f.write_text("t,x,y,z\n0,0,1.25,0.6\n1,0,1e308,0.6\n")
    with pytest.raises(InputFileError, match=r"far\.csv:3: hand .* farther than 3.0 m"):
        load_replay(f)


def test_a_long_read_prints_progress_lines(tmp_path, monkeypatch):
    monkeypatch.setattr(replay, "PROGRESS_S", 0.0)
    monkeypatch.setattr(replay, "_CHECK_EVERY", 100)
    lines: list[str] = []
    load_replay(_write(tmp_path / "long.csv", 1000), progress=lines.append)
    assert len(lines) >= 5 and all("reading" in ln and "long.csv" in ln for ln in lines)
    quiet: list[str] = []
    monkeypatch.setattr(replay, "PROGRESS_S", 3600.0)  # the negative control: a short read
    load_replay(_write(tmp_path / "short.csv", 1000), progress=quiet.append)
    assert quiet == []


def test_the_shipped_example_is_a_valid_replay():
    m = load_replay(EXAMPLE)
    assert m.t[0] == 0.0 and m.t[-1] >= 25.0
    assert np.allclose(m.position_at(0.0), (0.0, 1.25, 0.6))
    assert m.position_at(5.5)[1] < 1.0  # the first reach is in the shared area


def test_lookups_use_contiguous_arrays(tmp_path, monkeypatch):
    """np.interp copies a strided array on every call: a lookup would cost O(samples)."""
    m = load_replay(_write(tmp_path / "r.csv", 100))
    seen: list[bool] = []
    real = np.interp

    def spy(x, xp, fp, *args, **kwargs):
        seen.append(xp.flags["C_CONTIGUOUS"] and fp.flags["C_CONTIGUOUS"])
        return real(x, xp, fp, *args, **kwargs)

    monkeypatch.setattr(np, "interp", spy)
    assert np.allclose(m.position_at(0.5), (0.0, 1.25, 0.6))
    m.elbow_at(0.5)
    assert len(seen) == 6 and all(seen)
    strided = np.zeros((10, 3))[:, 1]  # the negative control: what the spy would catch
    spy(0.5, np.arange(10.0), strided)
    assert seen[-1] is False
