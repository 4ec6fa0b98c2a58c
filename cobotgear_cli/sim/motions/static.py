"""``human.motion = "static"``: the hand stays at the scenario's placement."""

from __future__ import annotations

from cobotgear_cli.config.motions import StaticSection
from cobotgear_cli.sim.human import HandMotion, StaticHand
from cobotgear_cli.sim.motions.base import MotionContext


def build(section: StaticSection, ctx: MotionContext) -> HandMotion:
    h = ctx.config.human
    return StaticHand(ctx.scenario.position, h.elbow_offset, ctx.offsets)
