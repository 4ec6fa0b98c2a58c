"""The output contract: atomic files, ``meta.json`` provenance."""

from __future__ import annotations

import importlib.metadata
import json
import os
import subprocess
import tempfile
from pathlib import Path
from typing import Any

import pandas as pd

from cobotgear_cli import __version__
from cobotgear_cli.precision import CSV_DECIMALS, csv_text

_PACKAGES = (
    "pybullet",
    "pin",
    "example-robot-data",
    "numpy",
    "pandas",
    "matplotlib",
    "typer",
    "pydantic",
)


_UMASK = os.umask(0)
os.umask(_UMASK)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename: never half-written."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; give the usual mode
        os.replace(tmp, path)
    except OSError as exc:  # a full disk, a file too large: name the file it was for
        Path(tmp).unlink(missing_ok=True)
        if exc.filename is None:
            raise OSError(exc.errno, exc.strerror, str(path)) from None
        raise
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_csv(path: Path, df: pd.DataFrame, decimals: int | None = CSV_DECIMALS) -> None:
    """A CSV at the tool's one precision (``precision.py``)."""
    atomic_write_text(path, csv_text(df, decimals))


def package_versions() -> dict[str, str]:
    out = {"cobotgear": __version__}
    for name in _PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


#: What "dirty" means: a tracked file differs, other than the outputs that ``make
#: reproduce-figures`` rewrites itself (``results/`` and the claims block of README.md).
_SOURCE = (".", ":(exclude)results", ":(exclude)README.md")


def git_commit(root: Path | None = None) -> str | None:
    """The commit of the checkout the package runs from (or of ``root``), with ``-dirty``
    when a tracked file other than ``results/`` and README.md differs from it."""
    root = root or Path(__file__).resolve().parent.parent
    try:
        res = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    commit = res.stdout.strip()
    if res.returncode != 0 or not commit:
        return None
    dirty = subprocess.run(
        [
            "git",
            "--no-optional-locks",
            "-C",
            str(root),
            "status",
            "--porcelain",
            "--untracked-files=no",
            "--",
            *_SOURCE,
        ],
        capture_output=True,
        text=True,
        timeout=5,
        check=False,
    ).stdout.strip()
    return commit + ("-dirty" if dirty else "")


def write_json(path: Path, payload: dict[str, Any]) -> None:
    atomic_write_text(path, json.dumps(payload, indent=2, sort_keys=True) + "\n")
