"""PyBullet, imported without its start-up banner.

``import pybullet`` prints "pybullet build time: ..." from C; a CLI whose errors are one
line must not add one. The banner is swallowed by pointing the standard output and error
descriptors at /dev/null for the duration of the import.
"""

from __future__ import annotations

import os
import sys


def _quiet_import():
    fds = []
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
            fds.append(stream.fileno())
        except (AttributeError, OSError, ValueError):  # no real descriptor (captured)
            pass
    saved = [os.dup(fd) for fd in fds]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd in fds:
            os.dup2(devnull, fd)
        import pybullet
    finally:
        for fd, keep in zip(fds, saved, strict=True):
            os.dup2(keep, fd)
            os.close(keep)
        os.close(devnull)
    return pybullet


pb = _quiet_import()
