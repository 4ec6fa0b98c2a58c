"""``human.motion = "random"``: reaches to uniform targets in a box at Poisson-spaced
times, drawn from the run seed (``sim/human.random_reaches``)."""

from __future__ import annotations

from cobotgear_cli.config.motions import RandomSection
from cobotgear_cli.sim.human import HandMotion, random_reaches
from cobotgear_cli.sim.motions.base import MotionContext
from cobotgear_cli.sim.motions.reaches import reach_motion


def build(section: RandomSection, ctx: MotionContext) -> HandMotion:
    reaches = random_reaches(ctx.seed, section.rest, section.random, section.max_speed_mps)
    return reach_motion(section.kind, reaches, ctx)
