"""Measurements taken during a run, each one module, built from the case through one table.

``TABLE`` lists them; the driver builds every one whose ``wanted(case)`` is true and puts it on
its schedule (``measure.base``). A new measurement is a module with a ``Measurement`` subclass
and one line here.
"""
from sphflume.io.folder import RunFolder
from sphflume.measure.base import Measurement
from sphflume.measure.boards import BoardLog
from sphflume.measure.density import DensityLog
from sphflume.measure.energy import EnergyLog
from sphflume.measure.forces import ForceLog
from sphflume.measure.frames import Frames
from sphflume.measure.gauges import PressureProbes, WaveGauges
from sphflume.measure.overtopping import OvertoppingLog
from sphflume.measure.profiles import VelocityProfiles
from sphflume.measure.runup import RunupLog

TABLE: tuple[type[Measurement], ...] = (
    Frames,            # particles_NNNN.vtu + particles.pvd, every time.output_interval
    WaveGauges,        # gauges.csv
    PressureProbes,    # pressure.csv (pressure_probes and face_probes)
    ForceLog,          # forces.csv
    VelocityProfiles,  # velocity.csv
    OvertoppingLog,    # overtopping.csv
    RunupLog,          # runup.csv
    BoardLog,          # wavemakers.csv
    DensityLog,        # density.csv
    EnergyLog,         # energy.csv (last: its extra pair loops leave the others' rates as they were)
)


def build(model, case, folder, skip=()) -> list[Measurement]:
    """Every measurement of ``TABLE`` the case asks for, less those named in ``skip``; ``folder``
    an ``io.folder.RunFolder`` (or a path: a new one there)."""
    if not isinstance(folder, RunFolder):
        folder = RunFolder(folder)
        folder.path.mkdir(parents=True, exist_ok=True)
    return [cls(model, case, folder) for cls in TABLE if cls.name not in skip and cls.wanted(case)]


__all__ = ["TABLE", "Measurement", "build"]
