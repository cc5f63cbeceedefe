"""Time integrators (thesis §3.3.1) on an ODE with a known solution: each advertised order is
measured by halving the step, the way an integrator's order is defined."""
import math

import numpy as np
import pytest

import sphflume
from conftest import make_case
from sphflume.engine import integrators
from sphflume.engine.particles import FIXED, FLUID, ParticleSet

OMEGA = 2.0 * math.pi  # oscillator frequency [rad/s]: one period per second
KAPPA = 1.5            # density relaxation rate [1/s]
RHO0 = 1000.0


class _Oscillator:
    """A stand-in for ``engine.model.Model`` with what an integrator uses: particles, rates,
    evaluate(), time_step(), move_boards(t), positions_updated(t), boundary.density_floor,
    fluid_floor.
    Its "forces" are a harmonic oscillator a = −ω² x and a density relaxation
    dρ/dt = −κ (ρ − ρ0), whose exact solutions are known."""

    class _Boundary:
        density_floor = -math.inf

    class _Scheme:
        verlet_euler_every = 40

    def __init__(self, integrator, dt):
        x = np.array([1.0, 0.0])
        z = np.array([0.0, 0.0])
        vx = np.array([0.0, 0.0])
        vz = np.array([OMEGA, 0.0])
        rho = np.array([1010.0, 1005.0])
        kind = np.array([FLUID, FIXED])
        self.particles = ParticleSet(x, z, vx, vz, rho, kind, extra_fields=integrator.extra_fields)
        n = 2

        class R:
            ax = np.zeros(n)
            az = np.zeros(n)
            drho = np.zeros(n)
        self.rates = R()
        self.boundary = self._Boundary()
        self.fluid_floor = np.full(n, -math.inf)  # scheme.fluid_tension = true: no floor on the fluid
        self.dt = dt
        self.evaluations = 0
        integrator.init_state(self.particles)

    def evaluate(self, final=True):
        p, r = self.particles, self.rates
        r.ax[:] = -OMEGA ** 2 * p.x
        r.az[:] = -OMEGA ** 2 * p.z
        r.drho[:] = -KAPPA * (p.rho - RHO0)
        r.ax[p.kind != FLUID] = 0.0  # a boundary particle keeps its place
        r.az[p.kind != FLUID] = 0.0
        self.evaluations += 1
        return r

    def time_step(self):
        return self.dt

    def move_boards(self, t):
        pass

    def positions_updated(self, t, dt=0.0):
        pass


def _error(name, dt, t_end=1.0):
    integ = integrators.INTEGRATORS[name](_Oscillator._Scheme())
    m = _Oscillator(integ, dt)
    t = 0.0
    for _ in range(round(t_end / dt)):
        t += integ.step(m, t)[0]
    p = m.particles
    ex, ez = math.cos(OMEGA * t), math.sin(OMEGA * t)  # x = cos ωt, z = sin ωt (a circle)
    pos = math.hypot(p.x[0] - ex, p.z[0] - ez)
    rho = abs(p.rho[0] - (RHO0 + 10.0 * math.exp(-KAPPA * t))) / 10.0
    rho_b = abs(p.rho[1] - (RHO0 + 5.0 * math.exp(-KAPPA * t))) / 5.0
    assert p.x[1] == 0.0 and p.z[1] == 0.0  # fixed boundary particle did not move
    return pos, rho, rho_b, m.evaluations / round(t_end / dt)


#: observed order of (position, fluid density, boundary density) each scheme must show. Beeman's
#: position is third order on the oscillator (its corrector is Adams–Moulton's in a, with the
#: predicted aⁿ⁺¹; measured 3.00), its density second (the same two-rate predictor–corrector).
EXPECTED = {"symplectic": (2, 2, 2), "predictor_corrector": (2, 2, 2), "beeman": (3, 2, 2)}


