"""The whole-arm human's bodies (sim/body.py) and the world's region map."""

import numpy as np
import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.sim.human import StaticHand
from cobotgear_cli.sim.setup import (
    body_offsets,
    place_human,
    robot_model,
    start_configuration,
    world_for,
)


@pytest.fixture(scope="module")
def setup():
    cfg = load_config("point-to-point")
    model = robot_model(tuple(cfg.robot.tool_offset))
    q0, _ = start_configuration(model, cfg)
    return cfg, model, world_for(cfg), q0


def _with(cfg, **human):
    return cfg.model_copy(update={"human": cfg.human.model_copy(update=human)})


def test_regions_of_each_body_kind_and_no_leftovers(setup):
    cfg, _, world, q0 = setup
    far = StaticHand((0.0, -2.0, 0.5), cfg.human.elbow_offset)
    whole = _with(cfg, body="whole_arm")
    place_human(world, q0, far, whole.human)
    assert sorted(world.human.regions.values()) == sorted(
        ["hand", "forearm", "upper_arm", "head", "torso"]
    )
    place_human(world, q0, far, whole.human)  # a second run: rebuilt, not doubled
    assert len(world.human.regions) == 5
    place_human(world, q0, far, cfg.human)  # back to the paper's human
    paper = ["forearm", "hand"] if cfg.human.forearm else ["hand"]
    assert sorted(world.human.regions.values()) == paper
    assert world.human.extras is None and world.human.extra == {}


def test_extra_bodies_sit_at_the_pose_and_touch_the_robot(setup):
    cfg, model, world, q0 = setup
    tcp = model.kinematics(q0).tcp_in_base
    wa = cfg.human.whole_arm
    offsets = body_offsets(cfg.human)
    # a hand placed so that the head centre is at the TCP: only the head touches
    head_to_hand = -(np.array(wa.shoulder_offset) + np.array(cfg.human.elbow_offset))
    hand_at = tcp - np.array(wa.head_offset) + head_to_hand
    person = StaticHand(tuple(hand_at), cfg.human.elbow_offset, offsets)
    assert np.allclose(person.pose_at(0.0).head, tcp)
    place_human(world, q0, person, cfg.human)  # negative control: no head body
    world.step()
    assert not world.hand_in_contact() and world.clearance_m() > 0.0
    place_human(world, q0, person, _with(cfg, body="whole_arm").human)
    world.step()
    assert world.hand_in_contact()
    assert world.clearance_m() < -0.05  # the TCP is inside a 10 cm head sphere
    import pybullet as pb

    touched = {
        world.human.regions[b]
        for b in world.human.regions
        if pb.getContactPoints(world.robot, b, physicsClientId=world.client)
    }
    assert touched == {"head"}
    place_human(world, q0, StaticHand((0.0, -2.0, 0.5)), cfg.human)


def test_upper_arm_capsule_spans_shoulder_to_elbow(setup):
    cfg, _, world, q0 = setup
    person = StaticHand((0.0, -1.5, 0.5), cfg.human.elbow_offset, body_offsets(cfg.human))
    place_human(world, q0, person, _with(cfg, body="whole_arm").human)
    pose = person.pose_at(0.0)
    import pybullet as pb

    body = world.human.extra["upper_arm"]
    r = cfg.human.whole_arm.upper_arm_radius_m
    for point, outside in ((pose.shoulder, 0.0), (pose.elbow, 0.0), (pose.head, 0.05)):
        probe = pb.createCollisionShape(pb.GEOM_SPHERE, radius=1e-3, physicsClientId=world.client)
        pid = pb.createMultiBody(
            0.0,
            probe,
            basePosition=world.base_to_world(point).tolist(),
            physicsClientId=world.client,
        )
        pts = pb.getClosestPoints(body, pid, 1.0, physicsClientId=world.client)
        d = min(p[8] for p in pts)
        pb.removeBody(pid, physicsClientId=world.client)
        if outside:
            assert d > outside  # the head is well away from the upper arm
        else:
            assert d == pytest.approx(-r - 1e-3, abs=2e-3)  # the ends are on the axis
    place_human(world, q0, StaticHand((0.0, -2.0, 0.5)), cfg.human)
