"""``cbf``: the barrier rows, the QP filter, and the controller (controller/cbf.py)."""

import numpy as np

from cobotgear_cli.controller import ControllerParams, ControlState, Mode, RobotState
from cobotgear_cli.controller.arm_law import HumanBody
from cobotgear_cli.controller.cbf import barrier_rows, filter_qp
from cobotgear_cli.controller.registry import make_controller
from tests.controller.test_cobotgear import LIMITS, MODEL, Q0, make_state

P = ControllerParams(kind="cbf")


def with_points(state):
    k = MODEL.kinematics(Q0)
    robot = RobotState.from_kinematics(Q0, np.zeros(6), k, MODEL.point_jacobians(Q0, 0.0175))
    return ControlState(
        state.t_s,
        robot,
        state.hand,
        state.goal_in_base,
        state.goal_rot_in_base,
        state.goal_velocity_in_base,
    )


def test_the_filter_keeps_every_barrier_and_the_nominal_breaks_one():
    tcp = MODEL.kinematics(Q0).tcp_in_base
    far = make_controller(ControllerParams(kind="none"), LIMITS)
    goal = np.array([0.3, 0.8, 0.7])
    ahead = tcp + 0.08 * (goal - tcp) / np.linalg.norm(goal - tcp)  # a hand on the path
    s = with_points(make_state(Q0, np.zeros(6), ahead))
    nominal = far.step(s).dq_radps
    pts = s.robot.point_jacobians
    body = [HumanBody("hand", ahead, None, 0.04)]
    a, b = barrier_rows(pts, body, {"hand": (0.0, 0.0, 0.0)}, P, LIMITS.n_joints)
    assert len(b) > 0 and np.any(a @ nominal > b)  # negative control: nominal breaks one
    out = make_controller(P, LIMITS).step(s)
    assert out.mode is Mode.AVOID_TYPE2
    assert np.all(a @ out.dq_radps <= b + 1e-9)
    assert np.all(np.abs(out.dq_radps) <= LIMITS.speed_radps)


def test_far_from_the_human_it_is_the_position_controller():
    s = with_points(make_state(Q0, np.zeros(6), (0.0, -1.5, 0.7)))
    out = make_controller(P, LIMITS).step(s)
    ref = make_controller(ControllerParams(kind="none"), LIMITS).step(s)
    assert out.mode is Mode.POSITION and np.allclose(out.dq_radps, ref.dq_radps, atol=1e-12)


def test_an_approaching_body_tightens_the_barrier():
    pts = MODEL.point_jacobians(Q0, 0.0175)
    tcp = pts[-1].position_in_base
    body = [HumanBody("hand", tcp + np.array([0.0, 0.2, 0.0]), None, 0.04)]
    _, b_still = barrier_rows(pts[-1:], body, {"hand": (0.0, 0.0, 0.0)}, P, LIMITS.n_joints)
    _, b_coming = barrier_rows(pts[-1:], body, {"hand": (0.0, -1.0, 0.0)}, P, LIMITS.n_joints)
    _, b_going = barrier_rows(pts[-1:], body, {"hand": (0.0, 1.0, 0.0)}, P, LIMITS.n_joints)
    assert b_coming[0] < b_still[0] < b_going[0]
    assert np.isclose(b_still[0] - b_coming[0], 1.0)  # the approach speed itself


def test_an_infeasible_filter_is_reported():
    jac = MODEL.kinematics(Q0).jacobian_in_base
    a = np.vstack([jac[0], -jac[0]])
    b = np.array([-1.0, -1.0])  # x-speed below -1 and above 1 at once
    assert filter_qp(np.zeros(6), jac, a, b, LIMITS.speed_radps, 1e-3) is None
    ok = filter_qp(np.zeros(6), jac, a[:1], b[:1], LIMITS.speed_radps, 1e-3)
    assert ok is not None and jac[0] @ ok <= -1.0 + 1e-9
