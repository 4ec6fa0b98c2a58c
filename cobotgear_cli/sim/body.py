"""The whole-arm human's bodies beyond the hand sphere and the forearm capsule (those two
are the world's own, ``World.move_hand``/``move_forearm``): an upper-arm capsule from the
shoulder to the elbow, a head sphere, and a torso capsule from chest to pelvis, all static
collision bodies placed from a ``HumanPose`` every physics step. Sizes: ``[human.whole_arm]``
(sources in docs/trackers.md).

``human.body = "hand_forearm"`` (the default, the paper's setup) adds none of them, so the
default runs do not change.
"""

from __future__ import annotations

import numpy as np

from cobotgear_cli.config import HumanConfig
from cobotgear_cli.sim.bullet import pb
from cobotgear_cli.sim.pose import HumanPose
from cobotgear_cli.sim.world import World


def capsule_pose(world: World, a_in_base: np.ndarray, b_in_base: np.ndarray) -> tuple:
    """(centre, quaternion x y z w) in the world frame of a capsule whose axis (+z) runs
    from ``a`` to ``b`` (base frame)."""
    a = world.base_to_world(a_in_base)
    b = world.base_to_world(b_in_base)
    axis = b - a
    n = float(np.linalg.norm(axis))
    z = axis / n if n > 1e-9 else np.array([0.0, 0.0, 1.0])
    cross = np.cross([0.0, 0.0, 1.0], z)
    w = 1.0 + float(z[2])
    quat = np.array([0.0, 1.0, 0.0, 0.0] if w < 1e-9 else [*cross, w])
    return ((a + b) / 2.0).tolist(), (quat / np.linalg.norm(quat)).tolist()


class ExtraBodies:
    """Upper arm, head and torso of the whole-arm human in one world (built once per
    size; ``place`` moves them)."""

    def __init__(self, world: World, h: HumanConfig, pose: HumanPose):
        self.world = world
        wa = h.whole_arm
        c = world.client
        upper_len = float(np.linalg.norm(pose.shoulder - pose.elbow))
        torso_len = float(np.linalg.norm(pose.chest - pose.pelvis))
        shapes = {
            "upper_arm": pb.createCollisionShape(
                pb.GEOM_CAPSULE, radius=wa.upper_arm_radius_m, height=upper_len, physicsClientId=c
            ),
            "head": pb.createCollisionShape(
                pb.GEOM_SPHERE, radius=wa.head_radius_m, physicsClientId=c
            ),
            "torso": pb.createCollisionShape(
                pb.GEOM_CAPSULE, radius=wa.torso_radius_m, height=torso_len, physicsClientId=c
            ),
        }
        self.bodies = {
            region: pb.createMultiBody(0.0, shape, physicsClientId=c)
            for region, shape in shapes.items()
        }
        self.key = (round(upper_len, 9), round(torso_len, 9), wa)
        self._at: float | None = None
        world.set_extra_human_bodies(self.bodies)
        self.place(pose)

    def place(self, pose: HumanPose) -> None:
        c = self.world.client
        for region, (a, b) in (
            ("upper_arm", (pose.shoulder, pose.elbow)),
            ("torso", (pose.chest, pose.pelvis)),
        ):
            centre, quat = capsule_pose(self.world, a, b)
            pb.resetBasePositionAndOrientation(self.bodies[region], centre, quat, physicsClientId=c)
        pb.resetBasePositionAndOrientation(
            self.bodies["head"],
            self.world.base_to_world(pose.head).tolist(),
            [0, 0, 0, 1],
            physicsClientId=c,
        )

    def remove(self) -> None:
        for body in self.bodies.values():
            pb.removeBody(body, physicsClientId=self.world.client)
        self.world.set_extra_human_bodies({})


def extra_bodies_for(world: World, h: HumanConfig, pose: HumanPose) -> ExtraBodies | None:
    """The whole-arm extras for ``h`` in ``world`` placed at ``pose`` (reused when the sizes
    are the same as the ones there), or None (and none left behind) for ``hand_forearm``."""
    old = world.extras if isinstance(world.extras, ExtraBodies) else None
    if h.body != "whole_arm":
        if old is not None:
            old.remove()
            world.extras = None
        return None
    upper_len = float(np.linalg.norm(pose.shoulder - pose.elbow))
    torso_len = float(np.linalg.norm(pose.chest - pose.pelvis))
    if old is not None and old.key == (round(upper_len, 9), round(torso_len, 9), h.whole_arm):
        old.place(pose)
        return old
    if old is not None:
        old.remove()
    extras = ExtraBodies(world, h, pose)
    world.extras = extras
    return extras
