"""Forces on structures: the sum of the fluid's forces on a solid's boundary particles.

Each boundary particle carries, from the last force evaluation, the reaction to the pressure
and viscous terms it exerted on its fluid neighbours (``loops``): summed over a solid, that is
the fluid's force on the solid [N per m width]. (The thesis' sampling-volume method, eqs 5-1 …
5-5, is the other way, to come with issue 3's sampling columns.)
"""
from __future__ import annotations

from pathlib import Path

from .output import CsvLog, read_series


def solid_force(sim, solid: int) -> tuple[float, float]:
    """(Fx, Fz) [N/m] of the fluid on ``case.solids[solid]`` at the last force evaluation."""
    p, r = sim.particles, sim.rates
    mine = p.solid == solid
    m = sim.params.mass
    return float(m * r.ax[mine].sum()), float(m * r.az[mine].sum())


class ForceLog:
    """Writes ``forces.csv``: t [s], then Fx and Fz [N/m] of each force probe."""

    def __init__(self, probes, folder: Path):
        self.probes = probes
        self.log = CsvLog(Path(folder) / "forces.csv", [f"{p.name}_{c}" for p in probes for c in ("Fx", "Fz")])

    def __call__(self, sim) -> None:
        vals = []
        for pr in self.probes:
            vals += solid_force(sim, pr.solid)
        self.log.row(sim.t, vals, ".4f")

    def close(self) -> None:
        self.log.close()


read_forces = read_series  # (column names after t, rows) of a forces.csv
