"""The interface every controller implements, so that adding one means adding one file."""

from __future__ import annotations

from typing import Protocol

from cobotgear_cli.controller.output import ControlOutput
from cobotgear_cli.controller.state import ControlState


class Controller(Protocol):
    """A pure controller: state in, command out; no simulator, no I/O."""

    name: str

    def reset(self) -> None:
        """Forget internal memory (mode latch, last command) before a new run."""

    def step(self, state: ControlState) -> ControlOutput:
        """One control tick."""
        ...
