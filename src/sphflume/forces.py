"""Forces on structures: the sum of the fluid's forces on a solid's boundary particles.

Each boundary particle carries, from the last force evaluation, the reaction to the pressure
and viscous terms it exerted on its fluid neighbours (``loops``): summed over a solid, that is
the fluid's force on the solid [N per m width]. (The thesis' sampling-volume method, eqs 5-1 …
5-5, is the other way, to come with issue 3's sampling columns.)
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np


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
        self.path = Path(folder) / "forces.csv"
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._fh = open(self.path, "w", newline="")
        self._csv = csv.writer(self._fh)
        self._csv.writerow(["t"] + [f"{p.name}_{c}" for p in probes for c in ("Fx", "Fz")])

    def __call__(self, sim) -> None:
        vals = [f"{sim.t:.6f}"]
        for pr in self.probes:
            vals += [f"{v:.4f}" for v in solid_force(sim, pr.solid)]
        self._csv.writerow(vals)
        self._fh.flush()

    def close(self) -> None:
        self._fh.close()


def read_forces(path) -> tuple[list[str], np.ndarray]:
    """(column names after t, rows) of a forces.csv."""
    with open(path) as fh:
        names = fh.readline().strip().split(",")[1:]
    return names, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
