"""``ssm``: ISO/TS 15066 speed and separation monitoring with the measured human speed.

ISO/TS 15066 (clause 5.5.4.2.3) lets v_h be the human's measured speed in the direction of
the robot when the person is tracked; ISO 13855's constant 1.6/2.0 m/s is for an untracked
person (that version stays as ``ssm-iso13855``, controller/ssm.py). The human point
velocities are estimated from the accepted samples (``controller/human_speeds.py``: finite
difference, smoothing ``velocity_smoothing``).

The joint command qdot of the position controller's nominal velocity v_PC is scaled by the
factor k of ``controller/ssm_guard.py``: every robot point slows continuously as its
separation shrinks, and the robot stops when any separation reaches S_p(0). The robot
points are the control points of ``cobotgear-arm`` (robot/model.py, with their link radii)
when the state carries them, else the TCP; the human bodies are the tracked points and
segments (``state.human_points``) or the gated hand, a sphere of radius
``ssm_separation_offset_m``.
"""

from __future__ import annotations

import numpy as np

from cobotgear_cli.controller.arm_law import human_bodies
from cobotgear_cli.controller.modes import Mode
from cobotgear_cli.controller.output import ControlOutput
from cobotgear_cli.controller.ssm_guard import ssm_factor
from cobotgear_cli.controller.state import ControlState
from cobotgear_cli.controller.tracked_nominal import TrackedNominalController, robot_points
from cobotgear_cli.controller.vec3 import Vec3, norm, scale, sub


class TrackedSsmController(TrackedNominalController):
    """SSM on the nominal path with the measured, directed human speed, over the whole arm
    when the state carries the control points (else the TCP alone)."""

    def step(self, state: ControlState) -> ControlOutput:
        t = state.t_s
        nom = self.nominal(state)
        if nom is None:
            return self.protective_stop(t)
        hand, tcp, speeds, v, cmd = nom.hand, nom.tcp, nom.speeds, nom.v, nom.cmd
        factor = self._scale(state, hand, speeds, cmd.dq_radps)
        dq = cmd.dq_radps * factor
        self.record_command(dq, t)
        mode = Mode.POSITION if factor >= 1.0 else Mode.SSM_SLOW
        return ControlOutput(
            dq,
            mode,
            scale(v, cmd.scale * factor),
            norm(sub(hand, tcp)),
            float("nan"),
            0.0,
            cmd.scale * factor,
            cmd.damping,
        )

    def _scale(
        self, state: ControlState, hand: Vec3, speeds: dict[str, Vec3], dq: np.ndarray
    ) -> float:
        """k = min over robot points i and human bodies b of min(1, v_allow(S_ib, v_h,ib) /
        |J_i qdot|): the nominal joint command slowed by one factor."""
        p = self.params
        bodies = human_bodies(state, hand, p.ssm_separation_offset_m)
        return ssm_factor(robot_points(state.robot), bodies, speeds, dq, p.ssm)
