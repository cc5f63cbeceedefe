"""Velocity profiles: the mean velocity of the fluid particles in sample boxes stacked over a
height range at one x (the thesis' VELOCITY option of its extraction code, appendix A)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from sphflume.io.output import CsvLog
from sphflume.measure.sampling import bin_means


def box_means(x, z, u, w, x0, x1, edges):
    """Mean (u, w) [m/s] and count of the particles in [x0, x1) × [edges[k], edges[k+1])."""
    return bin_means((x >= x0) & (x < x1), z, edges, u, w)


class VelocityProfiles:
    """Writes ``velocity.csv``: t [s], then u and w [m/s] of every box of every profile
    (columns ``{name}_{k}_u``, ``{name}_{k}_w``, box k = 1 at the bottom; NaN where empty)."""

    def __init__(self, sim, profiles, folder: Path):
        self.profiles = profiles
        dx = sim.case.resolution.dx
        self.boxes = []
        cols = []
        for vp in profiles:
            half = 0.5 * (vp.width if vp.width is not None else 2.0 * dx)
            self.boxes.append((vp.x - half, vp.x + half, np.linspace(vp.z[0], vp.z[1], vp.boxes + 1)))
            cols += [f"{vp.name}_{k + 1}_{c}" for k in range(vp.boxes) for c in ("u", "w")]
        self.log = CsvLog(Path(folder) / "velocity.csv", cols)

    def sample(self, sim) -> np.ndarray:
        p = sim.particles
        fl = p.kind == 0
        x, z, u, w = p.x[fl], p.z[fl], p.vx[fl], p.vz[fl]
        out = []
        for x0, x1, edges in self.boxes:
            mu, mw, _ = box_means(x, z, u, w, x0, x1, edges)
            out.append(np.stack([mu, mw], 1).ravel())
        return np.concatenate(out)

    def __call__(self, sim) -> None:
        self.log.row(sim.t, self.sample(sim), ".5f")

    def close(self) -> None:
        self.log.close()
