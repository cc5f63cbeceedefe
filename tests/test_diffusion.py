"""The δ-SPH density diffusion terms on still water plus a linear dynamic density: Antuono et
al.'s (2010) term (on the dynamic density) is nearly zero for it wherever its particles' supports
hold a gradient (the free surface and the bed included), while Molteni & Colagrossi's and
Fourtakas et al.'s are not, at the free surface above all: the hydrostatic part Fourtakas
removes is still water's only, and a wave's dynamic density has a vertical gradient of its own
(validation/RESULTS.md: there the Fourtakas term moved density from the two top rows downward
and fed the fluid energy)."""
import numpy as np

from conftest import make_case
from sphflume.engine.model import Model
from sphflume.engine.particles import FLUID
from sphflume.physics import eos

DX, H = 0.02, 0.04       # the cases' h = 2dx
LEVEL = 0.5


def _diffusion_rates(name):
    """dρ/dt [kg/m³/s] of each fluid particle of a jittered block at rest whose density is still
    water's (Tait at ρ0 g × depth) plus the linear field 4(x − 0.5) + 10(z − 0.25): at rest
    continuity gives nothing, so the rate is the δ-term alone. Returns (x, z, dρ/dt) of the fluid."""
    case = make_case(resolution=dict(dx=DX, coef_dx=2.0), scheme=dict(density_diffusion=name),
                     fluid_regions=[dict(type="still_water", level=LEVEL)])
    m = Model(case)
    p = m.particles
    fl = p.kind == FLUID
    rng = np.random.default_rng(5)
    p.x[fl] += rng.uniform(-0.2, 0.2, fl.sum()) * DX  # disorder: a lattice's symmetry would hide errors
    p.z[fl] += rng.uniform(-0.2, 0.2, fl.sum()) * DX
    p.vx[:] = 0.0
    p.vz[:] = 0.0
    b = eos.tait_b(case.fluid.rho0, m.c0, case.fluid.gamma)
    still = np.array([eos.hydrostatic_density(max(LEVEL - zi, 0.0), case.fluid.rho0, case.fluid.gravity, b,
                                              case.fluid.gamma) for zi in p.z])
    p.rho[:] = still + 4.0 * (p.x - 0.5) + 10.0 * (p.z - 0.25)
    m.moved()
    r = m.evaluate()
    fl = p.kind == FLUID
    return p.x[fl].copy(), p.z[fl].copy(), r.drho[fl].astype(np.float64)


def test_antuono_term_all_but_vanishes_for_a_linear_dynamic_field_where_the_others_do_not():
    x, z, d_ant = _diffusion_rates("antuono")
    top = z.max()
    near_side = (x < 3 * H) | (x > 1.0 - 3 * H)
    near_bed_or_top = (z < 3 * H) | (z > top - 3 * H)
    # a particle in a corner of the block has a quarter of a support, det M ≈ 0.04, below the
    # term's 0.1: its gradient is taken as zero, and its pairs (with it and with its neighbours,
    # a support further) keep half of the linear part; the other particles, the surface and bed
    # rows included, have gradients exact for a linear field. What is left is not round-off: the
    # hydrostatic difference is taken from each particle's own pressure, and the linear part
    # (±3 kg/m³) moves that pressure ±1.5 kPa, the still-water slope it removes by ±2 %, so the
    # dynamic field each particle sees differs slightly from its neighbours': measured 0.11 kg/m³/s
    # at most, 0.34 % of the Fourtakas term's surface value (32 kg/m³/s). Bound 1 %: the term
    # without its gradients (that is, Fourtakas') fails it 100×
    keep = ~(near_side & near_bed_or_top)
    surface = keep & (z > top - 2 * H)
    for name in ("molteni", "fourtakas"):
        xo, zo, d = _diffusion_rates(name)
        assert np.allclose(xo, x) and np.allclose(zo, z)  # the same particles in the same order
        # the surface rows see a term ∝ δ c0 |∇ρᵈ| ≈ 0.1 · 22 · 10 = 22 kg/m³/s from the cut
        # support: measured 33 and 32 kg/m³/s at the top row
        assert np.abs(d[surface]).max() > 10.0, (name, np.abs(d[surface]).max())
    assert np.abs(d_ant[keep]).max() < 0.01 * np.abs(d[surface]).max(), np.abs(d_ant[keep]).max()
