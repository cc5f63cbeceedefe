"""Accurate wall boundary (mDBC), pressure on sloping faces and the two force methods, against
hydrostatics on the Hsiao & Lin seawall (issue 3: the thesis' fig 6-20 check, which it passed
with an 11 % mean error)."""
import math

import numpy as np
import pytest

import sphflume
from conftest import every_band, make_case, position_codes
from sphflume.setup.case import CaseError, case_from_dict
from sphflume.measure.forces import read_forces
from sphflume.measure.gauges import read_gauges
from sphflume.engine.loops import pressure_field
from sphflume.engine.particles import FIXED, FLUID

RHO_G = 1000.0 * 9.81
SEAWALL = dict(type="seawall", toe=[13.6, 0.18], front_slope=0.30 / 0.076, crest_z=0.256,
               crest_width=0.048, back_slope=0.097 / 0.054, back_z=0.202)
# pressure points on the front face (../shared/data/hsiao_lin_2010/GEOMETRY.txt) below SWL 0.24 m
FACE_X = [13.63, 13.67, 13.70, 13.73, 13.77, 13.80]


def _seawall_case(boundary, dx=0.005, end=0.6, **extra):
    raw = dict(name="seawall_still", domain=dict(x=[12.95, 14.35], z=[0.1, 0.45]),
               resolution=dict(dx=dx, coef_dx=1.4142136), eos=dict(coef_sound=20.0, depth=0.09),
               scheme=dict(boundary=boundary), time=dict(end=end, output_interval=end),
               fluid_regions=[dict(type="still_water", level=0.24, x=[12.95, 13.9])],  # seaward side only
               solids=[SEAWALL, dict(type="beach", points=[[13.0, 0.15], [14.3, 0.215]], base_z=0.1),
                       dict(type="tank", x=[13.0, 14.3], z=[0.1, 0.45], walls=["left", "right"])],
               face_probes=[dict(name="p", solid=0, face="front", x=FACE_X)],
               forces=[dict(name="direct", solid=0),
                       dict(name="sampling", solid=0, method="sampling", face="front"),
                       dict(name="plain", solid=0, method="sampling", face="front", offset=1.5 * dx,
                            box=[2 * dx, dx], extrapolate=False)],
               gauge_interval=0.02)
    raw.update(extra)
    return case_from_dict(raw, "<test>")


def test_ghost_nodes_mirror_through_the_exposed_surface():
    case = _seawall_case("mdbc")
    sim = sphflume.Simulation(case, write_vtk=False, progress=False)
    p = sim.particles
    gx, gz = p.row("ghost_x"), p.row("ghost_z")
    dx = 0.005
    # behind the tank's left wall (x = 13.0), above the beach: mirrored straight across
    left = (p.kind == FIXED) & (np.abs(p.x - (13.0 - 0.5 * dx)) < 1e-9) & (p.z > 0.2)
    assert left.sum() > 10
    np.testing.assert_allclose(gx[left], dx, atol=1e-9)
    np.testing.assert_allclose(gz[left], 0.0, atol=1e-9)
    # under the 1:4 front face: along its normal (−sin φ, cos φ), twice the distance to it
    phi = math.atan(0.076 / 0.30)
    face = (p.kind == FIXED) & (p.x > 13.65) & (p.x < 13.8) & (p.z > 0.18 + (p.x - 13.6) * 0.076 / 0.3 - 0.004)
    assert face.sum() > 10
    dist = ((p.x[face] - 13.6) * -math.sin(phi) + (p.z[face] - 0.18) * math.cos(phi))  # < 0: inside
    np.testing.assert_allclose(gx[face], 2 * -dist * -math.sin(phi), atol=1e-4 * dx + 0.1 * dx)
    np.testing.assert_allclose(gz[face], 2 * -dist * math.cos(phi), atol=0.1 * dx)
    # every boundary particle within the kernel support of the water has a ghost in the water
    # (the corner of the tank wall and the beach, where both surfaces are partly buried, included)
    fl = p.kind == FLUID
    near = (p.kind != FLUID) & (np.min(np.hypot(p.x[:, None] - p.x[fl][None, ::7], p.z[:, None] - p.z[fl][None, ::7]),
                                   axis=1) < sim.params.h)
    assert (np.hypot(gx[near], gz[near]) > 0).all()


