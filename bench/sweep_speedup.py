"""A sweep on two Dask workers (one thread each) against the same points one after the other on
one worker with both threads: what `sphflume sweep` gains on this machine over a loop of runs.

    python bench/sweep_speedup.py [--end-time 2] [--values 1.0,1.2,1.4,1.6] [--cores 2]

The points are the Hsiao & Lin short domain, thesis scheme, preview spacing, the Riemann
limiter β varied (the same time step, so the same work at each point). Each configuration runs in a fresh folder, alone (run it from a copy of the sources
if you edit them meanwhile: a sweep imports modules as it goes).
Prints a Markdown table and, as its last line, the rows as JSON.
"""
import argparse
import csv
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def sweep(out: Path, workers: int, threads: int, a) -> dict:
    cmd = [str(Path(sys.executable).parent / "sphflume"), "sweep", "hsiao_lin2010", "--domain", "short",
           "--scheme", "thesis", "--vary", f"scheme.beta={a.values}",
           "--end-time", str(a.end_time), "--workers", str(workers), "--threads", str(threads),
           "--out", str(out)]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    with open(out / "sweep.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    if any(r["status"] != "completed" for r in rows):
        raise SystemExit(f"{out}: a point did not complete: {[r['status'] for r in rows]}")
    point = [float(r["point_s"]) for r in rows]
    steps = sum(int(r["steps"]) for r in rows)
    return dict(workers=workers, threads=threads, points=len(rows), wall_s=wall,
                sum_point_s=sum(point), median_point_s=statistics.median(point), steps=steps)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--end-time", type=float, default=2.0)
    ap.add_argument("--values", default="1.0,1.2,1.4,1.6")
    ap.add_argument("--cores", type=int, default=2)
    a = ap.parse_args()
    root = Path(tempfile.mkdtemp(prefix="sphflume_speedup_"))
    try:
        # a first sweep fills Numba's disk cache, so that neither timed one pays the compile alone
        sweep(root / "warm", 1, a.cores, argparse.Namespace(values="1.0", end_time=0.01))
        serial = sweep(root / "serial", 1, a.cores, a)
        parallel = sweep(root / "parallel", a.cores, 1, a)
    finally:
        shutil.rmtree(root, ignore_errors=True)
    rows = [serial, parallel]
    print("| workers × threads | points | sweep wall [s] | points' own times, sum [s] | median point [s] | steps |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['workers']} × {r['threads']} | {r['points']} | {r['wall_s']:.0f} | "
              f"{r['sum_point_s']:.0f} | {r['median_point_s']:.0f} | {r['steps']} |")
    print(f"speed-up of {a.cores} workers over one after the other: "
          f"{serial['wall_s'] / parallel['wall_s']:.2f}×")
    print(json.dumps(rows))


if __name__ == "__main__":
    main()
