"""Robot-human contacts as the standards see them, from PyBullet (docs/safety.md).

``ContactMonitor.step`` runs after every physics step in which contacts are checked: it
asks PyBullet for the contact points between the robot and each human body
(``HumanBodies.regions``: body id -> ISO/TS 15066 region), and keeps one open event per
(robot link, human body) pair while they touch. At each contact step it takes the deepest
point of the pair and evaluates, with the robot state of the step before (the state going
into the impact: after a step the contact impulse has already stopped the link):

- the robot point's velocity from the joint speeds the motors were driving toward (the
  robot's own motion: the simulated human is kinematic, infinitely massive, and a deep
  penetration can throw the measured joint speeds to many m/s at the link, energy the
  robot does not bring) and its effective mass along the normal (pinocchio,
  ``robot/effective_mass.py``);
- the human point's velocity (the body's pose now and one step earlier, finite difference);
- the closing speed along the normal and the transferred energy (``safety/pfl.py``).

``ssm_sample`` runs at every trace sample: the time during which a moving robot (TCP faster
than 0.01 m/s, not in free drive) is closer to a human body than the protective distance
S_p computed with the human's real speed toward the TCP (``safety/separation.py``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cobotgear_cli.config import ExperimentConfig
from cobotgear_cli.robot.effective_mass import EffectiveMass
from cobotgear_cli.robot.model import UR10Model
from cobotgear_cli.safety.pfl import (
    MOVING_SPEED_MPS,
    ContactEvent,
    contact_event,
    region_limits,
    transferred_energy_j,
)
from cobotgear_cli.safety.separation import protective_distance_m
from cobotgear_cli.sim.bullet import pb
from cobotgear_cli.sim.proximity import CLEARANCE_CAP_M
from cobotgear_cli.sim.world import World

Pose = tuple[np.ndarray, np.ndarray]  # position (world, m), rotation matrix


@dataclass(slots=True)
class _Observation:
    """The state after one checked physics step."""

    step: int
    q: np.ndarray
    dq: np.ndarray  # the motors' joint-speed target, rad/s
    poses: dict[int, tuple]  # body -> its getBasePositionAndOrientation answer


@dataclass(slots=True)
class _Open:
    """A running event of one (robot link, human body) pair."""

    start_s: float
    last_s: float
    robot_body: str
    region: str
    guiding: bool
    robot_speed_mps: float
    best: tuple[float, float, float] = field(default=(-1.0, 0.0, float("inf")))
    # (energy J, closing speed m/s, robot effective mass kg) at the largest energy


def _pose(raw: tuple) -> Pose:
    """(position, rotation matrix) of a ``getBasePositionAndOrientation`` answer."""
    pos, quat = raw
    rot = np.array(pb.getMatrixFromQuaternion(quat)).reshape(3, 3)
    return np.array(pos), rot


def _minimal_rotation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The rotation by the smallest angle that takes unit vector ``a`` to ``b`` (Rodrigues;
    the identity for a half turn, which no body makes in one physics step)."""
    k = np.cross(a, b)
    c = float(a @ b)
    if c <= -1.0 + 1e-12:
        return np.eye(3)
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + kx + kx @ kx / (1.0 + c)


def surface_point_velocity(p: np.ndarray, now: Pose, pre: Pose, dt_s: float) -> np.ndarray:
    """Velocity (m/s) of the surface point at ``p`` of a human body (a sphere, or a capsule
    along its pose's z column) from its pose ``now`` and ``dt_s`` earlier: the point at the
    same axial coordinate and radial offset, carried by the axis' translation and swing.

    The bodies are symmetric about their axis, so a turn about it moves no surface: it is
    left out. A capsule's orientation is built from +z (``sim/body.py``), and near -z (a
    torso from chest to pelvis) a tilt of a degree turns it about its axis by a large
    angle; the material point of the pose would then move 0.3 m in a step (a closing speed
    of 54 m/s at a torso contact that moved at 1 m/s)."""
    (x1, r1), (x0, r0) = now, pre
    a1, a0 = r1[:, 2], r0[:, 2]
    d = p - x1
    s = float(d @ a1)
    p0 = x0 + s * a0 + _minimal_rotation(a1, a0) @ (d - s * a1)
    return (p - p0) / dt_s


