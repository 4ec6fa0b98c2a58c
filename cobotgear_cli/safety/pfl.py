"""Power and force limiting (ISO/TS 15066 Annex A) on every contact event: the event
record, its label from the motion at first touch, and its verdicts.

The label (docs/safety.md), decided in this order from the speeds at the first touching
step (the state going into the contact):

- ``robot_moving``: the robot's contact point moves toward the person (along the contact
  normal) faster than ``MOVING_SPEED_MPS``, whatever the person does;
- ``human_into_still_robot``: otherwise, when the closing speed exceeds
  ``GUIDING_SPEED_MPS``;
- ``guiding``: otherwise (a slow, deliberate touch). The controller's mode (free drive)
  stays a column and decides nothing.

The verdicts, on every contact whatever its label: a robot-moving contact with the head
(face) is a violation; a contact longer than ``QUASI_STATIC_AFTER_S`` or one that clamps
is judged against the region's quasi-static force limit with PyBullet's normal force; the
transferred energy is judged against E_max under the URDF's effective mass
(``pfl_exceeded_urdf``) and under ISO/TS 15066 Annex A's simplified robot mass
(``pfl_exceeded_annex_a``); ``pfl_exceeded`` is the conservative one (either);
``pfl_exceeded_robot_share`` judges only the energy the robot's own motion brings,
0.5 mu v_robot_n^2 (under the larger of the two masses), so that a person punching a
still robot is not the robot's violation. Pure: numbers in, verdicts out.
"""

from __future__ import annotations

from dataclasses import dataclass

from cobotgear_cli.safety.limits import (
    GUIDING_SPEED_MPS,
    MOVING_SPEED_MPS,
    NO_CONTACT_REGIONS,
    QUASI_STATIC_AFTER_S,
    region_limits,
    transferred_energy_j,
)

ROBOT_MOVING = "robot_moving"
HUMAN_INTO_STILL_ROBOT = "human_into_still_robot"
GUIDING = "guiding"
#: The labels, in the order they are decided.
LABELS = (ROBOT_MOVING, HUMAN_INTO_STILL_ROBOT, GUIDING)


def contact_label(
    robot_speed_normal_mps: float,
    closing_speed_mps: float,
    moving_mps: float = MOVING_SPEED_MPS,
    guiding_mps: float = GUIDING_SPEED_MPS,
) -> str:
    """The label of a contact from the speeds at its first touch (m/s, along the normal
    from the robot to the person): ``robot_moving``, ``human_into_still_robot`` or
    ``guiding``, in that order."""
    if robot_speed_normal_mps > moving_mps:
        return ROBOT_MOVING
    if closing_speed_mps > guiding_mps:
        return HUMAN_INTO_STILL_ROBOT
    return GUIDING


@dataclass(frozen=True, slots=True)
class ContactEvent:
    """One run of consecutive contact steps between a robot body and a human region.

    At the first touching step: the robot point's speed (``robot_speed_mps``) and its
    speed toward the person along the normal (``robot_speed_normal_mps``), the person's
    speed toward the robot along it (``human_speed_normal_mps``) and the closing speed
    (their sum). Over the event: the largest closing speed, the energies (the largest over
    its steps; ``robot_mass_urdf_kg`` is the URDF effective mass at the step of the largest
    URDF energy), the peak normal force (PyBullet, summed over the pair's points) and
    whether another body clamped the region against the robot. ``free_drive``: the
    controller was in free drive at the first touch (the mode; it decides nothing)."""

    start_s: float
    end_s: float
    duration_s: float
    robot_body: str
    region: str
    free_drive: bool
    robot_speed_mps: float
    robot_speed_normal_mps: float
    human_speed_normal_mps: float
    closing_speed_mps: float
    max_closing_speed_mps: float
    robot_mass_urdf_kg: float
    robot_mass_annex_a_kg: float
    energy_urdf_j: float
    energy_annex_a_j: float
    energy_robot_urdf_j: float
    energy_robot_annex_a_j: float
    peak_force_n: float
    clamped: bool

    @property
    def label(self) -> str:
        return contact_label(self.robot_speed_normal_mps, self.closing_speed_mps)

    @property
    def moving(self) -> bool:
        """The robot's point moved toward the person faster than ``MOVING_SPEED_MPS``."""
        return self.label == ROBOT_MOVING

    @property
    def collision(self) -> bool:
        """Not a slow, deliberate touch (``robot_moving`` or ``human_into_still_robot``)."""
        return self.label != GUIDING

    @property
    def human_mass_kg(self) -> float:
        return region_limits(self.region).effective_mass_kg

    @property
    def energy_limit_j(self) -> float:
        return region_limits(self.region).energy_limit_j

    @property
    def energy_robot_j(self) -> float:
        """The robot's own share under the larger of the two masses (the conservative)."""
        return max(self.energy_robot_urdf_j, self.energy_robot_annex_a_j)

    @property
    def head_violation(self) -> bool:
        """A robot-moving contact with the head (face): no transient contact allowed."""
        return self.moving and self.region in NO_CONTACT_REGIONS

    @property
    def quasi_static(self) -> bool:
        """Judged against the quasi-static force limit: longer than 0.5 s, or clamped."""
        return self.clamped or self.duration_s > QUASI_STATIC_AFTER_S

    @property
    def force_exceeded(self) -> bool:
        """A quasi-static contact whose peak normal force exceeds the region's limit."""
        lim = region_limits(self.region).force_quasi_static_n
        return self.quasi_static and self.peak_force_n > lim

    def _exceeded(self, energy_j: float) -> bool:
        return self.head_violation or self.force_exceeded or energy_j > self.energy_limit_j

    @property
    def pfl_exceeded_urdf(self) -> bool:
        return self._exceeded(self.energy_urdf_j)

    @property
    def pfl_exceeded_annex_a(self) -> bool:
        return self._exceeded(self.energy_annex_a_j)

    @property
    def pfl_exceeded(self) -> bool:
        """The conservative verdict: exceeded under either mass."""
        return self.pfl_exceeded_urdf or self.pfl_exceeded_annex_a

    @property
    def pfl_exceeded_robot_share(self) -> bool:
        """As ``pfl_exceeded`` with only the energy the robot's own motion brings."""
        return self._exceeded(self.energy_robot_j)

    def as_row(self) -> dict[str, object]:
        lim = region_limits(self.region)
        return {
            "start_s": self.start_s,
            "end_s": self.end_s,
            "duration_s": self.duration_s,
            "robot_body": self.robot_body,
            "region": self.region,
            "free_drive": self.free_drive,
            "label": self.label,
            "robot_speed_mps": self.robot_speed_mps,
            "robot_speed_normal_mps": self.robot_speed_normal_mps,
            "human_speed_normal_mps": self.human_speed_normal_mps,
            "closing_speed_mps": self.closing_speed_mps,
            "max_closing_speed_mps": self.max_closing_speed_mps,
            "robot_mass_urdf_kg": self.robot_mass_urdf_kg,
            "robot_mass_annex_a_kg": self.robot_mass_annex_a_kg,
            "human_mass_kg": lim.effective_mass_kg,
            "energy_urdf_j": self.energy_urdf_j,
            "energy_annex_a_j": self.energy_annex_a_j,
            "energy_robot_urdf_j": self.energy_robot_urdf_j,
            "energy_robot_annex_a_j": self.energy_robot_annex_a_j,
            "energy_limit_j": lim.energy_limit_j,
            "force_quasi_static_n": lim.force_quasi_static_n,
            "force_transient_n": lim.force_transient_n,
            "peak_force_n": self.peak_force_n,
            "clamped": self.clamped,
            "quasi_static": self.quasi_static,
            "head_violation": self.head_violation,
            "force_exceeded": self.force_exceeded,
            "pfl_exceeded_urdf": self.pfl_exceeded_urdf,
            "pfl_exceeded_annex_a": self.pfl_exceeded_annex_a,
            "pfl_exceeded_robot_share": self.pfl_exceeded_robot_share,
            "pfl_exceeded": self.pfl_exceeded,
        }


