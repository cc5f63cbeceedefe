"""What every measurement is to the driver: an object built from the case that samples the
model at its own interval and writes one file.

The driver (``sphflume.simulation``) lands a step exactly on every sampling instant, then, for
all the measurements due at that instant together, refreshes the model once if any of them
declares ``needs_refresh`` (one sort and one state pass however many sample), and calls
``sample(model, t)`` on each. ``close(model, t, status)`` is called once when the run stops,
whatever the status.

A measurement opens its files through the run folder (``folder.csv(name, columns)``,
``folder.vtk()``: ``io.folder``), which puts them back where a checkpoint left them when the run
resumes. One that keeps more than its file between samples gives it in ``state()`` and takes it
back in ``restore(state)`` (the checkpoint carries it).
"""
from __future__ import annotations


class Measurement:
    """Base class. Subclasses set ``name`` (its line in ``measure.TABLE``), ``needs_refresh``
    and ``interval``; they implement ``wanted``, ``sample`` and ``close``."""
    name = ""
    needs_refresh = False  # samples the sorted state, its EoS and wall state (interpolation)
    interval = 0.0         # [s]

    @classmethod
    def wanted(cls, case) -> bool:
        """Whether the case asks for this measurement."""
        raise NotImplementedError

    def __init__(self, model, case, folder):
        self.folder = folder  # an io.folder.RunFolder (folder / name is a path in it)

    def sample(self, model, t: float) -> None:
        raise NotImplementedError

    def close(self, model, t: float, status: str) -> None:
        pass

    def state(self) -> dict:
        """What the measurement holds besides its files (JSON-safe), for a checkpoint."""
        return {}

    def restore(self, state: dict) -> None:
        """Take back what ``state()`` gave, on a resume."""
