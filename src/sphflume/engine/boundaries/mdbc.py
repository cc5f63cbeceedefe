"""Modified dynamic boundary condition (mDBC; English et al. 2021; formulas in
``physics.mdbc``): each boundary particle's density is the fluid's at its ghost node (its mirror
image through the wall, ``setup.walls``), extrapolated back to the particle with first-order
consistency; fixed walls show the fluid the velocity of ``scheme.wall_velocity``. With
``scheme.wall_state = "pairwise"`` the pair loop shows each fluid particle, at every fixed wall
particle facing it, that particle's own image instead (``physics.mdbc.PAIRWISE``); the ghost state
is still computed, for the probes, the friction band and the output.

The ghost offsets are particle rows that exist only under this treatment, and travel with their
particles through every reorder (a board carries its ghost nodes with it, turned with a flap).
The integrated boundary density is overwritten at every evaluation, so no density clamp applies.

With ``scheme.wall_friction = "log_law"`` the free-slip walls brake the water by the wall law of
``physics.friction`` instead: each fluid particle within two spacings of a fixed wall (the wall
line of its nearest wall particle: halfway to that particle's ghost, normal along the offset)
takes the law's stress for its velocity along the wall, its share of the wall element's
stress weighted by its height and divided by the element's fill (a sheet thinner than the band
takes the whole stress), and the wall particle takes the reaction, so that the forces on a
solid include the shear.

With ``scheme.wall_friction = "laminar"`` the stress is the laminar boundary layer's instead
(``physics.stokes_layer``): every fixed wall particle that faces the fluid keeps the memories of
its outer velocity's history (its free-slip velocity along the wall, advanced once a step), and the
band's fluid particles over it take its τ/ρ along the wall, shared and sheet-scaled as above.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from sphflume.engine.boundaries import BoundaryTreatment, register
from sphflume.engine.loops import OPTS, jit_formula, cell_of, neighbour_walk
from sphflume.engine.neighbours import REACH as R
from sphflume.engine.particles import FIXED, FLUID
from sphflume.physics import friction, mdbc, stokes_layer

_friction_acceleration = jit_formula(friction.friction_acceleration)
_band_weight = jit_formula(friction.band_weight)
_sheet_factor = jit_formula(friction.sheet_factor)
_layer_acceleration = jit_formula(stokes_layer.acceleration)
_layer_advance = jit_formula(stokes_layer.advance)
_layer_stress = jit_formula(stokes_layer.stress)
_layer_decay = jit_formula(stokes_layer.decay_factors)


@nb.njit(inline="always", **OPTS)
def _faces_fluid(kind, gox, goz, j):
    """Whether particle j is a fixed wall particle that faces the fluid (it has a ghost node)."""
    return kind[j] == FIXED and (gox[j] != 0.0 or goz[j] != 0.0)


@nb.njit(inline="always", **OPTS)
def _nearest_wall_visit(acc, j, dx, dz, r2, d):
    best, bj = acc
    kind, gox, goz = d
    if r2 >= best or not _faces_fluid(kind, gox, goz, j):
        return acc
    return r2, np.int64(j)  # the walk's index may be unsigned: keep the pair's type fixed


_nearest_wall = neighbour_walk(_nearest_wall_visit, False)


@nb.njit(**OPTS)
def _cells_near_walls(kind, gox, goz, keys, ncx, ncells, near):
    """near[cell] = 1 for every cell whose neighbour walk reaches a fixed wall particle that faces
    the fluid (a ghost offset), else 0. Fixed walls never move and the grid is fixed: computed once."""
    near[:] = 0
    for j in range(kind.size):
        if not _faces_fluid(kind, gox, goz, j):
            continue
        cx, cz = cell_of(keys, j, ncx)
        for rz in range(-R, R + 1):
            for rx in range(-R, R + 1):
                c = (cz + rz) * ncx + cx + rx
                if 0 <= c < ncells:
                    near[c] = 1


@nb.njit(inline="always", **OPTS)
def _log_law(vtx, vtz, nx, nz, y, w, dp, nu, ks, tau_rho):
    """The turbulent wall law's acceleration for the particle's own velocity along the wall."""
    return _friction_acceleration(vtx, vtz, y, w, dp, nu, ks)


@nb.njit(inline="always", **OPTS)
def _laminar(vtx, vtz, nx, nz, y, w, dp, nu, ks, tau_rho):
    """The laminar layer's acceleration from its wall particle's τ/ρ, along the tangent (nz, −nx)."""
    return _layer_acceleration(tau_rho, nz, -nx, w)


def _make_wall_friction(law):
    """The band loop of one friction law (``_log_law``, ``_laminar``): a compile-time choice."""
    @nb.njit(parallel=True, **OPTS)
    def wall_friction(x, z, vx, vz, kind, pid, gox, goz, cell_start, keys, ncx, near, r2max, dp, area, nu, ks,
                      slot_of_pid, tau, fax, faz, share, wall):
        """The law's acceleration [m/s²] (fax, faz) of every fluid particle near a fixed wall,
        with its band share w·area [m] (area = dx·dz [m²]) and the wall particle that carries it
        (``wall``; −1: none). Only particles in cells flagged ``near`` walk their neighbours.
        ``tau[slot_of_pid[pid]]``: a wall particle's laminar τ/ρ [m²/s²] (unused by the log law)."""
        for i in nb.prange(x.size):
            wall[i] = -1
            if kind[i] != FLUID or near[keys[i]] == 0:
                continue
            cx, cz = cell_of(keys, i, ncx)
            _, j = _nearest_wall(x[i], z[i], cx, cz, i, r2max, x, z, kind, cell_start, ncx, (r2max, np.int64(-1)),
                                 (kind, gox, goz))
            if j < 0:
                continue
            L = math.sqrt(gox[j] * gox[j] + goz[j] * goz[j])
            nx, nz = gox[j] / L, goz[j] / L
            y = (x[i] - x[j]) * nx + (z[i] - z[j]) * nz - 0.5 * L  # height above the wall line
            w = _band_weight(y, dp)
            if w == 0.0:
                continue
            un = vx[i] * nx + vz[i] * nz
            slot = slot_of_pid[pid[j]]
            tau_rho = tau[slot] if slot >= 0 else 0.0
            fax[i], faz[i] = law(vx[i] - un * nx, vz[i] - un * nz, nx, nz, y, w, dp, nu, ks, tau_rho)
            share[i] = w * area
            wall[i] = j
    return wall_friction