#: The columns of a run's ``contacts.csv`` (one row per event), in ``as_row`` order; an
#: evaluation's ``events.csv`` has ``episode`` and ``controller`` in front.
CONTACT_COLUMNS = [
    *("start_s", "end_s", "duration_s", "robot_body", "region", "free_drive", "label"),
    *("robot_speed_mps", "robot_speed_normal_mps", "human_speed_normal_mps"),
    *("closing_speed_mps", "max_closing_speed_mps"),
    *("robot_mass_urdf_kg", "robot_mass_annex_a_kg", "human_mass_kg"),
    *("energy_urdf_j", "energy_annex_a_j", "energy_robot_urdf_j", "energy_robot_annex_a_j"),
    *("energy_limit_j", "force_quasi_static_n", "force_transient_n", "peak_force_n"),
    *("clamped", "quasi_static", "head_violation", "force_exceeded"),
    *("pfl_exceeded_urdf", "pfl_exceeded_annex_a", "pfl_exceeded_robot_share", "pfl_exceeded"),
]


def contact_event(
    region: str,
    robot_speed_normal_mps: float,
    human_speed_normal_mps: float = 0.0,
    *,
    robot_mass_urdf_kg: float,
    robot_mass_annex_a_kg: float,
    duration_s: float = 0.01,
    peak_force_n: float = 0.0,
    clamped: bool = False,
    free_drive: bool = False,
    robot_body: str = "tool",
    start_s: float = 0.0,
) -> ContactEvent:
    """An event whose speeds stayed those of its first touch (m/s along the normal from
    the robot to the person; the robot point moving along the normal only): its energies
    follow from them and the two masses."""
    m_h = region_limits(region).effective_mass_kg
    closing = robot_speed_normal_mps + human_speed_normal_mps
    v_r = max(0.0, robot_speed_normal_mps)
    return ContactEvent(
        start_s=start_s,
        end_s=start_s + duration_s,
        duration_s=duration_s,
        robot_body=robot_body,
        region=region,
        free_drive=free_drive,
        robot_speed_mps=abs(robot_speed_normal_mps),
        robot_speed_normal_mps=robot_speed_normal_mps,
        human_speed_normal_mps=human_speed_normal_mps,
        closing_speed_mps=closing,
        max_closing_speed_mps=max(0.0, closing),
        robot_mass_urdf_kg=robot_mass_urdf_kg,
        robot_mass_annex_a_kg=robot_mass_annex_a_kg,
        energy_urdf_j=transferred_energy_j(m_h, robot_mass_urdf_kg, closing),
        energy_annex_a_j=transferred_energy_j(m_h, robot_mass_annex_a_kg, closing),
        energy_robot_urdf_j=transferred_energy_j(m_h, robot_mass_urdf_kg, v_r),
        energy_robot_annex_a_j=transferred_energy_j(m_h, robot_mass_annex_a_kg, v_r),
        peak_force_n=peak_force_n,
        clamped=clamped,
    )
