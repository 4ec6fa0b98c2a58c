"""Nothing in the controller, the joint mapping or the trace columns assumes six joints:
every controller ticks on a 7-joint arm (example-robot-data's Franka Panda, fingers
locked, kinematics from pinocchio; no simulation), and a trace of it has q1..q7, dq1..dq7.
The last test is the negative control: with a 6 put back into the trace columns, the
trace check fails."""

import math

import numpy as np
import pinocchio as pin
import pytest

from cobotgear_cli.controller import ControllerParams, ControlState, HandEstimate, Mode
from cobotgear_cli.controller.arm_params import ArmParams
from cobotgear_cli.controller.joint_mapping import damped_least_squares, map_to_joints
from cobotgear_cli.controller.registry import CONTROLLER_NAMES, make_controller
from cobotgear_cli.controller.state import JointLimits, PointJacobian, RobotState
from cobotgear_cli.robot.base import RobotModel, joint_columns_in
from cobotgear_cli.robot.model import UR10Model
from cobotgear_cli.robot.urdf import share_dir
from cobotgear_cli.sim import trace as trace_module
from cobotgear_cli.sim.trace import TraceRecorder, trace_columns

PANDA_URDF = "example-robot-data/robots/panda_description/urdf/panda.urdf"
FINGERS = ("panda_finger_joint1", "panda_finger_joint2")
READY = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])  # rad
LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
GOAL_OFFSET = np.array([0.25, 0.15, -0.1])  # from the TCP, m


def panda() -> pin.Model:
    """The Panda arm with both finger joints locked: 7 revolute joints."""
    full = pin.buildModelFromUrdf(str(share_dir() / PANDA_URDF))
    locked = [full.getJointId(n) for n in FINGERS]
    return pin.buildReducedModel(full, locked, pin.neutral(full))


MODEL = panda()
LIMITS = JointLimits(
    np.asarray(MODEL.velocityLimit, dtype=float).copy(),
    np.asarray(MODEL.lowerPositionLimit, dtype=float).copy(),
    np.asarray(MODEL.upperPositionLimit, dtype=float).copy(),
)


def robot_state(q: np.ndarray, dq: np.ndarray) -> RobotState:
    """The state at q: TCP pose, 6x7 Jacobian, sqrt(det J J^T), link capsules (joint i to
    joint i + 1 origin, on link i; the tool from joint 7 to the TCP; 3x7 Jacobians), all in
    the Panda's root frame."""
    d = MODEL.createData()
    pin.computeJointJacobians(MODEL, d, q)
    pin.updateFramePlacements(MODEL, d)
    tcp = MODEL.getFrameId("panda_hand_tcp")
    jac = pin.getFrameJacobian(MODEL, d, tcp, LWA)
    w = math.sqrt(max(float(np.linalg.det(jac @ jac.T)), 0.0))
    points = tuple(
        PointJacobian(
            f"link{i}",
            d.oMi[i].translation.copy(),
            pin.getJointJacobian(MODEL, d, i, LWA)[:3].copy(),
            0.06,
            d.oMi[i + 1].translation.copy(),
            pin.getJointJacobian(MODEL, d, i + 1, LWA)[:3].copy(),
        )
        for i in range(2, MODEL.njoints - 1)
    )
    pose = d.oMf[tcp]
    wrist = MODEL.njoints - 1  # joint 7: the tool capsule runs from it to the TCP
    tool = PointJacobian(
        "tool",
        d.oMi[wrist].translation.copy(),
        pin.getJointJacobian(MODEL, d, wrist, LWA)[:3].copy(),
        0.04,
        pose.translation.copy(),
        jac[:3].copy(),
    )
    points = (*points, tool)
    return RobotState(
        q,
        dq,
        pose.translation.copy(),
        pose.rotation.copy(),
        jac,
        jac[:3] @ dq,
        w,
        d.oMi[MODEL.njoints - 1].translation.copy(),
        points,
    )


def control_state(hand_offset: np.ndarray, t: float = 0.0, valid: bool = True) -> ControlState:
    robot = robot_state(READY, np.zeros(7))
    goal = robot.tcp_in_base + GOAL_OFFSET
    hand = HandEstimate(robot.tcp_in_base + hand_offset, t, valid)
    return ControlState(t, robot, hand, goal, robot.tcp_rot_in_base, np.zeros(3))


def test_the_panda_has_seven_joints_and_a_full_rank_jacobian():
    assert MODEL.nq == MODEL.nv == 7 and LIMITS.n_joints == 7
    r = robot_state(READY, np.zeros(7))
    assert r.jacobian_in_base.shape == (6, 7) and r.manipulability > 1e-3
    assert all(p.jacobian_in_base.shape == (3, 7) for p in r.point_jacobians)


