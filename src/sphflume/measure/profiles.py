"""Velocity profiles: the mean velocity of the fluid particles in sample boxes stacked over a
height range at one x (the thesis' VELOCITY option of its extraction code, appendix A)."""
from __future__ import annotations


import numpy as np

from sphflume.measure.base import Measurement
from sphflume.measure.sampling import bin_means
from sphflume.engine.particles import FLUID


def box_means(x, z, u, w, x0, x1, edges):
    """Mean (u, w) [m/s] and count of the particles in [x0, x1) × [edges[k], edges[k+1])."""
    return bin_means((x >= x0) & (x < x1), z, edges, u, w)


class VelocityProfiles(Measurement):
    """Writes ``velocity.csv``: t [s], then u and w [m/s] of every box of every profile
    (columns ``{name}_{k}_u``, ``{name}_{k}_w``, box k = 1 at the bottom; NaN where empty)."""
    name = "velocity"

    @classmethod
    def wanted(cls, case):
        return bool(case.velocity_profiles)

    def __init__(self, model, case, folder):
        super().__init__(model, case, folder)
        self.interval = case.interval("velocity")
        self.profiles = profiles = case.velocity_profiles
        dx = case.resolution.dx
        self.boxes = []
        cols = []
        for vp in profiles:
            half = 0.5 * (vp.width if vp.width is not None else 2.0 * dx)
            self.boxes.append((vp.x - half, vp.x + half, np.linspace(vp.z[0], vp.z[1], vp.boxes + 1)))
            cols += [f"{vp.name}_{k + 1}_{c}" for k in range(vp.boxes) for c in ("u", "w")]
        self.log = folder.csv("velocity.csv", cols)

    def profiles_now(self, model) -> np.ndarray:
        """Mean u, w [m/s] of every box now."""
        p = model.particles
        fl = p.kind == FLUID
        x, z, u, w = p.x[fl], p.z[fl], p.vx[fl], p.vz[fl]
        out = []
        for x0, x1, edges in self.boxes:
            mu, mw, _ = box_means(x, z, u, w, x0, x1, edges)
            out.append(np.stack([mu, mw], 1).ravel())
        return np.concatenate(out)

    def sample(self, model, t: float) -> None:
        self.log.row(t, self.profiles_now(model), ".5f")

    def close(self, model, t, status) -> None:
        self.log.close()
