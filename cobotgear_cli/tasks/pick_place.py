"""The pick-and-place task of section V: the robot's goal sequence with suction actions,
and the human's schedule of reaches with the objects they carry.

The robot, for each of its objects in order: above it (``approach_height_m``), down to its
top, attach (suction), up, above its box, down, release, up. The human, starting at
``human_start_s``: for each of their objects, a minimum-jerk reach from where the hand is
to the object, a grasp pause, a reach to their box, a release pause; then back to rest.
"""

from __future__ import annotations

import numpy as np

from cobotgear_cli.config import ExperimentConfig, SceneObject
from cobotgear_cli.tasks.plan import Action, Attach, Carry, Release, Segment, TaskPlan


def _top(obj: SceneObject, half: float) -> np.ndarray:
    return np.array(obj.position) + np.array([0.0, 0.0, half])


def robot_plan(cfg: ExperimentConfig) -> TaskPlan:
    sc = cfg.scene
    h = sc.object_half_size_m
    up = np.array([0.0, 0.0, sc.approach_height_m])
    box = np.array(sc.robot_box)
    drop = box + np.array([0.0, 0.0, 2 * h + 0.03])
    goals: list[np.ndarray] = []
    actions: list[Action] = []
    for i, obj in enumerate(o for o in sc.objects if o.owner == "robot"):
        top = _top(obj, h)
        slot = drop + np.array([(-1) ** i * 0.04, (0.04 if i >= 2 else -0.04), 0.0])
        for g, a in (
            (top + up, None),
            (top, Attach(obj.name)),
            (top + up, None),
            (slot + up, None),
            (slot, Release()),
            (slot + up, None),
        ):
            goals.append(g)
            actions.append(a)
    return TaskPlan(tuple(goals), tuple(actions))


def human_plan(cfg: ExperimentConfig) -> tuple[list[Segment], tuple[Carry, ...]]:
    """The person's hand segments (from and back to ``human.rest``) and what they carry."""
    sc, hu = cfg.scene, cfg.human
    h = sc.object_half_size_m
    grip = np.array([0.0, 0.0, hu.radius_m + h])  # the hand centre sits above the object
    box = np.array(sc.human_box) + np.array([0.0, 0.0, 2 * h + 0.02])
    t = sc.human_start_s
    pos = np.array(hu.rest)
    segs: list[Segment] = []
    carries: list[Carry] = []
    for i, obj in enumerate(o for o in sc.objects if o.owner == "human"):
        at_obj = np.array(obj.position) + grip
        segs.append(Segment(t, sc.human_reach_s, pos, at_obj))
        t += sc.human_reach_s + sc.human_grasp_s
        slot = box + np.array([(-1) ** i * 0.04, (0.04 if i >= 2 else -0.04), 0.0])
        segs.append(Segment(t, sc.human_reach_s, at_obj, slot + grip))
        rest_in_box = slot - np.array([0.0, 0.0, h + 0.02])  # object centre on the box floor
        carries.append(
            Carry(obj.name, t, t + sc.human_reach_s, tuple(float(v) for v in rest_in_box))
        )
        t += sc.human_reach_s + sc.human_grasp_s
        pos = slot + grip
    segs.append(Segment(t, sc.human_reach_s, pos, np.array(hu.rest)))
    return segs, tuple(carries)
