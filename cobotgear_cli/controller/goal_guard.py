"""An occupied goal is never touched (repair I26; ``controller.goal_guard``).

The goal is *occupied* when a robot body at the goal pose would come within
``goal_clearance_m`` of the hand surface: the surface gap of ``controller/surface.py``
with every body translated by x_G - x_TCP (exact for the rigid end, wrist 3 link and
tool, which translate with the TCP while the tool orientation is held). While the goal is
occupied and the robot's own gap to the hand is at most ``goal_standoff_m``, the robot
holds: the commanded TCP velocity is zero (mode ``goal_blocked``; the orientation hold and
the joint mapping of ``controller/base.py`` still apply). It resumes, under the paper's
law, the first tick the goal is free again or the hand is farther than the standoff.

Free drive keeps precedence (a hand within d_ACT is guided, not waited for), so the
standoff lies above d_ACT (checked here: a standoff at or below d_ACT is never held at
before free drive takes over).
"""

from __future__ import annotations

from dataclasses import dataclass

from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.controller.state import ControlState
from cobotgear_cli.controller.surface import surface_gap
from cobotgear_cli.controller.vec3 import Vec3, sub, v3


@dataclass(frozen=True, slots=True)
class GoalCheck:
    """One tick's verdict: the gaps (m) now and at the goal pose, and whether to hold."""

    gap_now_m: float
    gap_at_goal_m: float
    occupied: bool
    hold: bool


def check_goal(state: ControlState, hand: Vec3, gap_now_m: float, p: ControllerParams) -> GoalCheck:
    """Whether the robot holds this tick: the goal is occupied (the gap at the goal pose
    below ``goal_clearance_m``) and the present gap ``gap_now_m`` (m) is at most
    ``goal_standoff_m``. Never holds with ``goal_guard`` off."""
    shift = sub(v3(state.goal_in_base), v3(state.robot.tcp_in_base))
    at_goal = surface_gap(state, hand, shift)
    occupied = p.goal_guard and at_goal < p.goal_clearance_m
    hold = occupied and gap_now_m <= p.goal_standoff_m
    return GoalCheck(gap_now_m, at_goal, occupied, hold)
