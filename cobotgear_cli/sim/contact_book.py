"""The episode's contact bookkeeping: when to query contacts every physics step (the last
clearance sample within the margin), the robot-human and robot-scene contact counts, and
the contact events and SSM time of ``sim/contacts.py``.

``collisions`` and ``guiding_contacts`` count the contact events by their label
(``safety/pfl.py``: from the motion at first touch, not from the mode), so that they are
aggregates of the event table; ``contact_steps`` counts the physics steps with any
robot-human contact."""

from __future__ import annotations

import numpy as np

from cobotgear_cli.sim.contacts import ContactMonitor
from cobotgear_cli.sim.outcome import ContactCounts
from cobotgear_cli.sim.world import World


class ContactBook:
    """Counts of one episode; ``check`` says whether contacts are queried every step."""

    def __init__(self, monitor: ContactMonitor, margin_m: float):
        self.monitor, self.margin_m = monitor, margin_m
        self.check = True
        self.steps = self.env_events = 0
        self.in_env = False

    def sample(
        self, world: World, t: float, tcp: np.ndarray, v_tcp: np.ndarray, clearance: float
    ) -> bool:
        """A trace sample at clearance ``clearance`` (m): whether the robot touches the
        human now (queried only within the margin); the SSM time is updated."""
        self.check = clearance < self.margin_m
        contact = self.check and world.hand_in_contact()
        self.monitor.ssm_sample(t, tcp, v_tcp, world.free_drive, clearance)
        return contact

    def after_step(self, t: float, step: int, free_drive: bool) -> None:
        """After physics step ``step`` (ending at ``t``), while contacts are checked."""
        if self.monitor.step(t, step, free_drive):
            self.steps += 1

    def scene_sample(self, touching: bool) -> None:
        """A trace sample: whether a robot link touches the scene."""
        if touching and not self.in_env:
            self.env_events += 1
        self.in_env = touching

    def counts(self) -> ContactCounts:
        """The counts; the events of the monitor are closed (``ContactMonitor.finish``)."""
        events = self.monitor.finish()
        collisions = sum(e.collision for e in events)
        return ContactCounts(self.steps, collisions, self.env_events, len(events) - collisions)
