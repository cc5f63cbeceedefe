"""The energy budget (``measure.energy``): the elastic energy's closed form, the budget closing
on a dam break, and a run that measures it identical to one that does not."""
import csv

import numpy as np
import pytest

import sphflume
from conftest import make_case
from sphflume.physics import eos


def test_internal_energy_is_the_integral_of_p_over_rho_squared():
    # e(ρ) = ∫ρ0^ρ p/ρ'² dρ' by the trapezoidal rule on 200,001 points (error ~1e-11 relative):
    # the closed form to 1e-9, in compression, in tension and at a 5 % impact
    rho0, c0, gamma = 1000.0, 20.0, 7.0
    b = eos.tait_b(rho0, c0, gamma)
    for rho in (990.0, 1000.5, 1010.0, 1050.0):
        x = np.linspace(rho0, rho, 200_001)
        f = np.array([eos.pressure(v, rho0, b, gamma) for v in x]) / x ** 2
        quad = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x)))
        assert eos.internal_energy(rho, rho0, b, gamma) == pytest.approx(quad, rel=1e-9)
    # small compressions: c0² e²/2, the acoustic energy (here e = 5e-4: to 0.1 %)
    assert eos.internal_energy(1000.5, rho0, b, gamma) == pytest.approx(0.5 * c0 ** 2 * 5e-4 ** 2, rel=1e-3)


def _dam_break(out, energy):
    # a 0.3 m column collapsing over a dry bed, DBC, α = 0.1 (so that the viscous work is a
    # sizeable share of the energy) and δ-SPH, to 0.4 s: the front has run 0.7 m and hit nothing
    # gauge_interval: the density log refreshes (sorts) the particles at the same instants with
    # or without the budget, so that the two runs sum their pairs in the same order
    extra = {"energy_interval": 0.002} if energy else {}
    case = make_case(domain=dict(x=[0.0, 1.5], z=[0.0, 0.5]),
                     resolution=dict(dx=0.01, coef_dx=1.4142136), eos=dict(coef_sound=10.0),
                     scheme=dict(alpha=0.1, density_diffusion="molteni"),
                     time=dict(end=0.4, output_interval=0.4),
                     fluid_regions=[dict(type="box", x=[0.0, 0.3], z=[0.0, 0.3])],
                     solids=[dict(type="tank", x=[0.0, 1.5], z=[0.0, 0.5])], gauge_interval=0.002, **extra)
    sim = sphflume.Simulation(case, out_dir=out, write_vtk=False, progress=False)
    sim.run()
    return sim


def test_energy_budget_closes_on_a_dam_break_and_leaves_the_run_alone(tmp_path):
    with_budget = _dam_break(tmp_path / "a", True)
    without = _dam_break(tmp_path / "b", False)
    # five extra pair loops a sample into scratch rates: the run itself bit for bit the same
    pa, pb = with_budget.particles, without.particles
    for name in ("x", "z", "vx", "vz", "rho"):
        np.testing.assert_array_equal(getattr(pa, name), getattr(pb, name))
    with open(tmp_path / "a" / "energy.csv") as fh:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]
    assert len(rows) > 150
    e0, e1 = rows[0], rows[-1]
    released = e0["potential"] - e1["potential"]
    assert released > 50.0  # J/m: the column has fallen (82.6 measured)
    # the artificial viscosity only takes energy (Monaghan's Π ≥ 0 on approaching pairs): its
    # power is ≤ 0 at every sample (a wrong sign or a pair counted once would break this)
    assert all(r["p_viscous"] <= 1e-12 for r in rows)
    # the budget: the total changes by the works of the terms (10.0 J/m spent of the 82.6
    # released, 8.2 by the viscosity), to what the symplectic step's O(dt²) error and the
    # trapezoidal rule at 2 ms leave: measured 4e-5 J/m, so 1e-3 of the spent energy is a wide
    # margin that a term missed, doubled or of the wrong sign (≥ 0.4 J/m here) cannot pass
    spent = -(e1["w_viscous"] + e1["w_diffusion"] + e1["w_walls"] + e1["w_pressure"])
    assert spent > 5.0
    assert abs(e1["unaccounted"]) < 1e-3 * spent, (e1["unaccounted"], spent)


@pytest.mark.parametrize("diffusion", ["fourtakas", "antuono"])
def test_still_water_gives_the_density_diffusion_no_work(diffusion):
    # Fourtakas' δ-term on still water as the cases start it (Tait at p = ρ0 g × depth): with
    # the hydrostatic difference taken from each particle's own state the term vanishes, rows at
    # the bed included, so it does no work. With the paper's form (the water's compressibility at
    # the surface at every depth) the bed row, whose neighbours are all above it, gained
    # 5 kg/m³/s and the term fed this 1 m tank ~0.1 W/m (measured on the Hsiao & Lin preview:
    # 2.1 W/m over its 15 m). The bound, 1e-6 W/m, is round-off over 500 particles' rates.
    # Antuono's term is taken on the same dynamic density, so it vanishes too, its gradients
    # included; on the total density it would not: Tait's still water is not linear in depth
    # (its gradient grows 4 % over this tank), and that curvature gave the bed row 0.3 kg/m³/s
    from sphflume.engine.model import Model
    from sphflume.engine.particles import FLUID
    case = make_case(domain=dict(x=[0.0, 1.0], z=[0.0, 0.4]), resolution=dict(dx=0.02, coef_dx=2.0),
                     eos=dict(coef_sound=10.0), scheme=dict(density_diffusion=diffusion),
                     fluid_regions=[dict(type="still_water", level=0.2)],
                     solids=[dict(type="tank", x=[0.0, 1.0], z=[0.0, 0.4])])
    model = Model(case)
    power = model.power_terms()
    full, _, no_diffusion = model._scratch[:3]
    fluid = model.particles.kind == FLUID
    d = np.abs(full.drho[fluid] - no_diffusion.drho[fluid])
    assert d.max() < 1e-9, d.max()  # kg/m³/s
    assert abs(power["diffusion"]) < 1e-6, power
    # the per-particle form sums to the totals (the same rates, summed in one order)
    per = model.power_terms(per_particle=True)
    for k, v in power.items():
        assert per[k].shape == (fluid.sum(),)
        assert abs(float(np.sum(per[k])) - v) <= 1e-12 * max(1.0, abs(v)), (k, v)
