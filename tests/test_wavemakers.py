"""Goring's solitary-wave piston (thesis eqs 5-6 … 5-11) and the moving-board machinery."""
import numpy as np
import pytest

import sphflume
from conftest import make_case
from sphflume.gauges import read_gauges
from sphflume.wavemakers import goring


@pytest.mark.parametrize("H_over_h", [0.1, 0.3, 0.5, 0.7])
def test_goring_trajectory_solves_eq_5_9(H_over_h):
    h = 0.2
    H = H_over_h * h
    tf = goring.duration(H, h)
    t = np.linspace(-tf / 2, tf / 2, 4001)
    X = goring.board_position(t, H, h)
    # eq 5-9 holds to round-off (the issue asks < 1e-10 m)
    assert np.abs(goring.residual(X, t, H, h)).max() < 1e-10
    # the stroke over t_f approaches eq 5-10's S = √(16Hh/3): the ends sit at tanh(±(3.8 + H/h))
    # of the full ±S/2, so the travelled stroke is within 0.2 % of S
    assert abs((X[-1] - X[0]) / goring.stroke(H, h) - 1) < 2e-3
    # the velocity formula is the time derivative of the trajectory (central differences, O(Δt²))
    U = goring.board_velocity(t, H, h)
    assert np.abs(np.gradient(X, t)[1:-1] - U[1:-1]).max() < 1e-4 * U.max()
    # peak board speed at mid-stroke: U = C·aκ/(1 + aκ) with aκ = H/h
    C = goring.celerity(H, h)
    assert U.max() == pytest.approx(C * H_over_h / (1 + H_over_h), rel=1e-9)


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
    law = sim.boards[0]
    moving = sim.particles.kind == 2
    disp = sim.particles.x[moving] - sim.particles.row("x_ref")[moving]
    assert np.allclose(disp, law.displacement(sim.t), atol=1e-12)
    assert np.allclose(sim.particles.vx[moving], law.velocity(sim.t), atol=1e-12)
    assert law.displacement(sim.t) > 0.09
    _, d = read_gauges(tmp_out / "gauges.csv")
    assert d[-1, 1] - 0.2 > 0.03
    info = res.info["wavemakers"][0]
    assert info["stroke_eq_5_10"] == pytest.approx(goring.stroke(0.06, 0.2))
    traj = np.loadtxt(tmp_out / "wavemakers.csv", delimiter=",", skiprows=1)
    assert np.allclose(traj[:, 1], law.displacement(traj[:, 0]), atol=1e-6)
    assert x0.size == sim.particles.n
