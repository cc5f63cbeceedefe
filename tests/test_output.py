"""What a run writes: VTU frames on schedule, a PVD collection, run.json; mass conservation."""
import json

import numpy as np

import sphflume
from conftest import make_case
from sphflume.cli import main
from sphflume.engine.particles import FLUID


def test_frames_run_json_and_mass(tmp_out):
    case = make_case(time=dict(end=0.1, output_interval=0.025))
    sim = sphflume.Simulation(case, out_dir=tmp_out, progress=False)
    x0 = sim.particles.in_original_order("x")
    n_f, mass = sim.particles.n_fluid, sim.fluid_mass()
    res = sim.run()
    # frames at t = 0, 0.025, …, 0.1: five, each within one time step after its schedule
    times = [t for t, _ in res.frames]
    assert len(times) == 5
    dt_max = res.info["dt"]["max"]
    for k, t in enumerate(times):
        assert 0.025 * k <= t + 1e-12 < 0.025 * k + dt_max + 1e-12
    first = res.frame(0)
    # the frame holds the case's particles in their original order
    np.testing.assert_array_equal(first["points"][:, 0], x0)
    assert set(first) >= {"points", "velocity", "density", "pressure", "type", "id"}
    assert (first["type"] == FLUID).sum() == n_f
    # initial pressure is hydrostatic: p = ρ0 g (0.5 − z) at the particle centres, to 0.1 %
    fl = first["type"] == FLUID
    p_exact = 1000 * 9.81 * (0.5 - first["points"][fl, 2])
    assert np.allclose(first["pressure"][fl], p_exact, rtol=1e-3, atol=1.0)
    info = json.loads((tmp_out / "run.json").read_text())
    assert info["status"] == "completed" and info["steps"] > 0
    assert info["particles"]["fluid"] == n_f and info["particles"]["total"] == sim.particles.n
    assert info["particle_steps_per_s"] > 0 and info["case"]["name"] == "test"
    # still water starting hydrostatic: the largest density variation is the bottom row's,
    # (1 + γ g d/c0²)^(1/γ) − 1 = 1.07^(1/7) − 1 = 0.97 % at c0 = 10√(gd), give or take ringing
    assert 0.009 < info["max_density_variation"] < 0.012
    # mass is carried by particles that are never created or destroyed: exactly conserved,
    # and every original particle is still present exactly once after all the reorders
    last = res.frame(-1)
    assert (last["type"] == FLUID).sum() * sim.params.mass == mass
    np.testing.assert_array_equal(np.sort(last["id"]), np.arange(sim.particles.n))


def test_cli_run_and_cases(tmp_path, capsys):
    assert main(["cases"]) == 0
    out = capsys.readouterr().out
    assert "dambreak" in out and "hydrostatic" in out
    rc = main(["run", "hydrostatic", "--out", str(tmp_path / "o"), "--end-time", "0.02", "--threads", "1",
               "--set", "resolution.dx=0.04"])
    assert rc == 0
    info = json.loads((tmp_path / "o" / "run.json").read_text())
    assert info["machine"]["threads"] == 1 and abs(info["t_end"] - 0.02) < 1e-3
    assert info["case"]["resolution"]["dx"] == 0.04
    assert (tmp_path / "o" / "particles.pvd").exists()


def test_every_builtin_case_validates_and_builds(capsys):
    for name in sphflume.builtin_cases():
        assert main(["check", name]) == 0
    assert capsys.readouterr().out.count(": ok") == len(sphflume.builtin_cases())


def test_frames_carry_the_vorticity_of_a_rigid_rotation(tmp_out):
    # eq 3-30 on a rigid rotation v = Ω × r (Ω = 2 rad/s counter-clockwise in the x–z plane):
    # ω = ∂u/∂z − ∂w/∂x = −2Ω = −4 /s everywhere (negative counter-clockwise, the thesis' sign).
    # Measured on the frame written at t = 0 for particles whose support is full (2h inside the
    # water): within 2 % (the uncorrected SPH gradient on a lattice: the moment M = 0.992)
    import numpy as np
    from conftest import make_case
    from sphflume.engine.particles import FLUID
    case = make_case(time=dict(end=1e-4, output_interval=1e-4),
                     fluid_regions=[dict(type="still_water", level=0.5)])
    sim = sphflume.Simulation(case, out_dir=tmp_out, progress=False)
    p = sim.particles
    om = 2.0
    p.vx[:] = -om * (p.z - 0.25)
    p.vz[:] = om * (p.x - 0.5)
    sim.model.moved()
    w = sim.model.vorticity()
    h = sim.params.h
    inner = (p.kind == FLUID) & (np.abs(p.x - 0.5) < 0.5 - 3 * h) & (p.z > 3 * h) & (p.z < 0.5 - 3 * h)
    assert inner.sum() > 100
    assert np.allclose(w[inner], -2 * om, rtol=0.02), (w[inner].min(), w[inner].max())
    assert (w[p.kind != FLUID] == 0).all()
    res = sim.run()
    fr = res.frame(0)
    assert "vorticity" in fr and fr["vorticity"].size == p.n


def test_compared_runs_share_a_row_whose_label_names_an_instant():
    # a report row that names when it happened ("at t = 8.35 s") is one quantity across runs:
    # `sphflume compare` puts the runs' values side by side in one row, not one row per run
    from sphflume.io.report import Row, comparison_rows
    a = [Row("max density variation (fluid, at t = 7.74 s)", "", "< 0.01", None, 0.016), Row("WG1", "m", 0.07, None, 0.064)]
    b = [Row("max density variation (fluid, at t = 8.35 s)", "", "< 0.01", None, 0.090), Row("WG1", "m", 0.07, None, 0.068)]
    rows = comparison_rows([a, b])
    assert [r.quantity for r in rows] == ["max density variation (fluid, at t = …)", "WG1"]
    assert [x.sphflume for x in rows[0].runs] == [0.016, 0.090]
