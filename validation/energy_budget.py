"""A run's energy budget between two instants, term by term, from its ``energy.csv``
(``energy_interval`` set in the case; ``measure.energy`` writes it).

    python validation/energy_budget.py RUN [RUN ...] [--from T0] [--to T1]

For each run: the change of the fluid's kinetic, potential, internal and total energy [J/m]
from the sample nearest T0 to the sample nearest T1 (the run's last by default), the work of
each term of the equations over the same interval (the difference of its ``w_*`` column) and
what the terms leave unaccounted (time integration, shifting, filters, floors). T0 defaults to
0; for a board-driven wave take it after the board stops (Hsiao & Lin's Grimshaw stroke ends at
2.35 s: ``--from 2.4``), or the board's work is read as the walls'.
"""
import argparse
import sys
from pathlib import Path

import numpy as np

from sphflume.io.results import Run, RunFileError
from sphflume.measure.energy import TERMS

ENERGIES = ("kinetic", "potential", "internal", "total")
#: the columns whose change the budget reports, in the table's order
COLUMNS = ENERGIES + tuple(f"w_{k}" for k in TERMS) + ("unaccounted",)


def budget(run: str, t0: float, t1: float | None) -> dict:
    """{name: change [J/m]} over the samples nearest t0 and t1 [s], with ``t0``/``t1`` the
    sampled instants; energies as ENERGIES, works as ``w_{term}``, and ``unaccounted``."""
    s = Run(run).series("energy")
    if s is None:
        raise RunFileError(Path(run) / "energy.csv", "missing: the run was made without energy_interval")
    t = s.t
    i0 = int(np.argmin(np.abs(t - t0)))
    i1 = len(t) - 1 if t1 is None else int(np.argmin(np.abs(t - t1)))
    out = {"t0": float(t[i0]), "t1": float(t[i1])}
    for k in COLUMNS:
        out[k] = float(s[k][i1] - s[k][i0])
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--from", dest="t0", type=float, default=0.0, help="start [s]")
    ap.add_argument("--to", dest="t1", type=float, help="end [s] (the last sample)")
    a = ap.parse_args()
    rows = []
    for run in a.runs:
        try:
            rows.append((run, budget(run, a.t0, a.t1)))
        except RunFileError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
    print("| run | from–to [s] | " + " | ".join(f"Δ{k}" if k in ENERGIES else k for k in COLUMNS) + " |")
    print("|---|---|" + "---:|" * len(COLUMNS))
    for run, b in rows:
        print(f"| {run} | {b['t0']:.2f}–{b['t1']:.2f} | " + " | ".join(f"{b[k]:+.3f}" for k in COLUMNS) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
