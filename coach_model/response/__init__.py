"""Responses of the coach to track input: outputs, harmonic, frequency and random responses."""

from .outputs import Output, OutputSet, output, output_set
from .track_input import axle_delays, axle_phase_factors, check_speed

__all__ = [
    "Output",
    "OutputSet",
    "axle_delays",
    "axle_phase_factors",
    "check_speed",
    "output",
    "output_set",
]
