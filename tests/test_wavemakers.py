"""Goring's solitary-wave piston (thesis eqs 5-6 … 5-11) and the moving-board machinery."""
import numpy as np
import pytest

import sphflume
from conftest import make_case
from sphflume.measure.gauges import read_gauges
from sphflume.setup.wavemakers import goring
from sphflume.engine.particles import FLUID, MOVING


@pytest.mark.parametrize("theory", ["boussinesq", "rayleigh", "grimshaw"])
@pytest.mark.parametrize("H_over_h", [0.1, 0.3, 0.5, 0.7])
def test_goring_trajectory_solves_eq_5_9(H_over_h, theory):
    h = 0.2
    H = H_over_h * h
    tf = goring.duration(H, h, theory=theory)
    t = np.linspace(-tf / 2, tf / 2, 4001)
    X = goring.board_position(t, H, h, theory=theory)
    # eq 5-9 holds to round-off (the issue asks < 1e-10 m)
    assert np.abs(goring.residual(X, t, H, h, theory=theory)).max() < 1e-10
    # the stroke is the wave's volume over h, ∫η dξ / h (the board pushes the wave out): by
    # quadrature of the profile, and in closed form eq 5-10's √(16Hh/3) for Boussinesq's κ,
    # √(16H(h + H)/3) for Rayleigh's
    xi = np.linspace(-80 * h, 80 * h, 400001)  # κξ ≥ 20 at the ends: the tails are below 1e-16
    S = np.trapezoid(goring.surface(xi, H, h, theory), xi) / h
    assert goring.stroke(H, h, theory) == pytest.approx(S, rel=1e-9)
    closed = {"boussinesq": np.sqrt(16 * H * h / 3), "rayleigh": np.sqrt(16 * H * (h + H) / 3)}
    if theory in closed:
        assert S == pytest.approx(closed[theory], rel=1e-9)
    # over t_f the board travels all but the tails: the ends sit near tanh(±3.8) = ±0.999 of
    # the full ±S/2, so the travelled stroke is within 0.2 % of S
    assert abs((X[-1] - X[0]) / S - 1) < 2e-3
    # the velocity formula is the time derivative of the trajectory (central differences, O(Δt²))
    U = goring.board_velocity(t, H, h, theory=theory)
    assert np.abs(np.gradient(X, t)[1:-1] - U[1:-1]).max() < 1e-4 * U.max()
    # peak board speed at mid-stroke, under the crest: U = C·ε/(1 + ε), ε = H/h
    C = goring.celerity(H, h, theory=theory)
    assert U.max() == pytest.approx(C * H_over_h / (1 + H_over_h), rel=1e-9)


def test_solitary_profiles_have_height_H():
    # every profile peaks at H at the crest; Grimshaw's celerity agrees with √(g(h + H)) to
    # first order in ε = H/h: they differ by about ε²/(40(1 + ε)), under ε²/30 (−0.6 % at 0.5)
    h = 0.2
    for e in (0.1, 0.3, 0.5):
        for theory in goring.THEORIES:
            xi = np.linspace(-5 * h, 5 * h, 100001)
            assert goring.surface(xi, e * h, h, theory).max() == pytest.approx(e * h, rel=1e-12)
        assert abs(goring.celerity(e * h, h, theory="grimshaw") / goring.celerity(e * h, h) - 1) < e * e / 30


def test_unknown_solitary_theory_is_refused():
    with pytest.raises(ValueError, match="theory 'kdv'"):
        goring.GoringPiston(H=0.06, h=0.2, theory="kdv")


def test_piston_law_is_at_rest_outside_the_stroke():
    p = goring.GoringPiston(H=0.06, h=0.2, t_start=0.5)
    assert p.displacement(0.0) == 0.0 and p.velocity(0.0) == 0.0
    end = p.t_start + p.duration
    assert p.displacement(end + 1.0) == pytest.approx(p.describe()["stroke_travelled"])
    assert p.velocity(end + 1.0) == 0.0


def _flume(**extra):
    base = dict(domain=dict(x=[0.0, 2.0], z=[0.0, 0.5]),
                resolution=dict(dx=0.02, coef_dx=1.4142136), eos=dict(coef_sound=10.0, depth=0.2),
                time=dict(end=1.0, output_interval=0.5),
                fluid_regions=[dict(type="still_water", level=0.2)],
                solids=[dict(type="tank", x=[0.0, 2.0], z=[0.0, 0.5], walls=["right", "bottom"])])
    return make_case(**(base | extra))


