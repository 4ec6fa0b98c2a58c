"""Progress on stderr: a bar in a terminal; outside one (a log, CI, a pipe), one line at
least every ``HEARTBEAT_S`` seconds, so that a long command is never silent for long."""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Protocol

import typer

#: Seconds between two progress lines outside a terminal (the promise is "at least every 10 s").
HEARTBEAT_S = 5.0
#: Seconds between two redraws of a terminal bar's label with the simulated time.
LABEL_PERIOD_S = 0.5


class Updater(Protocol):
    def update(self, n: int) -> None: ...


class _Lines:
    """Counts updates; a daemon thread prints ``label: k/n, t s`` every ``period_s``."""

    def __init__(self, label: str, total: int | None, period_s: float, start: int = 0):
        self.label, self.total, self.period_s = label, total, period_s
        self.done = start
        self.phase = ""  # what it does once the count is complete ("drawing figures")
        self.t0 = time.monotonic()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._beat, daemon=True)

    def line(self) -> str:
        count = f"{self.done}/{self.total}" if self.total is not None else "running"
        phase = f", {self.phase}" if self.phase else ""
        return f"{self.label}: {count}{phase}, {time.monotonic() - self.t0:.0f} s"

    def _beat(self) -> None:
        while not self._stop.wait(self.period_s):
            typer.echo(self.line(), err=True)

    def update(self, n: int = 1) -> None:
        self.done += n

    def __enter__(self) -> _Lines:
        typer.echo(self.line(), err=True)
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()
        typer.echo(self.line(), err=True)


def _is_terminal() -> bool:
    return sys.stderr.isatty()


@contextmanager
def progress(
    label: str, total: int | None, period_s: float = HEARTBEAT_S, start: int = 0
) -> Iterator[Updater]:
    """A progress bar (terminal) or periodic lines (elsewhere) counting from ``start``
    (the items a resume keeps); ``total`` None: no count."""
    if _is_terminal() and total is not None:
        with typer.progressbar(length=total, label=label, file=sys.stderr) as bar:
            if start:
                bar.update(start)
            yield bar
    elif _is_terminal():
        yield _Lines(label, None, period_s)  # interactive: the command prints its own output
    else:
        with _Lines(label, total, period_s, start) as lines:
            yield lines


class PhaseProgress:
    """One progress per phase of ``reproduce`` (a new one when the label changes)."""

    def __init__(self) -> None:
        self.label: str | None = None
        self._cm = None
        self._bar: Updater | None = None

    def __call__(self, label: str, done: int, total: int) -> None:
        if label != self.label:
            self.close()
            self._cm = progress(f"{label:<17}", total)
            self._bar = self._cm.__enter__()
            self.label = label
        if self._bar is not None and done:
            self._bar.update(1)

    def close(self) -> None:
        if self._cm is not None:
            self._cm.__exit__(None, None, None)
            self._cm = self._bar = None


class StartedProgress:
    """A progress that appears on its first call (``update(0)``: the command has passed
    its checks, or ``update(kept)``: it keeps that many finished items), so that a
    refused command shows none; ``on_start`` is called first with that count (a line
    to print before the bar)."""

    def __init__(
        self, label: str, total: int | None, on_start: Callable[[int], None] | None = None
    ) -> None:
        self.label, self.total, self.on_start = label, total, on_start
        self._cm = None
        self._bar: Updater | None = None
        self._drawn = 0.0  # when a terminal bar's label was last redrawn

    def update(self, n: int) -> None:
        if self._bar is None:
            if self.on_start is not None:
                self.on_start(n)
            self._cm = progress(self.label, self.total, start=n)
            self._bar = self._cm.__enter__()
        elif n:
            self._bar.update(n)
            if isinstance(self._bar, _Lines):
                self._bar.phase = ""  # the simulated time was that of a finished run

    def sim_time(self, what: str, t_s: float, timeout_s: float) -> None:
        """The simulated time of the run in progress (``study/road.py`` ``RunClock``):
        ``label: 0/1, sim 12.3 of 60 s, 15 s`` in the next line; a terminal bar's label
        at most every ``LABEL_PERIOD_S``."""
        text = f"{what} {t_s:.1f} of {timeout_s:g} s"
        bar = self._bar
        if isinstance(bar, _Lines):
            bar.phase = text
        elif bar is not None and time.monotonic() - self._drawn >= LABEL_PERIOD_S:
            self._drawn = time.monotonic()
            self._relabel(text)

    def phase(self, text: str) -> None:
        """Say what the command does now that the count is complete (``drawing figures``):
        in the lines from now on, at once; in a terminal, in the bar's label."""
        bar = self._bar
        if isinstance(bar, _Lines):
            bar.phase = text
            typer.echo(bar.line(), err=True)
        else:
            self._relabel(text)

    def _relabel(self, text: str) -> None:
        bar = self._bar
        if bar is not None and hasattr(bar, "render_progress"):  # click's progress bar
            bar.label = f"{self.label} ({text})"
            bar.render_progress()

    def line(self) -> str:
        """The progress line as it would print now ("" before the first update, or in a
        terminal, where a bar draws itself)."""
        return self._bar.line() if isinstance(self._bar, _Lines) else ""

    def close(self) -> None:
        if self._cm is not None:
            self._cm.__exit__(None, None, None)
            self._cm = self._bar = None
