"""A motion kind added through the registry alone: the schema accepts it, its relevance
rule refuses its keys under another motion, and a run plays it."""

from typing import ClassVar, Literal

import numpy as np
import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.config.motions import MOTION_SECTIONS, MotionSection
from cobotgear_cli.errors import ConfigError
from cobotgear_cli.sim.human import MotionDefaults
from cobotgear_cli.sim.loop import simulate
from cobotgear_cli.sim.motions import MOTIONS, register_motion
from cobotgear_cli.sim.outcome import RunSpec
from cobotgear_cli.sim.pose import HumanPose


class SlideSection(MotionSection):
    kind: Literal["slide"]
    reads: ClassVar[tuple[str, ...]] = ("human.push_max_n",)  # for the test: only it reads it
    rest: tuple[float, float, float]


class Slide(MotionDefaults):
    """The hand slides along +x from the rest position at 0.1 m/s."""

    def __init__(self, rest, offsets):
        self.rest, self.offsets = np.array(rest, dtype=float), offsets

    def position_at(self, t_s: float) -> np.ndarray:
        return self.rest + np.array([0.1 * t_s, 0.0, 0.0])

    def elbow_at(self, t_s: float) -> np.ndarray:
        return self.position_at(t_s) + np.array([0.0, 0.25, -0.1])

    def pose_at(self, t_s: float) -> HumanPose:
        return self.offsets.pose(self.position_at(t_s), self.elbow_at(t_s))


@pytest.fixture
def slide():
    register_motion(SlideSection, lambda section, ctx: Slide(section.rest, ctx.offsets))
    yield
    MOTION_SECTIONS.pop("slide")
    MOTIONS.pop("slide")


def test_a_registered_motion_is_configured_and_simulated(slide):
    cfg = load_config("point-to-point", ["human.motion=slide", "task.timeout_s=1.0"])
    assert cfg.human.section == SlideSection(kind="slide", rest=cfg.human.rest)
    scenario = cfg.human.scenarios()[0]
    out = simulate(RunSpec("slide", cfg.experiment.name, scenario, cfg, 0))
    t, x = out.trace["t"].to_numpy(), out.trace["hand_x"].to_numpy()
    assert np.allclose(x, cfg.human.rest[0] + 0.1 * t)


def test_a_registered_motion_declares_what_it_reads(slide):
    with pytest.raises(ConfigError, match=r"read with human\.motion = 'slide'"):
        load_config("point-to-point", ["human.push_max_n=30"])
    load_config("point-to-point", ["human.motion=slide", "human.push_max_n=30"])


def test_an_unregistered_motion_is_refused():
    with pytest.raises(ConfigError, match="unknown motion 'slide'"):
        load_config("point-to-point", ["human.motion=slide"])
