"""Solitary wave from the Goring piston (H/h = 0.3, h = 0.2 m): crest height, width at half
height and volume along the flume every 0.4 s, against the sech² wave of Goring's H.
Results: validation/RESULTS.md ("Solitary wave decay").

    python validation/goring_profile.py DX ['{"scheme key": value, ...}'] [COEF_SOUND]
"""
import json
import sys
import time

import numpy as np

import sphflume
from sphflume.setup.case import case_from_dict
from sphflume.measure.gauges import read_gauges


def main():
    dx = float(sys.argv[1])
    extra = json.loads(sys.argv[2]) if len(sys.argv) > 2 else {}
    coef = float(sys.argv[3]) if len(sys.argv) > 3 else 10.0
    h, H, L = 0.2, 0.06, 7.5
    scheme = {"integrator": "verlet", "alpha": 0.01}
    scheme.update(extra)
    if scheme.get("viscosity", "artificial") != "artificial":
        scheme.pop("alpha", None)
    xs = np.arange(0.5, 7.0, 0.05)  # a gauge every 5 cm
    raw = dict(name="goring_profile", domain=dict(x=[0, L], z=[-0.05, 0.6]), resolution=dict(dx=dx, coef_dx=1.4142136),
               eos=dict(coef_sound=coef, depth=h), scheme=scheme, time=dict(end=3.4, output_interval=3.4),
               fluid_regions=[dict(type="still_water", level=h)],
               solids=[dict(type="tank", x=[0, L], z=[0, 0.6], walls=["right", "bottom"])],
               wavemakers=[dict(type="goring_piston", x=0.0, z=[0.0, 0.5], wave_height=H, depth=h)],
               gauges=[dict(name=f"g{k}", x=float(x)) for k, x in enumerate(xs)], gauge_interval=0.1)
    out = "/tmp/sphflume_goring_profile"
    sim = sphflume.Simulation(case_from_dict(raw), overwrite=True, out_dir=out, write_vtk=False, progress=False)
    t0 = time.time()
    sim.run()
    _, d = read_gauges(f"{out}/gauges.csv")
    kap = np.sqrt(3 * H / (4 * h ** 3))
    w_theory = 2 * np.arccosh(np.sqrt(2)) / kap  # width of H sech²(κx) at half height [m]
    print(f"dx = {dx}, scheme {scheme}, coef_sound {coef}, {sim.particles.n} particles, "
          f"{time.time() - t0:.0f} s; Goring H = {H}, half-height width {w_theory:.2f} m, volume {2 * H / kap:.4f} m²")
    for tt in (1.6, 2.0, 2.4, 2.8, 3.2):
        i = int(np.argmin(abs(d[:, 0] - tt)))
        eta = d[i, 1:] - h
        k = int(np.nanargmax(eta))
        idx = np.flatnonzero(eta > eta[k] / 2)
        print(f"t = {tt}: crest {eta[k]:.4f} m ({eta[k] / H - 1:+.1%}) at x = {xs[k]:.2f} m, half-height width "
              f"{xs[idx[-1]] - xs[idx[0]]:.2f} m, volume {np.nansum(np.clip(eta, 0, None)) * 0.05:.4f} m²")


if __name__ == "__main__":
    main()
