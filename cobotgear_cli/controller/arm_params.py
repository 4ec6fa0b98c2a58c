"""Parameters of ``cobotgear-arm`` (docs/controllers.md, "Whole-arm law")."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

Combine = Literal["weighted", "null_space"]


class ArmParams(BaseModel):
    """The whole-arm repulsion: at each control point i with surface distance rho_i (m) to
    its nearest human point, inside d_AT, the radial retreat speed (m/s)

        u_i = min(u_max, k_arm (1 / rho_i^2 - 1 / d_AT^2))

    (the paper's eq. 4 shape, shifted to vanish at d_AT) with the row weight
    w_i = w_max (1 - rho_i / d_AT)^2.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    combine: Combine = Field(
        "weighted",
        description="how the point rows join the TCP task: weighted damped least squares, "
        "or the null space of the TCP position task",
    )
    k_arm_m3ps: float = Field(
        5e-4, gt=0.0, le=1.0, description="k_arm: radial gain, m^3/s (0.2 m/s at 5 cm)"
    )
    max_retreat_mps: float = Field(0.4, gt=0.0, le=2.0, description="u_max, m/s")
    weight_max: float = Field(
        20.0, gt=0.0, le=1e4, description="w_max: row weight at contact (TCP rows weigh 1)"
    )
    orientation_weight: float = Field(
        0.1,
        gt=0.0,
        le=1.0,
        description="weight of the orientation-hold rows (they yield before the position)",
    )
    match_approach: bool = Field(
        True,
        description="add the tracked body's measured approach speed to u_i (Flacco et al. "
        "2012 use the obstacle velocity the same way)",
    )
    hand_radius_m: float = Field(
        0.04, ge=0.0, le=0.3, description="radius of the hand sphere when only the hand is known"
    )