class ContactMonitor:
    """Contact events and SSM violation time of one episode."""

    def __init__(self, world: World, model: UR10Model, cfg: ExperimentConfig):
        self.world = world
        self.dt = 1.0 / cfg.sim.physics_hz
        self.period_s = cfg.sim.steps_per_trace * self.dt  # between two ssm samples
        self.ssm = cfg.controller.ssm
        self.mass = EffectiveMass(model)
        self.origin = world.base_to_world(np.zeros(3))  # pinocchio world = PyBullet's - this
        self.events: list[ContactEvent] = []
        self.ssm_violation_s = 0.0
        self._open: dict[tuple[int, int], _Open] = {}
        self._prev: _Observation | None = None
        self._ssm_prev: tuple[float, dict[int, np.ndarray]] | None = None
        self._episode_guiding = False
        self._names = world.robot_link_names()

    # -- contact events ------------------------------------------------------------------
    def step(self, t_s: float, step: int, free_drive: bool) -> bool:
        """After physics step ``step`` (ending at ``t_s``): update the events; True when any
        robot body touches any human body."""
        w, c = self.world, self.world.client
        regions = w.human.regions
        pairs: dict[tuple[int, int], tuple] = {}
        for body in regions:
            for pt in pb.getContactPoints(w.robot, body, physicsClientId=c):
                key = (pt[3], body)
                if key not in pairs or pt[8] < pairs[key][8]:
                    pairs[key] = pt
        gap = self._prev is None or self._prev.step != step - 1
        if gap:  # checking restarted: what was open has ended
            self._close_all()
        if pairs and not self._open:  # a contact episode begins (the loop's collision count)
            self._episode_guiding = free_drive
        q, _ = w.joint_state()
        raw = {b: pb.getBasePositionAndOrientation(b, physicsClientId=c) for b in regions}
        now = _Observation(step, q, w.motor_velocity(), raw)  # poses made when a pair needs them
        pre = now if gap or self._prev is None else self._prev
        for key, pt in pairs.items():
            self._update(key, pt, t_s, free_drive, pre, now, regions[key[1]])
        for key in [k for k in self._open if k not in pairs]:
            self._close(key)
        self._prev = now
        return bool(pairs)

    def _update(
        self,
        key: tuple[int, int],
        pt: tuple,
        t_s: float,
        free_drive: bool,
        pre: _Observation,
        now: _Observation,
        region: str,
    ) -> None:
        link, body = key
        p_robot = np.array(pt[5])
        p_human = np.array(pt[6])
        n = -np.array(pt[7])  # PyBullet's normal on B (human) points to A (robot)
        name = self._names.get(link, str(link))
        dyn = self.mass.at_point(pre.q, pre.dq, name, p_robot - self.origin, n)
        v_h = self._human_point_velocity(body, p_human, pre, now)
        closing = float((dyn.velocity_mps - v_h) @ n)
        ev = self._open.get(key)
        if ev is None:
            shown = "tool" if link == self.world.tool_link else name
            speed = float(np.linalg.norm(dyn.velocity_mps))
            # guiding: it began in free drive, or within a contact episode that did (so
            # that every robot-moving contact lies in an episode counted as a collision)
            guiding = free_drive or self._episode_guiding
            ev = _Open(t_s, t_s, shown, region, guiding, speed)
            self._open[key] = ev
        ev.last_s = t_s
        energy = transferred_energy_j(
            region_limits(region).effective_mass_kg, dyn.effective_mass_kg, closing
        )
        if energy > ev.best[0]:
            ev.best = (energy, closing, dyn.effective_mass_kg)

    def _human_point_velocity(
        self, body: int, p: np.ndarray, pre: _Observation, now: _Observation
    ) -> np.ndarray:
        """Velocity of the body's surface point at ``p`` (m/s, world), by the body's pose
        now and one step earlier (zero without an earlier pose)."""
        if pre is now or body not in pre.poses:
            return np.zeros(3)
        return surface_point_velocity(p, _pose(now.poses[body]), _pose(pre.poses[body]), self.dt)

    def _close(self, key: tuple[int, int]) -> None:
        ev = self._open.pop(key)
        _, closing, m_r = ev.best
        self.events.append(
            contact_event(
                round(ev.start_s, 9),
                round(ev.last_s, 9),
                ev.robot_body,
                ev.region,
                ev.guiding,
                ev.robot_speed_mps,
                closing,
                m_r,
            )
        )

    def _close_all(self) -> None:
        for key in list(self._open):
            self._close(key)

    def finish(self) -> tuple[ContactEvent, ...]:
        """Close the running events; all events in the order they ended (then began)."""
        self._close_all()
        return tuple(sorted(self.events, key=lambda e: (e.start_s, e.robot_body, e.region)))

    # -- speed and separation --------------------------------------------------------------
    def ssm_sample(
        self,
        t_s: float,
        tcp_in_base: np.ndarray,
        tcp_velocity_in_base: np.ndarray,
        free_drive: bool,
        clearance_m: float,
    ) -> None:
        """One trace sample: add a trace period to the violation time when a moving robot is
        within S_p of a human body. ``clearance_m`` is this sample's robot-human clearance
        (``World.clearance_m``, capped at ``CLEARANCE_CAP_M``): below the cap it is the
        separation itself, and only a larger S_p needs a farther query."""
        w, c = self.world, self.world.client
        tcp = w.base_to_world(tcp_in_base)
        v_r = float(np.linalg.norm(tcp_velocity_in_base))
        where = {
            b: np.array(pb.getBasePositionAndOrientation(b, physicsClientId=c)[0])
            for b in w.human.regions
        }
        prev = self._ssm_prev
        self._ssm_prev = (t_s, where)
        if free_drive or v_r <= MOVING_SPEED_MPS:
            return
        v_h = 0.0
        if prev is not None and t_s > prev[0]:
            for b, x in where.items():
                if b in prev[1]:
                    u = tcp - x
                    norm = float(np.linalg.norm(u))
                    if norm > 1e-9:
                        v = (x - prev[1][b]) / (t_s - prev[0])
                        v_h = max(v_h, float(v @ u) / norm)
        s_p = protective_distance_m(v_h, v_r, self.ssm)
        if clearance_m < CLEARANCE_CAP_M or s_p <= CLEARANCE_CAP_M:
            if clearance_m < s_p:
                self.ssm_violation_s += self.period_s
            return
        for b in where:
            pts = pb.getClosestPoints(w.robot, b, s_p, physicsClientId=c)
            if any(pt[8] < s_p for pt in pts):
                self.ssm_violation_s += self.period_s
                return
