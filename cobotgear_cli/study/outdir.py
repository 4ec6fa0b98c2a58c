"""Reusing an output folder: whose results it holds, and what of it has gone stale.

A folder belongs to one kind of command: a run or sweep (``experiment.json`` names the
experiment and the swept parameter) or an evaluation (``evaluation.json``). Another
command is refused (it would replace that command's ``summary.csv``); the same command
again may reuse the folder, and what it neither produces nor keeps (run folders of other
values or scenarios, figures it no longer draws) is moved into ``DIR/stale/<time>/``.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Iterable
from pathlib import Path

from cobotgear_cli.errors import CobotGearError, Key

STALE = "stale"


class OutputConflict(CobotGearError):
    """An output folder holds the results of another command."""


def _describe(experiment: str, sweep: str) -> str:
    return f"{experiment} {'sweep ' + sweep if sweep != 'none' else 'run'}"


#: the file only the root of a ``cobotgear reproduce`` output holds
REPRODUCE_MARK = "claims.csv"
#: The files that make a folder a cobotgear command's: run and sweep, evaluate, reproduce.
OWNER_FILES = ("experiment.json", "evaluation.json", REPRODUCE_MARK)


#: The mark a command keeps in its folder until it finishes (``study/folder.py``).
INCOMPLETE_MARK = ".incomplete"


def describe(experiment: str | None, sweep: str = "none") -> str:
    """How a command is named in the incomplete mark and in messages: ``evaluate`` for
    ``experiment=None``, else the experiment's run or sweep."""
    return "evaluate" if experiment is None else _describe(experiment, sweep)


def incomplete_owner(out: Path) -> str | None:
    """The description of the command that marked ``out`` incomplete, or None."""
    try:
        text = (out / INCOMPLETE_MARK).read_text(encoding="utf-8").strip()
    except FileNotFoundError:
        return None
    except (OSError, UnicodeDecodeError):
        return "an unreadable .incomplete mark"
    return text or "an unnamed command"


def check_owner(out: Path, experiment: str | None, sweep: str = "none") -> None:
    """Refuse ``out`` when it holds another command's results, finished or not (the
    incomplete mark names its command); ``experiment=None`` is ``evaluate``."""
    mine = describe(experiment, sweep)
    theirs = None
    if (out / REPRODUCE_MARK).is_file():  # the root of a `cobotgear reproduce --out`
        theirs = "reproduce"
    if experiment is not None and (out / "evaluation.json").is_file():
        theirs = "evaluate"
    meta = out / "experiment.json"
    if meta.is_file():
        try:
            data = json.loads(meta.read_text(encoding="utf-8"))
            held = _describe(str(data["experiment"]), str(data.get("sweep", "none")))
        except (OSError, ValueError, KeyError, TypeError):
            held = "an unreadable experiment.json"
        if held != mine:
            theirs = held
    marked = incomplete_owner(out)
    unfinished = ""
    if marked is not None and marked != mine:
        theirs, unfinished = marked, " (unfinished: that command resumes it)"
    if theirs is not None:
        raise OutputConflict(
            f"{out}: holds the results of '{theirs}'{unfinished}, not '{mine}'; choose another ",
            Key("out"),
            " (or remove that folder) so that neither replaces the other",
        )


def stale_dest(out: Path) -> Path:
    """Where one command moves its stale entries: ``out/stale/<UTC time>-<pid>/``."""
    return out / STALE / f"{time.strftime('%Y%m%dT%H%M%SZ', time.gmtime())}-{os.getpid()}"


def move_stale(out: Path, entries: Iterable[Path], dest: Path) -> list[Path]:
    """Move ``entries`` (under ``out``) into ``dest``, keeping their relative paths;
    returns where they went."""
    moved = []
    for e in entries:
        target = dest / e.relative_to(out)
        target.parent.mkdir(parents=True, exist_ok=True)
        os.rename(e, target)
        moved.append(target)
    return moved


def stale_runs(out: Path, wanted: Iterable[str]) -> list[Path]:
    """Run folders under ``out/runs`` that the command does not plan."""
    runs = out / "runs"
    keep = set(wanted)
    if not runs.is_dir():
        return []
    return sorted(p for p in runs.iterdir() if not p.name.startswith(".") and p.name not in keep)


def stale_figures(out: Path, drawn: Iterable[Path], also_keep: tuple[str, ...]) -> list[Path]:
    """Files in ``out/figures`` that were neither ``drawn`` now nor in ``also_keep``."""
    figs = out / "figures"
    keep = {p.resolve() for p in drawn}
    if not figs.is_dir():
        return []
    return sorted(
        p
        for p in figs.iterdir()
        if p.is_file() and p.resolve() not in keep and p.name not in also_keep
    )
