"""Forces on structures [N per m width, or on a width b], two ways.

``boundary``: each boundary particle carries, from the last force evaluation, the reaction to
the pressure and viscous terms it exerted on its fluid neighbours (``loops``); summed over a
solid, that is the fluid's force on the solid.

``sampling``: the thesis' sampling-volume method (§5.3, eqs 5-1 … 5-5). In axes turned to the
face — q = (r − a)·n across it, s = (r − a)·t along it (eqs 5-4, 5-5 with the origin at the
face's end a) — a column of boxes Δq × Δs centred at q = offset is stacked along the face (by default
2h × 2dz centred h off it: after an impact the water stands about h off a DBC wall);
each box's arithmetic mean particle pressure p̄ acts on its length Δs of the face (eqs 5-1,
5-2), along −n. Boxes with no particle (dry) carry nothing. Because a box centred off the
face reads the pressure there, not on the face, a second column at twice the offset is read
too and p̄ is extrapolated linearly to q = 0 (``extrapolate``, on by default; off gives the
thesis' plain method, which reads low by ≈ ρ g n_z·offset in still water).
"""
from __future__ import annotations


import numpy as np

from sphflume.engine.particles import FLUID
from sphflume.io.output import read_series
from sphflume.measure.base import Measurement
from sphflume.measure.sampling import bin_means
from sphflume.setup.faces import face_of, faces, nearest_face


def column_means(q, s, p, offset, dq, edges):
    """Mean pressure [Pa] of the particles in each box [offset ± dq/2] × [edges[k], edges[k+1]]
    (NaN where a box is empty)."""
    mean, _ = bin_means(np.abs(q - offset) <= 0.5 * dq, s, edges, p)
    return mean


class SamplingColumn:
    """The sampling-volume force on one face (see the module docstring)."""

    def __init__(self, case, k: int, probe):
        self.face = f = face_of(case, f"forces[{k}].face", probe.solid, probe.face)
        dz = case.resolution.spacing_z
        # by default the column spans [0, 2h] off the face: DBC's wall particles keep the water
        # about h off their row after an impact (0.030–0.037 m at h = 0.03 on Ramsden's wall), where
        # a column dx off the face and 2dx across read nothing, while still water lies at the face;
        # 2h across holds ≈ 8 particles a box at h = 2dx, which tames the pressure noise the
        # extrapolation doubles (tests/test_forces.py; validation/RESULTS.md)
        h = case.resolution.h
        self.offset = probe.offset if probe.offset is not None else h
        self.dq, ds = probe.box if probe.box is not None else (2.0 * h, 2.0 * dz)
        s0, s1 = 0.0, f.length
        if probe.z is not None and abs(f.t[1]) > 1e-9:
            a, b = sorted(((probe.z[0] - f.a[1]) / f.t[1], (probe.z[1] - f.a[1]) / f.t[1]))
            s0, s1 = max(s0, a), min(s1, b)
        n = max(1, int(round((s1 - s0) / ds)))
        self.edges = np.linspace(s0, s1, n + 1)
        self.extrapolate = probe.extrapolate is not False

    def pressures(self, model) -> np.ndarray:
        """Pressure [Pa] the face carries at each box along it."""
        p, f = model.particles, self.face
        fl = p.kind == FLUID
        rx, rz = p.x[fl] - f.a[0], p.z[fl] - f.a[1]
        q = rx * f.n[0] + rz * f.n[1]
        s = rx * f.t[0] + rz * f.t[1]
        pr = model.pressure()[fl]
        p1 = column_means(q, s, pr, self.offset, self.dq, self.edges)
        if self.extrapolate:
            p2 = column_means(q, s, pr, 2.0 * self.offset, self.dq, self.edges)
            p1 = np.where(np.isfinite(p2), 2.0 * p1 - p2, p1)
        return np.nan_to_num(p1, nan=0.0)

    def force(self, model) -> tuple[float, float]:
        """(Fx, Fz) [N/m] on the face: Σ p̄ Δs along −n (eqs 5-1, 5-2)."""
        F = float(np.sum(self.pressures(model) * np.diff(self.edges)))
        return -F * self.face.n[0], -F * self.face.n[1]


def _face_part(case, probe):
    """The selector of a boundary force on one face: the solid's particles (or wall pieces)
    nearer to that face than to its others (the faces built once, not at every sample)."""
    fs, name = faces(case.solids[probe.solid]), probe.face
    return lambda x, z: nearest_face(fs, name, x, z)


class ForceLog(Measurement):
    """Writes ``forces.csv``: t [s], then Fx and Fz [N] of each force probe (per metre width,
    times the probe's ``width``)."""
    name = "forces"

    @classmethod
    def wanted(cls, case):
        return bool(case.forces)

    def __init__(self, model, case, folder):
        super().__init__(model, case, folder)
        self.interval = case.interval("force")
        self.probes = probes = case.forces
        self.columns = [SamplingColumn(case, k, pr) if pr.method == "sampling" else None
                        for k, pr in enumerate(probes)]
        self.parts = [_face_part(case, pr) if pr.method == "boundary" and pr.face is not None else None
                      for pr in probes]
        self.log = folder.csv("forces.csv", [f"{p.name}_{c}" for p in probes for c in ("Fx", "Fz")])

    def sample(self, model, t: float) -> None:
        vals = []
        for pr, col, part in zip(self.probes, self.columns, self.parts):
            fx, fz = model.solid_force(pr.solid, part) if col is None else col.force(model)
            vals += [fx * pr.width, fz * pr.width]
        self.log.row(t, vals, ".4f")

    def close(self, model, t, status) -> None:
        self.log.close()


read_forces = read_series  # (column names after t, rows) of a forces.csv