@pytest.mark.parametrize("name", list(EXPECTED))
def test_integrator_order(name):
    # halving Δt divides an order-k scheme's error at t = 1 s by 2^k: observed order within
    # 0.15 of k (Δt = 1/200 … 1/800 s: in the asymptotic range, far above round-off), for the
    # position of an oscillator and the density of a fluid and of a boundary particle
    errs = [_error(name, dt) for dt in (1 / 200, 1 / 400, 1 / 800)]
    for k in range(3):
        orders = [math.log2(errs[i][k] / errs[i + 1][k]) for i in range(2)]
        assert all(abs(o - EXPECTED[name][k]) < 0.15 for o in orders), (name, k, orders)
    assert errs[0][3] == integrators.INTEGRATORS[name](_Oscillator._Scheme()).evaluations_per_step


def test_verlet_leapfrog_is_second_order_between_euler_steps():
    # the leapfrog of eqs 3-15…3-17 is second order; its Euler restart every M steps
    # (eqs 3-19…3-22) adds a first-order error, so with M = 40 the order over 1 s lies between
    # 1 and 2 and the error is still well below an Euler scheme's (≈ ω²Δt·t ≈ 0.2 at Δt = 1/200)
    errs = [_error("verlet", dt) for dt in (1 / 200, 1 / 400)]
    assert errs[0][0] < 0.02 and errs[1][0] < errs[0][0] / 1.9


@pytest.mark.parametrize("integrator", ["symplectic", "verlet", "predictor_corrector", "beeman"])
def test_fluid_tension_false_keeps_a_stretched_block_at_rho0(tmp_path, integrator):
    # a block of water pulled apart, u = 2 (x − 0.5) (∇·u = 2/s): continuity lowers its density
    # as dρ/dt = −2ρ, to about 0.97 ρ0 after 0.02 s (it starts ≤ 1 % above ρ0, hydrostatic).
    # With scheme.fluid_tension = false every integrator keeps every fluid particle at ρ0 or
    # above at every step; by default the density falls (the floor is not applied). With
    # "interior" the particles of the free surface (the block's top row and its two sides, all
    # at ∇·r ≈ 1) keep ρ ≥ ρ0 while those inside, 4 spacings or more from the air, fall as by
    # default (below 0.99 ρ0)
    level, x0, x1 = 0.3, 0.3, 0.7
    lows = {}
    for tension in (True, False, "interior"):
        case = make_case(scheme=dict(integrator=integrator, fluid_tension=tension),
                         fluid_regions=[dict(type="still_water", level=level, x=[x0, x1])],
                         time=dict(end=0.02, output_interval=0.02))
        sim = sphflume.Simulation(case, out_dir=tmp_path / f"{integrator}_{tension}", write_vtk=False,
                                  progress=False)
        p = sim.particles
        dx = case.resolution.dx
        fl = p.kind == FLUID
        p.vx[fl] = 2.0 * (p.x[fl] - 0.5)
        # the free surface by particle id: the top row and the two outer columns at the start
        # (the stretching moves them apart, it does not bury them)
        edge = fl & ((p.z > level - dx) | (p.x < x0 + dx) | (p.x > x1 - dx))
        inner = fl & (p.z < level - 4 * dx) & (p.x > x0 + 4 * dx) & (p.x < x1 - 4 * dx)
        edge_ids, inner_ids = set(p.pid[edge].tolist()), set(p.pid[inner].tolist())
        rows = {"all": [], "edge": [], "inner": []}

        def sample(s):
            q = s.particles
            f = q.kind == FLUID
            rows["all"].append(float(q.rho[f].min()))
            rows["edge"].append(float(q.rho[np.isin(q.pid, list(edge_ids))].min()))
            rows["inner"].append(float(q.rho[np.isin(q.pid, list(inner_ids))].min()))
        sim.add_callback(sample, 0.002)
        sim.run()
        lows[tension] = {k: min(v) for k, v in rows.items()}
    assert lows[True]["all"] < 0.99 * RHO0, lows
    assert lows[False]["all"] >= RHO0, lows
    assert lows["interior"]["edge"] >= RHO0, lows
    assert lows["interior"]["inner"] < 0.99 * RHO0, lows
