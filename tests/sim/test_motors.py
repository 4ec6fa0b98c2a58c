"""The speedj ramp, measured from the simulated joint speeds: with commands at the control
rate and the joint speeds sampled at the trace rate (as the run loop does), the leading
joint accelerates at ``robot.joint_accel_radps2`` within 2 %; the double advance of the
old ramp (once at the command, once after every physics step) is caught."""

import numpy as np
import pandas as pd
import pytest

from cobotgear_cli.analysis.metrics import max_joint_accel
from cobotgear_cli.config import load_config
from cobotgear_cli.sim.motors import Motors
from cobotgear_cli.sim.setup import robot_model, start_configuration, world_for

#: The acceptance bound of the summary's ``max_joint_accel_radps2`` (issue 18: 1.43 for
#: 1.4 rad/s^2, about 2 %).
BOUND = 1.43


@pytest.fixture(scope="module")
def setup():
    cfg = load_config("point-to-point")
    model = robot_model(tuple(cfg.robot.tool_offset))
    world = world_for(cfg)
    q0, _ = start_configuration(model, cfg)
    return cfg, world, q0


def _ramp_trace(cfg, world, q0, ticks=8):
    """Command wrist 3 (the lightest joint) and the shoulder lift toward a far speed at
    every control tick, as the loop does; return the joint speeds sampled at the trace
    period, as a trace with the speedj mode ``position``."""
    sim = cfg.sim
    world.reset(q0, np.array([0.0, -1.0, 0.5]), 0.04)
    target = np.array([0.0, 0.3, 0.0, 0.0, 0.0, 1.0])  # wrist 3 leads
    rows = []
    for step in range(ticks * sim.steps_per_tick + 1):
        if step % sim.steps_per_trace == 0:
            rows.append((step / sim.physics_hz, *world.joint_state()[1]))
        if step % sim.steps_per_tick == 0:
            world.command_velocity(target, cfg.robot.joint_accel_radps2)
        world.step()
    cols = ["t"] + [f"dq{j}" for j in range(1, 7)]
    tr = pd.DataFrame(rows, columns=cols)
    tr["mode"] = "position"
    return tr


def test_the_ramp_runs_at_the_configured_acceleration(setup):
    cfg, world, q0 = setup
    a = cfg.robot.joint_accel_radps2
    tr = _ramp_trace(cfg, world, q0)  # 0.8 s at 1.4 rad/s^2: 1.12 rad/s, not yet at 1.0
    dq6 = tr["dq6"].to_numpy()
    t = tr["t"].to_numpy()
    ramping = dq6[1:] < 0.99  # the intervals before the target is reached
    acc = np.diff(dq6)[ramping] / np.diff(t)[ramping]
    assert np.all(np.abs(acc[1:] - a) < 0.02 * a)  # every interval after the first
    assert abs(max_joint_accel(tr) - a) < 0.02 * a
    assert max_joint_accel(tr) <= BOUND
    # the other joint moves along the same straight line in joint-velocity space
    ratio = tr["dq2"].to_numpy()[1:][ramping] / dq6[1:][ramping]
    assert np.allclose(ratio[1:], 0.3, atol=0.01)


def test_free_drive_and_the_protective_stop_are_not_counted(setup):
    cfg, world, q0 = setup
    tr = _ramp_trace(cfg, world, q0, ticks=3)
    tr["dq6"] = tr["dq6"] * 10.0  # ten times the ramp
    for mode in ("free_drive", "protective_stop"):
        tr["mode"] = mode
        assert np.isnan(max_joint_accel(tr))
    tr["mode"] = "avoid_type1"
    assert max_joint_accel(tr) > 9 * BOUND  # a speedj mode counts (10 x 1.4)


def test_negative_control_the_double_advance_exceeds_the_bound(setup, monkeypatch):
    cfg, world, q0 = setup
    plain = Motors.speedj

    def advance_at_the_command_too(self, dq_radps, accel_radps2):
        plain(self, dq_radps, accel_radps2)
        self.advance()  # the old ramp: one extra advance per command

    monkeypatch.setattr(Motors, "speedj", advance_at_the_command_too)
    tr = _ramp_trace(cfg, world, q0)
    a = cfg.robot.joint_accel_radps2
    assert max_joint_accel(tr) > BOUND
    assert abs(max_joint_accel(tr) - a * 13 / 12) < 0.02 * a  # 13 advances in 12 steps
