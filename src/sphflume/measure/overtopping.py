"""Overtopping: the volume of water that has crossed a section (a seawall's crest) and the
discharge over it.

V(t) = (N₊(t) − N₊(0))·m/ρ0 [m³ per m width], N₊ the number of fluid particles beyond the
section (x > x_c): net volume crossed towards +x since t = 0, counted exactly (every particle
carries the same mass; m/ρ0 is its volume at rest, so V is the volume the water would have at
rest). Q = dV/dt [m³/s per m], central differences between samples (one-sided at the ends),
written when the run closes; during the run the file holds V and the last one-sided Q.
"""
from __future__ import annotations


import numpy as np

from sphflume.io.output import CsvLog, read_series
from sphflume.measure.base import Measurement
from sphflume.engine.particles import FLUID


class OvertoppingLog(Measurement):
    """Writes ``overtopping.csv``: t [s], then ``{name}_V`` [m³/m] and ``{name}_Q`` [m³/s/m]."""
    name = "overtopping"

    @classmethod
    def wanted(cls, case):
        return bool(case.overtopping)

    def __init__(self, model, case, folder):
        super().__init__(model, case, folder)
        self.interval = case.interval("overtopping")
        sections = case.overtopping
        self.x = np.array([s.x for s in sections], float)
        self.names = [s.name for s in sections]
        self.vol = model.params.mass / model.params.rho0
        self.path = self.folder / "overtopping.csv"
        # closing rewrites the file (central differences), so a resume rebuilds it from state()
        self.log = folder.csv("overtopping.csv", [f"{n}_{c}" for n in self.names for c in ("V", "Q")], rebuilt=True)
        self.n0 = None
        self.t, self.V = [], []

    def volumes(self, model) -> np.ndarray:
        p = model.particles
        xf = p.x[p.kind == FLUID]
        n = np.array([(xf > xc).sum() for xc in self.x], float)
        if self.n0 is None:
            self.n0 = n
        return (n - self.n0) * self.vol

    def sample(self, model, t: float) -> None:
        self._row(t, self.volumes(model))

    def _row(self, t: float, V: np.ndarray) -> None:
        Q = (V - self.V[-1]) / (t - self.t[-1]) if self.t and t > self.t[-1] else np.zeros_like(V)
        self.t.append(t)
        self.V.append(V)
        self.log.row(t, np.stack([V, Q], 1).ravel(), ".7g")

    def state(self) -> dict:
        return {"n0": None if self.n0 is None else self.n0.tolist(), "t": list(self.t),
                "V": [v.tolist() for v in self.V]}

    def restore(self, state: dict) -> None:
        self.n0 = None if state["n0"] is None else np.array(state["n0"], float)
        self.t, self.V = [], []
        for t, V in zip(state["t"], state["V"]):  # the rows as the run wrote them
            self._row(t, np.array(V, float))

    def close(self, model, t, status) -> None:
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
