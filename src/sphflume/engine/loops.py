"""Compiled particle loops (Numba, parallel over particles).

The loops only gather neighbours and call the formulas of ``kernels``, ``eos``,
``equations``, ``viscosity`` and ``diffusion``. Which formulas are called is fixed when the
loops are built (:func:`build`), so no option is tested per pair: the chosen functions are
compile-time constants of the closure and LLVM inlines them.

Particles must be sorted by cell (``neighbours``): the candidate neighbours of a particle in
cell (ix, iz) are, for each of the rows iz−R … iz+R (R = ``neighbours.REACH``), the contiguous
run ``cell_start[row + ix − R] : cell_start[row + ix + R + 1]``.
"""
from __future__ import annotations

import math
import types
from collections import namedtuple
from functools import lru_cache

import numba as nb
import numpy as np

from sphflume.physics import diffusion, eos, equations, interpolation, kernels, mdbc, viscosity
from sphflume.engine.neighbours import REACH as R
from sphflume.engine.particles import FIXED, FLUID, MOVING

# fastmath without 'nnan'/'ninf': sums may be reassociated (neighbour order is arbitrary anyway)
# and divisions by loop constants become multiplications, but NaN and infinity still propagate
# to the stability watch. Measured: interact 12.4 → 9.0 ms at 86k particles (bench/RESULTS.md).
OPTS = dict(error_model="numpy", nogil=True, fastmath={"arcp", "contract", "reassoc", "nsz"})

#: Constants of a run, computed once (all SI): h, particle mass, ρ0, B, γ, c0, g, α, ν,
#: η² = 0.01h², δ, Smagorinsky Cs, blending CI, Δ = particle spacing, (support·h)².
Params = namedtuple("Params", "h mass rho0 b gamma c0 g alpha nu eta2 delta cs_sps ci_sps dp r2max")


@lru_cache(maxsize=None)
def _jit(fn):
    """Compile a plain formula function, and the plain formula functions it calls."""
    g = dict(fn.__globals__)
    for name in fn.__code__.co_names:
        obj = g.get(name)
        if isinstance(obj, types.FunctionType) and obj.__module__.startswith("sphflume."):
            g[name] = _jit(obj)
    fresh = types.FunctionType(fn.__code__, g, fn.__name__, fn.__defaults__, fn.__closure__)
    return nb.njit(**OPTS)(fresh)


_eos_pressure = _jit(eos.pressure)
_eos_sound = _jit(eos.sound_speed_at_pressure)
_mdbc_density = _jit(mdbc.boundary_density)
_first_order = _jit(interpolation.first_order)
_mdbc_velocity = _jit(mdbc.wall_velocity)


@nb.njit(**OPTS)
def row_run(cell_start, cx, cz, ncx, rz):
    """Candidate neighbours in grid row cz + rz of a particle in cell (cx, cz): the particles of
    cells cx − R … cx + R of that row, one contiguous run [start, end)."""
    row = (cz + rz) * ncx + cx
    return cell_start[row - R], cell_start[row + R + 1]


@nb.njit(parallel=True, **OPTS)
def state_pass(prm, rho, pr2, cs, vol):
    """p/ρ² [Pa·m⁶/kg²] (eq 3-31), sound speed [m/s] and volume m/ρ [m²] of every particle."""
    for i in nb.prange(rho.size):
        r = rho[i]
        p = _eos_pressure(r, prm.rho0, prm.b, prm.gamma)
        pr2[i] = p / (r * r)
        cs[i] = _eos_sound(p, r, prm.rho0, prm.c0, prm.b)
        vol[i] = prm.mass / r


@nb.njit(parallel=True, **OPTS)
def pressure_field(prm, rho, p):
    """Pressure [Pa] of every particle (eq 3-31)."""
    for i in nb.prange(rho.size):
        p[i] = _eos_pressure(rho[i], prm.rho0, prm.b, prm.gamma)


