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
checks their sum against ``Model.power_terms``. With mDBC each part is also split by the wall
particle's ghost: full (its support at least half in the water) or thin (a film, a jet, a splash).

On a run with mDBC's ``wall_state = "pairwise"`` each wall particle j shows fluid particle i its
own image (``physics.mdbc``: velocity vᵢ′ mirrored, pressure pᵢ + ρᵢ g (zᵢ − zⱼ), ρⱼ = ρᵢ,
mⱼ = mᵢ), so the third part vanishes and the first splits in two: the parts printed are then

    −mᵢmⱼ Pᵢ (vᵢ + vᵢ′)·∇W         the image's own pressure (zero pair by pair for motion normal to
                                    the wall; along it, the lattice's share: a staircase's steps)
    −mᵢmⱼ (Pᵢ′ − Pᵢ) vᵢ·∇W         gravity's term, Pᵢ′ = max(Pᵢ + g(zᵢ − zⱼ)/ρᵢ, 0): no potential force
    0                              (ρᵢ = ρⱼ; a board, not a fixed wall, keeps the ghost-state parts)
"""
import math

import numba as nb
import numpy as np

import run_state
from sphflume.engine import loops
from sphflume.engine.particles import FIXED, FLUID
from sphflume.physics import kernels, mdbc


#: A wall particle's ghost is "thin" where the fluid fraction Σ Vⱼ Wⱼ there is below this: its
#: support is less than half full (a film, a jet, a splash, or the surface passing over it).
THIN_GHOST = 0.5


#: The three parts' names (module docstring), for each wall state.
PARTS = {False: ("wall pressure × fluid velocity", "wall velocity in continuity", "ρᵢ ≠ ρⱼ"),
         True: ("image pressure pᵢ (momentum and continuity)", "gravity's term ρg dz", "ρᵢ ≠ ρⱼ (the boards only)")}


def build_pass(kernel_name: str, pairwise: bool = False, slip: int = mdbc.FREE_SLIP):
    """A compiled pass: per fluid particle, the three parts [W/m] of its fluid–wall pairs' power
    (module docstring) into out[0…2] from wall particles whose ghost is full (fill ≥ THIN_GHOST)
    and into out[3…5] from those whose ghost is thin; ``fill`` [-]: each particle's ghost fill.
    With ``pairwise`` the parts of a pairwise wall state (slip mode ``slip``), from the ghost
    offsets (gox, goz) [m] that give each wall particle's normal."""
    kf = loops.jit_formula(kernels.get(kernel_name).f)
    image_velocity = loops.jit_formula(mdbc.image_velocity)
    image_pr2 = loops.jit_formula(mdbc.image_pr2)

    @nb.njit(inline="always")
    def visit(acc, j, dx, dz, r2, d):
        a, b, c, ta, tb, tc = acc
        prm, kind, vxi, vzi, pri, rhoi, vx, vz, pr2, vol, rho, fill, gox, goz = d
        if kind[j] == FLUID:
            return acc
        fw = kf(math.sqrt(r2), prm.h)
        vi_gw = (vxi * dx + vzi * dz) * fw
        if pairwise and kind[j] == FIXED and (gox[j] != 0.0 or goz[j] != 0.0):  # as engine.loops
            ix, iz = image_velocity(slip, vxi, vzi, gox[j], goz[j])
            m = prm.mass  # the image's mass: Vⱼρⱼ = (m/ρᵢ)ρᵢ
            da = -m * pri * (vi_gw + (ix * dx + iz * dz) * fw)
            db = -m * (image_pr2(pri, rhoi, prm.g, dz) - pri) * vi_gw
            dc = 0.0
        else:
            mj = vol[j] * rho[j]
            vj_gw = (vx[j] * dx + vz[j] * dz) * fw
            da, db, dc = -mj * pr2[j] * vi_gw, -pri * rhoi * vol[j] * vj_gw, pri * (rhoi * vol[j] - mj) * vi_gw
        if fill[j] < THIN_GHOST:
            return (a, b, c, ta + da, tb + db, tc + dc)
        return (a + da, b + db, c + dc, ta, tb, tc)

    walk = loops.neighbour_walk(visit, False)

    @nb.njit(parallel=True)
    def wall_pass(prm, x, z, vx, vz, rho, kind, pr2, vol, fill, gox, goz, cell_start, keys, ncx, out):
        for i in nb.prange(x.size):
            for k in range(6):
                out[k, i] = 0.0
            if kind[i] != FLUID:
                continue
            cx, cz = loops.cell_of(keys, i, ncx)
            acc = walk(x[i], z[i], cx, cz, i, prm.r2max, x, z, kind, cell_start, ncx,
                       (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
                       (prm, kind, vx[i], vz[i], pr2[i], rho[i], vx, vz, pr2, vol, rho, fill, gox, goz))
            for k in range(6):
                out[k, i] = prm.mass * acc[k]

    return wall_pass


def ghost_fill(model) -> np.ndarray:
    """Fluid fraction Σ Vⱼ Wⱼ [-] over the fluid at each particle's ghost node (1 where a wall
    particle's ghost lies inside the water; for fluid and interior particles, 1)."""
    p, c, g = model.particles, model.cells, model.cells.grid
    gx, gz = p.row("ghost_x"), p.row("ghost_z")
    out = np.ones(p.n)
    wall = (p.kind != FLUID) & ((gx != 0.0) | (gz != 0.0))
    f = np.zeros(int(wall.sum()))
    model.loops.fraction(model.params, p.x[wall] + gx[wall], p.z[wall] + gz[wall], p.x, p.z, p.kind, model.vol,
                         c.cell_start, g.x0, g.z0, 1.0 / g.cell, g.ncx, g.ncz, f)
    out[wall] = f
    return out


def main():
    a = run_state.arguments(__doc__)
    case, model, t = run_state.load(a.run, a.at)
    if model.loops.exchanges_mass or case.scheme.riemann != "none":
        raise SystemExit("wall_work.py reads the classical pair terms (riemann = 'none') only")
    p = model.particles
    total = model.power_terms()["pressure"]  # refreshes (sorts): every mask is taken after it
    c = model.cells
    out = np.zeros((6, p.n))
    fill = ghost_fill(model) if case.scheme.boundary == "mdbc" else np.ones(p.n)
    pairwise, slip = model.boundary.pair_image  # as the run's own pair loop was built
    gox, goz = model.pair_ghosts()
    build_pass(case.scheme.kernel, pairwise, slip)(model.params, p.x, p.z, p.vx, p.vz, p.rho, p.kind, model.pr2,
                                                   model.vol, fill, gox, goz, c.cell_start, model.keys_sorted,
                                                   c.grid.ncx, out)
    fl = p.kind == FLUID
    by_fill = out[:, fl]
    parts = by_fill[:3] + by_fill[3:]
    print(f"{a.run}: t = {t:.4g} s; the pressure term's power on the fluid {total:.4g} W/m, "
          f"its fluid–wall pairs' {parts.sum():.4g} W/m (the rest is the fluid's own pairs: round-off, "
          "or a board still moving)")
    names = PARTS[pairwise]
    print("| over | " + " | ".join(names) + " | sum [W/m] |")
    print("|---|---:|---:|---:|---:|")
    x = p.x[fl]
    win = (x >= a.x0) & (x <= a.x1)
    for label, s in (("window", win), ("all fluid", np.ones_like(win))):
        print(f"| {label} | " + " | ".join(f"{parts[k][s].sum():.4g}" for k in range(3)) +
              f" | {parts[:, s].sum():.4g} |")
    for label, k in (("window, wall particles with a full ghost", 0), (f"window, a thin ghost (fill < {THIN_GHOST})", 3)):
        print(f"| {label} | " + " | ".join(f"{by_fill[k + m][win].sum():.4g}" for m in range(3)) +
              f" | {by_fill[k:k + 3, win].sum():.4g} |")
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
