"""Regular waves from the piston (linear theory, Biesel transfer function) in constant depth,
absorbed by a damping zone: wave height two wavelengths from the paddle against the target H.
Results: validation/RESULTS.md ("Regular waves").

    python validation/regular_waves.py --kh 1.0 --H-over-h 0.1 --dx 0.005 [--set KEY=VALUE ...]

The height is the mean zero-down-crossing height over the periods that have reached the gauge
once the ramp's front has passed (arrival of the steady train at the group velocity, plus one
period) and before any wave reflected from the damping zone could return.
"""
import argparse
import json
import math
import time

import numpy as np

import sphflume
from sphflume.setup.case import case_from_dict
from sphflume.cli import parse_overrides
from sphflume.measure.gauges import read_gauges
from sphflume.setup.wavemakers.regular import RegularPiston, transfer


def period_for(kh, h, g=9.81):
    """T [s] of the wave with k h = kh in depth h [m] (ω² = g k tanh kh)."""
    k = kh / h
    return 2 * math.pi / math.sqrt(g * k * math.tanh(kh))


def crossing_heights(t, eta, mean_level):
    """Zero-down-crossing wave heights [m] and the times of their crossings [s]."""
    e = eta - mean_level
    down = np.flatnonzero((e[:-1] > 0) & (e[1:] <= 0))
    tc = t[down] + e[down] / (e[down] - e[down + 1]) * (t[1] - t[0])
    heights = [float(np.nanmax(e[a:b + 1]) - np.nanmin(e[a:b + 1])) for a, b in zip(down[:-1], down[1:])]
    return np.array(heights), tc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kh", type=float, default=1.0)
    ap.add_argument("--H-over-h", type=float, default=0.1)
    ap.add_argument("--depth", type=float, default=0.2)
    ap.add_argument("--dx", type=float, default=0.005)
    ap.add_argument("--periods", type=int, default=4, help="steady periods to measure at the gauge")
    ap.add_argument("--damping-wavelengths", type=float, default=1.5)
    ap.add_argument("--coef-sound", type=float, default=10.0, help="c0 = coef·√(g h)")
    ap.add_argument("--coef-dx", type=float, default=1.4142136, help="h = coef·dx")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="scheme option")
    ap.add_argument("--out", default="/tmp/sphflume_regular")
    a = ap.parse_args()
    h = a.depth
    H = a.H_over_h * h
    T = period_for(a.kh, h)
    k = a.kh / h
    L = 2 * math.pi / k
    c = L / T
    cg = 0.5 * c * (1 + 2 * a.kh / math.sinh(2 * a.kh))
    ramp = 2 * T
    maker = RegularPiston(H=H, T=T, h=h, ramp=ramp)
    S = maker.stroke
    x_board = 0.5 * S + 2 * a.dx  # the board swings ±S/2 about its rest position
    x_gauge = x_board + 2 * L
    x_damp = x_gauge + 0.5 * L
    length = math.ceil((x_damp + a.damping_wavelengths * L) / a.dx) * a.dx  # end wall on a lattice line
    # the steady train reaches the gauge after the ramp, at the group velocity; measure
    # `periods` periods after one more period (the window may outlast t_reflect, the earliest
    # return of a wave reflected off the zone's start: it is printed so the record can be read)
    t_steady = ramp + (x_gauge - x_board) / cg + T
    t_end = t_steady + a.periods * T
    t_reflect = ramp + (2 * x_damp - x_gauge - x_board) / cg  # earliest return of a reflection
    scheme = parse_overrides(a.set)
    raw = dict(name="regular_waves", domain=dict(x=[0, length], z=[0, 2.5 * h]),
               resolution=dict(dx=a.dx, coef_dx=a.coef_dx), eos=dict(coef_sound=a.coef_sound, depth=h + H),
               scheme=scheme, time=dict(end=t_end, output_interval=t_end),
               fluid_regions=[dict(type="still_water", level=h, x=[x_board, length])],
               solids=[dict(type="tank", x=[0, length], z=[0, 2.5 * h], walls=["right", "bottom"])],
               wavemakers=[dict(type="regular_piston", x=x_board, z=[0.0, 2.0 * h], wave_height=H, period=T,
                                depth=h, ramp=ramp)],
               damping=[dict(x=[x_damp, length], strength=10.0)],
               gauges=[dict(name="two_wavelengths", x=x_gauge), dict(name="one_wavelength", x=x_board + L)],
               gauge_interval=T / 100, output=dict(vtk=False))
    sim = sphflume.Simulation(case_from_dict(raw), overwrite=True, out_dir=a.out, write_vtk=False, progress=False)
    t0 = time.time()
    sim.run()
    _, d = read_gauges(f"{a.out}/gauges.csv")
    t = d[:, 0]
    out = {}
    for col, name, x in ((1, "two_wavelengths", x_gauge), (2, "one_wavelength", x_board + L)):
        eta = d[:, col] - h
        t_from = ramp + (x - x_board) / cg + T
        sel = t >= t_from
        heights, tc = crossing_heights(t[sel], eta[sel], float(np.nanmean(eta[sel])))
        out[name] = dict(x=x, heights=heights.tolist(), H_mean=float(heights.mean()) if heights.size else None,
                         error=float(heights.mean() / H - 1) if heights.size else None)
    print(json.dumps(dict(kh=a.kh, H=H, h=h, T=T, L=L, stroke=S, transfer=transfer(a.kh), dx=a.dx,
                          H_over_dx=H / a.dx, coef_dx=a.coef_dx, coef_sound=a.coef_sound, scheme=scheme, particles=sim.particles.n,
                          measured_until=t_end, reflection_could_return_at=t_reflect,
                          wall_s=round(time.time() - t0), **out)))


if __name__ == "__main__":
    main()
