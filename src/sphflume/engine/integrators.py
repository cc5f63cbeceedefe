"""Time integrators (thesis §3.3.1). Each step is an explicit, short list of operations on the
model (``engine.model``), which offers ``evaluate()`` (sort, then rates), ``time_step()`` (CFL,
eq 3-23), ``move_boards(t)`` and, at the end of every step, ``positions_updated(t)`` (boards
placed, fluid kept out of solids).

A step is given the time t [s] it starts from and ``clip``, the driver's rule that turns the CFL
step into the step taken (shortened to land exactly on a sampling instant or the end time).

Boundary particles integrate density only, kept at or above the boundary treatment's
``density_floor`` (DBC: ρ0, so a wall never pulls fluid onto it; mDBC: none); fluid particles
at or above their own floor ``Model.fluid_floor[i]``: ρ0 where ``scheme.fluid_tension`` forbids
tension there (everywhere, or at the free surface only), else −∞. Fixed ones keep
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
E0, E1, E2, E3, E4, E5, E6, E7, E8, E9, E10 = (EXTRA0 + k for k in range(11))


@nb.njit(parallel=True, **OPTS)
def _verlet_update(f, kind, ax, az, drho, dt, euler, rho_floor, fluid_floor):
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
            f[RHO, i] = fluid_floor[i] if rn < fluid_floor[i] else rn  # NaN stays NaN (the watch sees it)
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
def _symplectic_predict(f, kind, ax, az, drho, dt, rho_floor, fluid_floor):
    # extra rows E0…E4: the state at the start of the step (x, z, vx, vz, ρ)
    half = 0.5 * dt
    for i in nb.prange(kind.size):
        for r in range(5):
            f[E0 + r, i] = f[r, i]
        rn = f[RHO, i] + half * drho[i]
        if kind[i] != FLUID:
            f[RHO, i] = max(rn, rho_floor)
        else:
            f[RHO, i] = fluid_floor[i] if rn < fluid_floor[i] else rn  # NaN stays NaN (the watch sees it)
            f[X, i] += half * f[VX, i]
            f[Z, i] += half * f[VZ, i]
            f[VX, i] += half * ax[i]
            f[VZ, i] += half * az[i]


@nb.njit(parallel=True, **OPTS)
def _symplectic_correct(f, kind, ax, az, drho, dt, rho_floor, fluid_floor):
    half = 0.5 * dt
    for i in nb.prange(kind.size):
        # ρⁿ⁺¹ = ρⁿ (2 − ε)/(2 + ε), ε = −(Dⁿ⁺½/ρⁿ⁺½) Δt (Leimkuhler; as DualSPHysics)
        eps = -drho[i] / f[RHO, i] * dt
        rn = f[E4, i] * (2.0 - eps) / (2.0 + eps)
        if kind[i] != FLUID:
            f[RHO, i] = max(rn, rho_floor)
        else:
            f[RHO, i] = fluid_floor[i] if rn < fluid_floor[i] else rn  # NaN stays NaN (the watch sees it)
            vxn = f[E2, i] + dt * ax[i]
            vzn = f[E3, i] + dt * az[i]
            f[X, i] += half * vxn
            f[Z, i] += half * vzn
            f[VX, i] = vxn
            f[VZ, i] = vzn


@nb.njit(parallel=True, **OPTS)
def _midpoint_correct(f, kind, ax, az, drho, dt, rho_floor, fluid_floor):
    # predictor–corrector (Monaghan 1989): φⁿ⁺¹ = 2φⁿ⁺½ − φⁿ with φⁿ⁺½ = φⁿ + ½Δt Fⁿ⁺½, i.e.
    # φⁿ⁺¹ = φⁿ + Δt Fⁿ⁺½; the position moves with the predicted velocity vⁿ⁺½. E0…E4: state at n
    for i in nb.prange(kind.size):
        rn = f[E4, i] + dt * drho[i]
        if kind[i] != FLUID:
            f[RHO, i] = max(rn, rho_floor)
        else:
            f[RHO, i] = fluid_floor[i] if rn < fluid_floor[i] else rn  # NaN stays NaN (the watch sees it)
            f[X, i] = f[E0, i] + dt * f[VX, i]
            f[Z, i] = f[E1, i] + dt * f[VZ, i]
            f[VX, i] = f[E2, i] + dt * ax[i]
            f[VZ, i] = f[E3, i] + dt * az[i]


@nb.njit(parallel=True, **OPTS)
def _beeman_predict(f, kind, ax, az, drho, dt, first, rho_floor, fluid_floor):
    # Beeman (1976) predictor. E0…E4: state at n; E5…E7: rates at n − 1; E8…E10: rates at n
    for i in nb.prange(kind.size):
        if first:  # no earlier rates: take aⁿ⁻¹ = aⁿ (the first step is then Taylor's)
            f[E5, i], f[E6, i], f[E7, i] = ax[i], az[i], drho[i]
        for r in range(5):
            f[E0 + r, i] = f[r, i]
        f[E8, i], f[E9, i], f[E10, i] = ax[i], az[i], drho[i]
        rn = f[RHO, i] + dt * (1.5 * drho[i] - 0.5 * f[E7, i])
        if kind[i] != FLUID:
            f[RHO, i] = max(rn, rho_floor)
        else:
            f[RHO, i] = fluid_floor[i] if rn < fluid_floor[i] else rn  # NaN stays NaN (the watch sees it)
            c = dt * dt / 6.0
            f[X, i] += dt * f[VX, i] + c * (4.0 * ax[i] - f[E5, i])
            f[Z, i] += dt * f[VZ, i] + c * (4.0 * az[i] - f[E6, i])
            f[VX, i] += dt * (1.5 * ax[i] - 0.5 * f[E5, i])
            f[VZ, i] += dt * (1.5 * az[i] - 0.5 * f[E6, i])


@nb.njit(parallel=True, **OPTS)
def _beeman_correct(f, kind, ax, az, drho, dt, rho_floor, fluid_floor):
    # Beeman corrector with the rates at the predicted state (ax, az, drho = Fⁿ⁺¹):
    # x = xⁿ + vⁿΔt + (2Fⁿ + Fⁿ⁺¹)Δt²/6, v = vⁿ + (5Fⁿ⁺¹ + 8Fⁿ − Fⁿ⁻¹)Δt/12; then Fⁿ⁻¹ ← Fⁿ
    k = dt / 12.0
    for i in nb.prange(kind.size):
        rn = f[E4, i] + k * (5.0 * drho[i] + 8.0 * f[E10, i] - f[E7, i])
        if kind[i] != FLUID:
            f[RHO, i] = max(rn, rho_floor)
        else:
            f[RHO, i] = fluid_floor[i] if rn < fluid_floor[i] else rn  # NaN stays NaN (the watch sees it)
            c = dt * dt / 6.0
            f[X, i] = f[E0, i] + dt * f[E2, i] + c * (2.0 * f[E8, i] + ax[i])
            f[Z, i] = f[E1, i] + dt * f[E3, i] + c * (2.0 * f[E9, i] + az[i])
            f[VX, i] = f[E2, i] + k * (5.0 * ax[i] + 8.0 * f[E8, i] - f[E5, i])
            f[VZ, i] = f[E3, i] + k * (5.0 * az[i] + 8.0 * f[E9, i] - f[E6, i])
        f[E5, i], f[E6, i], f[E7, i] = f[E8, i], f[E9, i], f[E10, i]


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


def _floors(model):
    """The density floors [kg/m³]: the boundary treatment's for its particles, and each fluid
    particle's (an array: ρ0 where ``scheme.fluid_tension`` forbids tension, else −∞)."""
    return model.boundary.density_floor, model.fluid_floor


