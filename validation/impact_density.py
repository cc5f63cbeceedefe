"""Where the water's density departs from ρ0 during an impact, and by how much: the < 1 % row.

    python validation/impact_density.py RUN [--from T0] [--to T1] [--limit 0.01] [--x-range X0 X1]

For each frame of the run in [T0, T1]: the fluid particles that count as water (a fluid fraction
Σ VⱼW ≥ ``measure.density.BULK_FRACTION``, as ``density.csv``'s ``bulk_variation``), their
largest |ρ − ρ0|/ρ0, how many of them exceed the limit, the 99.9th percentile, and where the
largest one is and how fast it moved one frame before (|v|/c0: a water hammer's Δρ/ρ0 = ΔU/c0).
The frames are the run's own (positions, velocities, densities by particle id), so nothing is
re-run. The fraction is summed here over the frame with the case's kernel (``physics.kernels``),
h, ρ0 and c0 from the run's case.
"""
from __future__ import annotations

import argparse

import numba
import numpy as np

from sphflume.engine.model import speed_of_sound
from sphflume.engine.particles import FLUID
from sphflume.experiments.common import case_of
from sphflume.io.results import Run
from sphflume.measure.density import BULK_FRACTION
from sphflume.physics import kernels
from sphflume.setup import geometry


def fraction_sum(kernel: str):
    """A compiled Σⱼ VⱼW(rᵢⱼ, h) over points (x, z) [m] with volumes vol [m²], with the case's
    kernel (``physics.kernels``, the functions every backend compiles)."""
    kmod = kernels.get(kernel)
    w = numba.njit(kmod.w)
    reach = kmod.SUPPORT

    @numba.njit
    def fractions(x, z, vol, h):
        n = x.size
        cell = reach * h
        x0, z0 = x.min(), z.min()
        nx = int((x.max() - x0) / cell) + 1
        nz = int((z.max() - z0) / cell) + 1
        key = np.empty(n, np.int64)
        for i in range(n):
            key[i] = int((x[i] - x0) / cell) * nz + int((z[i] - z0) / cell)
        order = np.argsort(key)
        start = np.full(nx * nz, -1, np.int64)
        end = np.zeros(nx * nz, np.int64)
        for k in range(n - 1, -1, -1):
            start[key[order[k]]] = k
        for k in range(n):
            end[key[order[k]]] = k + 1
        out = np.zeros(n)
        for i in range(n):
            ci = int((x[i] - x0) / cell)
            cj = int((z[i] - z0) / cell)
            s = 0.0
            for u in range(max(ci - 1, 0), min(ci + 2, nx)):
                for v in range(max(cj - 1, 0), min(cj + 2, nz)):
                    c = u * nz + v
                    if start[c] < 0:
                        continue
                    for k in range(start[c], end[c]):
                        j = order[k]
                        s += vol[j] * w(np.hypot(x[i] - x[j], z[i] - z[j]), h)
            out[i] = s
        return out

    return fractions


def frame_density(run: Run, k: int, rho0: float, mass: float, h: float, fractions):
    """(water mask, |ρ−ρ0|/ρ0, positions N×2, velocities N×2, ids) of the fluid in frame k;
    ``fractions`` from :func:`fraction_sum`."""
    f = run.frame(k)
    fl = f["type"] == FLUID
    x, z = f["points"][fl, 0].copy(), f["points"][fl, 2].copy()
    rho = f["density"][fl]
    frac = fractions(x, z, mass / rho, h)
    return (frac >= BULK_FRACTION, np.abs(rho / rho0 - 1.0), np.column_stack([x, z]),
            f["velocity"][fl][:, [0, 2]], f["id"][fl])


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
    rho0, h, g, c0 = case.fluid.rho0, case.resolution.h, case.fluid.gravity, speed_of_sound(case)
    mass = rho0 * case.resolution.dx ** 2  # [kg/m] one lattice cell of water
    fractions = fraction_sum(case.scheme.kernel)
    depth = case.eos.depth if case.eos.depth is not None else geometry.fluid_depth(case)  # as c0's
    print(f"{a.run}: c0 = {c0:.2f} m/s, h = {h} m; at rest a depth d reads g·d/c0² "
          f"({g * depth / c0 ** 2:.2%} at the case's {depth} m)")
    print("  t [s]  water  max      >limit  >3 %   p99.9    where (x, z) [m]    |v| one frame before /c0")
    prev = None
    for k, (t, _) in enumerate(run.frames):
        if t < a.t0 - 1e-9 or t > a.t1 + 1e-9:
            prev = None
            continue
        water, dev, pos, vel, ids = frame_density(run, k, rho0, mass, h, fractions)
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
