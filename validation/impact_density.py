"""Where the water's density departs from ρ0 during an impact, and by how much: the < 1 % row.

    python validation/impact_density.py RUN [--from T0] [--to T1] [--limit 0.01] [--x-range X0 X1]

For each frame of the run in [T0, T1]: the fluid particles that count as water (a fluid fraction
Σ VⱼW ≥ ``measure.density.BULK_FRACTION``, as ``density.csv``'s ``bulk_variation``), their
largest |ρ − ρ0|/ρ0, how many of them exceed the limit, the 99.9th percentile, and where the
largest one is and how fast it moved one frame before (|v|/c0: a water hammer's Δρ/ρ0 = ΔU/c0).
The frames are the run's own (positions, velocities, densities by particle id), so nothing is
re-run: each frame is loaded into the case's model (``Model.load_frame``, as ``sphflume
remeasure`` does), which interpolates the fraction; h, ρ0 and c0 are the model's.
"""
from __future__ import annotations

import argparse

import numpy as np

from sphflume.engine.model import Model
from sphflume.engine.particles import FLUID
from sphflume.experiments.common import case_of
from sphflume.io.results import Run
from sphflume.measure.density import BULK_FRACTION
from sphflume.setup import geometry


def frame_density(run: Run, model: Model, k: int):
    """(water mask, |ρ−ρ0|/ρ0, positions N×2, velocities N×2, ids) of the fluid in frame k, its
    fluid fraction interpolated by the case's own model (as ``measure.density.bulk_variation``)."""
    t, _ = run.frames[k]
    f = run.frame(k)
    pts, v = f["points"], f["velocity"]
    model.load_frame(*(np.ascontiguousarray(c, np.float64) for c in (pts[:, 0], pts[:, 2], v[:, 0], v[:, 2],
                                                                      f["density"])),
                     f["type"], model.params.mass, t=t, case_order=True)
    fl = f["type"] == FLUID
    x, z = pts[fl, 0], pts[fl, 2]
    frac = model.interpolate(x, z, ("fraction",))["fraction"]
    return (frac >= BULK_FRACTION, np.abs(f["density"][fl] / model.params.rho0 - 1.0), np.column_stack([x, z]),
            v[fl][:, [0, 2]], f["id"][fl])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--from", dest="t0", type=float, default=0.0)
    ap.add_argument("--to", dest="t1", type=float, default=np.inf)
    ap.add_argument("--limit", type=float, default=0.01, help="the variation counted (default 1 %%)")
    ap.add_argument("--x-range", nargs=2, type=float, default=(-np.inf, np.inf), metavar=("X0", "X1"),
                    help="only the water in X0 ≤ x ≤ X1 [m] (for example the face a bore strikes)")
    a = ap.parse_args()
    run = Run(a.run)
    case = case_of(run)  # run.json's parameters are written when a sitting ends; the case is there from its start
    model = Model(case)
    h, g, c0 = model.params.h, model.params.g, model.params.c0
    depth = case.eos.depth if case.eos.depth is not None else geometry.fluid_depth(case)  # as c0's
    print(f"{a.run}: c0 = {c0:.2f} m/s, h = {h} m; at rest a depth d reads g·d/c0² "
          f"({g * depth / c0 ** 2:.2%} at the case's {depth} m)")
    print("  t [s]  water  max      >limit  >3 %   p99.9    where (x, z) [m]    |v| one frame before /c0")
    prev = None
    for k, (t, _) in enumerate(run.frames):
        if t < a.t0 - 1e-9 or t > a.t1 + 1e-9:
            prev = None
            continue
        water, dev, pos, vel, ids = frame_density(run, model, k)
        water &= (pos[:, 0] >= a.x_range[0]) & (pos[:, 0] <= a.x_range[1])
        dw = dev[water]
        if not dw.size:
            print(f"  {t:5.2f}  no water in x = {a.x_range[0]} … {a.x_range[1]} m")
            prev = None
            continue
        i = np.flatnonzero(water)[np.argmax(dw)]
        speed = np.hypot(*vel[i])
        if prev is not None:  # the same particle's speed a frame earlier, by id
            pids, pvel = prev
            j = np.searchsorted(pids, ids[i])
            if j < pids.size and pids[j] == ids[i]:
                speed = np.hypot(*pvel[j])
        srt = np.argsort(ids)
        prev = (ids[srt], vel[srt])
        print(f"  {t:5.2f}  {water.sum():6d} {dw.max():7.2%} {np.sum(dw > a.limit):6d} "
              f"{np.sum(dw > 0.03):5d} {np.quantile(dw, 0.999):7.2%}   ({pos[i, 0]:.3f}, {pos[i, 1]:.3f})"
              f"      {speed / c0:.3f}")


if __name__ == "__main__":
    main()
