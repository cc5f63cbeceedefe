"""Time integrators (thesis §3.3.1). Each step is an explicit, short list of operations on the
model (``engine.model``), which offers ``evaluate()`` (sort, then rates), ``time_step()`` (CFL,
eq 3-23), ``move_boards(t)`` and, at the end of every step, ``positions_updated(t)`` (boards
placed, fluid kept out of solids).

A step is given the time t [s] it starts from and ``clip``, the driver's rule that turns the CFL
step into the step taken (shortened to land exactly on a sampling instant or the end time).

Boundary particles integrate density only, kept at or above the boundary treatment's
``density_floor`` (DBC: ρ0, so a wall never pulls fluid onto it; mDBC: none). Fixed ones keep
their place; moving ones (wavemaker boards) are put where their law says after every position
update.
"""
from __future__ import annotations

import math

import numba as nb
from sphflume.engine.particles import EXTRA0, FLUID, MOVING, RHO, VX, VZ, X, XREF, Z, ZREF

OPTS = dict(error_model="numpy", nogil=True, cache=True)


# Rows of ParticleSet.f (``particles``): the loops index f[row, i] directly (unpacking row views
# of f inside a parallel loop, x, vx = f[0], f[2], gave wrong results under Numba 0.68's
# parfors). E0… are the integrator's own extra fields, which the particle set puts first after
# the base fields; ``init_state`` checks that the set it is given has them there.
E0, E1, E2, E3, E4 = (EXTRA0 + k for k in range(5))


@nb.njit(parallel=True, **OPTS)
def _verlet_update(f, kind, ax, az, drho, dt, euler, rho_floor):
    # extra rows: E0 = vx_prev, E1 = vz_prev, E2 = rho_prev
    for i in nb.prange(kind.size):
        if euler:  # eqs 3-19 … 3-21
            rn = f[RHO, i] + dt * drho[i]
        else:      # eqs 3-15 … 3-17
            rn = f[E2, i] + 2.0 * dt * drho[i]
        f[E2, i] = f[RHO, i]
        if kind[i] != FLUID:
            f[RHO, i] = max(rn, rho_floor)
        else:
            f[RHO, i] = rn
            if euler:
                vxn = f[VX, i] + dt * ax[i]
                vzn = f[VZ, i] + dt * az[i]
            else:
                vxn = f[E0, i] + 2.0 * dt * ax[i]
                vzn = f[E1, i] + 2.0 * dt * az[i]
            f[X, i] += dt * f[VX, i] + 0.5 * dt * dt * ax[i]
            f[Z, i] += dt * f[VZ, i] + 0.5 * dt * dt * az[i]
            f[E0, i] = f[VX, i]
            f[E1, i] = f[VZ, i]
            f[VX, i] = vxn
            f[VZ, i] = vzn


@nb.njit(parallel=True, **OPTS)
def _symplectic_predict(f, kind, ax, az, drho, dt, rho_floor):
    # extra rows E0…E4: the state at the start of the step (x, z, vx, vz, ρ)
    half = 0.5 * dt
    for i in nb.prange(kind.size):
        for r in range(5):
            f[E0 + r, i] = f[r, i]
        rn = f[RHO, i] + half * drho[i]
        if kind[i] != FLUID:
            f[RHO, i] = max(rn, rho_floor)
        else:
            f[RHO, i] = rn
            f[X, i] += half * f[VX, i]
            f[Z, i] += half * f[VZ, i]
            f[VX, i] += half * ax[i]
            f[VZ, i] += half * az[i]


@nb.njit(parallel=True, **OPTS)
def _symplectic_correct(f, kind, ax, az, drho, dt, rho_floor):
    half = 0.5 * dt
    for i in nb.prange(kind.size):
        # ρⁿ⁺¹ = ρⁿ (2 − ε)/(2 + ε), ε = −(Dⁿ⁺½/ρⁿ⁺½) Δt (Leimkuhler; as DualSPHysics)
        eps = -drho[i] / f[RHO, i] * dt
        rn = f[E4, i] * (2.0 - eps) / (2.0 + eps)
        if kind[i] != FLUID:
            f[RHO, i] = max(rn, rho_floor)
        else:
            f[RHO, i] = rn
            vxn = f[E2, i] + dt * ax[i]
            vzn = f[E3, i] + dt * az[i]
            f[X, i] += half * vxn
            f[Z, i] += half * vzn
            f[VX, i] = vxn
            f[VZ, i] = vzn


