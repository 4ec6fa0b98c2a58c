"""Parameters of ``cbf``, the control-barrier-function safety filter (docs/controllers.md)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field


class CbfParams(BaseModel):
    """Velocity-damper barrier per control point (NEO, Haviland & Corke 2021, facts.md):
    n_i^T J_i qdot <= gamma (rho_i - d_s) + n_i^T v_O,i for rho_i < d_i."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    gamma_per_s: float = Field(2.0, gt=0.0, le=100.0, description="barrier rate gamma, 1/s")
    safety_m: float = Field(
        0.02, ge=0.0, le=0.5, description="d_s: the surface distance kept, m (NEO: 0.05)"
    )
    influence_m: float = Field(
        0.3, gt=0.0, le=2.0, description="d_i: points farther than this add no row, m (NEO)"
    )
    metric_damping: float = Field(
        1e-3, gt=0.0, le=1.0, description="mu in the cost metric J^T J + mu I"
    )