def test_mdbc_wall_density_is_the_fluid_field_extrapolated():
    # the initial state is hydrostatic (linear in z): mDBC must extend it through the walls
    # exactly where the ghost has water around it (first-order consistency); 0.5 % allows the
    # lattice's kernel moment and the Tait curvature over 3 layers
    case = _seawall_case("mdbc")
    sim = sphflume.Simulation(case, write_vtk=False, progress=False)
    sim.model.evaluate()
    p = sim.particles
    pr = np.empty(p.n)
    pressure_field(sim.params, p.rho, pr)
    gx, gz = p.row("ghost_x"), p.row("ghost_z")
    fl = p.kind == FLUID
    # boundary particles within h of the water whose ghost lies well under the surface
    d = np.min(np.hypot(p.x[:, None] - p.x[fl][None, ::3], p.z[:, None] - p.z[fl][None, ::3]), axis=1)
    wet = (p.kind != FLUID) & (d < sim.params.h) & (p.z + gz < 0.225) & (p.x > 13.0)
    assert wet.sum() > 100
    hyd = RHO_G * (0.24 - p.z[wet])
    assert np.max(np.abs(pr[wet] - hyd)) < 0.005 * RHO_G * 0.09


@pytest.fixture(scope="module")
def seawall_runs(tmp_path_factory):
    out = {}
    for bc in ("mdbc", "dbc"):
        d = tmp_path_factory.mktemp(bc)
        sim = sphflume.Simulation(_seawall_case(bc), out_dir=d, write_vtk=False, progress=False)
        sim.run()
        _, a = read_gauges(d / "pressure.csv")
        _, f = read_forces(d / "forces.csv")
        out[bc] = (a[a[:, 0] >= 0.3].mean(axis=0)[1:], f[f[:, 0] >= 0.3].mean(axis=0)[1:])
    return out


def _hydrostatic_face():
    z = 0.18 + (np.array(FACE_X) - 13.6) * 0.076 / 0.30
    d = 0.06
    phi = math.atan(0.076 / 0.30)
    Fn = RHO_G * d * d / (2 * math.sin(phi))  # ∫ρg(0.24 − z) ds over the wet face [N/m]
    return RHO_G * (0.24 - z), Fn * math.sin(phi), -Fn * math.cos(phi), phi


@pytest.mark.slow
@pytest.mark.parametrize("bc", ["mdbc", "dbc"])
def test_still_water_pressure_on_the_seawall_face(seawall_runs, bc):
    # time-mean over t = 0.3…0.6 s, dx = 5 mm, probes on the face itself (offset 0), depths
    # 52 … 9 mm. Measured mDBC +1.0…+1.5 %, DBC +0.9…+5.5 % (the shallowest, 9 mm < 2h under
    # the surface). The +1 % is the symmetric pressure gradient's lattice bias also seen in the
    # hydrostatic tank; mDBC: within 2 % at every probe. DBC: 2 % where d ≥ 2h, 6 % above.
    p, _ = seawall_runs[bc]
    exact = _hydrostatic_face()[0]
    err = p / exact - 1
    if bc == "mdbc":
        assert np.all(np.abs(err) < 0.02), err
    else:
        assert np.all(np.abs(err[:5]) < 0.02) and abs(err[5]) < 0.06, err


