"""Whole run folders, atomically: a run is written into a hidden temporary folder beside
its final place and renamed into place when complete.

Replacing an existing run takes two renames (old aside, new in); a crash between them
leaves the old run aside as ``.old-<id>.<pid>``, which :func:`recover` (run under the
output lock, before anything else) puts back. So a failure at any point leaves either
the old run or the new one, never a mixture of their files.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

_UMASK = os.umask(0)
os.umask(_UMASK)

TMP_PREFIX = ".tmp-"
OLD_PREFIX = ".old-"


@contextmanager
def staged_dir(final: Path) -> Iterator[Path]:
    """Yield an empty temporary folder; on success it becomes ``final`` (replacing it),
    on any exception it is removed and ``final`` is left as it was."""
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f"{TMP_PREFIX}{final.name}.", dir=final.parent))
    try:
        yield tmp
        os.chmod(tmp, 0o777 & ~_UMASK)  # mkdtemp makes 0700; give the usual mode
        _put_in_place(tmp, final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _put_in_place(new: Path, final: Path) -> None:
    if not final.exists():
        os.rename(new, final)
        return
    old = final.parent / f"{OLD_PREFIX}{final.name}.{os.getpid()}"
    shutil.rmtree(old, ignore_errors=True)
    os.rename(final, old)
    os.rename(new, final)
    shutil.rmtree(old, ignore_errors=True)


def recover(parent: Path) -> None:
    """Tidy what a crash left in ``parent``: remove half-written temporary folders and put
    back an old run whose replacement never arrived."""
    if not parent.is_dir():
        return
    for p in parent.glob(f"{TMP_PREFIX}*"):
        shutil.rmtree(p, ignore_errors=True)
    for p in parent.glob(f"{OLD_PREFIX}*"):
        final = parent / p.name.removeprefix(OLD_PREFIX).rsplit(".", 1)[0]
        if final.exists():
            shutil.rmtree(p, ignore_errors=True)
        else:
            os.rename(p, final)
