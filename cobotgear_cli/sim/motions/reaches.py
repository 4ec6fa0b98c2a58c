"""``human.motion = "reaches"``: scripted minimum-jerk reaches from ``human.rest`` (each
out to its target, a dwell, and back), no faster than ``human.max_speed_mps``."""

from __future__ import annotations

from cobotgear_cli.config.motions import ReachesSection
from cobotgear_cli.errors import ConfigError
from cobotgear_cli.sim.human import HandMotion, SegmentMotion, reach_segments
from cobotgear_cli.sim.motions.base import MotionContext

Vec3 = tuple[float, float, float]


def build(section: ReachesSection, ctx: MotionContext) -> HandMotion:
    reaches = [(r.start_s, r.target, r.duration_s, r.dwell_s) for r in section.reaches]
    return reach_motion(section.kind, reaches, ctx)


def reach_motion(
    kind: str, reaches: list[tuple[float, Vec3, float, float]], ctx: MotionContext
) -> SegmentMotion:
    """The reaches (start s, target, duration s, dwell s) from ``human.rest``; ConfigError
    when they overlap or a reach is faster than ``human.max_speed_mps``."""
    h = ctx.config.human
    try:
        segments = reach_segments(h.rest, reaches)
    except ValueError as exc:
        raise ConfigError(f"human.reaches: {exc}") from None
    motion = SegmentMotion(h.rest, segments, h.elbow_offset, ctx.offsets)
    peak = motion.peak_speed()
    if peak > h.max_speed_mps + 1e-9:
        raise ConfigError(
            f"human.{kind}: peak hand speed {peak:.2f} m/s exceeds human.max_speed_mps "
            f"= {h.max_speed_mps} (minimum-jerk peak is 1.875 D/T)"
        )
    return motion
