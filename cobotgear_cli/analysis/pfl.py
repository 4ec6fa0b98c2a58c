"""Per-run figures of the contact events (the event type, its label and verdicts are in
``safety/pfl.py``, below both the simulation and the analysis): every figure here is an
aggregate of the run's event table (``contacts.csv``, an evaluation's ``events.csv``)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from cobotgear_cli.safety.pfl import HUMAN_INTO_STILL_ROBOT, ContactEvent


@dataclass(frozen=True, slots=True)
class ContactSummary:
    """Per-run figures of all events, whatever their label: the robot-moving and
    human-into-still-robot events, the largest closing speed and (conservative) energy, and
    whether any event exceeds PFL (``pfl_exceeded``: under either mass, the conservative
    verdict)."""

    robot_moving_contacts: int = 0
    human_into_still_robot_contacts: int = 0
    max_contact_speed_mps: float = 0.0
    max_contact_energy_j: float = 0.0
    pfl_exceeded: bool = False
    pfl_exceeded_urdf: bool = False
    pfl_exceeded_annex_a: bool = False
    pfl_exceeded_robot_share: bool = False


def summarize_contacts(events: Sequence[ContactEvent]) -> ContactSummary:
    return ContactSummary(
        robot_moving_contacts=sum(e.moving for e in events),
        human_into_still_robot_contacts=sum(e.label == HUMAN_INTO_STILL_ROBOT for e in events),
        max_contact_speed_mps=max((e.max_closing_speed_mps for e in events), default=0.0),
        max_contact_energy_j=max(
            (max(e.energy_urdf_j, e.energy_annex_a_j) for e in events), default=0.0
        ),
        pfl_exceeded=any(e.pfl_exceeded for e in events),
        pfl_exceeded_urdf=any(e.pfl_exceeded_urdf for e in events),
        pfl_exceeded_annex_a=any(e.pfl_exceeded_annex_a for e in events),
        pfl_exceeded_robot_share=any(e.pfl_exceeded_robot_share for e in events),
    )
