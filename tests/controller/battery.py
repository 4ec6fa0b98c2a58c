"""A closed-loop battery of controller ticks for the parameter-reads check
(tests/controller/test_reads.py): a point-kinematics UR10 driven by the controller's own
joint command (held for 100 ms, the paper's T), toward a goal past a tracked human whose
hand sits in the path, comes at the tool, and drops out for a while (tracking lost, then
stale). Every scenario gives each controller the hand and the whole-arm points (hand,
elbow, shoulder, head, forearm), so each controller sees what it reads."""

from __future__ import annotations

import functools
import typing
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel

from cobotgear_cli.controller import ControllerParams, ControlState, HandEstimate, RobotState
from cobotgear_cli.controller.registry import make_controller
from cobotgear_cli.controller.state import TrackedPoint, TrackedSegment
from cobotgear_cli.robot.model import UR10Model

MODEL = UR10Model((0.0, 0.0, 0.1))
PERIOD_S = 0.1
Q0 = np.array([-1.405, -1.314, 1.187, -1.443, -1.571, 0.041])
ROT = np.diag([1.0, -1.0, -1.0])
SEGMENTS = (TrackedSegment("forearm", "elbow", "hand", 0.04),)


@dataclass(frozen=True)
class Scenario:
    """A goal and where the hand is at each tick (None: tracking lost)."""

    name: str
    goal: tuple[float, float, float]
    ticks: int

    def hand(self, k: int, tcp: np.ndarray) -> np.ndarray | None:
        if self.name == "in_path":
            return np.array([0.0, 0.8, 0.7])
        if self.name == "at_the_tool":  # walks at the tool at 0.3 m/s from 0.35 m away
            start = np.array([0.0, 1.15, 0.7])
            return start + min(1.0, k * PERIOD_S * 0.3 / 0.35) * (tcp - start)
        if self.name == "lost":  # in path, lost for ticks 8-13, frozen (stale) 14-19
            return None if 8 <= k < 14 else np.array([0.05, 0.85, 0.7])
        if self.name == "far":  # 2 m behind the base: every controller moves freely
            return np.array([0.0, -2.0, 0.7])
        raise ValueError(self.name)


SCENARIOS = (
    Scenario("in_path", (0.3, 0.8, 0.7), 30),
    Scenario("at_the_tool", (0.3, 0.8, 0.7), 22),
    Scenario("lost", (0.3, 0.8, 0.7), 24),
    Scenario("far", (0.3, 0.8, 0.7), 12),
)


def _state(t_s: float, q, dq, goal, hand, stamp_s: float) -> ControlState:
    k = MODEL.kinematics(q)
    robot = RobotState.from_kinematics(q, dq, k, MODEL.point_jacobians(q, 0.0175))
    if hand is None:
        return ControlState(
            t_s, robot, HandEstimate(np.zeros(3), stamp_s, False), goal, ROT, np.zeros(3)
        )
    points = (
        TrackedPoint("hand", hand, stamp_s, True, 0.04),
        TrackedPoint("elbow", hand + np.array([0.0, 0.28, -0.05]), stamp_s, True, 0.05),
        TrackedPoint("shoulder", hand + np.array([0.0, 0.5, 0.15]), stamp_s, True, 0.06),
        TrackedPoint("head", hand + np.array([0.1, 0.55, 0.4]), stamp_s, True, 0.1),
    )
    est = HandEstimate(np.asarray(hand, dtype=float), stamp_s, True)
    return ControlState(t_s, robot, est, goal, ROT, np.zeros(3), points, SEGMENTS)


@functools.cache
def states() -> tuple[tuple[ControlState, ...], ...]:
    """Each scenario's control states, from a closed-loop run of ``cobotgear`` (computed
    once): every controller is then fed the same states (open loop), so a parameter's
    effect shows in its commands without recomputing the kinematics."""
    out = []
    for sc in SCENARIOS:
        c = make_controller(ControllerParams(kind="cobotgear"), MODEL.limits)
        q, dq = Q0.copy(), np.zeros(6)
        goal = np.asarray(sc.goal, dtype=float)
        last_hand, stamp, seq = None, 0.0, []
        for k in range(sc.ticks):
            t = k * PERIOD_S
            tcp = MODEL.kinematics(q).tcp_in_base
            hand = sc.hand(k, tcp)
            if sc.name == "lost" and 14 <= k < 20:
                hand = last_hand  # a frozen (stale) sample: same position, old stamp
            else:
                stamp = t
            last_hand = hand if hand is not None else last_hand
            seq.append(_state(t, q, dq, goal, hand, stamp))
            dq = np.asarray(c.step(seq[-1]).dq_radps, dtype=float)
            q = q + PERIOD_S * dq
        out.append(tuple(seq))
    return tuple(out)


def run(params: ControllerParams) -> list[tuple[str, bytes]]:
    """(mode, joint command bytes) of every tick of every scenario, for ``params.kind``."""
    out = []
    for seq in states():
        c = make_controller(params, MODEL.limits)
        out.extend(
            (str(o.mode), np.asarray(o.dq_radps, dtype=float).tobytes()) for o in map(c.step, seq)
        )
    return out


def leaf_keys(model: type[BaseModel] = ControllerParams, prefix: str = "") -> list[str]:
    """Every dotted key below ``[controller]`` (``kind`` aside)."""
    keys = []
    for name, field in model.model_fields.items():
        ann = field.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            keys.extend(leaf_keys(ann, f"{prefix}{name}."))
        elif name != "kind":
            keys.append(prefix + name)
    return keys


def perturbations(base: ControllerParams, key: str) -> list[ControllerParams]:
    """Up to two valid changes of ``key`` in ``base``: a bool flipped, each other choice
    of a literal, a number x1.5 and x0.6 (x3, x0.3 when those break a constraint)."""
    data = base.model_dump()
    *tables, leaf = key.split(".")
    owner = data
    for t in tables:
        owner = owner[t]
    value = owner[leaf]
    model: type[BaseModel] = ControllerParams
    for t in tables:
        model = model.model_fields[t].annotation  # type: ignore[assignment]
    ann = model.model_fields[leaf].annotation
    if isinstance(value, bool):
        candidates: list[object] = [not value]
    elif typing.get_origin(ann) is typing.Literal:
        candidates = [a for a in typing.get_args(ann) if a != value]
    elif value:
        candidates = [value * f for f in (1.5, 0.6, 3.0, 0.3)]
    else:
        candidates = [0.05, 0.5]
    out = []
    for c in candidates:
        owner[leaf] = c
        try:
            out.append(ControllerParams.model_validate(data))
        except ValueError:
            continue
        if len(out) == 2:
            break
    owner[leaf] = value
    return out


def perturb_all(base: ControllerParams, keys: list[str], which: int) -> ControllerParams:
    """``base`` with every key of ``keys`` changed at once, each by its ``which``-th
    perturbation (a key whose change breaks a constraint with the others stays)."""
    params = base
    for key in keys:
        options = perturbations(params, key)
        if options:
            params = options[min(which, len(options) - 1)]
    return params
