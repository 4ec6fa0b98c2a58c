"""``human.motion = "task"``: the person doing their own pick-and-place task
(``tasks/pick_place.py`` plans the reaches and what they carry)."""

from __future__ import annotations

from cobotgear_cli.config.motions import TaskSection
from cobotgear_cli.sim.human import HandMotion, SegmentMotion
from cobotgear_cli.sim.motions.base import MotionContext
from cobotgear_cli.tasks.pick_place import human_plan


def build(section: TaskSection, ctx: MotionContext) -> HandMotion:
    h = ctx.config.human
    segments, carries = human_plan(ctx.config)
    return SegmentMotion(h.rest, segments, h.elbow_offset, ctx.offsets, carries)
