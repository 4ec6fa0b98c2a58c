"""Per-run figures of the contact events (the event type and the ISO/TS 15066 limits
are in ``safety/pfl.py``, below both the simulation and the analysis)."""

from __future__ import annotations

from dataclasses import dataclass

from cobotgear_cli.safety.pfl import ContactEvent


@dataclass(frozen=True, slots=True)
class ContactSummary:
    """Per-run figures of the events: collisions only (guiding contacts are apart)."""

    robot_moving_contacts: int = 0
    max_contact_speed_mps: float = 0.0
    max_contact_energy_j: float = 0.0
    pfl_exceeded: bool = False


def summarize_contacts(events: tuple[ContactEvent, ...] | list[ContactEvent]) -> ContactSummary:
    hits = [e for e in events if e.collision]
    return ContactSummary(
        robot_moving_contacts=sum(e.moving for e in hits),
        max_contact_speed_mps=max((e.closing_speed_mps for e in hits), default=0.0),
        max_contact_energy_j=max((e.energy_j for e in hits), default=0.0),
        pfl_exceeded=any(e.pfl_exceeded for e in hits),
    )