@pytest.mark.parametrize("bc", ["mdbc", "dbc"])
def test_still_water_force_on_the_seawall_both_methods(seawall_runs, bc):
    _, f = seawall_runs[bc]
    _, Fx, Fz, phi = _hydrostatic_face()
    F = math.hypot(Fx, Fz)
    direct, sampling, plain = f[0:2], f[2:4], f[4:6]
    # sampling volumes (the default column: 2h × 2dz boxes centred h off the face, extrapolated
    # to it): measured −1.2 % (mDBC), −0.8 % (DBC) in both components (with the old default, dx
    # off the face and 2dx across, −0.2 / +0.1 %): within 2 %
    assert abs(sampling[0] / Fx - 1) < 0.02 and abs(sampling[1] / Fz - 1) < 0.02, sampling
    # direct sum over the seawall's boundary particles: resultant and vertical within 2 %
    # (measured +0.5 %, +0.2 %). The horizontal part is a quarter of the resultant on a 1:4 face
    # and picks up the toe corner, where beach and seawall particles share the load: measured
    # +4.4 % (0.8 N/m, 1.1 % of the resultant); allowed 6 %.
    assert abs(math.hypot(*direct) / F - 1) < 0.02 and abs(direct[1] / Fz - 1) < 0.02, direct
    assert abs(direct[0] / Fx - 1) < 0.06, direct
    # the thesis' plain method (box centred 1.5 dx off the face, no extrapolation) reads the
    # pressure 1.5 dx into the water: lower by ρ g cos φ·q over the wet face length, ≈ −23 %
    # here (measured −21 %), which is why the thesis had to tune its sampling distance
    q = 1.5 * 0.005
    predicted = 1 - RHO_G * math.cos(phi) * q * (0.06 / math.sin(phi)) / F
    assert abs(math.hypot(*plain) / F - predicted) < 0.04, (math.hypot(*plain) / F, predicted)


@pytest.mark.parametrize("bc", ["dbc", "repulsive"])
def test_a_boundary_force_on_one_face_of_a_submerged_seawall(tmp_out, bc):
    # still water 0.30 m deep over the whole seawall (crest 0.256 m): each face carries its own
    # hydrostatic load −∫ρg(0.30 − z) n ds, the front face's 61.1 / −241.3 N/m. A boundary force
    # with face = "front" sums the particles (DBC) or wall pieces (repulsive) nearer that face
    # than the crest or back: within 1.5 % of the resultant (measured at dx 0.01, t 0.2…0.4 s:
    # DBC 0.35 %, repulsive 1.5 %: its walls push from h − dx/2 off the face); the three faces'
    # forces add up to the whole seawall's (a partition: 1e-3 N/m allows the CSV's 4 decimals)
    from sphflume.setup.faces import faces
    level = 0.30
    case = _seawall_case(bc, dx=0.01, end=0.4, face_probes=[],
                         fluid_regions=[dict(type="still_water", level=level, x=[12.95, 14.35])],
                         forces=[dict(name="all", solid=0)] + [dict(name=n, solid=0, face=n)
                                                                for n in ("front", "crest", "back")])
    f = faces(case.solids[0])["front"]
    s = np.linspace(0.0, f.length, 2001)
    exact = -np.trapezoid(RHO_G * (level - f.point_at(s)[1]), s) * f.n
    sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False).run()
    _, a = read_forces(tmp_out / "forces.csv")
    m = a[a[:, 0] >= 0.2].mean(axis=0)[1:]
    front = m[2:4]
    assert np.hypot(*(front - exact)) / np.hypot(*exact) < 0.015, (front, exact)
    np.testing.assert_allclose(m[0:2], m[2:4] + m[4:6] + m[6:8], atol=1e-3)
    # the whole seawall carries more than its front face: the crest's and back face's load
    assert -m[1] > -front[1] + 0.3 * 67.6