def _first_stage(model, clip):
    """Evaluate the rates at the step's start (the first of two: no position corrections) and
    choose the step: (rates, particles — sorted by the evaluation —, step taken, CFL step [s],
    the boundary and fluid density floors [kg/m³])."""
    model.evaluate(final=False)
    dt_cfl = model.time_step()
    dt = clip(dt_cfl) if clip else dt_cfl
    return model.rates, model.particles, dt, dt_cfl, _floors(model)


class _Counted:
    """An integrator whose only state is the number of steps it has taken (checkpointed)."""
    count = 0

    def state(self) -> dict:
        return {"count": self.count}

    def restore(self, state: dict) -> None:
        self.count = state["count"]


class Verlet(_Counted):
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
        _verlet_update(p.f, p.kind, r.ax, r.az, r.drho, dt, euler, *_floors(model))
        model.positions_updated(t + dt, dt)
        return dt, dt_cfl



class Symplectic:
    """Symplectic position-Verlet scheme (Leimkuhler 1997), second order, two force
    evaluations per step: half-step predictor, full-step corrector."""
    extra_fields = ("x0", "z0", "vx0", "vz0", "rho0")
    evaluations_per_step = 2
    velocity_fields = ("vx", "vz")
    _correct = staticmethod(_symplectic_correct)

    def init_state(self, p):
        _check_layout(self, p)

    def step(self, model, t: float, clip=None) -> tuple[float, float]:
        """Advance from t [s]; returns (the step taken, the CFL step) [s]."""
        r, p, dt, dt_cfl, floor = _first_stage(model, clip)
        _symplectic_predict(p.f, p.kind, r.ax, r.az, r.drho, dt, *floor)
        model.move_boards(t + 0.5 * dt)  # the guard acts once a step, at its end (half its cost)
        model.evaluate()
        self._correct(p.f, p.kind, r.ax, r.az, r.drho, dt, *floor)
        model.positions_updated(t + dt, dt)
        return dt, dt_cfl

    def state(self) -> dict:
        return {}

    def restore(self, state: dict) -> None:
        pass


