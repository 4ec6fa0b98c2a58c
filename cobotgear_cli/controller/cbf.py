"""``cbf``: a control-barrier-function safety filter on the position controller.

Not in the paper: the modern reference of the comparison. Per tick, with qdot_nom the joint
command of the position controller's nominal velocity v_PC (eqs. 1-3, orientation hold,
the shared slowing), and per control point i (``robot/model.py``, or the TCP alone) and its
nearest human body (tracked points and segments, or the gated hand): n_i the unit vector
from the point to the body, rho_i the surface distance (m) and v_O,i the body's velocity
estimated from its samples (``controller/human_speeds.py``; a segment takes the end that
approaches faster). The barrier h_i = rho_i - d_s has dh_i/dt = n_i^T (v_O,i - J_i qdot);
asking dh_i/dt >= -gamma h_i gives one linear row per point within d_i:

    n_i^T J_i qdot <= gamma (rho_i - d_s) + n_i^T v_O,i,

and the filter solves the QP (Goldfarb-Idnani, ``quadprog``)

    min (qdot - qdot_nom)^T (J^T J + mu I) (qdot - qdot_nom)
    s.t. the rows above and |qdot_j| <= qdot_max,j,

so qdot changes the TCP twist as little as the barriers allow. An infeasible QP (a body
closing faster than the robot can retreat) commands zero. Mode ``avoid_type2`` marks ticks
where the filter changed the command.
"""

from __future__ import annotations

import numpy as np
import quadprog

from cobotgear_cli.controller.arm_law import contact_normals, human_bodies
from cobotgear_cli.controller.joint_mapping import limit_margin_scale
from cobotgear_cli.controller.modes import Mode
from cobotgear_cli.controller.output import ControlOutput
from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.controller.state import ControlState
from cobotgear_cli.controller.tracked_nominal import TrackedNominalController, robot_points
from cobotgear_cli.controller.vec3 import ZERO, Vec3, norm, sub


def barrier_rows(
    points, bodies, speeds: dict[str, Vec3], params: ControllerParams, n_joints: int
) -> tuple[np.ndarray, np.ndarray]:
    """(A, b) with one row A_i qdot <= b_i (A is k x ``n_joints``) per control point within
    d_i of its nearest body."""
    c = params.cbf
    rows, bounds = [], []
    for _cp, hit, n in contact_normals(points, bodies, c.influence_m):
        ends = hit.body.ends or (hit.body.name,)
        approach = min(float(n @ np.asarray(speeds.get(e, ZERO))) for e in ends)
        rows.append(n @ hit.jacobian)
        bounds.append(c.gamma_per_s * (hit.surface_m - c.safety_m) + approach)
    if not rows:
        return np.zeros((0, n_joints)), np.zeros(0)
    return np.array(rows), np.array(bounds)


def filter_qp(
    dq_nom: np.ndarray, jac: np.ndarray, a: np.ndarray, b: np.ndarray, limits: np.ndarray, mu: float
) -> np.ndarray | None:
    """argmin (x - x_nom)^T (J^T J + mu I) (x - x_nom) s.t. A x <= b, |x| <= limits; None
    when infeasible."""
    eye = np.eye(len(dq_nom))
    g = jac.T @ jac + mu * eye
    c_mat = np.vstack([-a, -eye, eye]).T  # quadprog: C^T x >= c_vec
    c_vec = np.concatenate([-b, -limits, -limits])
    try:
        return quadprog.solve_qp(g, g @ dq_nom, c_mat, c_vec)[0]
    except ValueError:  # "constraints are inconsistent, no solution"
        return None


class CbfController(TrackedNominalController):
    """The position controller's command, filtered by velocity-damper barriers."""

    def step(self, state: ControlState) -> ControlOutput:
        p = self.params
        t = state.t_s
        nom = self.nominal(state)
        if nom is None:
            return self.protective_stop(t)
        hand, tcp, q_list, speeds, cmd = nom.hand, nom.tcp, nom.q_list, nom.speeds, nom.cmd
        robot = state.robot
        points = robot_points(robot)
        bodies = human_bodies(state, hand, p.ssm_separation_offset_m)
        a, b = barrier_rows(points, bodies, speeds, p, self.n_joints)
        dq = cmd.dq_radps
        mode = Mode.POSITION
        if len(b) and np.all(np.isfinite(a)) and np.all(np.isfinite(b)):
            if np.any(a @ dq > b):  # the nominal command breaks a barrier: filter it
                lim = self.limits.speed_radps
                solved = filter_qp(dq, robot.jacobian_in_base, a, b, lim, p.cbf.metric_damping)
                dq = (
                    np.zeros(self.n_joints)
                    if solved is None or not np.all(np.isfinite(solved))
                    else solved
                )
                s = limit_margin_scale(
                    q_list,
                    dq.tolist(),
                    self.limits.lower_rad,
                    self.limits.upper_rad,
                    p.joint_limit_margin_rad,
                )
                dq = np.clip(dq * s, -lim, lim)
                mode = Mode.AVOID_TYPE2
        elif len(b):
            dq = np.zeros(self.n_joints)
        self.record_command(dq, t)
        v_out = tuple((robot.jacobian_in_base[:3] @ dq).tolist())
        return ControlOutput(
            dq, mode, v_out, norm(sub(hand, tcp)), float("nan"), 0.0, cmd.scale, cmd.damping
        )