_WALL_FRICTION = {"log_law": _make_wall_friction(_log_law), "laminar": _make_wall_friction(_laminar)}


@nb.njit(parallel=True, **OPTS)
def _advance_layers(kind, pid, vx, vz, gox, goz, slot_of_pid, u_prev, memories, e, g, a, nu, tau):
    """Advance every wall particle's laminar-layer memories by one step: its outer velocity is its
    free-slip velocity along the wall (tangent (nz, −nx) of its ghost offset's normal n), whose
    change since the last step enters ``stokes_layer.advance``; then its τ/ρ [m²/s²] into ``tau``."""
    for i in nb.prange(kind.size):
        if kind[i] != FIXED:
            continue
        slot = slot_of_pid[pid[i]]
        if slot < 0:
            continue
        L = math.sqrt(gox[i] * gox[i] + goz[i] * goz[i])
        u = (vx[i] * goz[i] - vz[i] * gox[i]) / L
        _layer_advance(memories[slot], e, g, u - u_prev[slot])
        u_prev[slot] = u
        tau[slot] = _layer_stress(memories[slot], a, nu)


@nb.njit(**OPTS)
def _apply_friction(wall, share, fill, dp, fax, faz, ax, az):
    """Scale each band particle's friction by its wall element's sheet factor (the shares summed
    per wall particle into ``fill``), add it to the fluid's (ax, az) and its reaction to the wall
    particle's (serial: particles share wall particles). Returns the largest fluid |a|² [m²/s⁴]
    among them."""
    for i in range(wall.size):
        j = wall[i]
        if j >= 0:
            fill[j] = 0.0
    for i in range(wall.size):
        j = wall[i]
        if j >= 0:
            fill[j] += share[i] / dp
    a2max = 0.0
    for i in range(wall.size):
        j = wall[i]
        if j < 0:
            continue
        k = _sheet_factor(fill[j])
        fx, fz = fax[i] * k, faz[i] * k
        ax[i] += fx
        az[i] += fz
        ax[j] -= fx
        az[j] -= fz
        a2max = max(a2max, ax[i] * ax[i] + az[i] * az[i])
    return a2max


