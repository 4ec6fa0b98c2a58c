"""``human.motion = "replay"``: a recorded hand trajectory (``sim/replay.py`` reads it)."""

from __future__ import annotations

from pathlib import Path

from cobotgear_cli.config.motions import ReplaySection
from cobotgear_cli.sim.human import HandMotion
from cobotgear_cli.sim.motions.base import MotionContext
from cobotgear_cli.sim.replay import load_replay


def build(section: ReplaySection, ctx: MotionContext) -> HandMotion:
    path = Path(section.replay_csv or "")
    h = ctx.config.human
    return load_replay(path, h.elbow_offset, ctx.offsets, max_mb=section.replay_max_mb)