def test_face_errors_name_the_key():
    with pytest.raises(CaseError, match=r"face_probes\[0\]\.face: solids\[0\] \(seawall\) has no face 'frnt' "
                                        r"\(its faces: front, crest, back\)"):
        sphflume.Simulation(_seawall_case("mdbc", face_probes=[dict(name="p", solid=0, face="frnt", count=3)]),
                            write_vtk=False, progress=False)
    with pytest.raises(CaseError, match=r"face_probes\[0\]\.x: 13.95 is not on face 'front'"):
        sphflume.Simulation(_seawall_case("mdbc", face_probes=[dict(name="p", solid=0, face="front", x=[13.95])]),
                            write_vtk=False, progress=False)
    with pytest.raises(CaseError, match=r"forces\[0\]: method = 'sampling' needs face"):
        _seawall_case("mdbc", forces=[dict(name="f", solid=0, method="sampling")])
    with pytest.raises(CaseError, match=r"forces\[0\].face: solids\[1\] \(beach\) has no face 'front'"):
        sphflume.Simulation(_seawall_case("mdbc", forces=[dict(name="f", solid=1, method="sampling", face="front")]),
                            write_vtk=False, progress=False)
    with pytest.raises(CaseError, match=r"forces\[0\].face: solids\[1\] \(beach\) has no face 'crest'"):
        sphflume.Simulation(_seawall_case("mdbc", forces=[dict(name="f", solid=1, face="crest")]),
                            write_vtk=False, progress=False)
    with pytest.raises(CaseError, match=r"forces\[0\]: offset, box, z and extrapolate apply to method = 'sampling'"):
        _seawall_case("mdbc", forces=[dict(name="f", solid=0, face="front", offset=0.01)])


@pytest.mark.slow
def test_mdbc_vertical_wall_force_and_weight(tmp_out):
    # the issue-2 wall test with mDBC (dx = 0.02): ½ρgd² within 2 %, weight within 1 %
    # (measured 1.001 and 0.994: the bed particles under the wall's foot stand for its corner)
    d = 0.5
    case = make_case(eos=dict(coef_sound=20.0), time=dict(end=1.0, output_interval=1.0), scheme=dict(boundary="mdbc"),
                     fluid_regions=[dict(type="box", x=[0.0, 0.8], z=[0.0, d])],
                     solids=[dict(type="wall", x=[0.8, 0.9], z=[0.0, 0.7]), dict(type="tank", x=[0.0, 1.0], z=[0.0, 0.8])],
                     forces=[dict(name="wall", solid=0), dict(name="tank", solid=1)], gauge_interval=0.02)
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    sim.run()
    _, a = read_forces(tmp_out / "forces.csv")
    m = a[a[:, 0] >= 0.4].mean(axis=0)
    assert abs(m[1] / (0.5 * RHO_G * d * d) - 1) < 0.02
    assert abs(-(m[2] + m[4]) / (sim.fluid_mass() * 9.81) - 1) < 0.01


@pytest.mark.parametrize("bc", ["dbc", "mdbc"])
def test_wall_viscosity_scales_the_walls_viscous_term_only(bc):
    # a 0.1 m layer sliding at 0.5 m/s over a flat bed, one force evaluation: the bed's horizontal
    # force is the wall's viscous drag alone (the layer and the bed's lattice are symmetric about
    # x = 1 m, so their pressure terms cancel along x to round-off), so it is φ times the no-slip
    # wall's; free-slip (φ = 0) leaves no drag; and the fluid feels the opposite of what the bed
    # feels (the pair terms are each other's reactions), whatever φ. mDBC with its no-slip wall
    # velocity (its free-slip one already shows the fluid no shear)
    from sphflume.engine.model import Model
    drag = {}
    for phi in (1.0, 0.5, 0.0):
        case = make_case(domain=dict(x=[0.0, 2.0], z=[0.0, 0.5]), resolution=dict(dx=0.02, coef_dx=2.0),
                         eos=dict(coef_sound=10.0, depth=0.1), scheme=dict(boundary=bc, wall_viscosity=phi,
                                                                               **({"wall_velocity": "no_slip"} if bc == "mdbc" else {})),
                         fluid_regions=[dict(type="box", x=[0.6, 1.4], z=[0.0, 0.1])],
                         solids=[dict(type="tank", x=[0.0, 2.0], z=[0.0, 0.5], walls=["bottom"])])
        model = Model(case)
        p = model.particles
        fluid = p.kind == FLUID
        p.vx[fluid] = 0.5
        model.moved()
        model.evaluate()
        fx, fz = model.solid_force(0)
        drag[phi] = fx
        m = model.params.mass
        fluid = model.particles.kind == FLUID  # the evaluation sorted the particles
        if bc == "dbc":  # mDBC's wall particles are not the reaction's carriers (the wall rule is its own)
            assert m * model.rates.ax[fluid].sum() == pytest.approx(-fx, abs=1e-9 * abs(fz))
    assert drag[1.0] > 0.01 * 78.0  # dragged along (3.8 N/m DBC, 7.7 mDBC; the layer weighs 78 N/m)
    assert drag[0.5] == pytest.approx(0.5 * drag[1.0], rel=1e-9)
    assert abs(drag[0.0]) < 1e-9 * 78.0


