"""Modified dynamic boundary condition (mDBC; English et al. 2021; formulas in
``physics.mdbc``): each boundary particle's density is the fluid's at its ghost node (its mirror
image through the wall, ``setup.walls``), extrapolated back to the particle with first-order
consistency; fixed walls show the fluid the velocity of ``scheme.wall_velocity``.

The ghost offsets are particle rows that exist only under this treatment, and travel with their
particles through every reorder (a board carries its ghost nodes with it, turned with a flap).
The integrated boundary density is overwritten at every evaluation, so no density clamp applies.

With ``scheme.wall_friction = "log_law"`` the free-slip walls brake the water by the wall law of
``physics.friction`` instead: each fluid particle within two spacings of a fixed wall (the wall
line of its nearest wall particle: halfway to that particle's ghost, normal along the offset)
takes the law's stress for its velocity along the wall, and the wall particle takes the
reaction, so that the forces on a solid include the shear.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from sphflume.engine.boundaries import BoundaryTreatment, register
from sphflume.engine.loops import OPTS, jit_formula, cell_of, neighbour_walk
from sphflume.engine.particles import FIXED, FLUID
from sphflume.physics import friction, mdbc

_friction_acceleration = jit_formula(friction.friction_acceleration)


@nb.njit(inline="always", **OPTS)
def _nearest_wall_visit(acc, j, dx, dz, r2, d):
    best, bj = acc
    kind, gox, goz = d
    if kind[j] != FIXED or (gox[j] == 0.0 and goz[j] == 0.0) or r2 >= best:
        return acc
    return r2, np.int64(j)  # the walk's index may be unsigned: keep the pair's type fixed


_nearest_wall = neighbour_walk(_nearest_wall_visit, False)


@nb.njit(parallel=True, **OPTS)
def _wall_friction(x, z, vx, vz, kind, gox, goz, cell_start, keys, ncx, r2max, dp, nu, ks, ax, az, fax, faz, wall):
    """Add the wall law's acceleration [m/s²] to (ax, az) of every fluid particle near a fixed
    wall; (fax, faz) and ``wall`` keep each one's friction and the wall particle that takes its
    reaction (−1: none). Returns the largest fluid |a|² [m²/s⁴] after the addition."""
    a2max = 0.0
    for i in nb.prange(x.size):
        wall[i] = -1
        if kind[i] != FLUID:
            continue
        cx, cz = cell_of(keys, i, ncx)
        _, j = _nearest_wall(x[i], z[i], cx, cz, i, r2max, x, z, kind, cell_start, ncx, (r2max, np.int64(-1)),
                             (kind, gox, goz))
        if j < 0:
            continue
        L = math.sqrt(gox[j] * gox[j] + goz[j] * goz[j])
        nx, nz = gox[j] / L, goz[j] / L
        y = (x[i] - x[j]) * nx + (z[i] - z[j]) * nz - 0.5 * L  # height above the wall line
        un = vx[i] * nx + vz[i] * nz
        fx, fz = _friction_acceleration(vx[i] - un * nx, vz[i] - un * nz, y, dp, nu, ks)
        if fx == 0.0 and fz == 0.0:
            continue
        fax[i], faz[i], wall[i] = fx, fz, j
        ax[i] += fx
        az[i] += fz
        a2max = max(a2max, ax[i] * ax[i] + az[i] * az[i])
    return a2max


@nb.njit(**OPTS)
def _reactions(wall, fax, faz, ax, az):
    """Each wall particle takes the reactions of the friction it put on the fluid (serial: two
    fluid particles may share a wall particle)."""
    for i in range(wall.size):
        j = wall[i]
        if j >= 0:
            ax[j] -= fax[i]
            az[j] -= faz[i]


@register("mdbc")
class MDBC(BoundaryTreatment):
    extra_fields = ("ghost_x", "ghost_z")
    fluid_density_only = True      # a wall particle's extrapolated density at an impact is no instability
    pressure_over_boundary = True  # the walls carry the fluid's own pressure field

    def __init__(self, scheme):
        super().__init__(scheme)
        self.slip = mdbc.SLIP_MODES[scheme.wall_velocity]
        self.friction = scheme.wall_friction == "log_law"

    def setup(self, model, built):
        p = model.particles
        p.row("ghost_x")[:] = built["ghost_x"]
        p.row("ghost_z")[:] = built["ghost_z"]

    def wall_state(self, model):
        p, c, g = model.particles, model.cells, model.cells.grid
        model.loops.mdbc_pass(model.params, p.x, p.z, p.vx, p.vz, p.row("ghost_x"), p.row("ghost_z"), p.rho,
                              p.kind, p.body, model.board_motion[4], model.pr2, model.cs, model.vol,
                              c.cell_start, g.x0, g.z0, 1.0 / g.cell, g.ncx, g.ncz, self.slip)

    def after_interact(self, model) -> float:
        if not self.friction:
            return 0.0
        p, r, c, prm = model.particles, model.rates, model.cells, model.params
        n = p.n
        if getattr(self, "_wall", None) is None or self._wall.size != n:
            self._wall = np.empty(n, np.int64)
            self._fa = np.empty((2, n), p.f.dtype)
        a2 = _wall_friction(p.x, p.z, p.vx, p.vz, p.kind, p.row("ghost_x"), p.row("ghost_z"), c.cell_start,
                            model.keys_sorted, c.grid.ncx, prm.r2max, prm.dp, prm.nu, self.scheme.wall_roughness,
                            r.ax, r.az, self._fa[0], self._fa[1], self._wall)
        _reactions(self._wall, self._fa[0], self._fa[1], r.ax, r.az)
        return a2

    def describe(self):
        d = {"boundary": self.name, "wall_velocity": self.scheme.wall_velocity}
        if self.friction:
            d.update(wall_friction="log_law", wall_roughness_m=self.scheme.wall_roughness)
        return d
