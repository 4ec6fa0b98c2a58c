"""Power and force limiting (ISO/TS 15066 Annex A): body-region limits, the energy a
transient contact transfers, and the classification of contact events.

A transient contact between the robot (effective mass m_R at the contact point along the
normal) and a free human body region (effective mass m_H) transfers the kinetic energy

    E = 0.5 mu v_rel^2,   mu = (1/m_H + 1/m_R)^-1,

with v_rel the closing speed along the contact normal. The region tolerates E up to
E_max = F_max^2 / (2 k), its transient force limit F_max and effective spring constant k
(ISO/TS 15066 Annex A), equivalently v_rel up to F_max / sqrt(mu k). The numbers and their
sources (secondary ones marked) are in docs/safety.md. Pure: numbers in, verdicts out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: A robot point slower than this (m/s) counts as standing (ISO/TS 15066 treats contact
#: with a stationary robot differently from a moving one).
MOVING_SPEED_MPS = 0.01


@dataclass(frozen=True, slots=True)
class RegionLimits:
    """One ISO/TS 15066 body region: effective mass (Table A.3), quasi-static force limit
    (Table A.2), transient factor, effective spring constant (Table A.3)."""

    region: str
    iso_name: str
    effective_mass_kg: float
    force_quasi_static_n: float
    transient_factor: float
    spring_npm: float

    @property
    def force_transient_n(self) -> float:
        return self.force_quasi_static_n * self.transient_factor

    @property
    def energy_limit_j(self) -> float:
        """E_max = F_transient^2 / (2 k)."""
        return self.force_transient_n**2 / (2.0 * self.spring_npm)

    def max_speed_mps(self, robot_mass_kg: float) -> float:
        """The closing speed that transfers exactly E_max: F / sqrt(mu k)."""
        mu = reduced_mass_kg(self.effective_mass_kg, robot_mass_kg)
        return self.force_transient_n / math.sqrt(mu * self.spring_npm)


#: The regions the simulated human's bodies stand for (docs/safety.md gives the sources;
#: the head uses the face, the most sensitive head area; the torso uses the chest).
REGION_LIMITS: dict[str, RegionLimits] = {
    r.region: r
    for r in (
        RegionLimits("hand", "hands and fingers", 0.6, 140.0, 2.0, 75_000.0),
        RegionLimits("forearm", "lower arms and wrist joints", 2.0, 160.0, 2.0, 40_000.0),
        RegionLimits("upper_arm", "upper arms and elbow joints", 3.0, 150.0, 2.0, 30_000.0),
        RegionLimits("head", "face", 4.4, 65.0, 2.0, 75_000.0),
        RegionLimits("torso", "chest", 40.0, 140.0, 2.0, 25_000.0),
    )
}


def region_limits(region: str) -> RegionLimits:
    """The limits of ``region``; KeyError names the known regions."""
    try:
        return REGION_LIMITS[region]
    except KeyError:
        raise KeyError(
            f"body region {region!r} has no ISO/TS 15066 limits; known: {', '.join(REGION_LIMITS)}"
        ) from None


def reduced_mass_kg(human_kg: float, robot_kg: float) -> float:
    """mu = (1/m_H + 1/m_R)^-1; an infinite robot mass gives m_H."""
    if math.isinf(robot_kg):
        return human_kg
    return 1.0 / (1.0 / human_kg + 1.0 / robot_kg)


def transferred_energy_j(human_kg: float, robot_kg: float, closing_speed_mps: float) -> float:
    """E = 0.5 mu v_rel^2 for a closing speed v_rel (m/s); 0 when separating."""
    v = max(0.0, closing_speed_mps)
    return 0.5 * reduced_mass_kg(human_kg, robot_kg) * v * v


@dataclass(frozen=True, slots=True)
class ContactEvent:
    """One run of consecutive contact steps between a robot body and a human region.

    ``robot_speed_mps`` is the robot contact point's speed at the first step (before the
    contact's impulse), ``closing_speed_mps``, ``robot_mass_kg`` and ``energy_j`` are
    taken at the step of largest transferred energy. ``guiding``: it began in free drive.
    """

    start_s: float
    end_s: float
    robot_body: str
    region: str
    guiding: bool
    robot_speed_mps: float
    closing_speed_mps: float
    robot_mass_kg: float
    human_mass_kg: float
    energy_j: float
    energy_limit_j: float

    @property
    def moving(self) -> bool:
        """The robot was moving into it: its point faster than 0.01 m/s, not in free drive."""
        return not self.guiding and self.robot_speed_mps > MOVING_SPEED_MPS

    @property
    def collision(self) -> bool:
        return not self.guiding

    @property
    def pfl_exceeded(self) -> bool:
        """A robot-moving collision whose energy is over its region's transient limit (a
        person running into a standing robot is outside PFL, which limits what the robot's
        motion does)."""
        return self.moving and self.energy_j > self.energy_limit_j

    def as_row(self) -> dict[str, object]:
        return {
            "start_s": self.start_s,
            "end_s": self.end_s,
            "robot_body": self.robot_body,
            "region": self.region,
            "guiding": self.guiding,
            "moving": self.moving,
            "robot_speed_mps": self.robot_speed_mps,
            "closing_speed_mps": self.closing_speed_mps,
            "robot_mass_kg": self.robot_mass_kg,
            "human_mass_kg": self.human_mass_kg,
            "energy_j": self.energy_j,
            "energy_limit_j": self.energy_limit_j,
            "pfl_exceeded": self.pfl_exceeded,
        }


#: The columns of a run's ``contacts.csv`` (one row per event), in ``as_row`` order.
CONTACT_COLUMNS = [
    *("start_s", "end_s", "robot_body", "region", "guiding", "moving", "robot_speed_mps"),
    *("closing_speed_mps", "robot_mass_kg", "human_mass_kg", "energy_j", "energy_limit_j"),
    "pfl_exceeded",
]


def contact_event(
    start_s: float,
    end_s: float,
    robot_body: str,
    region: str,
    guiding: bool,
    robot_speed_mps: float,
    closing_speed_mps: float,
    robot_mass_kg: float,
) -> ContactEvent:
    """Classify one event from the measured numbers (the region's limits looked up)."""
    lim = region_limits(region)
    energy = transferred_energy_j(lim.effective_mass_kg, robot_mass_kg, closing_speed_mps)
    return ContactEvent(
        start_s,
        end_s,
        robot_body,
        region,
        guiding,
        robot_speed_mps,
        max(0.0, closing_speed_mps),
        robot_mass_kg,
        lim.effective_mass_kg,
        energy,
        lim.energy_limit_j,
    )
