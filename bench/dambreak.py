"""Benchmark: DualSPHysics 5.4's CaseDambreakVal2D (built-in case ``dambreak_val2d``).

    python bench/dambreak.py --dp 0.005 --end-time 0.02 --threads 2

Prints, as its last line, one JSON object: particles, steps, force_evaluations, wall_s,
particle_steps_per_s (and the run's settings). Writes the surge-front position x_front(t)
every 0.01 s to front.csv (columns t, x_front) in --out. Compilation is excluded from wall_s.
"""
import argparse
import datetime
import json
import platform
import resource
import sys
from pathlib import Path

import numpy as np

import sphflume
from sphflume.engine.particles import FLUID


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dp", type=float, default=0.005, help="particle spacing [m]")
    ap.add_argument("--end-time", type=float, default=0.02, help="physical time [s]")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="bench/out/dambreak")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="case override")
    a = ap.parse_args()
    overrides = {"resolution.dx": a.dp}
    for item in a.set:
        k, v = item.split("=", 1)
        overrides[k] = json.loads(v) if v[:1] in "0123456789-[{tf" else v
    case = sphflume.load_case("dambreak_val2d", overrides)
    out = Path(a.out)
    sim = sphflume.Simulation(case, overwrite=True, out_dir=out, end_time=a.end_time, threads=a.threads,
                              write_vtk=False, progress=False)
    front = []

    def record_front(s):
        p = s.particles
        front.append((s.t, float(p.x[p.kind == FLUID].max())))

    sim.add_callback(record_front, 0.01)
    info = sim.run().info
    np.savetxt(out / "front.csv", np.array(front), delimiter=",", header="t,x_front", comments="",
               fmt="%.6f")
    print(json.dumps({
        "case": "CaseDambreakVal2D", "dp": a.dp, "end_time": a.end_time, "threads": info["machine"]["threads"],
        "particles": info["particles"]["total"], "fluid": info["particles"]["fluid"],
        "steps": info["steps"], "force_evaluations": info["force_evaluations"],
        "wall_s": round(info["wall_s"], 4), "compile_s": round(info["compile_s"], 2),
        "particle_steps_per_s": info["particle_steps_per_s"],
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "machine": platform.platform(), "python": sys.version.split()[0],
        "date": datetime.date.today().isoformat(),
    }))


if __name__ == "__main__":
    main()