def test_wall_viscosity_is_refused_where_it_cannot_act():
    with pytest.raises(CaseError, match="wall_viscosity"):
        make_case(scheme=dict(boundary="repulsive", wall_viscosity=0.0))


def _beach_flume(boundary):
    """A dam break onto a 1:3 beach whose base lies on the domain's floor, at 0.02 m: the beach's
    band along that base is 0.1–0.3 m under the water, beyond any fluid particle's support."""
    return make_case(
        domain={"x": [0.0, 1.6], "z": [-0.1, 0.8]},
        resolution={"dx": 0.02, "coef_dx": 2.0},
        eos={"coef_sound": 20.0, "depth": 0.3},
        scheme={"boundary": boundary},
        fluid_regions=[{"type": "box", "x": [0.0, 0.5], "z": [0.0, 0.3]}],
        solids=[{"type": "beach", "points": [[0.7, 0.0], [1.6, 0.3]], "base_z": -0.1},
                {"type": "tank", "x": [0.0, 1.6], "z": [0.0, 0.8], "walls": ["left", "right", "bottom"]}])




def _open_within(case, x, z, radius):
    """Whether any point within ``radius`` [m] of each (x, z) lies in the domain and in no solid
    (where water can ever be), sampled every dx/4."""
    (x0, x1), (z0, z1) = case.domain.x, case.domain.z
    g = np.arange(-radius, radius + 1e-12, case.resolution.dx / 4)
    gx, gz = np.meshgrid(g, g)
    disk = gx ** 2 + gz ** 2 <= radius ** 2
    ox, oz = gx[disk], gz[disk]
    out = np.zeros(x.size, bool)
    for i in range(x.size):
        px, pz = x[i] + ox, z[i] + oz
        ok = (px > x0) & (px < x1) & (pz > z0) & (pz < z1)
        for s in case.solids:
            ok &= ~s.inside(px, pz)
        out[i] = ok.any()
    return out


@pytest.mark.parametrize("name", ["beach_flume", "ramsden1993", "hsiao_lin2010"])
def test_boundary_particles_water_cannot_reach_are_dropped(name):
    """Fixed particles farther from every surface the water can touch than a band's thickness
    are not built (a beach's base on the domain's floor, the bed under a beach); none that the
    water could ever reach is lost: no point of the domain outside the solids lies within the
    kernel support (2h) of a dropped particle. Ramsden's preview drops 4,817 of 9,219."""
    case = _beach_flume("dbc") if name == "beach_flume" else sphflume.load_case(name)
    from sphflume.setup.geometry import build_particles
    with every_band():
        old = build_particles(case, 2.0, 1.0)
    new = build_particles(case, 2.0, 1.0)
    gone = ~np.isin(position_codes(old), position_codes(new))
    assert np.isin(position_codes(new), position_codes(old)).all()  # nothing new, nothing moved
    assert (old["kind"][gone] == FIXED).all() and (new["kind"] == FLUID).sum() == (old["kind"] == FLUID).sum()
    assert gone.sum() > 0.1 * (old["kind"] != FLUID).sum()  # the base bands are there to drop
    assert not _open_within(case, old["x"][gone], old["z"][gone], 2 * case.resolution.h).any()


