"""Integrity manifests: the size and SHA-256 of the files a command wrote, written last.

A run folder's ``manifest.json`` lists every other file in it (``trace.csv``,
``meta.json``, ``baseline_trace.csv``, ``animation.gif``) with its ``config_hash``; an
evaluation's ``evaluation.manifest.json`` lists ``evaluation.csv``. ``--resume`` trusts a
file only when it still has the recorded size and digest: a truncated, emptied or
edited file fails the check and its results are simulated again.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from cobotgear_cli.errors import InputFileError
from cobotgear_cli.outputs import write_json
from cobotgear_cli.study.identity import code_sha256, file_sha256

MANIFEST = "manifest.json"


def _entry(path: Path) -> dict[str, Any]:
    return {"size_bytes": path.stat().st_size, "sha256": file_sha256(path)}


def write_manifest(manifest: Path, files: list[Path], config_hash: str = "") -> None:
    """Write ``manifest`` (atomically) for ``files``, which must be beside it, with the
    ``config_hash`` and the digest of the code that wrote them."""
    entries = {f.name: _entry(f) for f in sorted(files)}
    payload = {"config_hash": config_hash, "code_sha256": code_sha256(), "files": entries}
    write_json(manifest, payload)


def write_folder_manifest(folder: Path, config_hash: str) -> None:
    """The manifest of a whole folder: every file in it but the manifest itself."""
    files = [f for f in folder.iterdir() if f.is_file() and f.name != MANIFEST]
    write_manifest(folder / MANIFEST, files, config_hash)


def verified(manifest: Path, required: tuple[str, ...]) -> dict[str, Any] | None:
    """The manifest's content when every file it lists (and every ``required`` name) is
    there with the recorded size and SHA-256; None otherwise."""
    try:
        data = json.loads(manifest.read_text(encoding="utf-8"))
        files = data["files"]
        if not isinstance(files, dict) or any(r not in files for r in required):
            return None
        for name, entry in files.items():
            f = manifest.parent / name
            if not f.is_file() or f.stat().st_size != entry["size_bytes"]:
                return None
            if file_sha256(f) != entry["sha256"]:
                return None
    except (OSError, ValueError, KeyError, TypeError, InputFileError):
        return None
    return data if isinstance(data, dict) else None
