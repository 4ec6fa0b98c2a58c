"""The record of one running contact event (one robot link, one human body), step by step,
and the ``ContactEvent`` it becomes when the pair separates (``safety/pfl.py``).

Each touching step brings the robot point's velocity (the motors' own motion, state going
into the step), the human point's velocity, the normal n from the robot to the person,
the URDF effective mass along n, the pair's summed normal force (PyBullet) and whether
another body pushes the person back against the robot (a clamp). The first step fixes the
speeds the label is decided from; the energies, forces and speeds are the largest over
the steps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cobotgear_cli.safety.limits import region_limits, transferred_energy_j
from cobotgear_cli.safety.pfl import ContactEvent


@dataclass(frozen=True, slots=True)
class ContactStep:
    """One touching physics step of a pair (velocities m/s in world axes, n unit)."""

    t_s: float
    v_robot_mps: np.ndarray
    v_human_mps: np.ndarray
    normal: np.ndarray  # from the robot to the person
    robot_mass_urdf_kg: float
    force_n: float
    clamped: bool


class ContactRecord:
    """A running event of one (robot link, human body) pair."""

    def __init__(
        self, robot_body: str, region: str, free_drive: bool, annex_a_kg: float, dt_s: float
    ):
        self.robot_body, self.region, self.free_drive = robot_body, region, free_drive
        self.annex_a_kg, self.dt_s = annex_a_kg, dt_s
        self.human_kg = region_limits(region).effective_mass_kg
        self.start_s = self.last_s = float("nan")
        self.first: tuple[float, float, float] | None = None  # |v_r|, v_r.n, -v_h.n
        self.steps = 0
        self.max_closing = self.max_robot_n = 0.0
        self.energy_urdf = self.energy_robot_urdf = -1.0
        self.mass_urdf = float("inf")
        self.peak_force = 0.0
        self.clamped = False

    def add(self, s: ContactStep) -> None:
        v_rn = float(s.v_robot_mps @ s.normal)
        v_hn = 0.0 - float(s.v_human_mps @ s.normal)  # the person's speed toward the robot
        closing = v_rn + v_hn
        if self.first is None:
            self.start_s = s.t_s
            self.first = (float(np.linalg.norm(s.v_robot_mps)), v_rn, v_hn)
        self.last_s = s.t_s
        self.steps += 1
        self.max_closing = max(self.max_closing, closing)
        self.max_robot_n = max(self.max_robot_n, v_rn)
        energy = transferred_energy_j(self.human_kg, s.robot_mass_urdf_kg, closing)
        if energy > self.energy_urdf:
            self.energy_urdf, self.mass_urdf = energy, s.robot_mass_urdf_kg
        robot = transferred_energy_j(self.human_kg, s.robot_mass_urdf_kg, v_rn)
        self.energy_robot_urdf = max(self.energy_robot_urdf, robot)
        self.peak_force = max(self.peak_force, s.force_n)
        self.clamped = self.clamped or s.clamped

    def event(self) -> ContactEvent:
        """The finished event (at least one step added)."""
        assert self.first is not None
        speed, v_rn, v_hn = self.first
        m_h, m_a = self.human_kg, self.annex_a_kg
        return ContactEvent(
            start_s=round(self.start_s, 9),
            end_s=round(self.last_s, 9),
            duration_s=round(self.steps * self.dt_s, 9),
            robot_body=self.robot_body,
            region=self.region,
            free_drive=self.free_drive,
            robot_speed_mps=speed,
            robot_speed_normal_mps=v_rn,
            human_speed_normal_mps=v_hn,
            closing_speed_mps=v_rn + v_hn,
            max_closing_speed_mps=self.max_closing,
            robot_mass_urdf_kg=self.mass_urdf,
            robot_mass_annex_a_kg=m_a,
            energy_urdf_j=max(0.0, self.energy_urdf),
            energy_annex_a_j=transferred_energy_j(m_h, m_a, self.max_closing),
            energy_robot_urdf_j=max(0.0, self.energy_robot_urdf),
            energy_robot_annex_a_j=transferred_energy_j(m_h, m_a, self.max_robot_n),
            peak_force_n=self.peak_force,
            clamped=self.clamped,
        )
