"""Overtopping: the volume of water that has crossed a section (a seawall's crest) and the
discharge over it.

V(t) = (N₊(t) − N₊(0))·m/ρ0 [m³ per m width], N₊ the number of fluid particles beyond the
section (x > x_c): net volume crossed towards +x since t = 0, counted exactly (every particle
carries the same mass; m/ρ0 is its volume at rest, so V is the volume the water would have at
rest). Q = dV/dt [m³/s per m], central differences between samples (one-sided at the ends),
written when the run closes; during the run the file holds V and the last one-sided Q.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from sphflume.io.output import CsvLog, read_series


class OvertoppingLog:
    """Writes ``overtopping.csv``: t [s], then ``{name}_V`` [m³/m] and ``{name}_Q`` [m³/s/m]."""

    def __init__(self, sim, sections, folder: Path):
        self.x = np.array([s.x for s in sections], float)
        self.names = [s.name for s in sections]
        self.vol = sim.params.mass / sim.params.rho0
        self.path = Path(folder) / "overtopping.csv"
        self.log = CsvLog(self.path, [f"{n}_{c}" for n in self.names for c in ("V", "Q")])
        self.n0 = None
        self.t, self.V = [], []

    def volumes(self, sim) -> np.ndarray:
        p = sim.particles
        xf = p.x[p.kind == 0]
        n = np.array([(xf > xc).sum() for xc in self.x], float)
        if self.n0 is None:
            self.n0 = n
        return (n - self.n0) * self.vol

    def __call__(self, sim) -> None:
        V = self.volumes(sim)
        Q = (V - self.V[-1]) / (sim.t - self.t[-1]) if self.t and sim.t > self.t[-1] else np.zeros_like(V)
        self.t.append(sim.t)
        self.V.append(V)
        self.log.row(sim.t, np.stack([V, Q], 1).ravel(), ".7g")

    def close(self) -> None:
        self.log.close()
        if len(self.t) < 2:
            return
        t, V = np.array(self.t), np.array(self.V)
        Q = np.gradient(V, t, axis=0)
        cols = [f"{n}_{c}" for n in self.names for c in ("V", "Q")]
        log = CsvLog(self.path, cols)
        for k in range(t.size):
            log.row(t[k], np.stack([V[k], Q[k]], 1).ravel(), ".7g")
        log.close()


read_overtopping = read_series  # (column names after t, rows) of an overtopping.csv