@register("mdbc")
class MDBC(BoundaryTreatment):
    extra_fields = ("ghost_x", "ghost_z")
    fluid_density_only = True      # a wall particle's extrapolated density at an impact is no instability
    pressure_over_boundary = True  # the walls carry the fluid's own pressure field

    def __init__(self, scheme):
        super().__init__(scheme)
        self.slip = mdbc.SLIP_MODES[scheme.wall_velocity]
        # the ghost state keeps the base class's pair_image: one loop for every slip mode (the
        # slip is then mdbc_pass's argument, not the pair loop's)
        if mdbc.WALL_STATES[scheme.wall_state] == mdbc.PAIRWISE:
            self.pair_image = (True, self.slip)
        self.friction = scheme.wall_friction != "none"
        # the laminar layer's wall stress depends on its history (the layers' memories, below)
        self.frame_needs_history = "the laminar bed layer's memories" if scheme.wall_friction == "laminar" else ""
        self._wall = None  # the friction's work arrays, made at its first evaluation (cells sorted)
        # the laminar layer's memories, one row per fixed wall particle facing the fluid (by pid:
        # they stay with their wall points through every reorder); empty for the other laws
        self._slot_of_pid = None
        self._layers = {"u": np.zeros(0), "memories": np.zeros((0, 0)), "tau": np.zeros(1)}

    def setup(self, model, built):
        p = model.particles
        p.row("ghost_x")[:] = built["ghost_x"]
        p.row("ghost_z")[:] = built["ghost_z"]
        self._slot_of_pid = np.full(p.n, -1, np.int64)
        if self.scheme.wall_friction == "laminar":
            self._a, self._lam = stokes_layer.kernel_terms()
            walls = p.pid[(p.kind == FIXED) & ((p.row("ghost_x") != 0.0) | (p.row("ghost_z") != 0.0))]
            self._slot_of_pid[walls] = np.arange(walls.size)
            self._layers = {"u": np.zeros(walls.size), "memories": np.zeros((walls.size, self._a.size)),
                            "tau": np.zeros(max(walls.size, 1))}
            self._decay = np.empty((2, self._a.size))

    def after_step(self, model, dt):
        if self.scheme.wall_friction != "laminar":
            return
        p, lay = model.particles, self._layers
        e, g = self._decay
        _layer_decay(self._lam, dt, e, g)
        _advance_layers(p.kind, p.pid, p.vx, p.vz, p.row("ghost_x"), p.row("ghost_z"), self._slot_of_pid, lay["u"],
                        lay["memories"], e, g, self._a, model.params.nu, lay["tau"])

    def state_arrays(self):
        return self._layers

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
        if self._wall is None or self._wall.size != n:
            self._wall = np.empty(n, np.int64)
            self._work = np.zeros((4, n), p.f.dtype)  # friction x, z; band share; fill per wall particle
            self._near = np.zeros(c.cell_start.size, np.uint8)
            _cells_near_walls(p.kind, p.row("ghost_x"), p.row("ghost_z"), model.keys_sorted, c.grid.ncx,
                              self._near.size, self._near)
        fax, faz, share, fill = self._work
        _WALL_FRICTION[self.scheme.wall_friction](
            p.x, p.z, p.vx, p.vz, p.kind, p.pid, p.row("ghost_x"), p.row("ghost_z"), c.cell_start, model.keys_sorted,
            c.grid.ncx, self._near, prm.r2max, prm.dp, prm.mass / prm.rho0, prm.nu, self.scheme.wall_roughness,
            self._slot_of_pid, self._layers["tau"], fax, faz, share, self._wall)
        return _apply_friction(self._wall, share, fill, prm.dp, fax, faz, r.ax, r.az)

    def describe(self):
        d = {"boundary": self.name, "wall_velocity": self.scheme.wall_velocity, "wall_state": self.scheme.wall_state}
        if self.friction:
            d.update(wall_friction=self.scheme.wall_friction)
            if self.scheme.wall_friction == "log_law":
                d.update(wall_roughness_m=self.scheme.wall_roughness)
            else:
                d.update(wall_points=int(self._layers["u"].size), memories=int(self._a.size))
        return d
