"""The no-penetration guard (engine.guard) on the mDBC faults seen so far (issue 11)."""
from pathlib import Path

import numpy as np
import pytest

import sphflume
from sphflume.engine.model import Model
from sphflume.engine.particles import FLUID
from sphflume.setup import geometry
from tests.conftest import every_band, make_case, position_codes

STATE = Path(__file__).parent / "data" / "hsiao_lin_toe_state.npz"
#: the state was saved when the case's flume ended at x = 15 m (its lee beach now runs to 18 m;
#: the gauges up that beach go with it: this test reads none)
FLUME_OF_THE_STATE = {"domain.x": [0.0, 15.0], "solids.1.points": [[10.0, 0.0], [15.0, 0.25]],
                      "solids.2.x": [0.0, 15.0], "fluid_regions.0.x": [0.0, 15.0], "gauges": []}


def depth_inside(case, x, z):
    """How far [m] each point is inside the solids (0 outside): distance to the nearest point
    of the solids' exposed surface, for the points inside one."""
    from sphflume.setup.walls import obstacles
    o = obstacles(case, 4)
    inside = np.zeros(x.size, bool)
    for s in case.solids:
        inside |= s.inside(x, z)
    d = np.full(x.size, np.inf)
    for ax, az, bx, bz, *_ in o["piece"]:
        ex, ez = bx - ax, bz - az
        t = np.clip(((x - ax) * ex + (z - az) * ez) / (ex * ex + ez * ez), 0, 1)
        d = np.minimum(d, np.hypot(x - ax - t * ex, z - az - t * ez))
    return np.where(inside, d, 0.0)


def restart(case, state):
    """A model of ``case`` put in the saved state (arrays in particle-id order) at its time.
    The state was saved from a build that still held the boundary particles no water can reach
    (``walls.wet_surface_distance``): each particle's entry is found by its built position."""
    m = Model(case)
    p = m.particles
    now = position_codes(geometry.build_particles(case, m.loops.support, 1.0))  # this build, by particle id
    with every_band():
        saved = position_codes(geometry.build_particles(case, m.loops.support, 1.0))  # the saved state's build
    order = np.argsort(saved)
    entry = order[np.searchsorted(saved, now, sorter=order)]
    assert np.array_equal(saved[entry], now) and state["x"].size == saved.size
    for name in ("x", "z", "vx", "vz", "rho"):
        getattr(p, name)[:] = state[name][entry[p.pid]]
    m.move_boards(float(state["t"]))
    m.moved()
    return m


def run_to(m, t, t_end):
    while t < t_end - 1e-12:
        dt, _ = m.advance(t, lambda d: min(d, t_end - t))
        t += dt
    return t


@pytest.mark.slow
@pytest.mark.parametrize("guarded", [False, True])
def test_hsiao_lin_beach_toe_holds(guarded):
    """The beach toe fault (preview, mDBC): from the saved state at t = 6.6 s, without the guard
    water sinks through the 1:20 beach near its toe (x ≈ 10.2 m) as the crest passes — more than
    a lattice spacing deep by t = 7.3 s; with it no fluid particle is behind any wall line at any
    step (1e-9 m: round-off of putting it on the line). The unguarded half shows the test can fail."""
    state = np.load(STATE)
    case = sphflume.load_case("hsiao_lin2010", {"scheme.boundary": "mdbc", "scheme.no_penetration": guarded,
                                                **FLUME_OF_THE_STATE})
    m = restart(case, state)
    t, deepest = float(state["t"]), 0.0
    while t < 7.3 - 1e-9:
        t = run_to(m, t, min(t + 0.05, 7.3))
        p = m.particles
        fl = p.kind == FLUID
        deepest = max(deepest, depth_inside(case, p.x[fl], p.z[fl]).max())
    dx = case.resolution.dx
    if guarded:
        assert deepest < 1e-9
        assert m.guard.corrections > 0 and m.guard.deepest < dx  # it acted, before any was a spacing deep
    else:
        assert deepest > dx


def test_guard_puts_a_particle_back_in_front_of_a_wall_and_a_moving_board():
    """A fluid particle placed inside the bed, and one behind a piston board while it moves:
    after the position update each is on the wall line (the board's face where it is now) and
    has no velocity into the wall relative to the wall; the tangential velocity is kept."""
    case = make_case(
        domain={"x": [0.0, 1.0], "z": [0.0, 0.6]},
        fluid_regions=[{"type": "still_water", "level": 0.3}],
        solids=[{"type": "tank", "x": [0.0, 1.0], "z": [0.0, 0.6], "walls": ["right", "bottom"]}],
        wavemakers=[{"type": "goring_piston", "x": 0.0, "z": [0.0, 0.5], "wave_height": 0.06, "depth": 0.3}],
    )
    m = Model(case)
    p = m.particles
    fl = np.flatnonzero(p.kind == FLUID)
    i, j = fl[100], fl[200]
    t = 1.0
    m.move_boards(t)
    xb = m.board_motion[0, 0]          # the board's face is at x = 0 + displacement
    ub = m.board_motion[2, 0]
    assert ub > 0.01
    p.x[i], p.z[i], p.vx[i], p.vz[i] = 0.5, -0.004, 0.3, -0.7           # 4 mm into the bed, sinking
    p.x[j], p.z[j], p.vx[j], p.vz[j] = xb - 0.003, 0.2, ub - 0.5, 0.1   # 3 mm behind the face, slower than it
    # the still water has not followed the board: the particles it has overtaken are behind it too
    behind = int(((p.x[fl] < xb) & (p.z[fl] <= 0.5)).sum())
    m.positions_updated(t)
    assert p.z[i] == pytest.approx(0.0, abs=1e-12) and p.x[i] == pytest.approx(0.5)
    assert (p.vx[i], p.vz[i]) == pytest.approx((0.3, 0.0))
    assert p.x[j] == pytest.approx(xb, abs=1e-12) and p.z[j] == pytest.approx(0.2)
    assert (p.vx[j], p.vz[j]) == pytest.approx((ub, 0.1))
    assert m.guard.corrections == behind + 1                            # j is among those behind
    assert (p.x[fl] >= xb - 1e-12).all()


def test_guard_changes_nothing_where_no_particle_crosses(tmp_out):
    """The hydrostatic tank with the guard on and off: bit-identical states (the guard only
    acts on a particle behind a wall line)."""
    base = dict(domain={"x": [0.0, 0.4], "z": [0.0, 0.4]},
                fluid_regions=[{"type": "box", "x": [0.0, 0.4], "z": [0.0, 0.2]}],
                solids=[{"type": "tank", "x": [0.0, 0.4], "z": [0.0, 0.4], "walls": ["left", "right", "bottom"]}])
    out = []
    for on in (True, False):
        case = make_case(**base, scheme={"no_penetration": on})
        m = Model(case)
        run_to(m, 0.0, 0.05)
        out.append(m.particles.f.copy())
    assert np.array_equal(out[0], out[1])
