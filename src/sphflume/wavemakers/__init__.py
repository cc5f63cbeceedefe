"""Wavemaker board motions, one law per module (thesis §5.3; Goring 1978).

A law offers ``displacement(t)`` [m] from the board's rest position and ``velocity(t)`` [m/s],
plus a ``describe()`` dict (stroke, duration, …) for the run record.
"""
from .goring import GoringPiston


def from_case(spec, g: float):
    """The motion law a case's ``[[wavemakers]]`` entry describes."""
    if spec.type == "goring_piston":
        return GoringPiston(H=spec.wave_height, h=spec.depth, g=g, t_start=spec.start)
    raise ValueError(f"unknown wavemaker type {spec.type!r}")  # the schema admits no other


__all__ = ["GoringPiston", "from_case"]
