"""The numbers of the safety standards, below both the simulation and the analysis:
ISO/TS 15066 body-region limits, the energy a contact transfers and the contact event
(``pfl``), and the protective separation distance (``separation``). Pure: no package
import beyond the controller's parameters."""
