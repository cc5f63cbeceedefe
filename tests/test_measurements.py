"""Velocity profiles, overtopping and the flap wavemaker."""
import math

import numpy as np
import pytest

import sphflume
from conftest import make_case
from sphflume.setup.case import CaseError
from sphflume.io.output import read_series
from sphflume.engine.particles import MOVING


def test_velocity_profile_boxes_read_the_flow_they_hold(tmp_out):
    # water 0.3 m deep moving at u = 0.5 m/s, w = −0.1 m/s: sampled at t = 0 the profile's
    # boxes below the surface read exactly that (the mean of identical values), the box
    # that straddles the surface too, and the boxes above it are empty (NaN)
    case = make_case(fluid_regions=[dict(type="box", x=[0.1, 0.9], z=[0.0, 0.3], velocity=[0.5, -0.1])],
                     time=dict(end=0.004, output_interval=0.004),
                     velocity_profiles=[dict(name="v", x=0.5, z=[0.0, 0.5], boxes=10)], gauge_interval=0.002)
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    sim.run()
    names, a = read_series(tmp_out / "velocity.csv")
    assert names[:2] == ["v_1_u", "v_1_w"] and len(names) == 20
    row = a[0, 1:].reshape(10, 2)
    np.testing.assert_allclose(row[:6], [[0.5, -0.1]] * 6, rtol=1e-12)  # boxes 0…0.3 m
    assert np.isnan(row[6:]).all()                                      # boxes 0.3…0.5 m


def test_overtopping_counts_the_volume_that_spills_over_a_crest(tmp_out):
    # a block of water 0.3 m × 0.06 m (0.018 m³/m) resting on a platform that slopes 1:2.5 down
    # to its edge at x = 0.5 m slides off and pours over that edge into a basin. By t = 1.2 s it
    # has all crossed (measured: 0.978 of it at 1.0 s, all at 1.2 s): the volume counted past the
    # section is the block's within 2 % (a particle is m/ρ0 = dx² of water), never more, and
    # the discharge integrates back to it (trapezoidal rule on the samples; measured 1.0004).
    dx = 0.01
    zt = lambda x: 0.2 + 0.4 * (0.5 - x)  # noqa: E731  (the platform's top)
    case = make_case(domain=dict(x=[-0.3, 1.5], z=[0.0, 0.8]), resolution=dict(dx=dx, coef_dx=1.4142136),
                     eos=dict(coef_sound=10.0, depth=0.3), time=dict(end=1.2, output_interval=1.2),
                     fluid_regions=[dict(type="polygon", points=[[0.0, zt(0.0)], [0.3, zt(0.3)], [0.3, zt(0.3) + 0.06],
                                                                 [0.0, zt(0.0) + 0.06]])],
                     solids=[dict(type="polygon", points=[[-0.3, 0.0], [0.5, 0.0], [0.5, 0.2], [-0.3, zt(-0.3)]]),
                             dict(type="tank", x=[-0.3, 1.5], z=[0.0, 0.8], walls=["right", "bottom"])],
                     overtopping=[dict(name="edge", x=0.5)], gauge_interval=0.01)
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    V0 = sim.particles.n_fluid * dx * dx
    assert V0 == pytest.approx(0.018, rel=0.03)  # the block on the lattice
    sim.run()
    names, a = read_series(tmp_out / "overtopping.csv")
    assert names == ["edge_V", "edge_Q"]
    t, V, Q = a[:, 0], a[:, 1], a[:, 2]
    assert V[0] == 0.0 and abs(V[-1] / V0 - 1) < 0.02 and V.max() <= V0 + 1e-12
    assert abs(np.trapezoid(Q, t) / V[-1] - 1) < 0.02
    assert Q.max() > 0.02  # it poured (peak discharge measured 0.060 m³/s per m)


def _flap_case(tmp_path, rows):
    f = tmp_path / "flap.csv"
    f.write_text("t,X\n" + "\n".join(f"{t},{x}" for t, x in rows))
    raw = dict(domain=dict(x=[-0.1, 2.0], z=[0.0, 0.6]), resolution=dict(dx=0.02, coef_dx=1.4142136),
               eos=dict(coef_sound=10.0, depth=0.3), time=dict(end=0.5, output_interval=0.5),
               fluid_regions=[dict(type="still_water", level=0.3, x=[0.0, 2.0])],
               solids=[dict(type="tank", x=[0.0, 2.0], z=[0.0, 0.6], walls=["right", "bottom"])],
               wavemakers=[dict(type="file_flap", x=0.0, z=[0.0, 0.5], file=str(f), hinge_z=0.0)])
    return make_case(**raw)


def test_flap_turns_about_its_hinge(tmp_path):
    # the file moves the board's top (0.5 m above the hinge) towards +x at 0.1 m/s: at the
    # end (t ≈ 0.5 s) every board particle keeps its distance to the hinge, has turned by
    # atan(X/0.5), and moves with ω × r
    case = _flap_case(tmp_path, [(0.0, 0.0), (1.0, 0.1)])
    sim = sphflume.Simulation(case, out_dir=tmp_path / "out", write_vtk=False, progress=False)
    sim.run()
    p = sim.particles
    b = p.kind == MOVING
    x0, z0 = p.row("x_ref")[b], p.row("z_ref")[b]
    x, z = p.x[b], p.z[b]
    np.testing.assert_allclose(np.hypot(x, z), np.hypot(x0, z0), atol=1e-9)
    X = 0.1 * sim.t
    turned = np.arctan2(x, z) - np.arctan2(x0, z0)  # clockwise angle from the vertical
    np.testing.assert_allclose(turned, math.atan(X / 0.5), atol=1e-9)
    omega = (0.1 / 0.5) / (1 + (X / 0.5) ** 2)  # dθ/dt [rad/s]
    np.testing.assert_allclose(p.vx[b], omega * z, atol=1e-9)
    np.testing.assert_allclose(p.vz[b], -omega * x, atol=1e-9)


def test_flap_reference_must_be_above_the_hinge(tmp_path):
    f = tmp_path / "m.csv"
    f.write_text("0,0\n1,0.1\n")
    with pytest.raises(CaseError, match=r"wavemakers\[0\]: reference_z = 0.1 must be above the hinge"):
        make_case(domain=dict(x=[-0.1, 2.0], z=[0.0, 0.6]),
                  solids=[dict(type="tank", x=[0.0, 2.0], z=[0.0, 0.6], walls=["right", "bottom"])],
                  wavemakers=[dict(type="file_flap", x=0.0, z=[0.0, 0.5], file=str(f), hinge_z=0.2, reference_z=0.1)])
