"""Forces on structures from the fluid's forces on their boundary particles."""
from types import SimpleNamespace

import pytest
import numpy as np

import sphflume
from conftest import make_case
from sphflume.engine.particles import FLUID
from sphflume.measure.forces import SamplingColumn, read_forces


@pytest.mark.slow
def test_hydrostatic_force_on_a_wall_and_the_weight_on_the_tank(tmp_out):
    # still water d = 0.5 m between the tank's left wall and a vertical wall at x = 0.8 m
    # (dx = 0.01, c0 = 20√(gd)); time-means over the settled second t = 0.5…1.5 s.
    d, dx = 0.5, 0.01
    case = make_case(domain=dict(x=[0.0, 1.0], z=[0.0, 0.8]), resolution=dict(dx=dx, coef_dx=1.4142136),
                     eos=dict(coef_sound=20.0), time=dict(end=1.5, output_interval=1.5),
                     fluid_regions=[dict(type="box", x=[0.0, 0.8], z=[0.0, d])],
                     solids=[dict(type="wall", x=[0.8, 0.9], z=[0.0, 0.7]),
                             dict(type="tank", x=[0.0, 1.0], z=[0.0, 0.8])],
                     forces=[dict(name="wall", solid=0), dict(name="tank", solid=1)], gauge_interval=0.02)
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    sim.run()
    names, a = read_forces(tmp_out / "forces.csv")
    assert names == ["wall_Fx", "wall_Fz", "tank_Fx", "tank_Fz"]
    m = a[a[:, 0] >= 0.5].mean(axis=0)
    F = 0.5 * 1000 * 9.81 * d * d       # ½ ρ g d² = 1226 N/m
    W = sim.fluid_mass() * 9.81          # the water's weight [N/m]
    # the solids carry the weight: momentum is conserved pair by pair, so once settled the
    # time-mean is exact to the ringing's residue (measured 1.0001): 0.2 %. (The bed particles
    # under the wall's foot stand for the wall's corner and count for the wall: 0.3 % of it.)
    assert abs(-(m[2] + m[4]) / W - 1) < 2e-3
    # horizontal: ½ρgd² on the wall, the same and opposite on the tank's left wall, within 2 %
    # (measured −1.0 % at dx = 0.01, −2.0 % at dx = 0.02: the top half-spacing of the column,
    # where the kernel is truncated, carries less than its hydrostatic share; first order in dx)
    assert abs(m[1] / F - 1) < 0.02, m[1] / F
    assert abs(-m[3] / F - 1) < 0.02, m[3] / F
    assert abs(m[2]) < 0.01 * W         # and nearly no vertical load on a vertical wall


def test_probe_resort_keeps_forces_with_their_particles(tmp_out):
    # probes re-sort the particles between steps; the rates the force probes read must move
    # with them. Scramble a consistent state (particles and rates by the same permutation),
    # let refresh() sort it back, and the force on each solid is unchanged (to round-off).
    case = make_case(solids=[dict(type="wall", x=[0.8, 0.9], z=[0.0, 0.7]),
                             dict(type="tank", x=[0.0, 1.0], z=[0.0, 0.8])],
                     fluid_regions=[dict(type="box", x=[0.0, 0.8], z=[0.0, 0.5])])
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    sim.model.evaluate()
    before = [sim.model.solid_force(k) for k in (0, 1)]
    assert abs(before[0][0]) > 100.0  # the wall does carry a force (≈ ½ρgd² = 1226 N/m)
    perm = np.random.default_rng(1).permutation(sim.particles.n).astype(np.uint32)
    sim.particles.reorder(perm)
    for name in ("ax", "az", "drho"):
        getattr(sim.model.rates, name)[:] = getattr(sim.model.rates, name)[perm]
    sim.model.refresh()
    after = [sim.model.solid_force(k) for k in (0, 1)]
    np.testing.assert_allclose(after, before, rtol=1e-9)


def test_sampling_volumes_read_the_water_a_dbc_wall_keeps_off():
    # After an impact DBC keeps the water 2–2.5 dx off a wall's face at h = 2dx (Ramsden's medium
    # frames, t = 14.0…15.0 s: 0.030–0.037 m at dx = 0.015; the wall particles keep the density the
    # impact gave them), though in still water it lies within dx/3 of it. A column centred dx off
    # the face, 2dx across ([0, 0.03] m), then holds no particle and reads 0 (the fifteenth
    # session's Ramsden run at h = 2.5dx). The default column spans [0, 2h] (centred h off the
    # face, 2h across; its second column at 2h): it must find hydrostatic water standing 0.035 m
    # off a vertical face and give ½ρgd² (exact here: p depends on z only, so the extrapolation
    # adds nothing, and the boxes' edges fall between rows; 1 % allows round-off in their bounds).
    dx, d = 0.015, 0.12
    case = make_case(domain=dict(x=[0.0, 1.0], z=[0.0, 0.4]), resolution=dict(dx=dx, coef_dx=2.0),
                     fluid_regions=[dict(type="box", x=[0.0, 0.6], z=[0.0, d])],
                     solids=[dict(type="wall", x=[0.6, 0.7], z=[0.0, 0.36]),   # 12 boxes of 2dz
                             dict(type="tank", x=[0.0, 1.0], z=[0.0, 0.4], walls=["bottom"])],
                     forces=[dict(name="s", solid=0, method="sampling", face="front")], gauge_interval=0.02)
    X, Z = np.meshgrid(0.6 - 0.035 - dx * np.arange(12), dx * (0.5 + np.arange(8)))
    rho_g = 1000.0 * 9.81
    model = SimpleNamespace(particles=SimpleNamespace(kind=np.full(X.size, FLUID), x=X.ravel(), z=Z.ravel()),
                            pressure=lambda: rho_g * (d - Z.ravel()))
    fx, fz = SamplingColumn(case, 0, case.forces[0]).force(model)
    F = 0.5 * rho_g * d * d               # 70.6 N/m along +x, onto the wall's front face
    assert abs(fx / F - 1) < 0.01 and abs(fz) < 1e-9, fx / F