@pytest.mark.parametrize("boundary", ["dbc", "mdbc"])
def test_dropping_unreachable_boundary_particles_leaves_the_flow_as_it_was(boundary):
    """The dam break onto the beach, 150 steps of 2e-4 s (its front reaches the beach's toe),
    with and without the particles the water cannot reach: every fluid particle's position,
    velocity and density agree to round-off (1e-9 m, 1e-8 m/s, 1e-6 kg/m³ against a flow
    of 1 m/s; a dropped particle inside any fluid particle's support would change its rates
    by the kernel's weight, ~1e-2 of them, far above that)."""
    from sphflume.engine.model import Model
    case = _beach_flume(boundary)
    states = []
    for prune in (False, True):
        if prune:
            m = Model(case)
        else:
            with every_band():
                m = Model(case)
        t = 0.0
        for _ in range(150):
            dt, _ = m.advance(t, lambda d: 2e-4)
            t += dt
        p = m.particles
        fl = p.kind == FLUID
        order = np.argsort(p.pid[fl])
        states.append((m.particles.n, *(getattr(p, k)[fl][order].copy() for k in ("x", "z", "vx", "vz", "rho"))))
    (n_all, *full), (n_wet, *wet) = states
    assert n_wet < n_all
    assert np.abs(full[2]).max() > 0.5  # the water is moving
    for a, b, tol in zip(full, wet, (1e-9, 1e-9, 1e-8, 1e-8, 1e-6)):
        assert np.abs(a - b).max() < tol


def _ramsden_corner(scheme, end):
    """Ramsden's last 2.77 m of flume at rest, at the case's medium spacing (dx 0.015 m): the 1:50
    beach under 6 cm … 5 mm of still water (4 … 0.3 rows) where it meets the vertical wall."""
    return make_case(domain=dict(x=[21.0, 23.77], z=[-0.05, 0.8]),
                     resolution=dict(dx=0.015, dz="level", coef_dx=2.0, anchor=[-0.53, 0.0]),
                     eos=dict(coef_sound=10.0, depth=0.47), scheme=scheme,
                     time=dict(end=end, output_interval=end),
                     fluid_regions=[dict(type="still_water", level=0.47, x=[21.0, 23.77])],
                     solids=[dict(type="wall", x=[23.77, 23.97], z=[0.0, 0.8]),
                             dict(type="beach", points=[[0.52, 0.0], [23.77, 0.465]], base_z=-0.05),
                             dict(type="tank", x=[21.0, 23.97], z=[0.0, 0.8], walls=["left", "bottom"])])


@pytest.mark.slow
def test_thin_still_water_on_ramsdens_beach_stays_still_on_mdbc_walls():
    """Ramsden's mDBC walls (its ``wall_law`` scheme: free slip, the wall law, tension allowed) at
    the case's CFL number ζ = 0.2 keep the film over the beach's last 1.27 m (x > 22.5 m: under
    2.5 cm of still water, 0.3–1.7 rows) at rest: its fastest particle, over every step to 1 s,
    measured 0.064 m/s (in the first 0.06 s, as the lattice settles). At ζ = 0.4 the same film
    clumps and runs, 2.02 m/s by 0.54 s, and in the medium Ramsden run it rang the wall's forces
    at ±60 N/m long before the wave came (validation/RESULTS.md, the thirty-third session): this
    test fails there. Bound 0.1 m/s: a twentieth of that fault's speed, 1.6× the settling's.
    (The start transient at this flume's cut end, x = 21 m, reads 0.090 m/s and is not the film.)"""
    from sphflume.engine.model import Model
    from sphflume.setup.case import load_case
    scheme = load_case("ramsden1993", variants={"schemes": "wall_law"}).scheme.model_dump(exclude_unset=True)
    end = 1.0
    m = Model(_ramsden_corner(scheme, end))
    t, top = 0.0, 0.0
    while t < end - 1e-12:
        dt, _ = m.advance(t, lambda d: min(d, end - t))
        t += dt
        p = m.particles
        film = (p.kind == FLUID) & (p.x > 22.5)
        top = max(top, float(np.sqrt(p.vx[film] ** 2 + p.vz[film] ** 2).max()))
    assert top < 0.1, f"the still film reached {top:.3f} m/s"
