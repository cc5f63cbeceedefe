"""Malformed case files: each gives one line naming the file and the key, exit code 2, no traceback."""
import pytest

from sphflume.cli import main

BASE = """\
name = "t"
[domain]
x = [0.0, 1.0]
z = [0.0, 1.0]
[fluid]
rho0 = 1000.0
[resolution]
dx = 0.05
coef_dx = 1.4
[eos]
coef_sound = 10.0
[scheme]
kernel = "wendland_c2"
viscosity = "artificial"
alpha = 0.02
[time]
end = 0.1
output_interval = 0.05
[[fluid_regions]]
type = "box"
x = [0.0, 0.5]
z = [0.0, 0.5]
[[solids]]
type = "tank"
x = [0.0, 1.0]
z = [0.0, 1.0]
"""

TANK = 'type = "tank"\nx = [0.0, 1.0]\nz = [0.0, 1.0]\n'

# (id, old text, new text, key the message must name, words it must contain)
CASES = [
    ("negative_dx", "dx = 0.05", "dx = -0.05", "resolution.dx", "greater than 0"),
    ("zero_dx", "dx = 0.05", "dx = 0.0", "resolution.dx", "greater than 0"),
    ("unknown_top_key", 'name = "t"', 'name = "t"\ncolour = "blue"', "colour", "unknown key"),
    ("unknown_nested_key", "rho0 = 1000.0", "rho0 = 1000.0\nrhoo = 3.0", "fluid.rhoo", "unknown key"),
    ("negative_density", "rho0 = 1000.0", "rho0 = -1.0", "fluid.rho0", "greater than 0"),
    ("unknown_kernel", 'kernel = "wendland_c2"', 'kernel = "gaussian9"', "scheme.kernel", "gaussian9"),
    ("unknown_viscosity", 'viscosity = "artificial"', 'viscosity = "magic"', "scheme.viscosity", "magic"),
    ("unknown_tension", 'kernel = "wendland_c2"', 'kernel = "wendland_c2"\nfluid_tension = "surface"',
     "scheme.fluid_tension", "interior"),
    ("alpha_with_laminar", 'viscosity = "artificial"', 'viscosity = "laminar"', "scheme", "alpha applies"),
    ("cfl_too_big", 'kernel = "wendland_c2"', 'kernel = "wendland_c2"\ncfl = 3.0', "scheme.cfl", "less than or equal"),
    ("both_h_rules", "coef_dx = 1.4", "coef_dx = 1.4\ncoef_h = 0.9", "resolution", "exactly one"),
    ("no_h_rule", "coef_dx = 1.4", "", "resolution", "exactly one"),
    ("both_sound_rules", "coef_sound = 10.0", "coef_sound = 10.0\nc0 = 30.0", "eos", "exactly one"),
    ("missing_time", "[time]\nend = 0.1\noutput_interval = 0.05\n", "", "time", "missing"),
    ("negative_end", "end = 0.1", "end = -0.1", "time.end", "greater than 0"),
    ("output_after_end", "output_interval = 0.05", "output_interval = 5.0", "time.output_interval", "longer"),
    ("domain_reversed", "x = [0.0, 1.0]\nz = [0.0, 1.0]\n[fluid]", "x = [1.0, 0.0]\nz = [0.0, 1.0]\n[fluid]",
     "domain.x", "min < max"),
    ("domain_not_pair", "x = [0.0, 1.0]\nz = [0.0, 1.0]\n[fluid]", "x = [0.0]\nz = [0.0, 1.0]\n[fluid]",
     "domain.x", ""),
    ("dx_as_text", "dx = 0.05", 'dx = "fine"', "resolution.dx", "number"),
    ("fluid_outside_domain", "x = [0.0, 0.5]\nz = [0.0, 0.5]\n[[solids]]", "x = [0.0, 1.5]\nz = [0.0, 0.5]\n[[solids]]",
     "fluid_regions[0]", "outside the domain"),
    ("fluid_overlaps_solid", "[[solids]]\ntype = \"tank\"", "[[solids]]\ntype = \"box\"\nx = [0.2, 0.3]\nz = [0.0, 0.2]\n[[solids]]\ntype = \"tank\"",
     "fluid_regions[0]", "overlaps solids[0]"),
    ("unknown_region_type", 'type = "box"\nx = [0.0, 0.5]', 'type = "blob"\nx = [0.0, 0.5]', "fluid_regions[0]", "blob"),
    ("polygon_two_points", 'type = "box"\nx = [0.0, 0.5]\nz = [0.0, 0.5]', 'type = "polygon"\npoints = [[0.1, 0.1], [0.2, 0.2]]',
     "fluid_regions[0].points", "at least 3"),
    ("no_fluid", ['name = "t"', "[[fluid_regions]]\ntype = \"box\"\nx = [0.0, 0.5]\nz = [0.0, 0.5]\n"],
     ['name = "t"\nfluid_regions = []', ""], "fluid_regions", "at least 1"),
    ("tank_no_walls", TANK, TANK + "walls = []\n", "solids[0].walls", "at least one wall"),
    ("tank_bad_wall", TANK, TANK + "walls = [\"left\", \"roof\"]\n", "solids[0].walls[1]", "roof"),
    ("bad_precision", 'kernel = "wendland_c2"', 'kernel = "wendland_c2"\nprecision = "float16"', "scheme.precision", "float16"),
    ("density_band_reversed", "[time]", "[stability]\nrho_min = 1.2\n[time]", "stability.rho_min", "less than 1"),
    ("bad_toml", "[domain]", "[domain", "", "not valid TOML"),
    ("delta_without_diffusion", 'kernel = "wendland_c2"', 'kernel = "wendland_c2"\ndensity_diffusion = "none"\ndelta = 0.1', "scheme", "delta applies"),
    # the conservative Riemann solver's particles exchange mass: the options that assume equal masses
    # or a single evaluation per step are refused with it, naming the one to change
    ("vila_with_verlet", 'viscosity = "artificial"\nalpha = 0.02', 'viscosity = "laminar"\nriemann = "vila"\nintegrator = "verlet"',
     "scheme", "use integrator = 'symplectic'"),
    ("vila_with_filter", 'viscosity = "artificial"\nalpha = 0.02', 'viscosity = "laminar"\nriemann = "vila"\ndensity_filter = "mls"',
     "scheme", "no density_filter"),
    # Antuono's δ-term puts the dynamic density's gradient where the reconstruction reads the total's
    ("antuono_with_riemann", 'viscosity = "artificial"\nalpha = 0.02',
     'viscosity = "laminar"\nriemann = "parshikov"\ndensity_diffusion = "antuono"', "scheme", "use 'fourtakas' or 'none'"),
    ("gauge_outside_domain", 'name = "t"', 'name = "t"\ngauge_interval = 0.01\ngauges = [{name = "g1", x = 3.0}]',
     "", "gauges[0] (g1): x = 3.0 is outside the domain"),
    ("gauges_without_interval", 'name = "t"', 'name = "t"\ngauges = [{name = "g1", x = 0.5}]', "", "gauge_interval"),
    ("solitary_wave_too_high", "[[solids]]", '[[wavemakers]]\ntype = "goring_piston"\nx = 0.0\nz = [0.0, 0.8]\n'
     'wave_height = 0.5\ndepth = 0.5\n[[solids]]', "wavemakers[0]", "breaks above"),
    ("unknown_solitary_theory", "[[solids]]", '[[wavemakers]]\ntype = "goring_piston"\nx = 0.1\nz = [0.0, 0.8]\n'
     'wave_height = 0.1\ndepth = 0.5\ntheory = "kdv"\n[[solids]]', "wavemakers[0].theory", "boussinesq"),
    ("board_overlaps_wall", "[[solids]]", '[[wavemakers]]\ntype = "goring_piston"\nx = 0.0\nz = [0.0, 0.8]\n'
     'wave_height = 0.1\ndepth = 0.5\n[[solids]]', "wavemakers[0]", "overlaps a solid"),
    ("reserved_source", 'name = "t"', 'name = "t"\nsource = "x"', "source", "reserved"),
]


