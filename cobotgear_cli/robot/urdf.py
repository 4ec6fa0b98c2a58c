"""Where the UR10 description of example-robot-data lives on disk (never vendored)."""

from __future__ import annotations

import importlib.metadata
from functools import lru_cache
from pathlib import Path

from cobotgear_cli.errors import CobotGearError

_RELATIVE = "example-robot-data/robots/ur_description/urdf/ur10_robot.urdf"


@lru_cache(maxsize=1)
def share_dir() -> Path:
    """The ``share`` directory that holds ``example-robot-data`` (the package:// root)."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError as exc:  # pragma: no cover
        raise CobotGearError(
            "example-robot-data is not installed (pip install example-robot-data)"
        ) from exc
    candidates = [Path(str(dist.locate_file("cmeel.prefix/share")))]
    try:  # older releases ship a python module with its own path helper
        import example_robot_data  # type: ignore[import-not-found]

        candidates.append(Path(example_robot_data.getModelPath(_RELATIVE)).parent)
    except Exception:
        pass
    for c in candidates:
        if (c / _RELATIVE).is_file():
            return c
    raise CobotGearError(f"UR10 URDF not found in example-robot-data (looked for {_RELATIVE})")


def ur10_urdf() -> Path:
    """Path of example-robot-data's ``ur10_robot.urdf``."""
    return share_dir() / _RELATIVE
