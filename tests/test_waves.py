"""Waves made by the piston and measured down the flume, against theory."""
import numpy as np
import pytest

import sphflume
from conftest import make_case
from sphflume.setup.case import case_from_dict
from sphflume.measure.gauges import read_gauges
from sphflume.engine.particles import MOVING
from sphflume.setup.wavemakers import goring
from sphflume.engine.particles import FIXED


def test_a_board_on_a_bed_runs_on_into_it(tmp_out):
    # the board's columns continue `layers` rows into the bed, so no lattice gap is left at the
    # corner where a squeezed fluid particle could slip under it (it did, with h = 2dx, in the
    # Goring run below before the skirt existed); a board above the bed gets none
    def board_rows(z0):
        case = make_case(domain=dict(x=[0.0, 1.0], z=[0.0, 0.6]), resolution=dict(dx=0.02, coef_dx=2.0),
                         fluid_regions=[dict(type="still_water", level=0.3)],
                         solids=[dict(type="tank", x=[0.0, 1.0], z=[0.0, 0.6], walls=["right", "bottom"])],
                         wavemakers=[dict(type="goring_piston", x=0.0, z=[z0, 0.5], wave_height=0.03, depth=0.3)])
        sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
        p = sim.particles
        return np.unique(np.round(p.z[p.kind == MOVING], 9)), sim.model.layers

    zb, layers = board_rows(0.0)
    assert zb.min() == pytest.approx(0.01 - layers * 0.02)  # `layers` rows below the bed's surface
    zb, _ = board_rows(0.1)
    assert zb.min() == pytest.approx(0.11)                  # off the bed: the board as given


def test_a_retreating_board_leaves_the_bed_whole_where_it_uncovers_it(tmp_out):
    # a regular-wave piston swings S/2 behind its rest face: the bed particles there must stay
    # (the skirt replaced them once and a particle leaked through the hole at t = 0.66 s);
    # behind S/2 the skirt replaces them (no doubled particles under the board)
    dx = 0.02
    case = make_case(domain=dict(x=[0.0, 2.0], z=[0.0, 0.6]), resolution=dict(dx=dx, coef_dx=2.0),
                     fluid_regions=[dict(type="still_water", level=0.3, x=[0.2, 2.0])],
                     solids=[dict(type="tank", x=[0.0, 2.0], z=[0.0, 0.6], walls=["right", "bottom"])],
                     wavemakers=[dict(type="regular_piston", x=0.2, z=[0.0, 0.5], wave_height=0.06, period=2.0,
                                      depth=0.3)])
    sim = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False)
    half = 0.5 * sim.model.boards[0].stroke
    assert half > 2 * dx  # the swing spans bed columns
    p = sim.particles
    bed = (p.kind == FIXED) & (p.z < 0)
    board = (p.kind == MOVING) & (p.z < 0)
    swept = lambda m: m & (p.x > 0.2 - half + 1e-9) & (p.x < 0.2)  # noqa: E731
    behind = lambda m: m & (p.x < 0.2 - half - 1e-9) & (p.x > 0.2 - sim.model.layers * dx)  # noqa: E731
    assert swept(bed).sum() == swept(board).sum() > 0   # bed kept where the board uncovers it
    assert behind(bed).sum() == 0 < behind(board).sum()  # the skirt alone where it never does


