"""How much of a run's motion, and of its viscous loss, is at the particle scale: read from the
run's checkpoint (its last saved state), or from its frame nearest t = T [s] (``--at``: positions,
velocities and densities of every particle put into the checkpoint's model by particle id).

    python validation/particle_scale.py RUN [--at T] [--x0 X0 --x1 X1] [--threads N]

Each fluid particle's velocity is split into the first-order consistent kernel interpolate of
the fluid's velocity at its position (``Model.interpolate``'s u and w: they reproduce any
linear field, so a wave's resolved motion passes through it) and the residual, the part no
linear field over one kernel support carries. The script prints, over the window x0…x1 [m]
and over the whole fluid: the kinetic energy [J/m] of each part, the rms residual against the rms speed [m/s], and
the viscosity's power [W/m] (``Model.power_terms``) on the state as it is and on the state with
every fluid velocity replaced by its interpolate. The difference of the two powers is the share
the particle-scale residual draws (the power is quadratic in the velocity, so the cross term of
the two parts goes with the residual's share), the residual's rms by rows above the bed in the
window, and the δ-term's power by rows below the surface. A particle-scale zigzag is read at about 0.73 of its rms (the interpolate keeps the
particle's own share of its kernel sum; tests/test_interpolation.py), so the residual is a lower
bound.
"""
import math

import numpy as np

import run_state
from sphflume.engine.model import Model
from sphflume.engine.particles import FLUID


def velocity_interpolates(model: Model) -> tuple[np.ndarray, np.ndarray]:
    """(u, w) [m/s]: the first-order interpolate of the fluid's velocity at every particle (its own
    velocity where no water is about it: a drop)."""
    model.refresh()  # sorted first, so that the points are the particles in their current order
    p = model.particles
    got = model.interpolate(p.x, p.z, ("u", "w"))
    u, w = got["u"], got["w"]
    lone = ~(np.isfinite(u) & np.isfinite(w))
    u[lone], w[lone] = p.vx[lone], p.vz[lone]
    return u, w


def viscous_power(model: Model) -> np.ndarray:
    """m v·a_visc [W/m] of every fluid particle, in the current order (``Model.power_terms``)."""
    return model.power_terms(per_particle=True)["viscous"]


def main():
    a = run_state.arguments(__doc__)
    case, model, t = run_state.load(a.run, a.at)
    p = model.particles
    u, w = velocity_interpolates(model)  # sorts the particles: every mask is taken after it
    fl = p.kind == FLUID
    m = model.params.mass
    vx, vz = p.vx.astype(np.float64), p.vz.astype(np.float64)
    ru, rw = vx - u, vz - w
    x = p.x[fl]
    win = (x >= a.x0) & (x <= a.x1)
    print(f"{a.run}: t = {t:.4g} s, {fl.sum()} fluid particles, window x = {a.x0:g} … {a.x1:g} m "
          f"({win.sum()} particles)")
    print("| over | KE [J/m] | KE of the interpolate | KE of the residual | rms speed [m/s] | rms residual [m/s] |")
    print("|---|---:|---:|---:|---:|---:|")
    for label, s in (("window", win), ("all fluid", np.ones_like(win))):
        def ke(a_, b_):
            return float(0.5 * m * np.sum((a_[fl] ** 2 + b_[fl] ** 2)[s]))
        n = max(int(s.sum()), 1)
        print(f"| {label} | {ke(vx, vz):.5g} | {ke(u, w):.5g} | {ke(ru, rw):.5g} | "
              f"{math.sqrt(ke(vx, vz) * 2 / m / n):.4g} | {math.sqrt(ke(ru, rw) * 2 / m / n):.4g} |")
    # rows above the bed: height over the lowest fluid particle of each dx-wide column
    dx = case.resolution.dx
    rows = run_state.rows_above_bed(x, p.z[fl], dx)
    col = np.floor((x - x.min()) / dx).astype(int)
    rx, rz = ru[fl], rw[fl]
    print("| rows above the bed (window) | particles | rms residual u [mm/s] | rms residual w [mm/s] |")
    print("|---:|---:|---:|---:|")
    top = int(rows[win].max()) if win.any() else 0
    for k in sorted({0, 1, 2, 3, 5} | set(range(10, top + 1, 10)) | {top}):
        s = win & (rows == k)
        if s.any():
            print(f"| {k} | {s.sum()} | {1e3 * math.sqrt(np.mean(rx[s] ** 2)):.3g} | "
                  f"{1e3 * math.sqrt(np.mean(rz[s] ** 2)):.3g} |")
    terms = model.power_terms(per_particle=True)
    pw = terms["viscous"]
    as_is = (float(pw[win].sum()), float(pw.sum()))
    # the δ-term's power by rows below the surface (the column's top particle): where the term
    # moves density, and whether it feeds the fluid energy there (its power is m (p/ρ²) D)
    surf = np.full(col.max() + 1, -np.inf)
    np.maximum.at(surf, col, p.z[fl])
    below = np.rint((surf[col] - p.z[fl]) / dx).astype(int)
    pd = terms["diffusion"]
    print("| δ-term's power [W/m] | top 2 rows | rows 2–5 below the surface | deeper | total |")
    print("|---|---:|---:|---:|---:|")
    for label, s in (("window", win), ("all fluid", np.ones_like(win))):
        parts = [float(pd[s & band].sum()) for band in (below < 2, (below >= 2) & (below <= 5), below > 5)]
        print(f"| {label} | " + " | ".join(f"{v:.4g}" for v in parts) + f" | {float(pd[s].sum()):.4g} |")
    p.vx[fl] = u[fl].astype(p.vx.dtype)
    p.vz[fl] = w[fl].astype(p.vz.dtype)
    # the walls' extrapolated velocities follow the fluid's; the positions have not moved, so
    # the refresh this asks for keeps the particles' order and the masks above hold
    model.moved()
    pw = viscous_power(model)
    smooth = (float(pw[win].sum()), float(pw.sum()))
    print("| viscous power [W/m] | the state | its velocity interpolated | the residual's share |")
    print("|---|---:|---:|---:|")
    for label, k in (("window", 0), ("all fluid", 1)):
        share = 1 - smooth[k] / as_is[k] if as_is[k] else float("nan")
        print(f"| {label} | {as_is[k]:.4g} | {smooth[k]:.4g} | {share:.1%} |")


if __name__ == "__main__":
    main()
