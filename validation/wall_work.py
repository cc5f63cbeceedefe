"""Where the walls' pressure does work on the fluid: read from a run's checkpoint (its last saved
state), or from its frame nearest t = T [s] (``--at``).

    python validation/wall_work.py RUN [--at T] [--x0 X0 --x1 X1] [--threads N]

A fixed wall does no work on the water in the continuum (p v·n = 0 on it), and between two
fluid particles the symmetric pressure term and continuity exchange kinetic and internal energy
exactly. What is left of the pressure term's power (``Model.power_terms``' ``pressure`` once the
boards stop) is the fluid–wall pairs'. For fluid particle i and wall particle j, with
Pₖ = pₖ/ρₖ², ∇ᵢWᵢⱼ = fw·xᵢⱼ and mⱼ = Vⱼρⱼ, the pair's share of dEᵢ/dt = mᵢ(vᵢ·aᵢ + Pᵢ dρᵢ/dt) is

    mᵢmⱼ[−(Pᵢ + Pⱼ) vᵢ·∇W] + mᵢPᵢρᵢVⱼ (vᵢ − vⱼ)·∇W
      = −mᵢmⱼ Pⱼ vᵢ·∇W          the wall's pressure on the moving fluid
        − mᵢPᵢρᵢVⱼ vⱼ·∇W        the wall's velocity (mDBC's mirrored one) in the fluid's continuity
        + mᵢPᵢ(ρᵢVⱼ − mⱼ) vᵢ·∇W  what ρᵢ ≠ ρⱼ leaves of the fluid's own pressure

(eqs 3-12, 3-13 as ``physics.equations`` writes them). A true mirror image (every wall particle
the reflection of a fluid particle, with its pressure and mirrored velocity) makes the sum
vanish pair by pair; mDBC's wall is a fixed lattice whose pressure is the fluid's *extrapolated*
(linearly continued, not mirrored) and whose velocity is mirrored. The script prints the three
parts over the window x0…x1 [m] and over the fluid, and by rows above the bed in the window, and
checks their sum against ``Model.power_terms``.
"""
import math

import numba as nb
import numpy as np

import run_state
from sphflume.engine import loops
from sphflume.engine.particles import FLUID
from sphflume.physics import kernels


def build_pass(kernel_name: str):
    """A compiled pass: per fluid particle, the three parts [W/m] of its fluid–wall pairs' power
    (module docstring) into out[0…2]."""
    kf = loops.jit_formula(kernels.get(kernel_name).f)

    @nb.njit(inline="always")
    def visit(acc, j, dx, dz, r2, d):
        a, b, c = acc
        prm, kind, vxi, vzi, pri, rhoi, vx, vz, pr2, vol, rho = d
        if kind[j] == FLUID:
            return acc
        fw = kf(math.sqrt(r2), prm.h)
        mj = vol[j] * rho[j]
        vi_gw = (vxi * dx + vzi * dz) * fw
        vj_gw = (vx[j] * dx + vz[j] * dz) * fw
        return (a - mj * pr2[j] * vi_gw, b - pri * rhoi * vol[j] * vj_gw, c + pri * (rhoi * vol[j] - mj) * vi_gw)

    walk = loops.neighbour_walk(visit, False)

    @nb.njit(parallel=True)
    def wall_pass(prm, x, z, vx, vz, rho, kind, pr2, vol, cell_start, keys, ncx, out):
        for i in nb.prange(x.size):
            out[0, i] = out[1, i] = out[2, i] = 0.0
            if kind[i] != FLUID:
                continue
            cx, cz = loops.cell_of(keys, i, ncx)
            a, b, c = walk(x[i], z[i], cx, cz, i, prm.r2max, x, z, kind, cell_start, ncx, (0.0, 0.0, 0.0),
                           (prm, kind, vx[i], vz[i], pr2[i], rho[i], vx, vz, pr2, vol, rho))
            out[0, i] = prm.mass * a
            out[1, i] = prm.mass * b
            out[2, i] = prm.mass * c

    return wall_pass


def main():
    a = run_state.arguments(__doc__)
    case, model, t = run_state.load(a.run, a.at)
    if model.loops.exchanges_mass or case.scheme.riemann != "none":
        raise SystemExit("wall_work.py reads the classical pair terms (riemann = 'none') only")
    p = model.particles
    total = model.power_terms()["pressure"]  # refreshes (sorts): every mask is taken after it
    c = model.cells
    out = np.zeros((3, p.n))
    build_pass(case.scheme.kernel)(model.params, p.x, p.z, p.vx, p.vz, p.rho, p.kind, model.pr2, model.vol,
                                   c.cell_start, model.keys_sorted, c.grid.ncx, out)
    fl = p.kind == FLUID
    parts = out[:, fl]
    print(f"{a.run}: t = {t:.4g} s; the pressure term's power on the fluid {total:.4g} W/m, "
          f"its fluid–wall pairs' {parts.sum():.4g} W/m (the rest is the fluid's own pairs: round-off, "
          "or a board still moving)")
    names = ("wall pressure × fluid velocity", "wall velocity in continuity", "ρᵢ ≠ ρⱼ")
    print("| over | " + " | ".join(names) + " | sum [W/m] |")
    print("|---|---:|---:|---:|---:|")
    x = p.x[fl]
    win = (x >= a.x0) & (x <= a.x1)
    for label, s in (("window", win), ("all fluid", np.ones_like(win))):
        print(f"| {label} | " + " | ".join(f"{parts[k][s].sum():.4g}" for k in range(3)) +
              f" | {parts[:, s].sum():.4g} |")
    rows = run_state.rows_above_bed(x, p.z[fl], case.resolution.dx)
    print("| rows above the bed (window) | particles | " + " | ".join(names) + " |")
    print("|---:|---:|---:|---:|---:|")
    for lo, hi in ((0, 0), (1, 1), (2, 3), (4, 7), (8, 10 ** 6)):
        s = win & (rows >= lo) & (rows <= hi)
        if s.any():
            print(f"| {lo}–{hi if hi < 10 ** 6 else 'top'} | {s.sum()} | " +
                  " | ".join(f"{parts[k][s].sum():.4g}" for k in range(3)) + " |")


if __name__ == "__main__":
    main()
