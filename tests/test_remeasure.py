"""A finished run's frames measured again (``sphflume remeasure``): the run's own measurements
reproduced from its frames, a gauge added after the run, and a case that is not the run's refused."""
import numpy as np
import pytest

import sphflume
from conftest import make_case
from sphflume.cli import main
from sphflume.io.output import read_series
from sphflume.replay import remeasure


def _column(**extra):
    # a 0.4 m column collapsing in a 1 m tank: the gauges and the force on the tank change
    # every frame
    base = dict(resolution=dict(dx=0.04, coef_dx=1.4142136), time=dict(end=0.15, output_interval=0.05),
                fluid_regions=[dict(type="box", x=[0.0, 0.4], z=[0.0, 0.4])],
                gauges=[dict(name="g1", x=0.2), dict(name="g2", x=0.6)], gauge_interval=0.05,
                forces=[dict(name="tank", solid=0)])
    return make_case(**(base | extra))


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("remeasure") / "run"
    sim = sphflume.Simulation(_column(), out_dir=out, progress=False)
    sim.run()
    # the force on the tank evaluated at the final state itself: the run's own record holds the
    # step's last evaluation (the symplectic scheme's mid-step state), the frame the state at t
    sim.model.evaluate()
    return out, sim.model.solid_force(0)


def test_own_measurements_are_reproduced_from_the_frames(run, tmp_path):
    run, final_force = run
    res = remeasure(run, tmp_path / "again")
    assert res.info["status"] == "completed" and res.info["frames"] == 4  # t = 0, 0.05, 0.1, 0.15
    assert not list((tmp_path / "again").glob("*.vtu"))  # the run's frames are not copied
    names, mine = read_series(run / "gauges.csv")
    names2, again = read_series(tmp_path / "again" / "gauges.csv")
    # the frames hold the state in float64 at the very instants the run sampled: the same
    # surfaces to the CSV's rounding (1e-6 m)
    assert names2 == names and again.shape == mine.shape
    np.testing.assert_allclose(again, mine, rtol=0, atol=2e-6)
    # the boundary particles' force on the last frame is the force of the final state (written
    # to 6 significant figures)
    names, f = read_series(tmp_path / "again" / "forces.csv")
    assert names[:2] == ["tank_Fx", "tank_Fz"] and f.shape[0] == 4
    np.testing.assert_allclose(f[-1, 1:3], final_force, rtol=2e-6)
    # the column does collapse (g1 falls by more than 5 cm), so the equality is not that of a
    # still state
    _, g = read_series(run / "gauges.csv")
    assert g[0, 1] - g[-1, 1] > 0.05


def test_a_gauge_added_after_the_run_reads_its_frames(run, tmp_path):
    run, _ = run
    case = _column(gauges=[dict(name="g1", x=0.2), dict(name="g1_water", x=0.2, reading="thickness")])
    remeasure(run, tmp_path / "added", case=case)
    names, d = read_series(tmp_path / "added" / "gauges.csv")
    assert names == ["g1", "g1_water"]
    # at x = 0.2 the water is one whole column: its thickness is its surface's height over the
    # bed (z = 0) to within a spacing's tenth plus the DBC gap the wall holds under the water
    # (the fluid's lowest row stands about dx/2 off the bed particles' surface)
    assert np.all(np.abs(d[:, 2] - d[:, 1]) < 0.04 * 0.6)
    assert np.all(d[:, 2] > 0.2)


def test_a_case_with_other_particles_is_refused(run, tmp_path, capsys):
    run, _ = run
    rc = main(["remeasure", str(run), "--case", "hydrostatic", "--out", str(tmp_path / "x")])
    assert rc == 2
    err = capsys.readouterr().err
    assert "particles" in err and "not the run's resolution or geometry" in err
    assert main(["remeasure", str(run), "--every", "0"]) == 2


def test_remeasured_density_record_is_each_frames_fluid_variation(tmp_path):
    """Measured again from frames, density.csv holds each frame's own fluid max |ρ−ρ0|/ρ0
    (there are no steps between frames to take a larger one from), to the printed 6 digits."""
    from sphflume.engine.particles import FLUID
    case = make_case(fluid_regions=[dict(type="box", x=[0.0, 0.3], z=[0.0, 0.4])],
                     gauge_interval=0.05, time=dict(end=0.2, output_interval=0.05))
    sphflume.Simulation(case, out_dir=tmp_path / "run", progress=False).run()
    run = sphflume.read_results(tmp_path / "run")
    again = remeasure(tmp_path / "run", tmp_path / "again", case)
    rec = again.series("density")
    assert len(rec.t) == len(run.frames) == 5
    for k in range(len(run.frames)):
        f = run.frame(k)
        fl = f["type"] == FLUID
        var = np.abs(f["density"] / 1000.0 - 1.0)
        # the wall particles under the falling column vary more than the fluid (1–5 % against
        # ≤ 1.2 %): a record that mixed them in would read theirs
        if k > 0:
            assert var[~fl].max() > 1.5 * var[fl].max()
        assert rec["max_variation"][k] == pytest.approx(var[fl].max(), rel=1e-5)


def _mdbc_column(friction):
    return _column(scheme=dict(boundary="mdbc", wall_friction=friction), time=dict(end=0.1, output_interval=0.05))


def test_an_mdbc_run_is_measured_again_from_its_frames(tmp_path):
    """mDBC's wall particles carry ghost offsets a frame does not hold: the model takes them from
    its own build, by the frames' particle order (the case's), and the wall state it extrapolates
    from each frame is the run's. The wall law's stress is the state's, so the force is too."""
    case = _mdbc_column("log_law")
    sim = sphflume.Simulation(case, out_dir=tmp_path / "run", progress=False)
    sim.run()
    sim.model.evaluate()
    final = sim.model.solid_force(0)
    res = remeasure(tmp_path / "run", tmp_path / "again")
    assert res.info["status"] == "completed" and res.info["frames"] == 3
    _, mine = read_series(tmp_path / "run" / "gauges.csv")
    _, again = read_series(tmp_path / "again" / "gauges.csv")
    np.testing.assert_allclose(again, mine, rtol=0, atol=2e-6)  # the CSV's rounding, as for DBC
    _, f = read_series(tmp_path / "again" / "forces.csv")
    # the force on the tank is mDBC's (its wall pressures and the wall law's friction) at the
    # final state, to the CSV's 6 figures (the collapsing column pushes the tank by > 50 N/m)
    assert abs(final[0]) > 50.0
    np.testing.assert_allclose(f[-1, 1:3], final, rtol=2e-6)


def test_a_run_whose_walls_keep_a_history_is_refused(tmp_path, capsys):
    """The laminar bed layer's stress depends on its memories, which no frame holds: measuring its
    frames again would start the layer from rest, so it is refused with the reason."""
    sphflume.Simulation(_mdbc_column("laminar"), out_dir=tmp_path / "run", progress=False).run()
    assert main(["remeasure", str(tmp_path / "run"), "--out", str(tmp_path / "x")]) == 2
    assert "the laminar bed layer's memories" in capsys.readouterr().err
