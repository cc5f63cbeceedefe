"""Stability watch: stop a run the moment it goes wrong, and say which particle, where, what.

Checked after every step: non-finite position, velocity or density; a fluid particle
outside the domain; a density outside [rho_min, rho_max]·ρ0; a time step below the floor.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba as nb

from sphflume.engine.particles import FLUID

OPTS = dict(error_model="numpy", nogil=True, cache=True)

OK, NONFINITE, OUTSIDE, DENSITY = 0, 1, 2, 3
_REASONS = {NONFINITE: "non-finite position, velocity or density",
            OUTSIDE: "fluid particle left the domain",
            DENSITY: "density outside the allowed band"}


class Unstable(RuntimeError):
    """The run went unstable; ``diagnosis`` says how."""

    def __init__(self, diagnosis: str, details: dict):
        super().__init__(diagnosis)
        self.diagnosis = diagnosis
        self.details = details


@nb.njit(**OPTS)
def _code(x, z, vx, vz, rho, kind, xlo, xhi, zlo, zhi, rlo, rhi, fluid_only):
    if not (math.isfinite(x) and math.isfinite(z) and math.isfinite(vx)
            and math.isfinite(vz) and math.isfinite(rho)):
        return NONFINITE
    if kind == FLUID and (x < xlo or x > xhi or z < zlo or z > zhi):
        return OUTSIDE
    if (kind == FLUID or not fluid_only) and (rho < rlo or rho > rhi):
        return DENSITY
    return OK


@nb.njit(parallel=True, **OPTS)
def _count_bad(x, z, vx, vz, rho, kind, xlo, xhi, zlo, zhi, rlo, rhi, fluid_only, rho0):
    """Unhealthy particles, and the fluid's max |ρ − ρ0|/ρ0 (the thesis' table 6-1 check)."""
    bad = 0
    var = 0.0
    for i in nb.prange(x.size):
        if _code(x[i], z[i], vx[i], vz[i], rho[i], kind[i], xlo, xhi, zlo, zhi, rlo, rhi, fluid_only) != OK:
            bad += 1
        if kind[i] == FLUID:
            var = max(var, abs(rho[i] - rho0) / rho0)
    return bad, var


@nb.njit(**OPTS)
def _first_bad(x, z, vx, vz, rho, kind, xlo, xhi, zlo, zhi, rlo, rhi, fluid_only):
    for i in range(x.size):
        c = _code(x[i], z[i], vx[i], vz[i], rho[i], kind[i], xlo, xhi, zlo, zhi, rlo, rhi, fluid_only)
        if c != OK:
            return i, c
    return -1, OK


@dataclass
class Watch:
    """Bounds of a healthy run: domain box [m], density band [kg/m³], dt floor [s]."""
    xlo: float
    xhi: float
    zlo: float
    zhi: float
    rho_lo: float
    rho_hi: float
    dt_min: float
    rho0: float = 1000.0
    fluid_density_only: bool = False     # the density band applies to fluid particles only
    max_density_variation: float = 0.0   # over the run so far
    max_density_time: float = 0.0        # when it was reached [s]
    density_variation: float = 0.0       # at the last check
    since_sample: float = 0.0            # the largest since the density record's last sample

    def check(self, particles, t: float, step: int, dt: float) -> None:
        """Raise :class:`Unstable` if the particles or the step are not healthy."""
        p = particles
        # the band applies to the fluid only where the wall densities are derived from the
        # fluid's (mDBC): a wall particle's extrapolated value at an impact is no instability
        args = (p.x, p.z, p.vx, p.vz, p.rho, p.kind, self.xlo, self.xhi, self.zlo, self.zhi,
                self.rho_lo, self.rho_hi, self.fluid_density_only)
        bad, var = _count_bad(*args, self.rho0)
        self.density_variation = var
        if var > self.max_density_variation:
            self.max_density_variation, self.max_density_time = var, t
        self.since_sample = max(self.since_sample, var)
        if bad:
            i, code = _first_bad(*args)
            kind = "fluid" if p.kind[i] == FLUID else "boundary"
            details = dict(reason=_REASONS[code], particle=int(p.pid[i]), kind=kind,
                           x=float(p.x[i]), z=float(p.z[i]), vx=float(p.vx[i]), vz=float(p.vz[i]),
                           rho=float(p.rho[i]), t=t, step=step)
            raise Unstable(
                f"unstable at t = {t:.6g} s (step {step}): {details['reason']}: {kind} particle "
                f"{details['particle']} at (x, z) = ({details['x']:.4g}, {details['z']:.4g}) m, "
                f"v = ({details['vx']:.4g}, {details['vz']:.4g}) m/s, ρ = {details['rho']:.6g} kg/m³ "
                f"(allowed {self.rho_lo:.6g}…{self.rho_hi:.6g})", details)
        if not (dt >= self.dt_min):
            raise Unstable(f"unstable at t = {t:.6g} s (step {step}): time step {dt:.3g} s fell "
                           f"below the floor {self.dt_min:.3g} s", dict(reason="time step collapsed",
                                                                     dt=dt, t=t, step=step))
