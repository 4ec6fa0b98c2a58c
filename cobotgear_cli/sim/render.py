"""Headless pictures of the world with PyBullet's TinyRenderer (no GPU, no display).

The human's bodies (hand, forearm, and the whole-arm ones) are drawn skin-coloured, the
d_AT zone as a ring of orange beads around the hand (TinyRenderer has no transparency),
the task's waypoints as black dots.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from cobotgear_cli.outputs import atomic_write_bytes
from cobotgear_cli.sim.bullet import pb
from cobotgear_cli.sim.world import World

SKIN = [0.95, 0.65, 0.55, 1.0]
ZONE = [1.0, 0.55, 0.0, 1.0]
BEADS = 36


class Renderer:
    """Camera on a world; ``frame()`` returns an RGB image (H x W x 3, uint8)."""

    def __init__(
        self,
        world: World,
        d_at_m: float,
        markers: list[np.ndarray] | None = None,
        width: int = 480,
        height: int = 360,
    ):
        self.world, self.width, self.height, self.d_at_m = world, width, height, d_at_m
        c = world.client
        for body in (world.human.hand, world.human.forearm, *world.human.extra_ids):
            if body is not None:
                pb.changeVisualShape(body, -1, rgbaColor=SKIN, physicsClientId=c)
        bead = pb.createVisualShape(pb.GEOM_SPHERE, radius=0.008, rgbaColor=ZONE, physicsClientId=c)
        self.ring = [pb.createMultiBody(0.0, -1, bead, physicsClientId=c) for _ in range(BEADS)]
        dot = pb.createVisualShape(
            pb.GEOM_SPHERE, radius=0.015, rgbaColor=[0.1, 0.1, 0.1, 1.0], physicsClientId=c
        )
        self.markers = [
            pb.createMultiBody(0.0, -1, dot, world.base_to_world(m).tolist(), physicsClientId=c)
            for m in (markers or [])
        ]
        eye = world.base_to_world(np.array([1.1, 1.9, 1.0]))
        target = world.base_to_world(np.array([0.0, 0.7, 0.35]))
        self.view = pb.computeViewMatrix(
            eye.tolist(), target.tolist(), [0, 0, 1], physicsClientId=c
        )
        self.proj = pb.computeProjectionMatrixFOV(55, width / height, 0.05, 10.0, physicsClientId=c)

    def frame(self, hand_in_base: np.ndarray) -> np.ndarray:
        c = self.world.client
        for k, body in enumerate(self.ring):
            a = 2.0 * np.pi * k / BEADS
            p = hand_in_base + self.d_at_m * np.array([np.cos(a), np.sin(a), 0.0])
            pb.resetBasePositionAndOrientation(
                body, self.world.base_to_world(p).tolist(), [0, 0, 0, 1], physicsClientId=c
            )
        img = pb.getCameraImage(
            self.width,
            self.height,
            self.view,
            self.proj,
            renderer=pb.ER_TINY_RENDERER,
            physicsClientId=c,
        )
        rgba = np.reshape(np.asarray(img[2], dtype=np.uint8), (self.height, self.width, 4))
        return rgba[:, :, :3].copy()

    def close(self) -> None:
        for body in [*self.ring, *self.markers]:
            pb.removeBody(body, physicsClientId=self.world.client)


def save_png(path: Path, rgb: np.ndarray) -> None:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(rgb).save(buf, format="PNG")
    atomic_write_bytes(path, buf.getvalue())


def save_gif(path: Path, frames: list[np.ndarray], fps: float) -> None:
    from PIL import Image

    images = [Image.fromarray(f) for f in frames]
    buf = io.BytesIO()
    images[0].save(
        buf,
        format="GIF",
        save_all=True,
        append_images=images[1:],
        duration=round(1000 / fps),
        loop=0,
    )
    atomic_write_bytes(path, buf.getvalue())