class PredictorCorrector(Symplectic):
    """Predictor–corrector (Monaghan 1989; SPHysics' default), second order, two force
    evaluations per step: every field to the half step with the rates at n (the symplectic
    scheme's predictor), rates there, then φⁿ⁺¹ = φⁿ + Δt Fⁿ⁺½ (positions with the half-step
    velocity)."""
    _correct = staticmethod(_midpoint_correct)


class Beeman(_Counted):
    """Beeman's scheme (Beeman 1976; SPHysics' step_beeman), a predictor–corrector of third
    order in position and second in velocity that reuses the previous step's rates: two force
    evaluations per step, a⁻¹ kept per particle."""
    extra_fields = ("x0", "z0", "vx0", "vz0", "rho0", "ax_prev", "az_prev", "drho_prev",
                    "ax_now", "az_now", "drho_now")
    evaluations_per_step = 2
    velocity_fields = ("vx", "vz")

    def __init__(self):
        self.count = 0

    def init_state(self, p):
        _check_layout(self, p)

    def step(self, model, t: float, clip=None) -> tuple[float, float]:
        """Advance from t [s]; returns (the step taken, the CFL step) [s]."""
        r, p, dt, dt_cfl, floor = _first_stage(model, clip)
        _beeman_predict(p.f, p.kind, r.ax, r.az, r.drho, dt, self.count == 0, *floor)
        self.count += 1
        model.move_boards(t + dt)
        model.evaluate()
        _beeman_correct(p.f, p.kind, r.ax, r.az, r.drho, dt, *floor)
        model.positions_updated(t + dt, dt)
        return dt, dt_cfl



def _check_layout(integrator, p) -> None:
    """The compiled updates address the integrator's fields as rows E0, E1, …: the particle set
    must hold them there (it does when they are its first extra fields)."""
    rows = [p.index(name) for name in integrator.extra_fields]
    if rows != list(range(EXTRA0, EXTRA0 + len(rows))):
        raise ValueError(f"{type(integrator).__name__} needs its fields {integrator.extra_fields} at rows "
                         f"{EXTRA0}…, the particle set has them at {rows}")


#: The integrators a case's ``scheme.integrator`` may name (thesis §3.3.1: all four of SPHysics').
INTEGRATORS = {
    "verlet": lambda scheme: Verlet(scheme.verlet_euler_every),
    "symplectic": lambda scheme: Symplectic(),
    "predictor_corrector": lambda scheme: PredictorCorrector(),
    "beeman": lambda scheme: Beeman(),
}


def get(scheme):
    """The integrator a case's scheme names."""
    return INTEGRATORS[scheme.integrator](scheme)
