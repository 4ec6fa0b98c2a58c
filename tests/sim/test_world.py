"""The PyBullet world: frames, contact queries and free drive."""

import numpy as np
import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.sim.free_drive import Admittance
from cobotgear_cli.sim.setup import robot_model, start_configuration, world_for


@pytest.fixture(scope="module")
def setup():
    cfg = load_config("point-to-point")
    model = robot_model(tuple(cfg.robot.tool_offset))
    world = world_for(cfg)
    q0, _ = start_configuration(model, cfg)
    return cfg, model, world, q0


def test_pinocchio_and_pybullet_agree_on_flange_in_base_frame(setup):
    _, _, world, q0 = setup
    world.reset(q0, np.array([0.0, -1.0, 0.5]), 0.04)
    flange = robot_model((0.0, 0.0, 0.0)).kinematics(q0).tcp_in_base
    assert np.allclose(world.tcp_from_bullet(), flange, atol=1e-6)


def test_clearance_and_contact_against_pybullet_queries(setup):
    _, _, world, q0 = setup
    flange = robot_model((0.0, 0.0, 0.0)).kinematics(q0).tcp_in_base
    world.reset(q0, flange + np.array([0.0, 0.0, 0.6]), 0.04)
    far = world.clearance_m()
    assert far > 0.1 and not world.hand_in_contact()
    world.human.move_hand(flange)  # hand centre at the flange: inside wrist 3
    world.step()
    assert world.clearance_m() < 0.0
    assert world.hand_in_contact()


def _free_drive(world, model, adm, force, steps, dt):
    """Run the free-drive admittance for ``steps`` physics steps under a constant force;
    return the largest measured joint speed over UR's limit (ratio)."""
    worst = 0.0
    for _ in range(steps):
        q, dq = world.joint_state()
        kin = model.kinematics(q)
        world.free_drive_velocity(adm.step(force, kin.jacobian_in_base, q, dt))
        world.step()
        worst = max(worst, float(np.max(np.abs(dq) / model.limits.speed_radps)))
    return worst


def test_free_drive_holds_still_moves_along_the_push_and_stops(setup):
    cfg, model, world, q0 = setup
    dt = 1.0 / cfg.sim.physics_hz
    m, d = cfg.sim.free_drive_mass_kg, cfg.sim.free_drive_damping_nspm
    adm = Admittance(m, d, model.limits.speed_radps)
    world.reset(q0, np.array([0.0, -1.0, 0.5]), 0.04)
    tcp0 = model.kinematics(q0).tcp_in_base
    _free_drive(world, model, adm, np.zeros(3), round(10.0 / dt), dt)  # 10 s, no force
    q1, _ = world.joint_state()
    tcp1 = model.kinematics(q1).tcp_in_base
    assert np.linalg.norm(tcp1 - tcp0) < 0.001  # less than 1 mm in 10 s
    force = np.array([0.0, 0.0, 20.0])  # 20 N up for 1 s: steady speed F / D
    _free_drive(world, model, adm, force, round(1.0 / dt), dt)
    q2, _ = world.joint_state()
    moved = model.kinematics(q2).tcp_in_base - tcp1
    tau = m / d
    expected = 20.0 / d * (1.0 - tau * (1.0 - np.exp(-1.0 / tau)))  # first-order response
    assert 0.8 * expected < moved[2] < 1.1 * expected
    assert np.linalg.norm(moved[:2]) < 0.1 * moved[2]  # along the push
    _free_drive(world, model, adm, np.zeros(3), round(0.5 / dt), dt)  # the push ends
    q3, dq3 = world.joint_state()
    v = model.kinematics(q3).jacobian_in_base[:3] @ dq3
    assert np.linalg.norm(v) < 0.002  # stopped within 0.5 s (6 time constants)


def test_free_drive_never_exceeds_ur_joint_speeds_under_a_huge_push(setup):
    cfg, model, world, q0 = setup
    dt = 1.0 / cfg.sim.physics_hz
    adm = Admittance(cfg.sim.free_drive_mass_kg, 1.0, model.limits.speed_radps)
    world.reset(q0, np.array([0.0, -1.0, 0.5]), 0.04)
    worst = _free_drive(world, model, adm, np.array([0.0, 500.0, 0.0]), round(0.5 / dt), dt)
    assert 0.5 < worst < 1.02  # it is driven hard, and stays within the limits


def test_speedj_ramps_at_the_configured_acceleration(setup):
    cfg, _model, world, q0 = setup
    dt = 1.0 / cfg.sim.physics_hz
    a = cfg.robot.joint_accel_radps2
    world.reset(q0, np.array([0.0, -1.0, 0.5]), 0.04)
    target = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])  # wrist 3 to 1 rad/s
    world.command_velocity(target, a)
    speeds = []
    for _ in range(round(0.2 / dt)):
        world.step()
        speeds.append(world.joint_state()[1][5])
    accel = np.diff(speeds) / dt
    assert np.max(np.abs(accel)) < 1.1 * a  # bounded by the leading-joint acceleration
    assert abs(speeds[-1] - a * 0.2) < 0.05 * a * 0.2 + 0.01  # and it gets there at that rate
    world.command_velocity(np.zeros(6))  # unlimited: the protective stop's own ramp
    world.step()
    world.step()
    assert abs(world.joint_state()[1][5]) < 0.05


def test_the_tool_is_a_collision_body(setup):
    cfg, model, world, q0 = setup
    assert world.tool_link is not None
    kin = model.kinematics(q0)  # TCP at the tool's end, 0.1 m from the flange
    flange = robot_model((0.0, 0.0, 0.0)).kinematics(q0).tcp_in_base
    axis = (kin.tcp_in_base - flange) / np.linalg.norm(kin.tcp_in_base - flange)
    side = np.cross(axis, [1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    mid = (kin.tcp_in_base + flange) / 2.0
    r_hand, r_tool = 0.04, cfg.robot.tool_radius_m
    world.reset(q0, mid + side * 0.08, r_hand)
    # the geometry: the hand surface 8 cm - 4 cm - 1.75 cm from the cylinder's side
    assert abs(world.clearance_m() - (0.08 - r_hand - r_tool)) < 0.002
    world.human.move_hand(kin.tcp_in_base)  # the hand centre at the TCP: a contact on the tool
    world.step()
    assert world.clearance_m() < 0.0 and world.hand_in_contact()