@lru_cache(maxsize=None)
def build(kernel_name: str, viscosity_name: str, diffusion_name: str):
    """Compile the loops of one scheme. Returns a namespace with ``interact`` and ``sps_pass``."""
    kmod = kernels.get(kernel_name)
    vmod = viscosity.get(viscosity_name)
    dmod = diffusion.get(diffusion_name)
    kf = _jit(kmod.f)
    kw = _jit(kmod.w)
    visc_pair = _jit(vmod.pair)
    diff_pair = _jit(dmod.pair)
    cont_pair = _jit(equations.continuity_pair)
    pres_pair = _jit(equations.pressure_pair)
    cv_rate = _jit(equations.courant_viscous_rate)
    use_sps = vmod.USES_SPS
    if use_sps:
        stress = _jit(vmod.stress)
        stress_pair = _jit(vmod.stress_pair)
    else:
        @nb.njit(**OPTS)
        def stress_pair(a, b, c, d, e, f, g, h, i, j, k):
            return 0.0, 0.0
        stress = None

    @nb.njit(**OPTS)
    def fluid_particle(i, prm, x, z, vx, vz, rho, kind, pr2, cs, vol, txx, txz, tzz, cell_start, key, ncx):
        xi, zi, vxi, vzi, rhoi = x[i], z[i], vx[i], vz[i], rho[i]
        pri, ci = pr2[i], cs[i]
        if use_sps:
            txi, tci, tzi = txx[i], txz[i], tzz[i]
        else:
            txi = tci = tzi = 0.0
        h, m = prm.h, prm.mass
        ax = 0.0
        az = 0.0
        dr = 0.0
        mu = 0.0
        cz = key // ncx
        cx = key - cz * ncx
        for rz in range(-R, R + 1):
            j0, j1 = row_run(cell_start, cx, cz, ncx, rz)
            for j in range(j0, j1):
                dx = xi - x[j]
                dz = zi - z[j]
                r2 = dx * dx + dz * dz
                if r2 >= prm.r2max or j == i:
                    continue
                fw = kf(math.sqrt(r2), h)
                ir2 = 1.0 / (r2 + prm.eta2)
                dvx = vxi - vx[j]
                dvz = vzi - vz[j]
                rhoj = rho[j]
                volj = vol[j]
                px, pz = pres_pair(pri, pr2[j], dx, dz, fw)
                vxa, vza = visc_pair(prm, dvx, dvz, dx, dz, r2, ir2, fw, rhoi, rhoj, ci, cs[j])
                if use_sps:
                    sx, sz = stress_pair(txi, tci, tzi, txx[j], txz[j], tzz[j], rhoi, rhoj, fw, dx, dz)
                else:
                    sx = sz = 0.0
                ax += m * (px + vxa + sx)
                az += m * (pz + vza + sz)
                dr += cont_pair(rhoi, volj, dvx, dvz, dx, dz, fw)
                if kind[j] == FLUID:
                    dr += diff_pair(prm, rhoi, rhoj, dz, r2, ir2, fw, volj)
                mu = max(mu, cv_rate(h, dvx, dvz, dx, dz, ir2))
        return ax, az - prm.g, dr, mu

    @nb.njit(**OPTS)
    def boundary_particle(i, prm, x, z, vx, vz, rho, kind, pr2, cs, vol, cell_start, key, ncx):
        # DBC (Crespo et al. 2007): boundary particles obey continuity with the fluid around them.
        # Also returned: the fluid's force on the particle per unit mass [m/s²], the reaction to
        # the pressure and viscous terms it exerts on its fluid neighbours (eq 3-13, 3-29).
        xi, zi, vxi, vzi, rhoi = x[i], z[i], vx[i], vz[i], rho[i]
        pri, ci = pr2[i], cs[i]
        m = prm.mass
        dr = 0.0
        fx = 0.0
        fz = 0.0
        cz = key // ncx
        cx = key - cz * ncx
        for rz in range(-R, R + 1):
            j0, j1 = row_run(cell_start, cx, cz, ncx, rz)
            for j in range(j0, j1):
                if kind[j] != FLUID:
                    continue
                dx = xi - x[j]
                dz = zi - z[j]
                r2 = dx * dx + dz * dz
                if r2 >= prm.r2max:
                    continue
                fw = kf(math.sqrt(r2), prm.h)
                ir2 = 1.0 / (r2 + prm.eta2)
                dvx = vxi - vx[j]
                dvz = vzi - vz[j]
                dr += cont_pair(rhoi, vol[j], dvx, dvz, dx, dz, fw)
                px, pz = pres_pair(pri, pr2[j], dx, dz, fw)
                vxa, vza = visc_pair(prm, dvx, dvz, dx, dz, r2, ir2, fw, rhoi, rho[j], ci, cs[j])
                fx += m * (px + vxa)
                fz += m * (pz + vza)
        return dr, fx, fz

    @nb.njit(parallel=True, **OPTS)
    def interact(prm, x, z, vx, vz, rho, kind, pr2, cs, vol, txx, txz, tzz, cell_start, keys, ncx,
                 ax, az, drho):
        """Rates of every particle: dρ/dt [kg/m³/s]; for fluid the acceleration [m/s²], for
        boundary particles the fluid's force on them per unit mass [m/s²] (no gravity).
        Returns (max |a|² over fluid [m²/s⁴], min over fluid of h/(cᵢ + maxⱼ|h vᵢⱼ·xᵢⱼ/r²|) [s])."""
        a2max = 0.0
        dtcv = np.inf
        for i in nb.prange(x.size):
            if kind[i] == FLUID:
                a_x, a_z, d, mu = fluid_particle(i, prm, x, z, vx, vz, rho, kind, pr2, cs, vol,
                                                 txx, txz, tzz, cell_start, np.int64(keys[i]), ncx)
                ax[i] = a_x
                az[i] = a_z
                drho[i] = d
                a2max = max(a2max, a_x * a_x + a_z * a_z)
                dtcv = min(dtcv, prm.h / (cs[i] + mu))
            else:
                drho[i], ax[i], az[i] = boundary_particle(i, prm, x, z, vx, vz, rho, kind, pr2, cs, vol,
                                                          cell_start, np.int64(keys[i]), ncx)
        return a2max, dtcv

    sps_pass = None
    if use_sps:
        @nb.njit(parallel=True, **OPTS)
        def sps_pass(prm, x, z, vx, vz, rho, kind, cell_start, keys, ncx, txx, txz, tzz):
            """SPS stress of every fluid particle from its SPH velocity gradient."""
            for i in nb.prange(x.size):
                if kind[i] != FLUID:
                    txx[i] = txz[i] = tzz[i] = 0.0
                    continue
                xi, zi, vxi, vzi = x[i], z[i], vx[i], vz[i]
                key = np.int64(keys[i])
                cz = key // ncx
                cx = key - cz * ncx
                uxx = uxz = uzx = uzz = 0.0
                for rz in range(-R, R + 1):
                    j0, j1 = row_run(cell_start, cx, cz, ncx, rz)
                    for j in range(j0, j1):
                        dx = xi - x[j]
                        dz = zi - z[j]
                        r2 = dx * dx + dz * dz
                        if r2 >= prm.r2max or j == i:
                            continue
                        fw = kf(math.sqrt(r2), prm.h) * prm.mass / rho[j]
                        # ∂u/∂x ≈ Σ Vⱼ (uⱼ − uᵢ) ∂W/∂x = −Σ Vⱼ dv fw dx
                        dvx = vxi - vx[j]
                        dvz = vzi - vz[j]
                        uxx -= dvx * fw * dx
                        uxz -= dvx * fw * dz
                        uzx -= dvz * fw * dx
                        uzz -= dvz * fw * dz
                txx[i], txz[i], tzz[i] = stress(prm, rho[i], uxx, uxz, uzx, uzz)

    @nb.njit(parallel=True, **OPTS)
    def fraction(prm, px, pz, x, z, kind, vol, cell_start, gx0, gz0, inv_cell, ncx, ncz, out):
        """Fluid fraction Σ Vⱼ W over the fluid particles at points (px, pz) [m]: 1 inside the
        water, falling through ½ across the free surface."""
        for k in nb.prange(px.size):
            ix = min(max(int(math.floor((px[k] - gx0) * inv_cell)), R), ncx - 1 - R)
            iz = min(max(int(math.floor((pz[k] - gz0) * inv_cell)), R), ncz - 1 - R)
            sw = 0.0
            for rz in range(-R, R + 1):
                j0, j1 = row_run(cell_start, ix, iz, ncx, rz)
                for j in range(j0, j1):
                    if kind[j] != FLUID:
                        continue
                    dx = px[k] - x[j]
                    dz = pz[k] - z[j]
                    r2 = dx * dx + dz * dz
                    if r2 >= prm.r2max:
                        continue
                    sw += kw(math.sqrt(r2), prm.h) * vol[j]
            out[k] = sw

    @nb.njit(**OPTS)
    def corrected_sums(prm, qx, qz, x, z, kind, vol, field, vx, vz, cell_start, gx0, gz0, inv_cell,
                       ncx, ncz, with_boundary):
        """The sums of ``interpolation`` at the point (qx, qz) [m] for the field f:
        (a00 … a22, Σ VfW, Σ Vf∂ₓW, Σ Vf∂zW, Σ V vx W, Σ V vz W), over the fluid particles
        (and the boundary particles too if ``with_boundary``)."""
        h = prm.h
        ix = min(max(int(math.floor((qx - gx0) * inv_cell)), R), ncx - 1 - R)
        iz = min(max(int(math.floor((qz - gz0) * inv_cell)), R), ncz - 1 - R)
        a00 = a01 = a02 = a10 = a11 = a12 = a20 = a21 = a22 = 0.0
        r0 = r1 = r2 = 0.0
        su = sw = 0.0
        for rz in range(-R, R + 1):
            j0, j1 = row_run(cell_start, ix, iz, ncx, rz)
            for j in range(j0, j1):
                if kind[j] != FLUID and not with_boundary:
                    continue
                dx = x[j] - qx
                dz = z[j] - qz
                rr = dx * dx + dz * dz
                if rr >= prm.r2max:
                    continue
                r = math.sqrt(rr)
                v = vol[j]
                w = kw(r, h) * v
                fw = kf(r, h) * v
                wxg = -dx * fw  # Vⱼ ∇_g W(x_g − x_j)
                wzg = -dz * fw
                a00 += w
                a01 += dx * w
                a02 += dz * w
                a10 += wxg
                a11 += dx * wxg
                a12 += dz * wxg
                a20 += wzg
                a21 += dx * wzg
                a22 += dz * wzg
                fj = field[j]
                r0 += fj * w
                r1 += fj * wxg
                r2 += fj * wzg
                su += w * vx[j]
                sw += w * vz[j]
        return a00, a01, a02, a10, a11, a12, a20, a21, a22, r0, r1, r2, su, sw

    @nb.njit(parallel=True, **OPTS)
    def mdbc_pass(prm, x, z, vx, vz, gox, goz, rho, kind, body, theta, pr2, cs, vol, cell_start,
                  gx0, gz0, inv_cell, ncx, ncz, slip):
        """mDBC: density of every boundary particle from the fluid at its ghost node
        (``mdbc.boundary_density``), then its p/ρ², sound speed and volume. A moving
        particle's ghost offset is turned by its body's angle theta[body] [rad] (flaps).
        Fixed particles also get the velocity ``mdbc.wall_velocity`` (slip mode ``slip``)
        makes from the fluid's Shepard velocity at the ghost."""
        m = prm.mass
        for i in nb.prange(x.size):
            if kind[i] == FLUID:
                continue
            ox, oz = gox[i], goz[i]
            if ox == 0.0 and oz == 0.0:  # interior particle: never meets the fluid
                rho[i] = prm.rho0
                pr2[i] = 0.0
                cs[i] = prm.c0
                vol[i] = m / prm.rho0
                continue
            if kind[i] == MOVING:
                th = theta[body[i]]
                if th != 0.0:
                    c, s = math.cos(th), math.sin(th)
                    ox, oz = c * ox - s * oz, s * ox + c * oz
            a00, a01, a02, a10, a11, a12, a20, a21, a22, r0, r1, r2, su, sw = corrected_sums(
                prm, x[i] + ox, z[i] + oz, x, z, kind, vol, rho, vx, vz, cell_start, gx0, gz0, inv_cell,
                ncx, ncz, False)
            rb = _mdbc_density(a00, a01, a02, a10, a11, a12, a20, a21, a22, r0, r1, r2, -ox, -oz, prm.rho0)
            if kind[i] == FIXED and slip != 0:
                vx[i], vz[i] = _mdbc_velocity(slip, su, sw, a00, ox, oz)
            rho[i] = rb
            p = _eos_pressure(rb, prm.rho0, prm.b, prm.gamma)
            pr2[i] = p / (rb * rb)
            cs[i] = _eos_sound(p, rb, prm.rho0, prm.c0, prm.b)
            vol[i] = m / rb

    @nb.njit(parallel=True, **OPTS)
    def interpolate_linear(prm, px, pz, x, z, kind, vol, field, vx, vz, cell_start, gx0, gz0, inv_cell,
                           ncx, ncz, with_boundary, wet_min, out):
        """First-order consistent interpolate of ``field`` at points (px, pz) [m]
        (``interpolation.first_order``) over the fluid particles (and the boundary particles if
        ``with_boundary``); NaN where Σ Vⱼ W < wet_min (no water there)."""
        for k in nb.prange(px.size):
            a00, a01, a02, a10, a11, a12, a20, a21, a22, r0, r1, r2, _, _ = corrected_sums(
                prm, px[k], pz[k], x, z, kind, vol, field, vx, vz, cell_start, gx0, gz0, inv_cell,
                ncx, ncz, with_boundary)
            if a00 < wet_min:
                out[k] = np.nan
            else:
                out[k] = _first_order(a00, a01, a02, a10, a11, a12, a20, a21, a22, r0, r1, r2, 0.0, 0.0)

    class Loops:
        pass

    loops = Loops()
    loops.interact = interact
    loops.fraction = fraction
    loops.pressure_field = pressure_field
    loops.sps_pass = sps_pass
    loops.mdbc_pass = mdbc_pass
    loops.interpolate_linear = interpolate_linear
    loops.uses_sps = use_sps
    loops.support = kmod.SUPPORT
    return loops