@nb.njit(parallel=True, **OPTS)
def move_boards(f, kind, body, disp_x, disp_z, vel_x, vel_z, theta, omega, hinge_x, hinge_z):
    """Place moving boundary particles by their body's rigid motion: turned by theta[body]
    [rad, counter-clockwise] about (hinge_x, hinge_z)[body] from their reference position,
    then shifted by disp[body] [m]; velocity vel[body] + omega[body] × r [m/s]."""
    for i in nb.prange(kind.size):
        if kind[i] == MOVING:
            b = body[i]
            rx = f[XREF, i] - hinge_x[b]
            rz = f[ZREF, i] - hinge_z[b]
            th = theta[b]
            if th != 0.0:
                c, s = math.cos(th), math.sin(th)
                rx, rz = c * rx - s * rz, s * rx + c * rz
            f[X, i] = hinge_x[b] + rx + disp_x[b]
            f[Z, i] = hinge_z[b] + rz + disp_z[b]
            f[VX, i] = vel_x[b] - omega[b] * rz
            f[VZ, i] = vel_z[b] + omega[b] * rx


class Verlet:
    """Verlet scheme (Verlet 1967; eqs 3-15 … 3-22): one force evaluation per step, with
    an Euler step every ``euler_every`` steps to keep the two leapfrog chains together."""
    extra_fields = ("vx_prev", "vz_prev", "rho_prev")
    evaluations_per_step = 1
    velocity_fields = ("vx", "vz", "vx_prev", "vz_prev")  # the leapfrog carries the previous velocity too

    def __init__(self, euler_every: int = 40):
        self.euler_every = euler_every
        self.count = 0

    def init_state(self, p):
        _check_layout(self, p)
        p.row("vx_prev")[:] = p.vx
        p.row("vz_prev")[:] = p.vz
        p.row("rho_prev")[:] = p.rho

    def step(self, model, t: float, clip=None) -> tuple[float, float]:
        """Advance from t [s]; returns (the step taken, the CFL step) [s]."""
        model.evaluate()
        dt_cfl = model.time_step()
        dt = clip(dt_cfl) if clip else dt_cfl
        self.count += 1
        euler = (self.count % self.euler_every == 0) or self.count == 1
        p, r = model.particles, model.rates
        _verlet_update(p.f, p.kind, r.ax, r.az, r.drho, dt, euler, model.boundary.density_floor)
        model.positions_updated(t + dt)
        return dt, dt_cfl

    def state(self) -> dict:
        return {"count": self.count}

    def restore(self, state: dict) -> None:
        self.count = state["count"]


class Symplectic:
    """Symplectic position-Verlet scheme (Leimkuhler 1997), second order, two force
    evaluations per step: half-step predictor, full-step corrector."""
    extra_fields = ("x0", "z0", "vx0", "vz0", "rho0")
    evaluations_per_step = 2
    velocity_fields = ("vx", "vz")

    def init_state(self, p):
        _check_layout(self, p)

    def step(self, model, t: float, clip=None) -> tuple[float, float]:
        """Advance from t [s]; returns (the step taken, the CFL step) [s]."""
        r = model.rates
        model.evaluate()
        dt_cfl = model.time_step()
        dt = clip(dt_cfl) if clip else dt_cfl
        floor = model.boundary.density_floor
        p = model.particles  # after the sort: the arrays are the reordered ones
        _symplectic_predict(p.f, p.kind, r.ax, r.az, r.drho, dt, floor)
        model.move_boards(t + 0.5 * dt)  # the guard acts once a step, at its end (half its cost)
        model.evaluate()
        _symplectic_correct(p.f, p.kind, r.ax, r.az, r.drho, dt, floor)
        model.positions_updated(t + dt)
        return dt, dt_cfl

    def state(self) -> dict:
        return {}

    def restore(self, state: dict) -> None:
        pass


def _check_layout(integrator, p) -> None:
    """The compiled updates address the integrator's fields as rows E0, E1, …: the particle set
    must hold them there (it does when they are its first extra fields)."""
    rows = [p.index(name) for name in integrator.extra_fields]
    if rows != list(range(EXTRA0, EXTRA0 + len(rows))):
        raise ValueError(f"{type(integrator).__name__} needs its fields {integrator.extra_fields} at rows "
                         f"{EXTRA0}…, the particle set has them at {rows}")


def get(scheme) -> Verlet | Symplectic:
    """The integrator a case's scheme names."""
    if scheme.integrator == "verlet":
        return Verlet(scheme.verlet_euler_every)
    return Symplectic()
