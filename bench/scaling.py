"""Time per step and memory per particle from 10k to 1M particles (CaseDambreakVal2D geometry,
dp chosen for each size). Each size runs in its own process so that its peak memory is its own.

    python bench/scaling.py --threads 2 [--sizes 1e4 3e4 1e5 3e5 1e6] [--steps 10]

Prints a Markdown table and, as its last line, the rows as JSON.
"""
import argparse
import json
import subprocess
import sys

CHILD = r"""
import json, resource, sys, time
import numba
import numpy as np
import sphflume
dp, threads, steps = float(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
case = sphflume.load_case("dambreak_val2d", {"resolution.dx": dp})
sim = sphflume.Simulation(case, overwrite=True, out_dir="/tmp/sphflume_scaling", threads=threads, write_vtk=False, progress=False)
# Simulation applies its thread count inside run() only; these model calls need it set here
numba.set_num_threads(threads)
for _ in range(3):  # compile and warm up
    sim.model.advance(0.0)
ts = []
for _ in range(steps):
    t0 = time.perf_counter(); sim.model.advance(0.0); ts.append(time.perf_counter() - t0)
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps(dict(dp=dp, particles=sim.particles.n, ms_per_step=1e3 * float(np.median(ts)),
                      peak_rss_mb=rss / 1024, rss_after_import_mb=rss0 / 1024)))
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--sizes", type=float, nargs="+", default=[1e4, 3e4, 1e5, 3e5, 1e6])
    a = ap.parse_args()
    rows = []
    for n in a.sizes:
        dp = 0.005 * (80_000 / n) ** 0.5  # fluid particles ≈ 80,000 (0.005/dp)²
        out = subprocess.run([sys.executable, "-c", CHILD, f"{dp:.6g}", str(a.threads), str(a.steps)],
                             capture_output=True, text=True, check=True).stdout.splitlines()[-1]
        r = json.loads(out)
        r["ns_per_particle_step"] = 1e6 * r["ms_per_step"] / r["particles"]
        r["bytes_per_particle"] = (r["peak_rss_mb"] - r["rss_after_import_mb"]) * 2**20 / r["particles"]
        rows.append(r)
        print(f"| {r['particles']:>9,} | {r['dp']:.5f} | {r['ms_per_step']:9.2f} | {r['ns_per_particle_step']:6.1f} "
              f"| {r['peak_rss_mb']:7.0f} | {r['bytes_per_particle']:6.0f} |", flush=True)
    print(json.dumps(rows))


if __name__ == "__main__":
    print("| particles | dp [m] | ms/step | ns/(particle·step) | peak RSS [MB] | bytes/particle above import |")
    print("|---:|---:|---:|---:|---:|---:|")
    main()
