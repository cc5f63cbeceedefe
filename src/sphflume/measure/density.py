"""The fluid's density variation over time: max |ρ − ρ0|/ρ0 over the fluid particles, the
thesis' table 6-1 check (Monaghan's < 1 %), as a record, so that a report can read it where it
matters (at an impact) rather than only over the whole run.

Each row holds, in ``max_variation``, the largest value the stability watch saw at any step
since the previous row (the watch checks every step), not the value at the sampling instant: a
spike between two samples is kept. ``bulk_variation`` is the largest at the sampling instant
over the water only: the fluid particles with at least ``BULK_FRACTION`` of a kernel of fluid
around them. That leaves out films, sheets and drops, whose SPH density (continuity over one to
five neighbours) is not the water's compressibility, which the < 1 % check is about: in the
Hsiao & Lin wall-law preview the all-fluid value at the impact is 10.9 %, a sheet of five
particles behind the seawall, while the water, the face's impact included, reads 1.2 %
(validation/RESULTS.md, "Where the wall law's density at the impact comes from").
"""
from __future__ import annotations

import numpy as np

from sphflume.engine.particles import FLUID
from sphflume.measure.base import Measurement

#: Fluid fraction Σ VⱼW (fluid only) a particle needs to count as water: at rest the row next to
#: a wall reads 0.68 and the surface row 0.69 (Hsiao & Lin preview), a thinning sheet 0.5 or
#: less, a lone drop 0.14 (W(0)·dx² at h = 2dx).
BULK_FRACTION = 0.6


def bulk_variation(model, rho0: float) -> float:
    """max |ρ − ρ0|/ρ0 [-] over the fluid particles with a fluid fraction ≥ ``BULK_FRACTION``
    (NaN if there are none). Refreshes the model first (a refresh sorts the particles: the
    indices are taken after it)."""
    model.refresh()
    p = model.particles
    fl = np.flatnonzero(p.kind == FLUID)
    if not fl.size:
        return float("nan")
    frac = model.interpolate(p.x[fl], p.z[fl], ("fraction",))["fraction"]
    water = frac >= BULK_FRACTION
    return float(np.abs(p.rho[fl[water]] / rho0 - 1.0).max()) if water.any() else float("nan")


class DensityLog(Measurement):
    """Writes ``density.csv``: t [s], ``max_variation`` [-] (fluid, since the previous row),
    ``bulk_variation`` [-] (the water, at the row's instant)."""
    name = "density"
    needs_refresh = True  # the water-only reading's fraction pass needs the current cell list

    @classmethod
    def wanted(cls, case):
        return True  # every run: from the watch's own per-step check, and one fraction pass a sample

    def __init__(self, model, case, folder):
        super().__init__(model, case, folder)
        self.interval = case.gauge_interval or case.time.output_interval
        self.log = folder.csv("density.csv", ["max_variation", "bulk_variation"])

    def sample(self, model, t: float) -> None:
        w = model.watch
        self.log.row(t, [w.since_sample, bulk_variation(model, w.rho0)], ".6g")
        w.since_sample = w.density_variation  # the next row starts from the state now
