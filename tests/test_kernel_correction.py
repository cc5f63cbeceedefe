"""Kernel gradient correction (Bonet & Lok 1999; thesis §3.3.4): the corrected gradient of a
linear field is exact on a disordered particle set, and it removes the hydrostatic bias."""
import numpy as np
import pytest

import sphflume
from conftest import make_case
from sphflume.engine.particles import FLUID

RHO, G = 1000.0, 9.81


def test_corrected_gradient_of_a_linear_field_is_exact_on_disordered_particles(tmp_out):
    # particles of a water block jittered by up to 0.3 dx, then linear ρ, u, w fields: the
    # corrected gradients (the M⁻¹-corrected SPH gradient the Riemann solver and the kernel
    # gradient correction share) equal the fields' slopes to 1e-10 relative wherever the
    # support is full enough to be corrected (det M ≥ GRADIENT_DET_MIN)
    from sphflume.engine.loops import GRADIENT_DET_MIN  # noqa: F401  (the rule the pass applies)
    case = make_case(scheme=dict(riemann="parshikov"), time=dict(end=1e-4, output_interval=1e-4),
                     fluid_regions=[dict(type="still_water", level=0.5)])
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    m, p = sim.model, sim.particles
    rng = np.random.default_rng(7)
    fl = p.kind == FLUID
    dx = case.resolution.dx
    p.x[fl] += rng.uniform(-0.3, 0.3, fl.sum()) * dx
    p.z[fl] += rng.uniform(-0.3, 0.3, fl.sum()) * dx
    a = (1000.0, 3.0, -7.0)     # ρ = 1000 + 3x − 7z
    b = (0.1, -0.4, 0.25)       # u = 0.1 − 0.4x + 0.25z
    c = (-0.2, 0.6, 0.05)       # w = −0.2 + 0.6x + 0.05z
    p.rho[:] = a[0] + a[1] * p.x + a[2] * p.z
    p.vx[:] = b[0] + b[1] * p.x + b[2] * p.z
    p.vz[:] = c[0] + c[1] * p.x + c[2] * p.z
    m.moved()
    m.refresh()
    cl = m.cells
    m.loops.gradient_pass(m.params, p.x, p.z, p.vx, p.vz, p.rho, m.pr2, p.kind, m.vol, cl.cell_start,
                          m.keys_sorted, cl.grid.ncx, m.grad)
    fl = p.kind == FLUID
    done = fl & (np.abs(m.grad).sum(axis=0) > 0)
    assert done.sum() > 0.7 * fl.sum()  # most particles are corrected (all but the surface ones)
    want = np.array([a[1], a[2], b[1], b[2], c[1], c[2]])[:, None]
    err = np.abs(m.grad[:, done] - want).max() / np.abs(want).max()
    assert err < 1e-10, err


@pytest.mark.slow
def test_gradient_correction_removes_the_hydrostatic_bias(tmp_out):
    # the tank of test_hydrostatic (dx = 0.01, c0 = 20√(gd), 1 s, mean over t = 0.4…1 s):
    # uncorrected the bottom pressure sits +1.2 % above ρgd (the lattice moment and the start
    # density, validation/RESULTS.md); corrected it must be within 0.3 % (issue 13)
    from test_hydrostatic import _settle
    s, _ = _settle(tmp_out, 0.5, 0.01, t_end=1.0, t_avg=0.4, kernel_correction="gradient")
    ratio = s[:, 0].mean() / (RHO * G * 0.5)
    assert abs(ratio - 1) < 0.003, ratio