def _write(tmp_path, old, new):
    text = BASE
    for o, n in zip(*((old, new) if isinstance(old, list) else ([old], [new]))):
        assert o in text, o
        text = text.replace(o, n, 1)
    p = tmp_path / "case.toml"
    p.write_text(text)
    return p


def test_base_case_is_valid(tmp_path, capsys):
    p = _write(tmp_path, "name", "name")
    assert main(["check", str(p)]) == 0
    assert "ok" in capsys.readouterr().out


@pytest.mark.parametrize("cid,old,new,key,words", CASES, ids=[c[0] for c in CASES])
def test_malformed_case_gives_one_line_error(tmp_path, capsys, cid, old, new, key, words):
    p = _write(tmp_path, old, new)
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in err
    assert err.startswith(f"error: {p}: ")
    if key:
        assert f": {key}" in err, err
    assert words in err, err


def test_missing_file_and_unknown_builtin(capsys):
    assert main(["check", "no/such/case.toml"]) == 2
    assert "no such case file" in capsys.readouterr().err
    assert main(["check", "nonexistent_case_name"]) == 2
    assert "built-in" in capsys.readouterr().err


def test_bad_override(capsys):
    assert main(["check", "dambreak", "--set", "resolution.dx=-1"]) == 2
    assert "resolution.dx" in capsys.readouterr().err


def test_every_scheme_choice_is_documented_and_the_page_is_current():
    # each value the schema accepts for a choice key is in the options table (so a new option
    # cannot ship undocumented), and docs/options.md is that table as generated
    import typing
    from pathlib import Path
    from sphflume.engine import boundaries
    from sphflume.setup.case.options import CHOICE_KEYS, OPTIONS, markdown
    from sphflume.setup.case.schema import Scheme
    listed = {(o.key, o.value) for o in OPTIONS}
    for key in CHOICE_KEYS:
        ann = Scheme.model_fields[key].annotation
        # the built-in treatments (a test module registers one of its own)
        values = ([n for n, cls in boundaries.TREATMENTS.items() if cls.__module__.startswith("sphflume.")]
                  if key == "boundary" else typing.get_args(ann))
        missing = [v for v in values if (key, v) not in listed]
        assert not missing, (key, missing)
    page = Path(__file__).resolve().parents[1] / "docs" / "options.md"
    assert page.read_text() == markdown(), "docs/options.md is stale: regenerate it from options.markdown()"
