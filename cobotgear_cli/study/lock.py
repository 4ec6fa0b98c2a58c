"""One writer per output folder: an advisory lock file, ``DIR/.cobotgear.lock``.

The lock is a POSIX record lock (``fcntl.lockf``) on that file, taken without waiting: a
second command writing into the same folder is refused at once, and told the PID of the
holder (written into the file). Record locks belong to the process: worker processes do
not inherit them, and the kernel drops the lock when the holder exits, even on SIGKILL,
so a stale lock file never blocks anybody.
"""

from __future__ import annotations

import errno
import fcntl
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from cobotgear_cli.errors import CobotGearError, InputFileError, Key

LOCK_NAME = ".cobotgear.lock"


class OutputBusy(CobotGearError):
    """Another command holds the lock of an output folder."""


def _holder(fd: int) -> str:
    try:
        text = os.pread(fd, 64, 0).decode("ascii", "replace").strip()
    except OSError:
        text = ""
    return text if text.isdigit() else "unknown"


@contextmanager
def output_lock(out: Path) -> Iterator[Path]:
    """Hold the lock of ``out`` (created if needed) for the block; OutputBusy if taken."""
    path = out / LOCK_NAME
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
    except OSError as exc:
        raise InputFileError(f"{out}: cannot write there ({exc.strerror or exc})") from None
    try:
        try:
            fcntl.lockf(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno not in (errno.EACCES, errno.EAGAIN):
                raise InputFileError(f"{path}: cannot lock ({exc.strerror or exc})") from None
            raise OutputBusy(
                f"{out}: another cobotgear command (PID {_holder(fd)}) is writing there; "
                "wait for it to finish or choose another ",
                Key("out"),
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
        yield path
    finally:
        os.close(fd)  # releases the lock (the file stays: it is only advisory)
