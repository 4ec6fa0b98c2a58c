"""One rule for every output folder: where it may be, when it is complete, and what a
reuse does with what is already there.

- **Where.** ``--out`` is refused at the filesystem root, inside the installed package,
  and inside another command's run folder (``runs/<id>/``) or ``figures/``
  (:func:`check_location`). A reproduce root's own sub-folders (``results/sweep-d_at``)
  are ordinary folders of their commands.
- **Complete.** From its first write until it finishes, a command keeps the mark
  ``DIR/.incomplete`` (the command's description, one line). ``figures`` refuses a
  marked folder, the owner check reads the mark as the folder's owner (so an interrupted
  evaluation stays an evaluation), and ``--resume`` finishes it.
- **Reuse.** What a rerun replaces is moved into ``DIR/stale/<time>/`` before the first
  write (:func:`rewriting`); when the command fails (anything but an interruption,
  after which the folder is left marked and resumable), what it wrote is moved into
  ``DIR/stale/<time>-failed/`` and the old entries are put back. A folder that holds
  files no cobotgear command wrote (no ownership file, no mark) has every entry moved
  aside before the first write: a user's file is never overwritten.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

from cobotgear_cli.errors import CobotGearError, InputFileError, Interrupted
from cobotgear_cli.outputs import atomic_write_text
from cobotgear_cli.study.lock import LOCK_NAME
from cobotgear_cli.study.outdir import STALE, move_stale, stale_dest

INCOMPLETE_MARK = ".incomplete"
#: The files that make a folder a cobotgear command's (experiment.json: run and sweep;
#: evaluation.json: evaluate; claims.csv: the root of reproduce).
OWNER_FILES = ("experiment.json", "evaluation.json", "claims.csv")
_PACKAGE = Path(__file__).resolve().parents[1]


class FolderIncomplete(CobotGearError):
    """A folder whose command has not finished (interrupted, killed, or still running)."""


def incomplete_owner(out: Path) -> str | None:
    """The description of the command that marked ``out`` incomplete, or None."""
    try:
        text = (out / INCOMPLETE_MARK).read_text(encoding="utf-8").strip()
    except FileNotFoundError:
        return None
    except (OSError, UnicodeDecodeError):
        return "an unreadable .incomplete mark"
    return text or "an unnamed command"


def check_complete(out: Path) -> None:
    """FolderIncomplete when ``out`` carries the incomplete mark."""
    owner = incomplete_owner(out)
    if owner is not None:
        raise FolderIncomplete(
            f"{out}: incomplete ('{owner}' did not finish there); re-run that command with "
            "the same options and resume to finish it before drawing from it"
        )


def check_location(out: Path) -> None:
    """InputFileError when ``out`` is the filesystem root, inside the package, or inside a
    run folder (``runs/<id>``) or ``figures/`` of another command's folder."""
    where = Path(os.path.abspath(out))
    if where == Path(where.anchor):
        raise InputFileError(f"{out}: the filesystem root; choose a folder of its own")
    if where == _PACKAGE or _PACKAGE in where.parents:
        raise InputFileError(f"{out}: inside the installed package {_PACKAGE}")
    for parent in where.parents:
        inner = where.relative_to(parent).parts
        if inner[0] in ("runs", "figures") and any((parent / f).is_file() for f in OWNER_FILES):
            raise InputFileError(
                f"{out}: inside {parent / inner[0]}, which belongs to the command whose "
                f"results are in {parent}; choose a folder outside it"
            )


def foreign_entries(out: Path) -> list[Path]:
    """Every entry of ``out`` when no cobotgear command owns it (no ownership file and no
    mark): they are the user's, to be moved aside, not overwritten. Else nothing."""
    if not out.is_dir() or incomplete_owner(out) is not None:
        return []
    if any((out / f).is_file() for f in OWNER_FILES):
        return []
    return sorted(p for p in out.iterdir() if p.name not in (STALE, LOCK_NAME))


def _entries(out: Path) -> set[Path]:
    """The top-level entries of ``out`` and its run folders (what a command writes)."""
    found = {p for p in out.iterdir() if p.name not in (STALE, LOCK_NAME, INCOMPLETE_MARK)}
    runs = out / "runs"
    if runs.is_dir():
        found |= set(runs.iterdir())
    return found


@contextmanager
def rewriting(out: Path, owner: str, replaced: Iterable[Path]) -> Iterator[list[Path]]:
    """Mark ``out`` incomplete for ``owner``, move ``replaced`` (and, in a folder no
    command owns, every entry) into ``out/stale/<time>/`` and yield the list of where they
    went (the caller may add to it). On success the mark is removed; on an interruption
    it stays; on any other failure what the command wrote is moved into
    ``out/stale/<time>-failed/`` and the old entries are put back (the mark removed unless
    the folder was already incomplete before)."""
    out.mkdir(parents=True, exist_ok=True)
    was_incomplete = incomplete_owner(out)
    dest = stale_dest(out)
    aside = list(dict.fromkeys([*foreign_entries(out), *replaced]))
    moved = move_stale(out, aside, dest)
    before = _entries(out)
    atomic_write_text(out / INCOMPLETE_MARK, owner + "\n")
    try:
        yield moved
    except (Interrupted, KeyboardInterrupt):
        raise
    except BaseException:
        _restore(out, before, dict(zip(aside, moved, strict=True)), dest)
        if was_incomplete is None:
            (out / INCOMPLETE_MARK).unlink(missing_ok=True)
        else:
            atomic_write_text(out / INCOMPLETE_MARK, was_incomplete + "\n")
        raise
    (out / INCOMPLETE_MARK).unlink(missing_ok=True)


def _restore(out: Path, before: set[Path], moved: dict[Path, Path], dest: Path) -> None:
    """Move what appeared or changed since ``before`` into ``dest``-failed, then put the
    ``moved`` entries (original -> where they went) back."""
    failed = dest.with_name(dest.name + "-failed")
    new = sorted(_entries(out) - before | {p for p in moved if p.exists()})
    try:
        move_stale(out, new, failed)
        for original, aside in moved.items():
            original.parent.mkdir(parents=True, exist_ok=True)
            os.rename(aside, original)
    except OSError:  # the disk that failed the command may fail this too: keep both
        pass