def test_the_joint_mapping_solves_a_six_by_seven_jacobian():
    jac = robot_state(READY, np.zeros(7)).jacobian_in_base
    twist = np.array([0.1, -0.05, 0.02, 0.0, 0.1, 0.0])
    dq = damped_least_squares(jac, twist, 0.0)  # undamped: the minimum-norm solution
    assert dq.shape == (7,) and np.allclose(jac @ dq, twist, atol=1e-9)
    cmd = map_to_joints(jac, twist, LIMITS.speed_radps, 0.05, 1e-6, 1.0)
    assert cmd.dq_radps.shape == (7,) and cmd.damping == 0.0 and cmd.scale == 1.0
    assert np.allclose(jac @ cmd.dq_radps, twist, atol=1e-9)
    fast = map_to_joints(jac, 100.0 * twist, LIMITS.speed_radps, 0.05, 1e-6, 1.0)
    assert np.all(np.abs(fast.dq_radps) <= LIMITS.speed_radps) and fast.scale < 1.0


AHEAD = 0.08 * GOAL_OFFSET / np.linalg.norm(GOAL_OFFSET)  # a hand on the TCP's path, m


def ticks(c, offset, n: int = 3) -> list:
    """``n`` ticks, 0.1 s apart, with the hand held at the TCP plus ``offset``."""
    return [c.step(control_state(offset, t=0.1 * k)) for k in range(n)]


@pytest.mark.parametrize("name", CONTROLLER_NAMES)
def test_every_controller_steps_a_seven_joint_arm(name):
    # the hand ahead of the tool is within d_ACT of its surface: with the surface gap (I27)
    # the arm law would hand over to free drive; the printed distance keeps it avoiding
    c = make_controller(ControllerParams(kind=name, free_drive_distance="centre"), LIMITS)
    far = ticks(c, np.array([0.0, -1.5, 0.0]))[-1]
    assert far.mode is Mode.POSITION and far.dq_radps.shape == (7,)
    assert np.abs(far.dq_radps).max() > 0.0
    c.reset()
    near = ticks(c, AHEAD)
    for out in near:
        assert out.dq_radps.shape == (7,) and np.all(np.isfinite(out.dq_radps))
        assert np.all(np.abs(out.dq_radps) <= LIMITS.speed_radps)
    if name == "none":
        return
    assert {o.mode for o in near} != {Mode.POSITION}  # the hand on the path changed it
    if hasattr(c, "last_rows"):  # the whole-arm law: repulsion rows of 7 columns
        assert c.last_rows and all(r.row.shape == (7,) for r in c.last_rows)
    lost = c.step(control_state(AHEAD, t=0.35, valid=False))
    assert lost.mode is Mode.PROTECTIVE_STOP and lost.dq_radps.shape == (7,)


@pytest.mark.parametrize("combine", ["weighted", "null_space"])
def test_the_arm_law_combines_seven_joint_rows(combine):
    p = ControllerParams(
        kind="cobotgear-arm", arm=ArmParams(combine=combine), free_drive_distance="centre"
    )
    c = make_controller(p, LIMITS)
    out = ticks(c, AHEAD)[-1]
    assert c.last_rows and out.dq_radps.shape == (7,) and np.all(np.isfinite(out.dq_radps))
    assert np.abs(out.dq_radps).max() > 0.0


def test_free_drive_commands_seven_zeros():
    c = make_controller(ControllerParams(kind="cobotgear"), LIMITS)
    out = ticks(c, np.array([0.0, 0.0, 0.03]))[-1]
    assert out.mode is Mode.FREE_DRIVE and np.array_equal(out.dq_radps, np.zeros(7))


def test_the_ur10_model_is_a_robot_model_with_six_joints():
    m = UR10Model((0.0, 0.0, 0.1))
    assert isinstance(m, RobotModel)
    assert m.n_joints == len(m.joint_names) == m.limits.n_joints == 6
    assert m.kinematics(np.zeros(6)).jacobian_in_base.shape == (6, m.n_joints)


def seven_joint_trace_is_right() -> bool:
    """A trace recorder for the 7-joint arm writes q1..q7 then dq1..dq7 after t, mode."""
    columns = list(TraceRecorder(LIMITS.n_joints).frame().columns)
    joints = [f"q{i}" for i in range(1, 8)] + [f"dq{i}" for i in range(1, 8)]
    return columns[:16] == ["t", "mode", *joints] and columns[16] == "tcp_x"


def test_a_seven_joint_trace_has_q7_and_dq7():
    assert seven_joint_trace_is_right()


def test_the_trace_readers_find_seven_joint_columns():
    """metrics, intercept and bench select the joint columns with ``joint_columns_in``."""
    columns = [*trace_columns(7), "elbow_x", "q_x"]
    assert joint_columns_in(columns, "q") == [f"q{i}" for i in range(1, 8)]
    assert joint_columns_in(columns, "dq") == [f"dq{i}" for i in range(1, 8)]


def test_negative_control_a_six_in_the_trace_columns_fails(monkeypatch):
    """``joint_columns`` with the old ``range(1, 7)`` put back: the check must fail."""
    monkeypatch.setattr(
        trace_module, "joint_columns", lambda prefix, n: [f"{prefix}{i}" for i in range(1, 7)]
    )
    assert not seven_joint_trace_is_right()
