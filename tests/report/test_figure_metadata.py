"""Figures carry no timestamp: PNG text chunks name only the software, PDFs have no
CreationDate (so that a rerun writes the same bytes)."""

import io
import struct

from cobotgear_cli.report.common import plt, save_figure


def _png_chunks(data: bytes) -> list[tuple[str, bytes]]:
    out, i = [], 8
    while i < len(data):
        (n,) = struct.unpack(">I", data[i : i + 4])
        out.append((data[i + 4 : i + 8].decode(), data[i + 8 : i + 8 + n]))
        i += 12 + n
    return out


def test_saved_figures_have_no_timestamp(tmp_path):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    png, pdf = save_figure(fig, tmp_path, "f")
    chunks = _png_chunks(png.read_bytes())
    texts = [c for t, c in chunks if t in ("tEXt", "iTXt", "zTXt")]
    assert "tIME" not in {t for t, _ in chunks}
    assert texts == [b"Software\x00cobotgear"]
    assert b"CreationDate" not in pdf.read_bytes()


def test_the_checks_see_matplotlibs_default_timestamp():
    """The negative control: matplotlib's own PDF default carries a CreationDate."""
    fig, _ax = plt.subplots()
    buf = io.BytesIO()
    fig.savefig(buf, format="pdf")
    plt.close(fig)
    assert b"CreationDate" in buf.getvalue()
