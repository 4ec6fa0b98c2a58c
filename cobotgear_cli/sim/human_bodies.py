"""The human's collision bodies in one world: the hand sphere and the forearm capsule,
made and moved here, and the whole-arm bodies (``sim/body.py``) registered here, so that
contacts and clearance (``sim/proximity.py``, ``sim/contacts.py``) see them all."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Protocol

import numpy as np

from cobotgear_cli.sim.bullet import pb
from cobotgear_cli.sim.pose import HumanPose


class HumanExtras(Protocol):
    """The whole-arm bodies' owner (``sim/body.py``)."""

    def place(self, pose: HumanPose) -> None: ...

    def remove(self) -> None: ...


class HumanBodies:
    """The human bodies of the world of PyBullet client ``client``; ``to_world`` maps base
    frame points to the world frame."""

    def __init__(self, client: int, to_world: Callable[[np.ndarray], np.ndarray]):
        self.client, self.base_to_world = client, to_world
        self.hand: int | None = None
        self._hand_at: tuple[float, ...] | None = None
        self.hand_radius_m = float("nan")
        self.forearm: int | None = None
        self._forearm_key: tuple[float, float] | None = None
        self._forearm_at: tuple[float, ...] | None = None
        self.extra: dict[str, int] = {}  # whole-arm bodies by region (sim/body.py)
        self.extras: HumanExtras | None = None  # their owner (sim/body.py)
        self.extra_ids: tuple[int, ...] = ()

    @property
    def regions(self) -> dict[int, str]:
        """Body id -> body region ("hand", "forearm", "upper_arm", "head", "torso") of
        every human body in the world now."""
        out = {} if self.hand is None else {self.hand: "hand"}
        if self.forearm is not None:
            out[self.forearm] = "forearm"
        out.update({body: region for region, body in self.extra.items()})
        return out

    def set_extra(self, bodies: dict[str, int]) -> None:
        """The whole-arm bodies (region -> body id) that contacts and clearance include."""
        self.extra = dict(bodies)
        self.extra_ids = tuple(self.extra.values())

    def drop_extras(self) -> None:
        """Remove the whole-arm bodies of the last run (``sim/body.py`` adds them anew)."""
        if self.extras is not None:
            self.extras.remove()
            self.extras = None

    def place(
        self,
        hand_in_base: np.ndarray,
        hand_radius_m: float,
        forearm: tuple[np.ndarray, float, float] | None,
    ) -> None:
        """The hand sphere and the forearm capsule ((elbow in base, radius m, length m), or
        None) made when their sizes changed, and placed."""
        c = self.client
        if self.hand is None or not math.isclose(self.hand_radius_m, hand_radius_m):
            if self.hand is not None:
                pb.removeBody(self.hand, physicsClientId=c)
            shape = pb.createCollisionShape(pb.GEOM_SPHERE, radius=hand_radius_m, physicsClientId=c)
            self.hand = pb.createMultiBody(0.0, shape, physicsClientId=c)
            self.hand_radius_m = hand_radius_m
        self._hand_at = None
        self.move_hand(hand_in_base)
        if forearm is None:
            if self.forearm is not None:
                pb.removeBody(self.forearm, physicsClientId=c)
                self.forearm = None
                self._forearm_key = None
        else:
            elbow, radius, length = forearm
            key = (round(radius, 9), round(length, 9))
            if self.forearm is None or key != self._forearm_key:
                if self.forearm is not None:
                    pb.removeBody(self.forearm, physicsClientId=c)
                shape = pb.createCollisionShape(
                    pb.GEOM_CAPSULE, radius=radius, height=length, physicsClientId=c
                )
                self.forearm = pb.createMultiBody(0.0, shape, physicsClientId=c)
                self._forearm_key = key
            self._forearm_at = None
            self.move_forearm(elbow, hand_in_base)

    def move_forearm(self, elbow_in_base: np.ndarray, hand_in_base: np.ndarray) -> None:
        """Place the forearm capsule between elbow and hand (its axis along elbow-hand)."""
        if self.forearm is None:
            return
        key = tuple(float(x) for x in (*elbow_in_base, *hand_in_base))
        if key == self._forearm_at:
            return
        self._forearm_at = key
        e = self.base_to_world(elbow_in_base)
        h = self.base_to_world(hand_in_base)
        axis = h - e
        n = float(np.linalg.norm(axis))
        z = axis / n if n > 1e-9 else np.array([0.0, 0.0, 1.0])
        # quaternion rotating +z onto the axis: (+z x axis, 1 + cos), the cross product
        # written out in numpy's own order of operations (the same bits, without its cost)
        z0, z1, z2 = (float(v) for v in z)
        cross = [0.0 * z2 - 1.0 * z1, 1.0 * z0 - 0.0 * z2, 0.0 * z1 - 0.0 * z0]
        w = 1.0 + z2
        quat = [0.0, 1.0, 0.0, 0.0] if w < 1e-9 else [*cross, w]
        qn = np.array(quat) / np.linalg.norm(quat)
        pb.resetBasePositionAndOrientation(
            self.forearm, ((e + h) / 2.0).tolist(), qn.tolist(), physicsClientId=self.client
        )

    def move_hand(self, hand_in_base: np.ndarray) -> None:
        """Place the hand sphere; a no-op when it has not moved (keeps contact caches)."""
        p = tuple(float(x) for x in hand_in_base)
        if p == self._hand_at:
            return
        self._hand_at = p
        pb.resetBasePositionAndOrientation(
            self.hand,
            self.base_to_world(hand_in_base).tolist(),
            [0, 0, 0, 1],
            physicsClientId=self.client,
        )
