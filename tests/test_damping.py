"""Damping zones (the numerical absorbing beach)."""
import math

import numpy as np
import pytest

import sphflume
from conftest import make_case
from sphflume.setup.case import CaseError
from sphflume.engine.damping import factor
from sphflume.engine.particles import FLUID


def test_damping_factor_rises_as_the_square_of_the_distance_into_the_zone():
    dt, beta = 1e-3, 10.0
    assert factor(0.9, 1.0, 2.0, beta, dt) == 1.0                      # before the zone: untouched
    assert factor(1.5, 1.0, 2.0, beta, dt) == pytest.approx(1 - dt * beta * 0.25, abs=1e-15)
    assert factor(2.0, 1.0, 2.0, beta, dt) == pytest.approx(1 - dt * beta, abs=1e-15)
    assert factor(3.0, 1.0, 2.0, beta, dt) == pytest.approx(1 - dt * beta, abs=1e-15)  # full beyond
    # a zone pointing left (start 2, full 1) mirrors it
    assert factor(1.5, 2.0, 1.0, beta, dt) == factor(1.5, 1.0, 2.0, beta, dt)
    assert factor(2.5, 2.0, 1.0, beta, dt) == 1.0
    assert factor(1.5, 1.0, 2.0, 1e4, 1.0) == 0.0                       # never reverses the flow


@pytest.mark.parametrize("integrator", ["verlet", "symplectic"])
def test_flow_in_a_full_strength_zone_decays_at_the_zone_rate(tmp_out, integrator):
    # a 4 m long layer 0.1 m deep moving at u0 = 0.1 m/s, all of it in the zone's full part
    # (β = 10/s). The walls' pressure waves (c0 = 9.9 m/s) travel 0.99 m by t = 0.1 s, so the
    # middle 0.4 m sees a uniform flow that only the zone changes: u(t) = u0 Π(1 − βΔt) =
    # u0 e^(−βt)(1 + O(β²Δt t)), Δt ≈ 4e-4 s: within 0.5 %. Verlet's leapfrog carries the
    # previous velocity too: damping only the current one would leave u0 in the other chain
    # (u would stay near u0/2 … u0, tens of per cent off).
    u0, beta, t_end = 0.1, 10.0, 0.1
    case = make_case(domain=dict(x=[0.0, 4.0], z=[0.0, 0.3]), eos=dict(coef_sound=10.0, depth=0.1),
                     scheme=dict(integrator=integrator),
                     fluid_regions=[dict(type="box", x=[0.01, 3.99], z=[0.0, 0.1], velocity=[u0, 0.0])],
                     solids=[dict(type="tank", x=[0.0, 4.0], z=[0.0, 0.3])],
                     time=dict(end=t_end, output_interval=t_end),
                     damping=[dict(x=[-0.0, 0.0 + 1e-6], strength=beta)])
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    sim.run()
    p = sim.particles
    mid = (p.kind == FLUID) & (np.abs(p.x - 2.0) < 0.2) & (p.z > 0.03)
    u = float(p.vx[mid].mean())
    assert u == pytest.approx(u0 * math.exp(-beta * sim.t), rel=5e-3)
    # uniform flow: no vertical motion appears
    assert abs(float(p.vz[mid].mean())) < 0.01 * u0


def test_damping_zone_outside_the_domain_or_without_length_is_refused():
    with pytest.raises(CaseError, match=r"damping\[0\]\.x: 5\.0 is outside the domain"):
        make_case(damping=[dict(x=[0.5, 5.0])])
    with pytest.raises(CaseError, match=r"damping\[0\]\.x: start and full positions are the same .*no length"):
        make_case(damping=[dict(x=[0.5, 0.5])])
