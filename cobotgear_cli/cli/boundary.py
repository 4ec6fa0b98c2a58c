"""The CLI's one error boundary: the project's errors and any OSError (a full disk, a
read-only output folder) become one line on stderr and exit code 2; an interruption
prints what is on disk and how to finish, and exits with 130."""

from __future__ import annotations

import functools
import signal
import threading
from collections.abc import Callable
from typing import TypeVar

import typer

from cobotgear_cli.cli.flags import message
from cobotgear_cli.errors import CobotGearError, Interrupted

F = TypeVar("F", bound=Callable[..., object])

RESUME_HINT = "re-run the same command with --resume to finish"


def os_error_line(exc: OSError) -> str:
    """One line for an OSError: the file and the system's reason."""
    where = exc.filename if exc.filename is not None else "output"
    reason = exc.strerror or str(exc) or type(exc).__name__
    return f"{where}: {reason}"


def ignore_further_interrupts() -> None:
    """The command is already ending on a Ctrl-C (its workers stopped, its files as they
    are): a second press must not cut the exit short with a traceback."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def fail(message: str) -> None:
    typer.secho(f"error: {message}", fg=typer.colors.RED, err=True)
    raise typer.Exit(2)


def boundary(fn: F) -> F:
    """Wrap a command: CobotGearError -> one line and exit 2; Interrupted -> exit 130."""

    @functools.wraps(fn)
    def wrapper(*args: object, **kwargs: object) -> object:
        try:
            return fn(*args, **kwargs)
        except Interrupted as exc:
            ignore_further_interrupts()
            typer.secho(f"{exc}; {RESUME_HINT}", fg=typer.colors.YELLOW, err=True)
            raise typer.Exit(130) from None
        except CobotGearError as exc:
            fail(message(exc))
        except OSError as exc:  # a full disk, a file too large, a read-only --out, ...
            fail(os_error_line(exc))
        return None

    return wrapper  # type: ignore[return-value]
