"""A run that goes unstable stops at once, says which particle, where and why, and leaves
everything it wrote readable."""
import json

import numpy as np
import pytest

import sphflume
from conftest import make_case
from sphflume.cli import main
from sphflume.engine.particles import FLUID


def _run_expect_unstable(case, tmp_out):
    sim = sphflume.Simulation(case, out_dir=tmp_out, progress=False)
    with pytest.raises(sphflume.Unstable) as err:
        sim.run()
    info = json.loads((tmp_out / "run.json").read_text())
    assert info["status"] == "unstable" and info["diagnosis"] == err.value.diagnosis
    res = sphflume.read_results(tmp_out)
    assert len(res.frames) >= 1
    for k in range(len(res.frames)):  # every frame written, the last (unstable) one included
        assert res.frame(k)["points"].shape == (sim.particles.n, 3)
    return err.value, info, sim


def test_fluid_leaving_the_domain(tmp_out):
    # water thrown upwards at 4 m/s out of an open tank: it leaves once past the domain top
    # (z = 0.8 m) and the boundary band above it; ballistic flight from z ≈ 0.5 m reaches
    # 0.8 m at t ≈ 0.08 s and 0.8 m + band (≤ 4 layers of 0.02 m) by t ≈ 0.12 s
    case = make_case(fluid_regions=[dict(type="box", x=[0.3, 0.7], z=[0.3, 0.5], velocity=[0.0, 4.0])],
                     time=dict(end=1.0, output_interval=0.02))
    err, info, sim = _run_expect_unstable(case, tmp_out)
    d = err.details
    assert d["reason"] == "fluid particle left the domain" and d["kind"] == "fluid"
    assert d["z"] > 0.8 + sim.model.layers * 0.02 and 0.05 < d["t"] < 0.15
    assert f"particle {d['particle']}" in err.diagnosis and "(x, z)" in err.diagnosis


def test_water_inside_the_wall_band_has_not_left(tmp_out):
    # a right wall off the lattice (x = 1.007 m, dx = 0.02 m): its first layer lies up to dx past
    # the domain edge, so water may sit past x = 1.007 m without going through anything; only
    # past the boundary band has a particle left
    case = make_case(domain=dict(x=[0.0, 1.007], z=[0.0, 0.8]),
                     solids=[dict(type="tank", x=[0.0, 1.007], z=[0.0, 0.8])])
    sim = sphflume.Simulation(case, out_dir=tmp_out, progress=False)
    p, band = sim.particles, sim.model.layers * 0.02
    i = int(np.flatnonzero(p.kind == FLUID)[np.argmax(p.x[p.kind == FLUID])])
    p.x[i] = 1.007 + 0.5 * 0.02
    sim.model.watch.check(p, 0.0, 0, 1.0)  # in the wall's band: no stop
    p.x[i] = 1.007 + band + 0.001
    with pytest.raises(sphflume.Unstable, match="left the domain"):
        sim.model.watch.check(p, 0.0, 0, 1.0)


def test_density_out_of_band(tmp_out):
    # c0 = 1 m/s under 0.5 m of water: the hydrostatic density at the bottom is already
    # ρ0 (1 + 7ρ0 g d/(ρ0 c0²))^(1/7) = 1.66 ρ0, past the default 1.3 ρ0 bound: the watch
    # must catch it in the initial state, before any step, and still write what it found
    case = make_case(eos=dict(c0=1.0), time=dict(end=2.0, output_interval=0.05))
    err, info, _ = _run_expect_unstable(case, tmp_out)
    assert err.details["reason"] == "density outside the allowed band"
    assert err.details["rho"] > 1300.0 and err.details["step"] == 0


def test_time_step_floor(tmp_out):
    # a floor above the CFL step (0.2·h/c0 ≈ 2.6e-4 s here) must stop the first step
    case = make_case(stability=dict(dt_min=1e-2))
    err, info, _ = _run_expect_unstable(case, tmp_out)
    assert err.details["reason"] == "time step collapsed" and err.details["step"] == 1


