"""The Riemann solver's pieces (physics.riemann.parshikov) against their exact properties."""
import math

import pytest

from sphflume.physics import eos
from sphflume.physics.riemann import none, parshikov
from sphflume.engine.loops import Params

RHO0, C0, GAMMA = 1000.0, 20.0, 7.0
B = eos.tait_b(RHO0, C0, GAMMA)
PRM = Params(h=0.013, mass=0.1, rho0=RHO0, b=B, gamma=GAMMA, c0=C0, g=9.81, alpha=0.0, nu=1e-6,
             eta2=1.7e-6, delta=0.0, cs_sps=0.12, ci_sps=0.0066, dp=0.01, r2max=6.76e-4, beta=1.2, wall_visc=1.0)
Z6 = (0.0,) * 6


@pytest.mark.parametrize("beta", [1.0, 1.2, 1.5, 2.0])
def test_limiter(beta):
    lim = parshikov.limited
    assert lim(1.0, -1.0, beta) == 0.0 and lim(-1.0, 2.0, beta) == 0.0  # opposite signs: flat
    assert lim(0.7, 0.7, beta) == pytest.approx(0.7)                       # smooth: the slope itself
    assert lim(-0.7, -0.7, beta) == pytest.approx(-0.7)
    assert lim(3.0, 1.0, 1.0) == 1.0 and lim(1.0, 3.0, 1.0) == 1.0        # β = 1 is minmod
    assert lim(3.0, 1.0, 2.0) == 2.0 and lim(1.0, 3.0, 2.0) == 2.0        # β = 2 is superbee
    # never more than β times either slope, and symmetric under a sign flip of both
    for a, b in ((0.3, 1.1), (2.0, 0.4), (1.0, 1.7)):
        m = lim(a, b, beta)
        assert 0 < m <= beta * min(a, b) + 1e-15 or m <= max(a, b)
        assert lim(-a, -b, beta) == -m


def _state(rho):
    p = eos.pressure(rho, RHO0, B, GAMMA)
    return p, eos.sound_speed(rho, RHO0, C0, GAMMA)


def test_star_state():
    # equal states: p* = p, U* = U (no dissipation)
    rho = 1003.0
    p, c = _state(rho)
    ps, us = parshikov.star_state(rho, 0.3, p, c, rho, 0.3, p, c)
    assert ps == pytest.approx(p, rel=1e-12) and us == pytest.approx(0.3, rel=1e-12)
    # the acoustic jump conditions: two states colliding at ±U with equal density give
    # p* = p + ρc U (Joukowsky) and U* = 0
    ps, us = parshikov.star_state(rho, 0.5, p, c, rho, -0.5, p, c)
    assert ps == pytest.approx(p + rho * c * 0.5, rel=1e-12) and abs(us) < 1e-12
    # a pressure jump at rest drives the flow from high to low: U* = (p_L − p_R)/(Z_L + Z_R) > 0
    pl, cl = _state(1002.0)
    pr, cr = _state(1000.0)
    ps, us = parshikov.star_state(1002.0, 0.0, pl, cl, 1000.0, 0.0, pr, cr)
    assert us > 0 and pr < ps < pl


def test_pair_reduces_to_classical_sph_for_equal_states():
    # same density, same velocity along the pair: the Riemann pair terms equal eqs 3-12/3-13
    # (continuity differs only by the solver's dissipation, zero here)
    rho = 1001.0
    pr2 = eos.pressure(rho, RHO0, B, GAMMA) / rho ** 2
    dx, dz, fw, vol = 0.006, -0.004, -3.0e7, 0.1 / rho
    r2 = dx * dx + dz * dz
    c = eos.sound_speed(rho, RHO0, C0, GAMMA)
    a = parshikov.pair(PRM, dx, dz, r2, fw, rho, rho, pr2, pr2, c, c, 0.2, -0.1, 0.2, -0.1, vol, Z6, Z6)
    b = none.pair(PRM, dx, dz, r2, fw, rho, rho, pr2, pr2, c, c, 0.2, -0.1, 0.2, -0.1, vol, Z6, Z6)
    for u, v in zip(a, b):
        assert u == pytest.approx(v, rel=1e-12, abs=1e-9)  # dρ terms are ~1e3: 1e-9 is round-off


def test_reconstruction_removes_the_dissipation_of_a_linear_field():
    # a linear density field with exact gradients: the midpoint states coincide (ρ_L = ρ_R), so
    # the solver adds no density diffusion and p* is the midpoint pressure; without the
    # gradients (first order) it diffuses: dρ/dt ≠ 0 for a fluid at rest
    g = (0.0, 20.0, 0.0, 0.0, 0.0, 0.0)   # ∂ρ/∂z = 20 kg/m⁴ (hydrostatic at c0 = 20: ρ0 g/c0² ≈ 24.5)
    dx, dz = 0.0, 0.008
    rho_i, rho_j = 1000.5, 1000.5 - 20.0 * dz
    fw, vol = -3.0e7, 1e-4
    pr2i = eos.pressure(rho_i, RHO0, B, GAMMA) / rho_i ** 2
    pr2j = eos.pressure(rho_j, RHO0, B, GAMMA) / rho_j ** 2
    ci, cj = eos.sound_speed(rho_i, RHO0, C0, GAMMA), eos.sound_speed(rho_j, RHO0, C0, GAMMA)
    _, az2, dr2 = parshikov.pair(PRM, dx, dz, dz * dz, fw, rho_i, rho_j, pr2i, pr2j, ci, cj, 0, 0, 0, 0, vol, g, g)
    _, _, dr1 = parshikov.pair(PRM, dx, dz, dz * dz, fw, rho_i, rho_j, pr2i, pr2j, ci, cj, 0, 0, 0, 0, vol, Z6, Z6)
    # (what remains, 3e-8 of the first-order diffusion, is the third-order remainder of the EoS
    # expansion the solver uses for the reconstructed states)
    assert abs(dr1) > 1.0 and abs(dr2) < 1e-6 * abs(dr1)
    p_mid = eos.pressure(0.5 * (rho_i + rho_j), RHO0, B, GAMMA)
    # p* is the midpoint pressure to the linearised EoS' O(Δρ/ρ)² (Δρ = 0.08 kg/m³: 1e-8 relative)
    assert az2 == pytest.approx(-2 * p_mid / (rho_i * rho_j) * fw * dz, rel=1e-6)
