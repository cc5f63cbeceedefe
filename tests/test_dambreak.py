"""Dam breaks against the shallow-water solutions of Stoker (wet bed) and Ritter (dry bed)."""
import pytest
import numpy as np

import sphflume
from conftest import make_case
from sphflume.physics.analytic import ritter_front, stoker
from sphflume.engine.particles import FLUID

G = 9.81


def _surface(sim, width, x_max):
    """Top of the water [m] in columns of ``width``: highest fluid particle + dz/2."""
    p = sim.particles
    fl = p.kind == FLUID
    edges = np.arange(0.0, x_max + width, width)
    idx = np.clip(np.digitize(p.x[fl], edges) - 1, 0, edges.size - 2)
    top = np.zeros(edges.size - 1)
    np.maximum.at(top, idx, p.z[fl] + 0.5 * sim.case.resolution.spacing_z)
    return 0.5 * (edges[1:] + edges[:-1]), top


@pytest.mark.slow
def test_wet_bed_dam_break_matches_stoker(tmp_out):
    # depth ratio d1/d0 = 0.3 (d0 = 0.15 m, d1 = 0.045 m, 20 particles deep upstream), gate at
    # x0 = 1 m in a 3 m flume. Exact: h_m = 0.5914 d0 = 0.0887 m, S = 0.937 √(g d0) = 1.137 m/s.
    # Up to t = 1 s neither the rarefaction's reflection from the left wall (back at x ≈ 0.2 m
    # by then) nor the bore's arrival at the right wall (t ≈ 1.8 s) reaches the measured region.
    d0, d1, x0, dx = 0.15, 0.045, 1.0, 0.0075
    hm, um, S = stoker(d0, d1, G)
    case = make_case(domain=dict(x=[0.0, 3.0], z=[0.0, 0.4]),
                     resolution=dict(dx=dx, coef_dx=1.4142136), eos=dict(coef_sound=10.0),
                     scheme=dict(integrator="verlet", alpha=0.02, density_diffusion="fourtakas"),
                     time=dict(end=1.0, output_interval=1.0),
                     fluid_regions=[dict(type="box", x=[0.0, x0], z=[0.0, d0]),
                                    dict(type="box", x=[x0, 3.0], z=[0.0, d1])],
                     solids=[dict(type="tank", x=[0.0, 3.0], z=[0.0, 0.4])])
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    rec = []

    def probe(s):
        if s.t < 0.5 - 1e-9:  # the 2D collapse needs t√(g/d0) ≈ 4 to become a shallow-water bore
            return
        xc, top = _surface(s, dx, 3.0)
        ahead = np.nonzero((xc > x0) & (top > 0.5 * (hm + d1)))[0]
        plateau = (xc > x0 + 0.1) & (xc < x0 + 0.7 * S * s.t)  # behind the bore, ahead of the fan
        rec.append((s.t, xc[ahead.max()], np.median(top[plateau])))

    sim.add_callback(probe, 0.02)
    sim.run()
    t, xb, plateau = np.array(rec).T
    late = t >= 0.6 - 1e-9
    # bore speed = distance run since the break / time, over t = 0.6…1 s. (The 2D bore starts
    # behind the shallow-water one and is still catching up: its instantaneous slope over this
    # window runs 3–5 % above S at every resolution tried, see validation/RESULTS.md.)
    speed = np.mean((xb[late] - x0) / t[late])
    # 5 % as the issue asks; measured at this resolution: speed −2 %, depth −2 %
    assert abs(speed / S - 1) < 0.05, (speed, S)
    assert abs(plateau.mean() / hm - 1) < 0.05, (plateau.mean(), hm)


def test_dry_bed_front_never_ahead_of_ritter(tmp_out):
    # column d0 = 0.3 m, 0.3 m wide, dry bed ahead; front = the furthest fluid particle.
    # It may never pass x0 + 2√(g d0) t (Ritter's front, the fastest possible: no bed friction,
    # no vertical acceleration); the tolerance is dx/2, the half spacing between the wall
    # position x0 and the outermost particle centre at t = 0.
    d0, x0, dx = 0.3, 0.3, 0.01
    case = make_case(domain=dict(x=[0.0, 2.0], z=[0.0, 0.5]),
                     resolution=dict(dx=dx, coef_dx=1.4142136), eos=dict(coef_sound=10.0),
                     time=dict(end=0.5, output_interval=0.5),
                     fluid_regions=[dict(type="box", x=[0.0, x0], z=[0.0, d0])],
                     solids=[dict(type="tank", x=[0.0, 2.0], z=[0.0, 0.5])])
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    rec = []
    sim.add_callback(lambda s: rec.append((s.t, s.particles.x[s.particles.kind == FLUID].max())), 0.005)
    sim.run()
    t, front = np.array(rec).T
    ritter = ritter_front(t, d0, G, x0)
    assert (front <= ritter + 0.5 * dx).all(), (t[front > ritter + 0.5 * dx], front[front > ritter + 0.5 * dx])
    # and it does run: by t = 0.5 s (t√(g/d0) = 2.9) the front has covered more than half of
    # Ritter's distance (2D SPH and experiments reach 60–80 % of it at this stage)
    assert front[-1] - x0 > 0.5 * (ritter[-1] - x0)


@pytest.mark.slow
def test_repulsive_walls_keep_every_particle_in_the_tank(tmp_out):
    # Monaghan & Kos walls, no guard: the dry-bed collapse runs along the bed, up the far wall
    # (t ≈ 0.55 s) and falls back; every fluid particle must stay inside the tank's walls at
    # every sample (a particle through a wall would show as x ∉ (0, 2) or z < 0), the front
    # never passes Ritter's (the walls add no push along the bed) and the mass is all there
    d0, x0, dx = 0.3, 0.3, 0.01
    case = make_case(domain=dict(x=[0.0, 2.0], z=[0.0, 0.8]),
                     resolution=dict(dx=dx, coef_dx=1.4142136), eos=dict(coef_sound=10.0),
                     scheme=dict(boundary="repulsive", no_penetration=False),
                     time=dict(end=1.2, output_interval=1.2),
                     fluid_regions=[dict(type="box", x=[0.0, x0], z=[0.0, d0])],
                     solids=[dict(type="tank", x=[0.0, 2.0], z=[0.0, 0.8])])
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    rec = []

    def probe(s):
        p = s.particles
        fl = p.kind == FLUID
        rec.append((s.t, p.x[fl].min(), p.x[fl].max(), p.z[fl].min()))

    sim.add_callback(probe, 0.005)
    info = sim.run().info
    assert info["status"] == "completed"
    t, xmin, xmax, zmin = np.array(rec).T
    assert xmin.min() > 0.0 and xmax.max() < 2.0 and zmin.min() > 0.0, (xmin.min(), xmax.max(), zmin.min())
    early = t < 0.5
    assert (xmax[early] <= ritter_front(t[early], d0, G, x0) + 0.5 * dx).all()
    assert sim.particles.n_fluid == 900
