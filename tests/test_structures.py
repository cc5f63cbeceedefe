"""Named structures: their polygons, and the particles built around them."""
import numpy as np
import pytest

from conftest import make_case
from sphflume.physics import eos, kernels
from sphflume.setup import geometry
from sphflume.setup.case import case_from_dict

# Hsiao & Lin (2010) seawall as in ../shared/data/hsiao_lin_2010/GEOMETRY.txt
HSIAO_LIN_SEAWALL = dict(type="seawall", toe=[13.6, 0.18], front_slope=0.30 / 0.076, crest_z=0.256,
                         crest_width=0.048, back_slope=0.097 / 0.054, back_z=0.202)


def test_hsiao_lin_seawall_vertices():
    case = make_case(domain=dict(x=[0.0, 15.0], z=[0.0, 0.6]), solids=[HSIAO_LIN_SEAWALL,
                     dict(type="tank", x=[0.0, 15.0], z=[0.0, 0.6])],
                     fluid_regions=[dict(type="box", x=[1.0, 2.0], z=[0.0, 0.2])])
    (poly,) = case.solids[0].polygons()
    got = {(round(x, 6), round(z, 6)) for x, z in poly}
    # toe, top of the front face, end of the crest, foot of the back face, and the base corner
    assert got == {(13.6, 0.18), (13.9, 0.256), (13.948, 0.256), (14.045, 0.202), (14.045, 0.18)}
    # area by hand: front triangle ½·0.3·0.076 + crest strip 0.048·0.076 + back part
    # (a trapezoid 0.097 wide between heights 0.076 and 0.022 above the toe level)
    expected = 0.5 * 0.3 * 0.076 + 0.048 * 0.076 + 0.5 * 0.097 * (0.076 + 0.022)
    assert case.solids[0].area() == pytest.approx(expected, rel=1e-12)


def test_beach_and_caisson_areas():
    raw = make_case().model_dump()
    raw.pop("source")
    raw["domain"] = dict(x=[0.0, 12.0], z=[0.0, 1.0])
    raw["solids"] = [dict(type="beach", points=[[2.0, 0.0], [10.0, 0.4], [12.0, 0.4]], base_z=-0.1),
                     dict(type="caisson", mound=dict(toe_x=5.0, base_z=0.0, height=0.1, crest_width=0.5,
                                                     front_slope=2.0, back_slope=1.5),
                          caisson=dict(x=5.3, width=0.3, height=0.25)),
                     dict(type="tank", x=[0.0, 12.0], z=[0.0, 1.0])]
    raw["fluid_regions"] = [dict(type="box", x=[0.2, 1.0], z=[0.0, 0.3])]
    c = case_from_dict(raw)
    # beach: ∫(profile − base) = ½·8·0.4 + 2·0.4 + 10·0.1 (the slab below z = 0)
    assert c.solids[0].area() == pytest.approx(0.5 * 8 * 0.4 + 2 * 0.4 + 10 * 0.1, rel=1e-12)
    # mound trapezoid (crest 0.5, base 0.5 + 0.2 + 0.15) × 0.1 / 2 plus the caisson 0.3 × 0.25
    assert c.solids[1].area() == pytest.approx(0.5 * (0.5 + 0.85) * 0.1 + 0.3 * 0.25, rel=1e-12)


def test_still_water_over_beach_and_seawall_builds():
    # the Hsiao & Lin flume, coarse: still water 0.2 m over the flat bed and the 1:20 beach;
    # no fluid particle inside a solid, the seawall gets its own boundary particles, and the
    # water's particle count matches its area to within the half-spacing gaps at the bed
    dx = 0.02
    raw = dict(name="hl", domain=dict(x=[0.0, 15.0], z=[0.0, 0.6]), resolution=dict(dx=dx, coef_dx=1.4142136),
               eos=dict(coef_sound=10.0), time=dict(end=0.1, output_interval=0.1),
               fluid_regions=[dict(type="still_water", level=0.2)],
               solids=[dict(type="beach", points=[[10.0, 0.0], [15.0, 0.25]], base_z=-0.2), HSIAO_LIN_SEAWALL,
                       dict(type="tank", x=[0.0, 15.0], z=[0.0, 0.6])])
    case = case_from_dict(raw)
    b = eos.tait_b(1000.0, 14.0, 7.0)
    built = geometry.build_particles(case, kernels.get("wendland_c2").SUPPORT, b)
    fl = built["kind"] == 0
    x, z = built["x"], built["z"]
    for s in case.solids:
        assert not s.inside(x[fl], z[fl]).any()
    near_wall = (~fl) & (x > 13.6) & (x < 14.05) & (z > 0.18)
    assert near_wall.sum() > 10
    wet_area = 10.0 * 0.2 + 0.5 * 4.0 * 0.2  # flat part + the wedge over the beach up to x = 14
    n = fl.sum()
    # every lattice point outside the solids is water (no clearance along the beach, so fluid
    # and boundary particles make one unbroken lattice): the count matches the area to the
    # staircase of the lattice along the 4 m of slope, a quarter spacing on average
    # (measured: 2.3968 m² against 2.4 m²)
    assert abs(n * dx * dx - wet_area) < 4.0 * dx / 4


@pytest.mark.parametrize("solid,words", [
    (dict(type="beach", points=[[2.0, 0.0], [1.0, 0.4]], base_z=-0.1), "increasing x"),
    (dict(type="seawall", toe=[1.0, 0.2], front_slope=2.0, crest_z=0.1, crest_width=0.1, back_slope=1.0),
     "must be above"),
    (dict(type="caisson", mound=dict(toe_x=1.0, base_z=0.0, height=0.1, crest_width=0.2, front_slope=1.0,
                                     back_slope=1.0), caisson=dict(x=0.5, width=0.2, height=0.2)),
     "does not stand on the mound crest"),
])
def test_bad_structures_are_refused(solid, words):
    from sphflume.setup.case import CaseError
    raw = make_case().model_dump()
    raw.pop("source")
    raw["solids"] = [solid] + raw["solids"]
    with pytest.raises(CaseError) as err:
        case_from_dict(raw, "f.toml")
    assert "solids[0]" in str(err.value) and words in str(err.value)