def test_cli_reports_instability_without_traceback(tmp_path, capsys):
    p = tmp_path / "c.toml"
    p.write_text("""name = "throw"
[domain]
x = [0.0, 1.0]
z = [0.0, 0.8]
[resolution]
dx = 0.02
coef_dx = 1.4142136
[eos]
coef_sound = 10.0
[time]
end = 1.0
output_interval = 0.05
[[fluid_regions]]
type = "box"
x = [0.3, 0.7]
z = [0.3, 0.5]
velocity = [0.0, 4.0]
[[solids]]
type = "tank"
x = [0.0, 1.0]
z = [0.0, 0.8]
""")
    rc = main(["run", str(p), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert rc == 3 and "left the domain" in err and "Traceback" not in err


def test_density_record_keeps_every_steps_largest_variation(tmp_out):
    """density.csv holds, per sample, the fluid's largest |ρ−ρ0|/ρ0 at any step since the last
    sample: a falling column's impact spike between samples is kept, so the record's maximum is
    the run's own every-step maximum (to the printed 6 digits) and comes at the sample right
    after ``max_density_time``; sampled every 0.01 s over 60+ steps a sample, so a record of the
    values at the instants alone would read less."""
    case = make_case(fluid_regions=[dict(type="box", x=[0.0, 0.3], z=[0.0, 0.4])],
                     gauge_interval=0.01, time=dict(end=0.4, output_interval=0.4))
    sim = sphflume.Simulation(case, out_dir=tmp_out, progress=False)
    info = sim.run().info
    res = sphflume.read_results(tmp_out)
    rec = res.series("density")
    v = rec["max_variation"]
    assert len(v) == 41 and np.all(v > 0)
    assert v.max() == pytest.approx(info["max_density_variation"], rel=1e-5)
    k = int(np.argmax(v))
    assert rec.t[k] - 0.01 - 1e-9 <= info["max_density_time"] <= rec.t[k] + 1e-9


def test_report_reads_the_density_at_the_impact(tmp_path):
    """The report's "at the impact" row is the record's largest value within ±0.5 s of the
    impact's time and nothing outside it (a spike 1 s before the impact is not read)."""
    from sphflume.experiments.common import density_rows
    from sphflume.io.results import Run
    (tmp_path / "run.json").write_text(json.dumps({
        "status": "completed", "parameters": {"rho0": 1000.0, "g": 9.81, "b": 44857.0, "gamma": 7.0},
        "case": {"eos": {"depth": 0.2}}, "max_density_variation": 0.05, "max_density_time": 2.0}))
    t = np.round(np.arange(0.0, 5.0, 0.01), 2)
    v = np.full(t.size, 0.004)
    v[t == 2.0] = 0.05      # a start transient, 1 s before the impact
    v[t == 3.2] = 0.012     # at the impact
    (tmp_path / "density.csv").write_text("t,max_variation\n" + "".join(f"{a:.6f},{b:.6g}\n" for a, b in zip(t, v)))
    rows = density_rows(Run(tmp_path), (3.0, "force"))
    assert "at t = 2 s" in rows[0].quantity and rows[0].sphflume == 0.05
    assert "at the impact" in rows[1].quantity and rows[1].sphflume == pytest.approx(0.012)
    assert rows[1].passed is False


def test_density_records_bulk_reading_leaves_out_a_lone_drop(tmp_out):
    """A tank of still water and, above it, one drop at 0.9ρ0 (it has no neighbours: continuity
    keeps its density through its fall). The all-fluid record reads the drop, 10 %; the water-only
    record (fluid fraction ≥ BULK_FRACTION; the drop's is W(0)·dx² ≈ 0.3 at h = √2·dx) reads the
    water's own largest variation, which at rest is the hydrostatic one at the bed,
    (1 + ρ0 g d/B)^(1/γ) − 1 = 0.25 % for d = 0.5 m, c0 = 20√(gd): between 0.5× and 2× it (the bed
    row's start transient and the corners it leaves out), and well below the drop's."""
    case = make_case(fluid_regions=[dict(type="still_water", level=0.5), dict(type="box", x=[0.5, 0.52], z=[0.70, 0.72])],
                     eos=dict(coef_sound=20.0, depth=0.5), gauge_interval=0.02, time=dict(end=0.1, output_interval=0.1))
    sim = sphflume.Simulation(case, out_dir=tmp_out, progress=False, write_vtk=False)
    p = sim.particles
    drop = np.flatnonzero((p.kind == FLUID) & (p.z > 0.6))
    assert drop.size == 1
    p.rho[drop] = 900.0
    sim.run()
    rec = sphflume.read_results(tmp_out).series("density")
    assert len(rec.t) == 6
    assert np.all(rec["max_variation"] >= 0.0999)
    static = (1 + 1000.0 * 9.81 * 0.5 / (1000.0 * 400 * 9.81 * 0.5 / 7.0)) ** (1 / 7.0) - 1
    bulk = rec["bulk_variation"]
    assert np.all((bulk > 0.5 * static) & (bulk < 2.0 * static)), (bulk, static)
