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
- **Reuse.** What a rerun no longer produces goes into ``DIR/stale/<time>/`` and what it
  writes anew is held aside before the first write (:func:`rewriting`); the held
  entries are dropped once the command has finished. When it fails (anything but an
  interruption, after which the folder is left marked and resumable), what it wrote is
  moved into ``DIR/stale/<time>-failed/`` and every old entry is put back. A folder that holds
  files no cobotgear command wrote (no ownership file, no mark) has every entry moved
  aside before the first write: a user's file is never overwritten.
"""

from __future__ import annotations

import contextlib
import os
import shutil
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from cobotgear_cli.errors import CobotGearError, InputFileError, Interrupted
from cobotgear_cli.outputs import atomic_write_text
from cobotgear_cli.study.lock import LOCK_NAME
from cobotgear_cli.study.outdir import (
    INCOMPLETE_MARK,
    OWNER_FILES,
    STALE,
    incomplete_owner,
    move_stale,
    stale_dest,
)

_PACKAGE = Path(__file__).resolve().parents[1]


class FolderIncomplete(CobotGearError):
    """A folder whose command has not finished (interrupted, killed, or still running)."""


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


def _under(path: Path, folders: Iterable[Path]) -> bool:
    return any(f == path or f in path.parents for f in folders)


def _outermost(paths: Iterable[Path]) -> list[Path]:
    """``paths`` without repeats and without those inside another one of them."""
    unique = list(dict.fromkeys(paths))
    return [p for p in unique if not any(q in p.parents for q in unique)]


def _entries(out: Path) -> set[Path]:
    """The top-level entries of ``out`` and its run folders (what a command writes)."""
    found = {p for p in out.iterdir() if p.name not in (STALE, LOCK_NAME, INCOMPLETE_MARK)}
    runs = out / "runs"
    if runs.is_dir():
        found |= set(runs.iterdir())
    return found


@dataclass(slots=True)
class Rewrite:
    """A rewrite in progress: ``dest`` is this command's ``stale/<time>/`` folder and
    ``moved`` lists what went there (callers that move more aside append to it)."""

    dest: Path
    moved: list[Path] = field(default_factory=list)


@contextmanager
def rewriting(
    out: Path,
    owner: str,
    stale: Iterable[Path] = (),
    replaced: Iterable[Path] = (),
    grown: Iterable[Path] = (),
) -> Iterator[Rewrite]:
    """Rewrite ``out`` for the command ``owner`` (its description).

    Before the first write: the mark is set; ``stale`` entries (that the command neither
    produces nor keeps) and, in a folder no command owns, every entry go to
    ``out/stale/<time>/``; ``replaced`` entries (that the command writes anew under the
    same name) go to a hidden folder beside them, and ``grown`` files (that the command
    reads and then rewrites, such as an evaluation.csv it resumes) are copied there. On
    success the mark and the replaced
    entries are removed. On an interruption the mark stays (the folder is resumable). On
    any other failure what the command wrote is moved into ``out/stale/<time>-failed/``,
    every moved entry is put back, and the mark is as it was before."""
    out.mkdir(parents=True, exist_ok=True)
    was_incomplete = incomplete_owner(out)
    rw = Rewrite(stale_dest(out))
    held = rw.dest.with_name(f".replaced-{rw.dest.name}")
    aside = _outermost([*foreign_entries(out), *stale])
    again = [p for p in _outermost(replaced) if p.exists() and not _under(p, aside)]
    rw.moved.extend(move_stale(out, aside, rw.dest))
    back = dict(zip(aside, rw.moved, strict=True))
    back.update(zip(again, move_stale(out, again, held), strict=True))
    for f in (p for p in dict.fromkeys(grown) if p.is_file() and p not in back):
        back[f] = held / f.relative_to(out)
        back[f].parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(f, back[f])
    before = _entries(out)
    atomic_write_text(out / INCOMPLETE_MARK, owner + "\n")
    try:
        yield rw
    except (Interrupted, KeyboardInterrupt):
        raise
    except BaseException:
        _restore(out, before, back, rw.dest)
        if was_incomplete is None:
            (out / INCOMPLETE_MARK).unlink(missing_ok=True)
        else:
            atomic_write_text(out / INCOMPLETE_MARK, was_incomplete + "\n")
        raise
    shutil.rmtree(held, ignore_errors=True)
    with contextlib.suppress(OSError):  # no empty stale/ left behind
        rw.dest.parent.rmdir()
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
