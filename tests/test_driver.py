"""The driver's contracts: sampling instants hit exactly, one refresh per instant however many
measurements sample, boundary treatments plugged in through the registry alone, and the
measurement table."""
import numpy as np
import pytest

import sphflume
from conftest import make_case
from sphflume import measure
from sphflume.engine import boundaries
from sphflume.engine.boundaries.dbc import DBC
from sphflume.engine.particles import FLUID, Kind
from sphflume.io.output import read_series
from sphflume.setup.case import CaseError
from sphflume.simulation import landing_rule


def small_case(**sections):
    base = dict(resolution=dict(dx=0.04, coef_dx=1.4142136), time=dict(end=0.05, output_interval=0.025))
    base.update(sections)
    return make_case(**base)


def test_measurements_and_callbacks_sample_exactly_at_their_interval(tmp_out):
    # 0.0037 s is no multiple of any step: before the landing rule a sample came up to one
    # step (≈ 8e-4 s here) late. The CSV writes t to 1e-6 s; a callback sees t itself.
    case = small_case(gauges=[dict(name="g", x=0.5)], gauge_interval=0.0037)
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    seen = []
    sim.add_callback(lambda s: seen.append(s.t), 0.005)
    res = sim.run()
    _, rows = read_series(tmp_out / "gauges.csv")
    k = np.arange(rows.shape[0])
    assert rows.shape[0] == 14  # 0, 0.0037, …, 0.0481: every instant up to the end, none twice
    np.testing.assert_allclose(rows[:, 0], k * 0.0037, atol=6e-7)
    np.testing.assert_allclose(seen, np.arange(11) * 0.005, rtol=0, atol=1e-12)
    assert res.info["t_end"] == 0.05  # the end time is landed on too
    assert res.info["landed_steps"] > 0


def test_landing_rule():
    clip = landing_rule(1.0)
    assert clip(2.0) == 1.0    # reaches the instant: lands on it
    assert clip(1.0) == 1.0
    assert clip(0.7) == 0.5    # would leave a 0.3 sliver: two equal steps instead
    assert clip(0.4) == 0.4    # far from it: the CFL step


def test_measurements_due_together_share_one_refresh(tmp_out):
    # gauges and pressure probes both need a sorted, fresh state; at the same instants they
    # must share one sort. Counted: refreshes = instants, and every sort is an evaluation's
    # or a refresh's (a second refresh at the same instant would double the first count).
    case = small_case(gauges=[dict(name="g", x=0.5)], pressure_probes=[dict(name="p", x=0.5, z=0.25)],
                      gauge_interval=0.01)
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    res = sim.run()
    _, g = read_series(tmp_out / "gauges.csv")
    _, p = read_series(tmp_out / "pressure.csv")
    np.testing.assert_array_equal(g[:, 0], p[:, 0])
    instants = g.shape[0]
    assert instants == 6
    assert res.info["refreshes"] == instants
    assert res.info["sorts"] == res.info["force_evaluations"] + instants
    # the last row was sampled at t = 0.05 on the state the run ends with, after the gauges'
    # refresh, not its own: it equals a reading on a state sorted and computed afresh now
    sim.model.moved()
    sim.model.refresh()
    fresh = sim.model.interpolate(np.array([0.5]), np.array([0.25]), ("pressure",))["pressure"][0]
    assert p[-1, 1] == pytest.approx(fresh, abs=1e-3)  # the CSV's 3 decimals
    assert 0.5 * 1000 * 9.81 * 0.25 < fresh < 1000 * 9.81 * 0.25  # and it is water's pressure


def test_a_measurement_that_needs_no_refresh_causes_none(tmp_out):
    # overtopping reads positions only; the density record, in every run, refreshes once a
    # sample (its water-only reading sums over neighbours): the refreshes are its samples, no more
    case = small_case(overtopping=[dict(name="o", x=0.5)], gauge_interval=0.01)
    res = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False).run()
    samples = len(read_series(tmp_out / "density.csv")[1])
    assert samples == 6
    assert res.info["refreshes"] == samples and res.info["sorts"] == res.info["force_evaluations"] + samples


calls = {"wall_state": 0, "setup": 0}


@boundaries.register("dbc_counted")
class CountedDBC(DBC):
    """A treatment defined here, in a test module: DBC that counts its calls."""

    def setup(self, model, built):
        calls["setup"] += 1
        super().setup(model, built)

    def wall_state(self, model):
        calls["wall_state"] += 1
        super().wall_state(model)


