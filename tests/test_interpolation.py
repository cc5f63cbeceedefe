"""Model.interpolate's velocity fields: the first-order consistent interpolate of the fluid's
velocity, which validation/particle_scale.py subtracts from each particle's own velocity to find
the motion at the particle scale."""
import numpy as np

import sphflume
from conftest import make_case
from sphflume.engine.particles import FLUID


def _block(tmp_out):
    case = make_case(time=dict(end=1e-4, output_interval=1e-4), fluid_regions=[dict(type="still_water", level=0.5)])
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    m, p = sim.model, sim.particles
    fl = p.kind == FLUID
    rng = np.random.default_rng(11)
    dx = case.resolution.dx
    p.x[fl] += rng.uniform(-0.3, 0.3, fl.sum()) * dx
    p.z[fl] += rng.uniform(-0.3, 0.3, fl.sum()) * dx
    return m, p, dx


def test_velocity_interpolate_is_exact_for_a_linear_field_and_keeps_a_zigzag_out(tmp_out):
    m, p, dx = _block(tmp_out)
    p.vx[:] = 0.3 - 0.4 * p.x + 0.25 * p.z
    p.vz[:] = -0.2 + 0.6 * p.x + 0.05 * p.z
    m.moved()
    m.refresh()
    fl = p.kind == FLUID
    got = m.interpolate(p.x, p.z, ("u", "w"))
    # away from the free surface (0.5 m) every support is full: exact to round-off (1e-10 of
    # the field's 0.4 m/s range); the walls take no part (fluid particles only), so the rows at
    # the walls are one-sided and still exact: the fit is first order
    inner = fl & (p.z < 0.5 - 3 * dx)
    for name, v in (("u", p.vx), ("w", p.vz)):
        err = np.abs(got[name][inner] - v[inner]).max()
        assert err < 1e-10, (name, err)
    # a particle-scale zigzag (±5 mm/s by the parity of each particle's column and row, which
    # no linear field over a support of 4 spacings carries) added to the same field: the
    # residual v − interpolate holds most of it. The interpolate keeps the particle's own share
    # of its kernel sum (V W(0) ≈ 0.14 with Wendland at h = 2dx) and what its jittered
    # neighbours' signs leave: measured here, the residual's rms is 0.73 of the zigzag's, the
    # interpolate departs from the linear field by 0.44 of it (rms), and the residual follows
    # the zigzag with correlation 0.92. Bounds: residual rms 0.5–1.25 of 5 mm/s, departure
    # < 0.6, correlation > 0.85 (a per-particle value, or a fit in another particle order,
    # fails them all)
    col = np.rint(p.x / dx).astype(int)
    row = np.rint(p.z / dx).astype(int)
    zig = 0.005 * np.where((col + row) % 2 == 0, 1.0, -1.0)
    lin = p.vz.copy()
    p.vz[:] = lin + zig
    m.moved()
    m.refresh()  # sorts: the fields go with the particles
    lin_sorted = -0.2 + 0.6 * p.x + 0.05 * p.z
    zig_sorted = p.vz - lin_sorted
    w = m.interpolate(p.x, p.z, ("w",))["w"]
    fl = p.kind == FLUID
    inner = fl & (p.z < 0.5 - 3 * dx) & (p.z > 3 * dx)
    resid = (p.vz - w)[inner]
    rms = np.sqrt(np.mean(resid ** 2))
    assert 0.5 * 0.005 < rms < 1.25 * 0.005, rms
    assert np.sqrt(np.mean((w[inner] - lin_sorted[inner]) ** 2)) < 0.6 * 0.005
    assert np.corrcoef(resid, zig_sorted[inner])[0, 1] > 0.85
