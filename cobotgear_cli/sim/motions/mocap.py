"""``human.motion = "mocap"``: a DeepMimic clip (``sim/mocap.py``) on the floor below the
pedestal."""

from __future__ import annotations

from cobotgear_cli.config.motions import MocapSection
from cobotgear_cli.sim.human import HandMotion
from cobotgear_cli.sim.mocap import MocapMotion
from cobotgear_cli.sim.motions.base import MotionContext


def build(section: MocapSection, ctx: MotionContext) -> HandMotion:
    return MocapMotion(section.mocap, -ctx.config.robot.pedestal_height_m)
