"""Hsiao & Lin: the water on and behind the seawall, run by run, against the lab's records.

    python validation/lee_of_seawall.py RUN [RUN …] [--png FIGURE]

For each run: the peak depth at WG28 / WG37 / WG40 in the report's window, split at the time the
overtopped water first reaches x = 15 m (the end of the flume before 2026-12-24) — before it, the
water the wave throws over the crest; after it, what comes back — and, from the run's frames,
the farthest the lee water climbs and when. The figure overlays the runs' records on the
measured ones (t from the crest at WG1, as the report's).
"""
from __future__ import annotations

import argparse

import numpy as np

from sphflume.engine.particles import FLUID
from sphflume.experiments import hsiao_lin2010 as hl
from sphflume.io.results import Run

SEAWALL = ("WG28", "WG37", "WG40")
OLD_END = 15.0  # [m] where the flume ended until 2026-12-24
BACK_TOE = 14.045  # [m] the seawall's landward foot


def lee_reach(run: Run):
    """(t [s], farthest x [m] of the fluid beyond the seawall's back toe) per frame."""
    out = []
    for k, (t, _) in enumerate(run.frames):
        f = run.frame(k)
        x = f["points"][:, 0][f["type"] == FLUID]
        lee = x[x > BACK_TOE]
        out.append((t, float(lee.max()) if lee.size else np.nan))
    return np.array(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--png")
    args = ap.parse_args()
    meas = hl.measured()
    lines = {}
    for path in args.runs:
        run = Run(path)
        case, h, base, bed, t1 = hl._aligned(run)
        g = run.series("gauges")
        reach = lee_reach(run) if run.frames else np.empty((0, 2))
        hit = reach[reach[:, 1] >= OLD_END - 0.05, 0] if reach.size else []
        t_hit = float(hit[0]) if len(hit) else np.inf
        far = int(np.nanargmax(reach[:, 1])) if reach.size and np.isfinite(reach[:, 1]).any() else None
        print(f"{path}: crest at WG1 t = {t1:.2f} s, record to {g.t[-1]:.2f} s; lee water reaches "
              + (f"x = {OLD_END - 0.05:g} m at t = {t_hit:.2f} s" if np.isfinite(t_hit) else f"never x = {OLD_END - 0.05:g} m")
              + (f"; farthest x = {reach[far, 1]:.3f} m at t = {reach[far, 0]:.2f} s" if far is not None else ""))
        for n in SEAWALL:
            a = meas[n]
            st = g.t - t1
            d = g[n] - base[n]
            w = (st >= a[0, 0] - 0.5) & (st <= a[-1, 0] + 0.5)
            mp = float(a[:, 1].max())
            before = w & (g.t < t_hit)
            after = w & (g.t >= t_hit)
            pk = lambda m: float(np.nanmax(d[m])) if m.any() else np.nan  # noqa: E731
            print(f"  {n}: measured {mp:.4f} m; run {pk(w):.4f} ({100 * (pk(w) / mp - 1):+.1f} %), before the "
                  f"lee water reaches {OLD_END - 0.05:g} m {pk(before):.4f} ({100 * (pk(before) / mp - 1):+.1f} %), "
                  f"after {pk(after):.4f}")
        lines[path] = (g, base, t1)
    if args.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(len(SEAWALL), 1, figsize=(9, 8), sharex=True)
        for ax, n in zip(axes, SEAWALL):
            a = meas[n]
            ax.plot(a[:, 0], a[:, 1], "k.-", label="measured")
            for path, (g, base, t1) in lines.items():
                ax.plot(g.t - t1, g[n] - base[n], lw=0.8, label=path)
            ax.set_ylabel(f"{n} depth [m]")
            ax.grid(True)
        axes[0].legend(fontsize=7)
        axes[-1].set_xlabel("t − t(crest at WG1) [s]")
        axes[-1].set_xlim(1.5, 10.5)
        fig.tight_layout()
        fig.savefig(args.png, dpi=90)


if __name__ == "__main__":
    main()
