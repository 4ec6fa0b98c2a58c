"""The pick-and-place scene in PyBullet: rack, boxes, objects, and the suction tool.

Robot objects are dynamic bodies; suction attaches one to the flange with a fixed
constraint at its current relative pose and releases it by removing the constraint.
Human objects are moved kinematically with the hand while carried (the tracker follows
the hand, not the object).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cobotgear_cli.config import SceneConfig
from cobotgear_cli.sim.bullet import pb
from cobotgear_cli.sim.world import World
from cobotgear_cli.tasks.plan import Action, Attach, Release


@dataclass
class Scene:
    world: World
    cfg: SceneConfig
    bodies: dict[str, int] = field(default_factory=dict)
    static: list[int] = field(default_factory=list)
    attached: tuple[str, int] | None = None

    @classmethod
    def build(cls, world: World, cfg: SceneConfig) -> Scene:
        sc = cls(world, cfg)
        c = world.client
        rz = 0.0

        def box(center_base, half, rgba=(0.6, 0.45, 0.3, 1.0)) -> int:
            shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=list(half), physicsClientId=c)
            vis = pb.createVisualShape(
                pb.GEOM_BOX, halfExtents=list(half), rgbaColor=rgba, physicsClientId=c
            )
            return pb.createMultiBody(
                0.0, shape, vis, world.base_to_world(center_base).tolist(), physicsClientId=c
            )

        sc.static.append(box(cfg.rack_center, cfg.rack_half_extents))
        b, wall, t = cfg.box_half_size_m, cfg.box_wall_height_m, 0.005
        for centre, rgba in (
            (cfg.robot_box, (0.2, 0.4, 0.8, 1.0)),
            (cfg.human_box, (0.5, 0.5, 0.5, 1.0)),
        ):
            cx, cy, cz = centre
            sc.static.append(box((cx, cy, cz - t), (b, b, t), rgba))
            for dx, dy, hx, hy in ((b, 0, t, b), (-b, 0, t, b), (0, b, b, t), (0, -b, b, t)):
                sc.static.append(box((cx + dx, cy + dy, cz + wall / 2), (hx, hy, wall / 2), rgba))
        h = cfg.object_half_size_m
        for obj in cfg.objects:
            if obj.shape == "cube":
                shape = pb.createCollisionShape(
                    pb.GEOM_BOX, halfExtents=[h, h, h], physicsClientId=c
                )
                vis = pb.createVisualShape(
                    pb.GEOM_BOX,
                    halfExtents=[h, h, h],
                    rgbaColor=list(obj.colour),
                    physicsClientId=c,
                )
            else:
                shape = pb.createCollisionShape(
                    pb.GEOM_CYLINDER, radius=h, height=2 * h, physicsClientId=c
                )
                vis = pb.createVisualShape(
                    pb.GEOM_CYLINDER,
                    radius=h,
                    length=2 * h,
                    rgbaColor=list(obj.colour),
                    physicsClientId=c,
                )
            mass = cfg.object_mass_kg if obj.owner == "robot" else 0.0
            body = pb.createMultiBody(
                mass, shape, vis, world.base_to_world(obj.position).tolist(), physicsClientId=c
            )
            pb.changeDynamics(body, -1, lateralFriction=0.8, physicsClientId=c)
            sc.bodies[obj.name] = body
        del rz
        world.scene_bodies = [world.floor, world.pedestal, *sc.static, *sc.bodies.values()]
        return sc

    def remove(self) -> None:
        c = self.world.client
        self.release()
        for body in [*self.static, *self.bodies.values()]:
            pb.removeBody(body, physicsClientId=c)
        self.world.scene_bodies = [self.world.floor, self.world.pedestal]

    # -- suction -------------------------------------------------------------------------
    def position(self, name: str) -> np.ndarray:
        p, _ = pb.getBasePositionAndOrientation(
            self.bodies[name], physicsClientId=self.world.client
        )
        return self.world.world_to_base(np.array(p))

    def attach(self, name: str, tcp_in_base: np.ndarray) -> bool:
        """Suction on: fix ``name`` to the flange if its top is within reach of the TCP."""
        top = self.position(name) + np.array([0.0, 0.0, self.cfg.object_half_size_m])
        if np.linalg.norm(top - tcp_in_base) > self.cfg.suction_range_m:
            return False
        w, c = self.world, self.world.client
        link = pb.getLinkState(
            w.robot, w.tool0_link, computeForwardKinematics=True, physicsClientId=c
        )
        obj_pos, obj_orn = pb.getBasePositionAndOrientation(self.bodies[name], physicsClientId=c)
        inv_pos, inv_orn = pb.invertTransform(link[4], link[5])
        rel_pos, rel_orn = pb.multiplyTransforms(inv_pos, inv_orn, obj_pos, obj_orn)
        cid = pb.createConstraint(
            w.robot,
            w.tool0_link,
            self.bodies[name],
            -1,
            pb.JOINT_FIXED,
            [0, 0, 0],
            rel_pos,
            [0, 0, 0],
            rel_orn,
            physicsClientId=c,
        )
        pb.changeConstraint(cid, maxForce=200.0, physicsClientId=c)
        self.attached = (name, cid)
        return True

    def release(self) -> None:
        if self.attached is not None:
            pb.removeConstraint(self.attached[1], physicsClientId=self.world.client)
            self.attached = None

    def grasp_ignore(self) -> set[int]:
        return {self.bodies[self.attached[0]]} if self.attached else set()

    def act(self, action: Action, tcp_in_base: np.ndarray) -> None:
        """Do the action of a goal the TCP (at ``tcp_in_base``) has reached."""
        if isinstance(action, Release):
            self.release()
        elif isinstance(action, Attach):
            self.attach(action.name, tcp_in_base)

    def contact_ignore(self, next_action: Action) -> set[int]:
        """The bodies a robot link may touch now: the object held, and the one the suction
        cup is about to pick (``next_action``)."""
        ignore = self.grasp_ignore()
        if isinstance(next_action, Attach):
            ignore |= {self.bodies[next_action.name]}
        return ignore

    # -- the human's objects ----------------------------------------------------------------
    def place(self, name: str, position_in_base: np.ndarray) -> None:
        pb.resetBasePositionAndOrientation(
            self.bodies[name],
            self.world.base_to_world(position_in_base).tolist(),
            [0, 0, 0, 1],
            physicsClientId=self.world.client,
        )

    def placed(self) -> tuple[int, int]:
        """How many of the robot's and of the person's objects are in their own box."""
        objs = self.cfg.objects
        return (
            sum(self.in_box(o.name, "robot") for o in objs if o.owner == "robot"),
            sum(self.in_box(o.name, "human") for o in objs if o.owner == "human"),
        )

    def in_box(self, name: str, owner: str) -> bool:
        centre = np.array(self.cfg.robot_box if owner == "robot" else self.cfg.human_box)
        p = self.position(name)
        b = self.cfg.box_half_size_m
        return bool(
            abs(p[0] - centre[0]) < b
            and abs(p[1] - centre[1]) < b
            and p[2] < centre[2] + self.cfg.box_wall_height_m + 0.05
        )
