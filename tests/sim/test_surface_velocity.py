"""The human surface-point velocity of a contact (``sim/contacts.surface_point_velocity``):
translation and axis swing count, a turn about a capsule's own axis does not. The
negative control is the material-point velocity of the pose, which a torso pointing down
(a capsule near -z, whose orientation ``sim/body.capsule_pose`` builds from +z) throws to
tens of m/s for a tilt of under a degree."""

import numpy as np
import pybullet as pb
import pytest

from cobotgear_cli.sim.contacts import surface_point_velocity

DT = 1.0 / 240.0


def capsule(centre, axis):
    """(centre, rotation) of a capsule along ``axis`` as sim/body.py builds it (from +z)."""
    z = np.asarray(axis, float) / np.linalg.norm(axis)
    w = 1.0 + z[2]
    quat = np.array([0.0, 1.0, 0.0, 0.0] if w < 1e-9 else [-z[1], z[0], 0.0, w])
    quat /= np.linalg.norm(quat)
    rot = np.array(pb.getMatrixFromQuaternion(quat.tolist())).reshape(3, 3)
    return np.asarray(centre, float), rot


def material_velocity(p, now, pre):
    (x1, r1), (x0, r0) = now, pre
    return (p - (x0 + r0 @ (r1.T @ (p - x1)))) / DT


def test_a_pure_translation_moves_every_surface_point_alike():
    pre = capsule([0.0, 0.0, 1.0], [0.3, 0.2, -1.0])
    now = capsule([0.0, 1.0 * DT, 1.0], [0.3, 0.2, -1.0])  # 1 m/s along y
    p = now[0] + np.array([0.15, 0.0, 0.1])
    assert np.allclose(surface_point_velocity(p, now, pre, DT), [0.0, 1.0, 0.0], atol=1e-9)


def test_an_axis_swing_moves_a_point_at_its_lever_arm():
    omega = 2.0  # rad/s about x, through the centre
    a0 = np.array([0.0, 0.0, 1.0])
    a1 = np.array([0.0, -np.sin(omega * DT), np.cos(omega * DT)])
    pre, now = capsule([0, 0, 0], a0), capsule([0, 0, 0], a1)
    p = 0.4 * a1  # on the axis, 0.4 m from the centre
    v = surface_point_velocity(p, now, pre, DT)
    assert np.linalg.norm(v) == pytest.approx(omega * 0.4, rel=1e-3)


def test_a_torso_pointing_down_tilting_half_a_degree_is_slow_but_its_material_point_is_not():
    t = np.radians(0.4)  # the axis moves from 0.4 deg off -z toward x to 0.4 deg toward y
    pre = capsule([0.0, 1.2, 0.4], [np.sin(t), 0.0, -np.cos(t)])
    now = capsule([0.0, 1.2, 0.4], [0.0, np.sin(t), -np.cos(t)])
    angle = np.arccos(np.clip(pre[1][:, 2] @ now[1][:, 2], -1.0, 1.0))  # about 0.57 deg
    p = now[0] + np.array([0.15, 0.0, 0.0])  # on the torso's surface, at its middle
    bound = angle / DT * 0.15  # the swing at the surface's 0.15 m lever arm
    assert np.linalg.norm(surface_point_velocity(p, now, pre, DT)) <= bound * (1 + 1e-9)
    # negative control: the pose's material point spins with the singular quaternion
    assert np.linalg.norm(material_velocity(p, now, pre)) > 10.0 * bound