def _goring_flume(H_over_h, dx, reach, scheme, out, theory="boussinesq", near=2, coef_dx=2.0):
    """Crests (height [m], time [s]) at ``near`` depths before and at ``reach`` depths beyond
    the stroke of a solitary wave H/h in h = 0.2 m."""
    h = 0.2
    H = H_over_h * h
    x_g = goring.stroke(H, h, theory) + reach * h
    C = goring.celerity(H, h)
    L = round((x_g + 1.5) / dx) * dx  # the end wall on a lattice line
    raw = dict(name="goring", domain=dict(x=[0, L], z=[0, 0.6]), resolution=dict(dx=dx, coef_dx=coef_dx),
               eos=dict(coef_sound=10.0, depth=h), scheme=scheme,
               time=dict(end=0.5 * goring.duration(H, h, theory=theory) + (x_g + 0.3) / C, output_interval=1.0),
               fluid_regions=[dict(type="still_water", level=h)],
               solids=[dict(type="tank", x=[0, L], z=[0, 0.6], walls=["right", "bottom"])],
               wavemakers=[dict(type="goring_piston", x=0.0, z=[0.0, 0.5], wave_height=H, depth=h, theory=theory)],
               gauges=[dict(name="near", x=x_g - near * h), dict(name="far", x=x_g)], gauge_interval=0.005)
    sim = sphflume.Simulation(case_from_dict(raw), out_dir=out, write_vtk=False, progress=False)
    sim.run()
    _, d = read_gauges(out / "gauges.csv")
    t = d[:, 0]
    crests = []
    for k in (1, 2):
        eta = d[:, k] - h
        i = int(np.nanargmax(eta))
        a, b, c = eta[i - 1], eta[i], eta[i + 1]  # parabola through the peak sample
        crests.append((b - 0.125 * (a - c) ** 2 / (a - 2 * b + c), t[i] + 0.5 * (a - c) / (a - 2 * b + c) * (t[1] - t[0])))
    return H, C, crests


@pytest.mark.slow
def test_goring_solitary_wave_keeps_its_height_and_speed(tmp_out):
    # H/h = 0.3 in h = 0.2 m, 20 particles over the depth, h = 2dx, mDBC with free-slip walls:
    # the crest 10 depths beyond the stroke within 2 % of H (the bound; measured −1.4 %,
    # validation/RESULTS.md, where the same flume to 30 depths loses 3.4 % more) and the crest
    # speed between gauges 8 and 10 depths out within 2 % of √(g(h + H)) (measured −0.7 % over
    # 10…30 depths). With h = √2·dx the same flume reads −19 %: the test guards the scheme
    # choice as much as the wavemaker.
    H, C, crests = _goring_flume(0.3, 0.01, 10, dict(boundary="mdbc", integrator="verlet"), tmp_out)
    (h_near, t_near), (h_far, t_far) = crests
    assert abs(h_far / H - 1) < 0.02, h_far / H
    speed = 2 * 0.2 / (t_far - t_near)
    assert abs(speed / C - 1) < 0.02, speed / C


@pytest.mark.slow
def test_grimshaw_profile_keeps_a_steep_wave_down_the_flume(tmp_out):
    # H/h = 0.5, the board pushing Grimshaw's third-order profile, h = 2.5dx (20 particles over
    # the depth, mDBC free-slip): the crest 10 depths beyond the stroke within 2 % of H (measured
    # −0.55 %) and its speed from 8 to 10 depths within 2 % of √(g(h + H)) (measured
    # −1.5 %). At h = 2dx the same flume reads −3.4 % at 10 depths (Goring's profile −4.0 %):
    # the bound can fail. The third bound, the height kept over the next 20 depths (less
    # than 5 % lost: −2.3 % measured, Goring's profile −5.4 %), runs the flume to 30 depths in
    # 410 s, a quarter of CI's time: it is `python validation/goring_flume.py --H-over-h 0.5
    # --dx 0.01 --coef-dx 2.5 --theory grimshaw --set boundary=mdbc` (validation/RESULTS.md).
    H, C, crests = _goring_flume(0.5, 0.01, 10, dict(boundary="mdbc", integrator="verlet"), tmp_out,
                                 theory="grimshaw", near=2, coef_dx=2.5)
    (h_8, t_8), (h_10, t_10) = crests
    assert abs(h_10 / H - 1) < 0.02, h_10 / H
    speed = 2 * 0.2 / (t_10 - t_8)
    assert abs(speed / C - 1) < 0.02, speed / C