def test_gauges_read_still_water_level(tmp_out):
    # still water 0.2 m deep: every gauge reads 0.2 m. The lattice's top row sits at
    # 0.19 m (half a spacing below the level); the fluid fraction ½-crossing of a uniform
    # lattice falls half a spacing above the top row: 0.2 m, to within dx/10.
    case = _flume(gauges=[dict(name="a", x=0.5), dict(name="b", x=1.5)], gauge_interval=0.05,
                  time=dict(end=0.2, output_interval=0.2),
                  solids=[dict(type="tank", x=[0.0, 2.0], z=[0.0, 0.5])])
    sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False).run()
    names, d = read_gauges(tmp_out / "gauges.csv")
    assert names == ["a", "b"] and d.shape[0] == 5
    assert np.abs(d[:, 1:] - 0.2).max() < 0.002


def test_board_moves_and_pushes_water(tmp_out):
    # a Goring stroke for H = 0.06 m in h = 0.2 m: the board follows its law exactly, and the
    # water it displaces raises the level near it — by t = 1 s (just before mid-stroke) the
    # board has moved 9.8 cm at 0.35 m/s, and the gauge 0.3 m in front of its rest position reads
    # more than half the target height (the crest, H = 6 cm, leaves the board at t ≈ 1.08 s)
    case = _flume(wavemakers=[dict(type="goring_piston", x=0.0, z=[0.0, 0.4], wave_height=0.06, depth=0.2)],
                  gauges=[dict(name="near", x=0.3)], gauge_interval=0.05)
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    x0 = sim.particles.in_original_order("x")
    res = sim.run()
    law = sim.model.boards[0]
    moving = sim.particles.kind == MOVING
    disp = sim.particles.x[moving] - sim.particles.row("x_ref")[moving]
    assert np.allclose(disp, law.displacement(sim.t), atol=1e-12)
    assert np.allclose(sim.particles.vx[moving], law.velocity(sim.t), atol=1e-12)
    assert law.displacement(sim.t) > 0.09
    _, d = read_gauges(tmp_out / "gauges.csv")
    assert d[-1, 1] - 0.2 > 0.03
    info = res.info["wavemakers"][0]
    assert info["stroke_theory"] == pytest.approx(goring.stroke(0.06, 0.2))
    traj = np.loadtxt(tmp_out / "wavemakers.csv", delimiter=",", skiprows=1)
    assert np.allclose(traj[:, 1], law.displacement(traj[:, 0]), atol=1e-6)
    assert x0.size == sim.particles.n


# ------------------------------------------------------------------ regular waves (Biesel)

from sphflume.setup.wavemakers import regular  # noqa: E402
from sphflume.setup.wavemakers.from_file import FileMotion, MotionFileError, read_motion  # noqa: E402


@pytest.mark.parametrize("T,h", [(0.8, 0.2), (1.5, 0.3), (3.0, 0.5), (1.0, 2.0)])
def test_dispersion_relation_solved(T, h):
    k = regular.wavenumber(T, h)
    w = 2 * np.pi / T
    assert abs(9.81 * k * np.tanh(k * h) - w * w) < 1e-12 * w * w


def test_biesel_transfer_function_values():
    # shallow water: H/S → kh; deep water: H/S → 2; at kh = 1 by hand:
    # 2(cosh 2 − 1)/(sinh 2 + 2) = 2·2.7622/5.6269 = 0.98179
    assert regular.transfer(1e-3) == pytest.approx(1e-3, rel=1e-3)
    assert regular.transfer(10.0) == pytest.approx(2.0, rel=1e-6)
    assert regular.transfer(1.0) == pytest.approx(2 * (np.cosh(2) - 1) / (np.sinh(2) + 2), rel=1e-15)
    assert regular.transfer(1.0) == pytest.approx(0.98179, abs=1e-5)


def test_regular_piston_ramp_and_velocity():
    p = regular.RegularPiston(H=0.02, T=1.2, h=0.3, ramp=2.4)
    t = np.linspace(0, 6, 60001)
    X = p.displacement(t)
    # at rest at t = 0, full stroke amplitude S/2 after the ramp
    assert X[0] == 0.0 and p.velocity(0.0) == 0.0
    after = t > 2.4
    assert np.abs(X[after]).max() == pytest.approx(0.5 * p.stroke, rel=1e-4)
    # velocity is the derivative of the displacement (central differences, O(Δt²))
    assert np.abs(np.gradient(X, t)[1:-1] - p.velocity(t)[1:-1]).max() < 1e-5
    assert p.describe()["transfer_H_over_S"] == pytest.approx(0.02 / p.stroke)


# ------------------------------------------------------------------ motion files

def test_motion_file_formats(tmp_path):
    sph = tmp_path / "paddle.dat"  # SPHysics: whitespace, t X U
    sph.write_text("0.0 0.0 0.0\n0.5 0.05 0.2\n1.0 0.1 0.0\n")
    csv = tmp_path / "paddle.csv"  # CSV with a header, no velocity column
    csv.write_text("t,X\n0.0,0.0\n0.5,0.05\n1.0,0.1\n")
    a, b = FileMotion.from_file(sph), FileMotion.from_file(csv)
    assert a.displacement(0.25) == pytest.approx(0.025) and b.displacement(0.75) == pytest.approx(0.075)
    assert a.velocity(0.25) == pytest.approx(0.1)      # interpolated from the file's U
    assert b.velocity(0.25) == pytest.approx(0.1)      # slope of X between rows
    assert b.velocity(5.0) == 0.0 and b.displacement(5.0) == pytest.approx(0.1)  # rests at the end


