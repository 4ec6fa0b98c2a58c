"""Link-capsule Jacobians of ``cobotgear-arm`` (robot/model.py) against finite
differences of the forward kinematics and against PyBullet's calculateJacobian."""

import numpy as np
import pybullet as pb

from cobotgear_cli.robot.model import ELBOW_UP_SEED_RAD, UR10Model
from cobotgear_cli.robot.urdf import share_dir, ur10_urdf

MODEL = UR10Model((0.0, 0.0, 0.1))
RNG = np.random.default_rng(7)
QS = [ELBOW_UP_SEED_RAD + RNG.uniform(-0.8, 0.8, 6) for _ in range(4)]
#: the URDF link each capsule rides on (its parent joint's child link)
LINK = {
    "upper_arm": "upper_arm_link",
    "elbow": "upper_arm_link",
    "forearm": "forearm_link",
    "wrist_1": "wrist_1_link",
    "wrist_2": "wrist_2_link",
    "wrist_3": "wrist_3_link",
    "tool": "tool0",
}


def points_on_links(q, s):
    """Position and Jacobian of the point a fraction s along every capsule."""
    out = {}
    for p in MODEL.point_jacobians(q):
        target = p.position_in_base + s * (p.end_position_in_base - p.position_in_base)
        out[p.name] = p.nearest(target)
    return out


def finite_difference(q, name, s, eps=1e-6):
    cols = []
    for j in range(6):
        dq = np.zeros(6)
        dq[j] = eps
        plus = points_on_links(q + dq, s)[name][0]
        minus = points_on_links(q - dq, s)[name][0]
        cols.append((plus - minus) / (2 * eps))
    return np.column_stack(cols)


def test_point_jacobians_match_finite_differences():
    names = set()
    for q in QS:
        for s in (0.0, 0.4, 1.0):  # both ends and a point between (interpolated)
            for name, (_, jac) in points_on_links(q, s).items():
                names.add(name)
                fd = finite_difference(q, name, s)
                assert jac.shape == (3, 6)
                assert np.allclose(jac, fd, atol=1e-7), (name, s)
                # negative control: the same check sees two swapped columns
                if np.linalg.norm(fd[:, 1] - fd[:, 2]) > 1e-3:
                    assert not np.allclose(jac[:, [0, 2, 1, 3, 4, 5]], fd, atol=1e-7)
    assert names == set(LINK)


def test_capsules_sit_on_the_arm():
    q = QS[0]
    links = {p.name: p for p in MODEL.point_jacobians(q)}
    assert np.allclose(links["tool"].end_position_in_base, MODEL.kinematics(q).tcp_in_base)
    assert np.allclose(links["tool"].position_in_base, MODEL.frame_position_in_base(q, "tool0"))
    wrist = MODEL.frame_position_in_base(q, "wrist_1_link")
    fore = links["forearm"]
    assert np.allclose(fore.end_position_in_base, wrist, atol=1e-12)
    assert np.allclose(fore.position_in_base, MODEL.frame_position_in_base(q, "forearm_link"))
    # the forearm is 0.5723 m long (UR10 DH a3); the elbow capsule joins upper arm and forearm
    assert np.isclose(np.linalg.norm(wrist - fore.position_in_base), 0.5723, atol=1e-6)
    assert np.allclose(links["elbow"].end_position_in_base, fore.position_in_base, atol=1e-12)


def test_point_jacobians_match_pybullet():
    c = pb.connect(pb.DIRECT)
    try:
        pb.setAdditionalSearchPath(str(share_dir()), physicsClientId=c)
        r = pb.loadURDF(str(ur10_urdf()), useFixedBase=True, physicsClientId=c)
        n = pb.getNumJoints(r, physicsClientId=c)
        links = {pb.getJointInfo(r, j, physicsClientId=c)[12].decode(): j for j in range(n)}
        movable = [
            j for j in range(n) if pb.getJointInfo(r, j, physicsClientId=c)[2] == pb.JOINT_REVOLUTE
        ]
        rz = np.diag([-1.0, -1.0, 1.0])  # UR base <-> base_link (PyBullet world), self-inverse
        for q in QS[:3]:
            for j, qj in zip(movable, q, strict=True):
                pb.resetJointState(r, j, qj, physicsClientId=c)
            for name, (pos, jac) in points_on_links(q, 0.7).items():
                link = links[LINK[name]]
                st = pb.getLinkState(r, link, computeForwardKinematics=True, physicsClientId=c)
                frame, rot = np.array(st[4]), np.array(pb.getMatrixFromQuaternion(st[5]))
                # this PyBullet build takes the point in the URDF link frame (measured: with
                # the centre-of-mass frame the upper arm's Jacobian is off by 0.28 m/rad)
                local = rot.reshape(3, 3).T @ (rz @ pos - frame)
                lin, _ = pb.calculateJacobian(
                    r, link, local.tolist(), list(q), [0.0] * 6, [0.0] * 6, physicsClientId=c
                )
                assert np.allclose(jac, rz @ np.array(lin), atol=1e-6), name
                # negative control: the link frame's own Jacobian differs off the joint axis
                if np.linalg.norm(local) > 0.05:
                    lin0, _ = pb.calculateJacobian(
                        r, link, [0.0, 0.0, 0.0], list(q), [0.0] * 6, [0.0] * 6, physicsClientId=c
                    )
                    assert not np.allclose(jac, rz @ np.array(lin0), atol=1e-6)
    finally:
        pb.disconnect(c)
