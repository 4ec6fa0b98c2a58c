"""The ISO/TS 15066 protective separation distance with measured speeds (the evaluation's
``ssm_violation_s``; docs/controllers.md).

    S_p = v_h (T_r + T_s) + v_r T_r + v_r T_s / 2 + C + Z_d + Z_r

with v_h the human's measured speed toward the robot and v_r the robot's speed (m/s), and
T_r, T_s, C, Z_d, Z_r from ``controller.ssm``. Unlike the ``ssm`` controller's ISO 13855
constant, v_h here is what the human really does.
"""

from __future__ import annotations

from cobotgear_cli.controller.params import SsmParams


def protective_distance_m(human_speed_mps: float, robot_speed_mps: float, p: SsmParams) -> float:
    """S_p (m) for the directed human speed and the robot speed (m/s, negatives as 0)."""
    v_h = max(0.0, human_speed_mps)
    v_r = max(0.0, robot_speed_mps)
    t_r, t_s = p.reaction_time_s, p.stopping_time_s
    return (
        v_h * (t_r + t_s)
        + v_r * t_r
        + v_r * t_s / 2.0
        + p.intrusion_m
        + p.human_uncertainty_m
        + p.robot_uncertainty_m
    )