@pytest.mark.parametrize("text,words", [
    ("0 0\n0 0.1\n", "time must increase"),
    ("0 0 0 0\n1 1 1 1\n", "expected 2 or 3 columns"),
    ("0 0\n", "at least two rows"),
    ("0 0\n1 x\n", "line 2: not numbers"),
])
def test_bad_motion_files(tmp_path, text, words):
    f = tmp_path / "m.dat"
    f.write_text(text)
    with pytest.raises(MotionFileError) as err:
        read_motion(f)
    assert str(f) in str(err.value) and words in str(err.value)


def test_board_follows_motion_file(tmp_path):
    motion = tmp_path / "paddle.csv"
    motion.write_text("t,X,U\n0.0,0.0,0.1\n1.0,0.1,0.1\n")  # 0.1 m/s for one second
    raw = _flume(wavemakers=[dict(type="file_piston", x=0.0, z=[0.0, 0.4], file="paddle.csv")],
                 time=dict(end=0.3, output_interval=0.3)).model_dump()
    raw.pop("source")
    import tomllib  # noqa: F401  (the case is written as TOML next to the motion file)
    case_file = tmp_path / "case.toml"
    case_file.write_text(_to_toml(raw))
    sim = sphflume.Simulation(sphflume.load_case(case_file), out_dir=tmp_path / "o", write_vtk=False,
                              progress=False)
    sim.run()
    moving = sim.particles.kind == MOVING
    assert np.allclose(sim.particles.x[moving] - sim.particles.row("x_ref")[moving], 0.1 * sim.t, atol=1e-9)


def _to_toml(d, prefix=""):
    """A minimal TOML writer for the test's case dict (tables, arrays of tables, scalars)."""
    import json
    scalars, tables, arrays = [], [], []
    for k, v in d.items():
        if isinstance(v, dict):
            tables.append((k, v))
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            arrays.append((k, v))
        elif v is not None:
            scalars.append(f"{k} = {json.dumps(v)}")
    out = "\n".join(scalars) + "\n"
    for k, v in tables:
        out += f"[{prefix}{k}]\n" + _to_toml(v, prefix + k + ".")
    for k, items in arrays:
        for it in items:
            out += f"[[{prefix}{k}]]\n" + _to_toml(it, prefix + k + ".")
    return out


# ------------------------------------------------------------------ dam-break gate

@pytest.mark.parametrize("lift_speed", [None, 1.5])
def test_gate_holds_then_releases(tmp_out, lift_speed):
    # a 0.3 m column held by a gate that opens at t = 0.2 s: until then the front stays at the
    # gate (within a spacing); by t = 0.45 s it has run more than 0.1 m past it. Lifted at
    # 1.5 m/s the gate clears the 0.3 m column in 0.2 s; removed at once, it is gone at 0.2 s.
    case = make_case(domain=dict(x=[0.0, 1.5], z=[0.0, 0.6]), resolution=dict(dx=0.02, coef_dx=1.4142136),
                     time=dict(end=0.45, output_interval=0.45),
                     fluid_regions=[dict(type="box", x=[0.0, 0.3], z=[0.0, 0.3])],
                     solids=[dict(type="tank", x=[0.0, 1.5], z=[0.0, 0.6])],
                     gates=[dict(x=[0.3, 0.36], z=[0.0, 0.4], open_at=0.2, lift_speed=lift_speed)])
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    front = []
    sim.add_callback(lambda s: front.append((s.t, s.particles.x[s.particles.kind == FLUID].max())), 0.01)
    sim.run()
    t, f = np.array(front).T
    assert f[t < 0.2].max() < 0.3 + 0.02
    assert f[-1] > 0.3 + 0.1
    gate = sim.particles.kind == MOVING
    lift = sim.particles.z[gate] - sim.particles.row("z_ref")[gate]
    expected = 1.0e3 if lift_speed is None else lift_speed * (sim.t - 0.2)
    assert np.allclose(lift, expected)


def test_missing_motion_file_is_a_case_error(tmp_path):
    from sphflume.setup.case import CaseError
    case = _flume(wavemakers=[dict(type="file_piston", x=0.0, z=[0.0, 0.4], file="absent.csv")])
    with pytest.raises(CaseError) as err:
        sphflume.Simulation(case, out_dir=tmp_path, progress=False)
    assert "wavemakers[0].file" in str(err.value) and "no such motion file" in str(err.value)
