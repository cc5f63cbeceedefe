"""What checkpointing costs: the benchmark case (DualSPHysics' CaseDambreakVal2D, 86k
particles at dp = 5 mm) run with the default checkpoint interval and with a short one, several
times, alternating. Each run times its own checkpoint writes (run.json: checkpoints), so the
fraction of wall time they take is measured inside the same run, free of the machine's noise
between runs; the whole runs' wall times are printed too.

    python bench/checkpoint_cost.py --end-time 0.1 --repeats 3 --short 5
"""
import argparse
import json
import statistics

import sphflume


def one(interval: float, end: float, threads: int) -> dict:
    case = sphflume.load_case("dambreak_val2d", {"output.checkpoint_interval": interval})
    sim = sphflume.Simulation(case, overwrite=True, out_dir="/tmp/sphflume_ckpt_cost", end_time=end,
                              threads=threads, write_vtk=False, progress=False)
    i = sim.run().info
    c = i["checkpoints"]
    return {"interval_s": interval, "wall_s": i["wall_s"], "written": c["written"], "checkpoint_s": c["this_sitting_s"],
            "per_checkpoint_s": c["this_sitting_s"] / max(c["written"], 1),
            "fraction": c["this_sitting_s"] / i["wall_s"], "particles": i["particles"]["total"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--end-time", type=float, default=0.1)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--short", type=float, default=5.0, help="the short interval [s of wall time]")
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    rows = {300.0: [], a.short: []}
    for _ in range(a.repeats):
        for interval in rows:
            r = one(interval, a.end_time, a.threads)
            rows[interval].append(r)
            print(json.dumps(r))
    for interval, rs in rows.items():
        print(f"interval {interval:g} s: median wall {statistics.median(r['wall_s'] for r in rs):.2f} s, "
              f"checkpoints {statistics.median(r['written'] for r in rs):g}, median per checkpoint "
              f"{statistics.median(r['per_checkpoint_s'] for r in rs) * 1e3:.1f} ms, median fraction of the wall time "
              f"{statistics.median(r['fraction'] for r in rs) * 100:.3f} %")


if __name__ == "__main__":
    main()
