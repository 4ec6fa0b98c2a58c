"""Blend of the position and avoidance velocities, paper eqs. (13) and (16).

Printed: v = v_PC (1 - e^{tau rho(x_R, r_O)}) + v_rep e^{tau rho(x_R, x_O)} with
tau = 20 cm^-1. As printed the weight exceeds 1 for every rho > 0, and "r_O" is
undefined; the tool reads both rho as the TCP-obstacle distance d_RO and uses a decaying
exponential (docs/interpretation.md). The reading is ``params.blend``:

- ``exp_rate``: w = exp(-tau rho), tau in 1/m;
- ``exp_rate_shifted``: w = exp(-tau (rho - d_ACT)), clipped to 1: weight 1 where free
  drive takes over, decaying outward;
- ``exp_length``: w = exp(-rho / lambda), "tau = 20 cm^-1" read as the decay length
  lambda = 20 cm (``blend_length_m``).

With ``blend_taper_m`` = b > 0 (default 0.05 m) the weight fades in linearly over
the outer band of the zone (b at most (d_AT - d_ACT) / 2):
w_c = w(rho) min(1, (d_AT - rho) / b), 0 at d_AT and the
printed w from d_AT - b inward. As printed (b = 0), w jumps from 0 (position control,
rho > d_AT) to w(d_AT) (0.38 for the default reading) as the robot enters the zone, and
the command jumps with it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.controller.vec3 import Vec3


def _raw_weight(rho_m: float, params: ControllerParams) -> float:
    rho = rho_m if rho_m > 0.0 else 0.0
    if params.blend == "exp_rate":
        return math.exp(-params.tau_per_m * rho)
    if params.blend == "exp_rate_shifted":
        return math.exp(-params.tau_per_m * max(rho - params.d_act, 0.0))
    return math.exp(-rho / params.blend_length_m)


def blend_weight(rho_m: float, params: ControllerParams) -> float:
    """The avoidance weight w in [0, 1]; non-increasing in rho; with a taper band
    (``blend_taper_m`` > 0) it is 0 at rho = d_AT."""
    w = _raw_weight(rho_m, params)
    band = params.blend_taper_m
    half = 0.5 * (params.d_at - params.d_act)
    if band > half:
        band = half
    if band > 0.0:
        room = params.d_at - rho_m
        if room < band:
            w *= room / band if room > 0.0 else 0.0
    return 1.0 if w > 1.0 else (w if w > 0.0 else 0.0)


def blend_velocity(v_pc: Sequence[float], v_rep: Sequence[float], weight: float) -> Vec3:
    """Eqs. (13) and (16): v = v_PC (1 - w) + v_rep w."""
    a = 1.0 - weight
    return (
        a * v_pc[0] + weight * v_rep[0],
        a * v_pc[1] + weight * v_rep[1],
        a * v_pc[2] + weight * v_rep[2],
    )