def test_a_boundary_treatment_plugs_in_from_outside(tmp_out):
    calls.update(wall_state=0, setup=0)
    plain = sphflume.Simulation(small_case(), out_dir=tmp_out / "a", write_vtk=False, progress=False)
    plain.run()
    sim = sphflume.Simulation(small_case(scheme=dict(boundary="dbc_counted")), out_dir=tmp_out / "b",
                              write_vtk=False, progress=False)
    res = sim.run()
    assert isinstance(sim.model.boundary, CountedDBC) and calls["setup"] == 1
    # every state pass went through it: the compile evaluation + every step's + refreshes
    assert calls["wall_state"] == 1 + res.info["force_evaluations"] + res.info["refreshes"]
    # and it is DBC: the same run to the last bit
    for name in ("x", "z", "rho"):
        np.testing.assert_array_equal(sim.particles.in_original_order(name),
                                      plain.particles.in_original_order(name))
    assert res.info["boundary"]["boundary"] == "dbc_counted"


def test_unknown_boundary_treatment_is_a_case_error():
    with pytest.raises(CaseError) as err:
        small_case(scheme=dict(boundary="ghost_fluid"))
    assert "scheme.boundary" in str(err.value) and "dbc" in str(err.value) and "mdbc" in str(err.value)


def test_mdbc_rows_and_no_dbc_clamp_only_where_chosen(tmp_out):
    dbc = sphflume.Simulation(small_case(), out_dir=tmp_out, progress=False).model
    mdbc = sphflume.Simulation(small_case(scheme=dict(boundary="mdbc")), out_dir=tmp_out, progress=False).model
    assert "ghost_x" not in dbc.particles.fields and "ghost_x" in mdbc.particles.fields
    assert dbc.boundary.density_floor == 1000.0 and mdbc.boundary.density_floor == -np.inf
    assert not dbc.boundary.pressure_over_boundary and mdbc.boundary.pressure_over_boundary


def test_measurement_table_builds_what_the_case_asks_for(tmp_out):
    case = small_case(gauges=[dict(name="g", x=0.5)], overtopping=[dict(name="o", x=0.5)], gauge_interval=0.01)
    model = sphflume.Model(case)
    names = [m.name for m in measure.build(model, case, tmp_out)]
    assert names == ["frames", "gauges", "overtopping", "density"]  # density: every run
    assert [m.name for m in measure.build(model, case, tmp_out, skip={"frames"})] == ["gauges", "overtopping", "density"]
    assert len({cls.name for cls in measure.TABLE}) == len(measure.TABLE)


def test_kind_enum_is_what_the_particles_store():
    model = sphflume.Model(small_case())
    assert set(np.unique(model.particles.kind)) == {Kind.FLUID, Kind.FIXED}
    assert FLUID == Kind.FLUID == 0 and model.particles.fluid.sum() == model.particles.n_fluid


def _imports(path):
    import ast
    tree = ast.parse(path.read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
    return out


def test_import_graph_flows_one_way():
    # case → particles → model → measurements → files → report: nothing reaches back up.
    # Only the CLI, the package's API and the studies (sweeps: many runs, above one) import the
    # driver; the engine imports no measurement,
    # no output and no report; the formulas import nothing of the package but formulas.
    from pathlib import Path
    root = Path(sphflume.__file__).parent
    for path in root.rglob("*.py"):
        mod = ".".join(path.relative_to(root.parent).with_suffix("").parts)
        imps = _imports(path)
        if any(i == "sphflume.simulation" or i.startswith("sphflume.simulation.") for i in imps):
            assert mod in ("sphflume.__init__", "sphflume.cli") or mod.startswith(("sphflume.experiments",
                                                                                   "sphflume.study")), mod
        if not mod.startswith("sphflume.study") and mod not in ("sphflume.__init__", "sphflume.cli"):
            assert not any(i.startswith("sphflume.study") for i in imps), mod  # nothing below a study uses it
        if mod.startswith("sphflume.engine"):
            assert not any(i.startswith(("sphflume.measure", "sphflume.io", "sphflume.experiments")) for i in imps), mod
        if mod.startswith("sphflume.physics"):
            assert all(not i.startswith("sphflume.") or i.startswith("sphflume.physics") for i in imps), mod
        if mod.startswith("sphflume.setup"):
            assert not any(i.startswith(("sphflume.measure", "sphflume.io", "sphflume.simulation")) for i in imps), mod


def test_a_run_on_one_thread_leaves_the_process_thread_count_alone(tmp_out):
    # a run with --threads 1 once left every later run in the process (the rest of the test
    # suite) on one thread: the count is the run's own, set only while it works
    import numba
    before = numba.get_num_threads()
    seen = []
    sim = sphflume.Simulation(small_case(), out_dir=tmp_out, threads=1, write_vtk=False, progress=False)
    sim.add_callback(lambda s: seen.append(numba.get_num_threads()), 0.025)
    res = sim.run()
    assert seen and set(seen) == {1} and res.info["machine"]["threads"] == 1
    assert numba.get_num_threads() == before
