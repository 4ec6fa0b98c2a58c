"""ISO/TS 15066 Annex A body-region limits, the energy a transient contact transfers, and
the speeds and times that label and judge a contact (docs/safety.md gives every source,
secondary ones marked).

A transient contact between the robot (effective mass m_R at the contact point along the
normal) and a free human body region (effective mass m_H) transfers the kinetic energy

    E = 0.5 mu v_rel^2,   mu = (1/m_H + 1/m_R)^-1,

with v_rel the closing speed along the contact normal. The region tolerates E up to
E_max = F_max^2 / (2 k), its transient force limit F_max and effective spring constant k
(ISO/TS 15066 Annex A), equivalently v_rel up to F_max / sqrt(mu k). Pure: numbers in,
numbers out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: A robot point moving toward the person slower than this (m/s, along the contact normal)
#: counts as standing: the ``robot_moving`` label's threshold (the project's own choice,
#: 1 cm/s; the comparison reports the rates at ``MOVING_THRESHOLDS_MPS`` as well).
MOVING_SPEED_MPS = 0.01
#: The thresholds at which the comparison reports the robot-moving contact rate (m/s).
MOVING_THRESHOLDS_MPS = (0.005, 0.01, 0.02, 0.05, 0.1)
#: A contact that closes slower than this (m/s) with a standing robot is ``guiding``: ISO
#: 10218-1's reduced speed for manual modes (250 mm/s), a bound on the robot's speed, used
#: here as a bound on the closing speed of a deliberate touch.
GUIDING_SPEED_MPS = 0.25
#: A contact longer than this (s) is judged as quasi-static (against the quasi-static
#: force limit), as is one that clamps; ISO/TS 15066 calls contacts up to 0.5 s transient.
QUASI_STATIC_AFTER_S = 0.5
#: Another body clamps the human against the robot when its push on the human and the
#: robot's make more than 120 degrees (the cosine of the angle between them below this).
CLAMP_COSINE = -0.5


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
#: Regions where a moving robot may not touch at all (the conservative reading of
#: ISO/TS 15066 for the face and skull, docs/safety.md).
NO_CONTACT_REGIONS = frozenset({"head"})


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
