"""Command line: a thin layer over the Python API.

    sphflume cases                       list the built-in cases
    sphflume check FILE                  validate a case file, run nothing
    sphflume run CASE_OR_FILE [--out DIR] [--end-time T] [--threads N] [--set KEY=VALUE ...]
"""
from __future__ import annotations

import argparse
import ast
import sys

from .case import CaseError, builtin_cases, load_case


def _value(text: str):
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def _overrides(items) -> dict:
    out = {}
    for item in items or []:
        if "=" not in item:
            raise CaseError("--set", item, "expected KEY=VALUE, e.g. resolution.dx=0.01")
        k, v = item.split("=", 1)
        out[k.strip()] = _value(v.strip())
    return out


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="sphflume", description="A numerical wave flume on weakly-compressible SPH.")
    sub = p.add_subparsers(dest="command", required=True)
    sub.add_parser("cases", help="list the built-in cases")
    c = sub.add_parser("check", help="validate a case file (or built-in case) without running it")
    c.add_argument("case", help="built-in case name or path to a TOML case file")
    c.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a case key")
    r = sub.add_parser("run", help="run a case")
    r.add_argument("case", help="built-in case name or path to a TOML case file")
    r.add_argument("--out", help="output folder (default: the case's output.folder)")
    r.add_argument("--end-time", type=float, help="physical end time [s] (default: the case's time.end)")
    r.add_argument("--threads", type=int, help="CPU threads (default: all cores)")
    r.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a case key, e.g. --set resolution.dx=0.01 (repeatable)")
    r.add_argument("--no-vtk", action="store_true", help="do not write particle files")
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "cases":
            from rich.console import Console
            from rich.table import Table
            t = Table(title="built-in cases")
            t.add_column("name", style="bold")
            t.add_column("description")
            for name, desc in builtin_cases().items():
                t.add_row(name, desc)
            Console().print(t)
            return 0
        case = load_case(args.case, _overrides(args.set))
        if args.command == "check":
            from . import eos, kernels
            from .geometry import build_particles
            from .simulation import speed_of_sound
            c0 = speed_of_sound(case)
            built = build_particles(case, kernels.get(case.scheme.kernel).SUPPORT,
                                    eos.tait_b(case.fluid.rho0, c0, case.fluid.gamma))
            nf = int((built["kind"] == 0).sum())
            print(f"{case.source}: ok — {nf} fluid and {built['kind'].size - nf} boundary particles "
                  f"({built['layers']} layers), h = {case.resolution.h:.4g} m, c0 = {c0:.4g} m/s")
            return 0
        return _run(case, args)
    except CaseError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


def _run(case, args) -> int:
    from .simulation import Simulation
    from .watch import Unstable
    if args.threads is not None and args.threads < 1:
        print(f"error: --threads: must be ≥ 1, got {args.threads}", file=sys.stderr)
        return 2
    if args.end_time is not None and not args.end_time > 0:
        print(f"error: --end-time: must be > 0 s, got {args.end_time}", file=sys.stderr)
        return 2
    try:
        sim = Simulation(case, out_dir=args.out, end_time=args.end_time, threads=args.threads,
                         write_vtk=False if args.no_vtk else None)
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    p = sim.particles
    print(f"{case.name}: {p.n_fluid} fluid + {p.n_boundary} boundary particles, h = {sim.params.h:.4g} m, "
          f"c0 = {sim.c0:.4g} m/s, {case.scheme.integrator}, {sim.threads} thread(s), to t = {sim.end_time} s")
    try:
        res = sim.run()
    except Unstable as err:
        print(f"error: {err.diagnosis}\nwhat was written so far is in {sim.out_dir}", file=sys.stderr)
        return 3
    i = res.info
    print(f"{i['status']}: {i['steps']} steps to t = {i['t_end']:.4g} s in {i['wall_s']:.1f} s "
          f"({i['particle_steps_per_s']:.3g} particle-steps/s); results in {res.out_dir} "
          f"(particles.pvd for ParaView, run.json)")
    return 0 if i["status"] == "completed" else 1


if __name__ == "__main__":
    sys.exit(main())
