"""Where a Hsiao & Lin run's solitary wave loses its height: the crest's envelope along the
flume, read from a finished run's particle frames (``replay.remeasure``) by gauges every
``--step`` metres from the board to the seawall's toe.

    python validation/hl_crest_envelope.py RUN [--step 0.25] [--every 1]

Prints the crest height (each gauge's highest η above its own level at rest) against the
board's target H and the measured crests at WG1/WG3/WG10; the gauges and envelope.csv go to the
folder <RUN>_envelope beside the run.
The frames' interval (0.05 s in the built-in cases) samples a passing crest six times or more:
its peak is read within 1 % (sech² over half an interval, κcΔt/2 ≈ 0.1).
"""
import argparse
from pathlib import Path

import numpy as np

from sphflume.experiments import hsiao_lin2010 as hl
from sphflume.experiments.common import case_of, rest_levels, still_water_level
from sphflume.io.results import Run, peak
from sphflume.replay import remeasure
from sphflume.setup.case import case_from_dict


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--step", type=float, default=0.25, help="gauge spacing [m]")
    ap.add_argument("--every", type=int, default=1, help="every K-th frame")
    a = ap.parse_args()
    run = Run(a.run)
    case = case_of(run)
    board = case.wavemakers[0]
    toe = case.solids[0].toe[0]
    xs = np.round(np.arange(board.x + 0.5, toe - 0.05, a.step), 4)
    raw = case.model_dump(mode="json")
    raw.pop("source", None)
    # gauges only: the envelope needs nothing else of the case's measurements
    raw.update(gauges=[dict(name=f"E{x:g}", x=float(x)) for x in xs], face_probes=[], pressure_probes=[],
               forces=[], velocity_profiles=[], overtopping=[], runup=[])
    # the gauges read the fluid alone: an mDBC run's frames are measured as DBC (a frame has no
    # ghost nodes for mDBC's rows, and none is needed here; nor the wall law, which is mDBC's)
    raw["scheme"] = dict(raw["scheme"], boundary="dbc", wall_friction="none", wall_roughness=0.0)
    out = Path(a.run).parent / f"{Path(a.run).name}_envelope"
    g = remeasure(a.run, out, case=case_from_dict(raw, "crest envelope"), every=a.every,
                  overwrite=True).series("gauges")
    t = g.t
    h = still_water_level(case)
    rest = rest_levels(g, g.names, h)  # each gauge's level at rest, as the lab report takes it
    crest = np.array([peak(t, g[n] - rest[n])[1] for n in g.names])
    H = board.wave_height
    rows = np.column_stack([xs, xs - board.x, crest, crest / H - 1])
    np.savetxt(out / "envelope.csv", rows, delimiter=",", header="x,distance_from_board,crest,crest_vs_H",
               comments="", fmt="%.6f")
    meas = {n: peak(r[:, 0], r[:, 1])[1] for n, r in hl.measured().items() if n in ("WG1", "WG3", "WG10")}
    wg = {q.name: q.x for q in case.gauges}
    print(f"{run.folder.name}: {len(t)} frames; board at x = {board.x} m, H = {H} m in h = {h} m "
          f"({board.theory}); gauges every {a.step} m")
    print("| x [m] | from the board [m] (depths) | crest [m] | vs H |")
    print("|---:|---:|---:|---:|")
    for x, dist, c, e in rows[:: max(1, int(round(1.0 / a.step)))]:
        print(f"| {x:.2f} | {dist:.2f} ({dist / h:.0f}) | {c:.4f} | {100 * e:+.1f} % |")
    for n, m in meas.items():
        k = int(np.argmin(np.abs(xs - wg[n])))
        print(f"{n} (x = {wg[n]}): envelope {crest[k]:.4f} at x = {xs[k]:.2f}; measured {m:.4f}")
    # the loss split: to the first metre past the board, then per metre of travel to WG1
    near = crest[np.argmin(np.abs(xs - (board.x + 1.0)))]
    k1 = int(np.argmin(np.abs(xs - wg["WG1"])))
    slope = np.polyfit(xs[(xs >= board.x + 1.0) & (xs <= wg["WG1"])],
                       crest[(xs >= board.x + 1.0) & (xs <= wg["WG1"])], 1)[0]
    print(f"1 m from the board: {near:.4f} ({100 * (near / H - 1):+.1f} % of H); from there to WG1 "
          f"{1000 * slope:+.2f} mm per metre ({100 * (crest[k1] / near - 1):+.1f} % over "
          f"{wg['WG1'] - board.x - 1.0:.1f} m)")


if __name__ == "__main__":
    main()
