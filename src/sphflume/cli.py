"""Command line: a thin layer over the Python API.

    sphflume cases                       list the built-in cases
    sphflume options                     every solver option, its equation, reference and SPHysics input
    sphflume check FILE                  validate a case file, run nothing
    sphflume run CASE_OR_FILE [--out DIR] [--end-time T] [--threads N] [--set KEY=VALUE ...]
                 [--resolution NAME] [--scheme NAME] [--domain NAME] [--overwrite] [--force]
    sphflume resume RUN_DIR [--end-time T] [--threads N] [--set scheme.cfl=Z]   continue a stopped run from its checkpoint
    sphflume validate CASE [--resolution preview|thesis|fine] [...]   run, then write the report
    sphflume report CASE RUN_DIR                                      rebuild a report from a run
    sphflume compare RUN_DIR RUN_DIR ... [--out DIR]                  runs of one lab case side by side
    sphflume sweep CASE_OR_SWEEP_FILE --vary KEY=V1,V2,… [--vary …] [--zip | --one-at-a-time] [--end-time T]
                 [--resolution R] [--scheme S] [--domain D] [--set KEY=VALUE …] [--out DIR]
                 [--workers N] [--threads N] [--scheduler ADDRESS] [--vtk] [--parquet]
                 [--quantity TEXT …] [--list]   a parameter study on Dask (local cores or a cluster)
    sphflume sphysics FOLDER [--case CASE] [--extract INPUT] [--out DIR] [--nb N]   a SPHysics 2D run
                 read back: frames, the case's measurements, the thesis' appendix-A extraction
    sphflume remeasure RUN_DIR [--case CASE] [--out DIR] [--every K]   a finished run's frames measured
                 again (a gauge, probe or force added after the run), at the frames' interval
"""
from __future__ import annotations

import argparse
import math
import signal
import sys

from sphflume.setup.case import CaseError, builtin_cases, load_case
from sphflume.setup.case.variants import parse_value

#: Exit codes: 0 completed, 1 stopped early (unstable is 3), 2 refused input, 128 + signal
#: number when stopped by a signal (130 SIGINT, 143 SIGTERM), as a shell reports it.
EXIT_UNSTABLE = 3


def parse_overrides(items) -> dict:
    """{key: value} from ``KEY=VALUE`` strings (values as Python literals, else text)."""
    out = {}
    for item in items or []:
        if "=" not in item:
            raise CaseError("--set", item, "expected KEY=VALUE, e.g. resolution.dx=0.01")
        k, v = item.split("=", 1)
        out[k.strip()] = parse_value(v.strip())
    return out


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="sphflume", description="A numerical wave flume on weakly-compressible SPH.")
    sub = p.add_subparsers(dest="command", required=True)
    sub.add_parser("cases", help="list the built-in cases")
    sub.add_parser("options", help="list every solver option with its equation, reference and SPHysics input")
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
    rs = sub.add_parser("resume", help="continue a stopped run from its checkpoint (or extend a finished one)")
    rs.add_argument("run_dir", help="the run's output folder")
    rs.add_argument("--end-time", type=float, help="physical end time [s] (default: the run's)")
    rs.add_argument("--threads", type=int, help="CPU threads (default: the run's, for a bit-identical result)")
    rs.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="change, from the checkpoint on, a key the state does not depend on: scheme.cfl (the CFL number)")
    v = sub.add_parser("validate", help="run a laboratory case and write its validation report")
    v.add_argument("case", help="hsiao_lin2010, ramsden1993 or esteban2008")
    v.add_argument("--out", help="output folder (default: the case's output.folder + the variants)")
    v.add_argument("--end-time", type=float, help="physical end time [s] (default: the case's)")
    v.add_argument("--threads", type=int, help="CPU threads (default: all cores)")
    v.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a case key")
    for q in (r, v):
        q.add_argument("--overwrite", action="store_true", help="clear the output folder if it holds another run")
    for q in (r, v, c):
        q.add_argument("--force", action="store_true",
                       help="run even if the particles are estimated not to fit in this machine's memory")
        q.add_argument("--resolution", help="the case's resolution variant (default: its first, preview)")
        q.add_argument("--scheme", help="the case's scheme variant (default: modern; each case file's [schemes.*] tables: thesis, wall_law, ...)")
        q.add_argument("--domain", help="the case's domain variant (hsiao_lin2010: full or short)")
    rp = sub.add_parser("report", help="rebuild the validation report of a finished run")
    rp.add_argument("case", help="hsiao_lin2010, ramsden1993 or esteban2008")
    rp.add_argument("run_dir", help="the run's output folder")
    cp = sub.add_parser("compare", help="runs of one laboratory case side by side (a convergence table, "
                        "records overlaid)")
    cp.add_argument("runs", nargs="+", help="the runs' output folders")
    cp.add_argument("--out", help="where to write compare.md/.html (default: sphflume_out/compare_CASE)")
    sw = sub.add_parser("sweep", help="a parameter study: the case run at every point of a grid of settings, on "
                        "Dask (this machine's cores, or a cluster), with the study's table and report")
    sw.add_argument("case", help="built-in case name, a TOML case file, or a sweep file (TOML with a [vary] table)")
    sw.add_argument("--vary", action="append", metavar="KEY=V1,V2,…",
                    help="a case key and its values (repeatable: a full grid), e.g. resolution.coef_dx=1.5,2.0; "
                    "resolution=preview,medium varies the resolution variant")
    sw.add_argument("--zip", action="store_true", help="pair the --vary lists instead of a full grid")
    sw.add_argument("--one-at-a-time", action="store_true", help="the base point (each key's first value) and "
                    "each key varied alone from it, as the thesis' sensitivity study (instead of a full grid)")
    sw.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a case key for every point")
    sw.add_argument("--resolution", help="the case's resolution variant for every point")
    sw.add_argument("--scheme", help="the case's scheme variant for every point")
    sw.add_argument("--domain", help="the case's domain variant for every point")
    sw.add_argument("--end-time", type=float, help="every point's end time [s] (default: the case's)")
    sw.add_argument("--out", help="the sweep's folder (default: sphflume_out/sweep_CASE)")
    sw.add_argument("--workers", type=int, help="local Dask worker processes (default: cores / threads)")
    sw.add_argument("--threads", type=int, help="CPU threads per run (default 1)")
    sw.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler, e.g. tcp://10.0.0.5:8786 "
                    "(start its workers with --nthreads 1)")
    sw.add_argument("--vtk", action="store_true", help="particle frames too (default: the records only)")
    sw.add_argument("--parquet", action="store_true", help="also write sweep.parquet (needs pyarrow)")
    sw.add_argument("--list", action="store_true", help="list the points (particles, estimated steps), run nothing")
    sw.add_argument("--quantity", action="append", metavar="TEXT",
                    help="tabulate only the report rows whose name holds TEXT (repeatable)")
    rm = sub.add_parser("remeasure", help="measure a finished run's particle frames again, by its own case "
                        "or another (a gauge, probe, force or overtopping line added after the run)")
    rm.add_argument("run_dir", help="the run folder (with particles.pvd)")
    rm.add_argument("--case", help="a case (built-in or TOML) with the run's particles, whose measurements to "
                    "take (default: the run's own case)")
    rm.add_argument("--out", help="output folder (default: RUN_DIR/remeasured)")
    rm.add_argument("--every", type=int, default=1, help="every K-th frame (default 1)")
    rm.add_argument("--overwrite", action="store_true", help="clear the output folder if it holds another run")
    rm.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a key of --case")
    rm.add_argument("--resolution", help="--case's resolution variant")
    rm.add_argument("--scheme", help="--case's scheme variant")
    rm.add_argument("--domain", help="--case's domain variant")
    sp = sub.add_parser("sphysics", help="read a SPHysics 2D run (PART files, DT) back: sphflume frames, "
                        "a case's measurements, the thesis' appendix-A extraction")
    sp.add_argument("folder", help="the SPHysics run folder (PART_0001…, DT, matlabin)")
    sp.add_argument("--case", help="a case (built-in or TOML) whose measurements to run on the frames; it must "
                    "give the run's h, c0, ρ0 and γ")
    sp.add_argument("--extract", help="an appendix-A extraction input file (A.1, or A.2 with the slope's angle "
                    "and origin)")
    sp.add_argument("--out", help="output folder (default: FOLDER/sphflume)")
    sp.add_argument("--nb", type=int, help="boundary particles at the top of each PART file (default: matlabin's)")
    sp.add_argument("--nbf", type=int, help="of which fixed (default: matlabin's, else all)")
    sp.add_argument("--overwrite", action="store_true", help="clear the output folder if it holds another run")
    sp.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a key of the case")
    sp.add_argument("--resolution", help="the case's resolution variant")
    sp.add_argument("--scheme", help="the case's scheme variant")
    sp.add_argument("--domain", help="the case's domain variant")
    return p


def _variants(args) -> dict:
    out = {}
    for group, name in (("resolutions", "resolution"), ("schemes", "scheme"), ("domains", "domain")):
        val = getattr(args, name, None)
        if val is not None:
            out[group] = val
    return out


def _terminate(signum, frame):
    from sphflume.simulation import Interrupted
    raise Interrupted(signum)


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    from sphflume.io.checkpoint import CheckpointError
    from sphflume.io.folder import RunFolderError
    from sphflume.io.results import RunFileError
    from sphflume.simulation import Interrupted, quiet_llvmlite_finalizers
    # SIGTERM stops the program as Ctrl-C does (a run installs its own handlers while it runs)
    old = signal.signal(signal.SIGTERM, _terminate)
    try:
        return _main(args)
    except CaseError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except (RunFolderError, CheckpointError, RunFileError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except (Interrupted, KeyboardInterrupt) as err:
        quiet_llvmlite_finalizers()  # the signal may have cut a compiler object in half
        signum = err.signum if isinstance(err, Interrupted) else signal.SIGINT
        what = " before the run started: nothing was written" if args.command in ("run", "validate", "resume") else ""
        print(f"stopped by {signal.Signals(signum).name}{what}", file=sys.stderr)
        return 128 + signum
    finally:
        signal.signal(signal.SIGTERM, old)


def _main(args) -> int:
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
    if args.command == "options":
        from rich.console import Console
        from rich.table import Table
        from sphflume.setup.case.options import OPTIONS
        t = Table(title="solver options (\\[scheme] keys of a case file; docs/options.md)")
        for col in ("key", "value", "what it does", "reference", "SPHysics 2D"):
            t.add_column(col)
        for o in OPTIONS:
            t.add_row(o.key, o.value, o.what, o.reference, o.sphysics)
        Console().print(t)
        return 0
    if args.command == "report":
        return _report(args.case, args.run_dir)
    if args.command == "compare":
        return _compare(args.runs, args.out)
    if args.command == "resume":
        return _resume(args)
    if args.command == "sphysics":
        return _sphysics(args)
    if args.command == "remeasure":
        return _remeasure(args)
    if args.command == "sweep":
        return _sweep(args)
    case = load_case(args.case, parse_overrides(args.set), _variants(args))
    if args.command == "validate":
        from sphflume import experiments
        if experiments.get(case.name) is None:
            print(f"error: {args.case}: not a laboratory case (validate: {', '.join(experiments.EXPERIMENTS)})",
                  file=sys.stderr)
            return 2
        if args.out is None:
            tag = "_".join(case.variants.values())
            args.out = f"{case.output.folder}_{tag}" if tag else case.output.folder
        args.no_vtk = False
        rc = _run(case, args)
        if rc not in (0, 1):
            return rc
        return _report(case.name, args.out)
    if args.command == "check":
        from sphflume.simulation import check
        c = check(case, force=args.force)
        print(f"{case.source}: ok — {c['fluid']} fluid and {c['boundary']} boundary particles "
              f"({c['layers']} layers), h = {c['h']:.4g} m, c0 = {c['c0']:.4g} m/s")
        return 0
    return _run(case, args)


def _run(case, args) -> int:
    from sphflume.simulation import Simulation
    if args.threads is not None and args.threads < 1:
        print(f"error: --threads: must be ≥ 1, got {args.threads}", file=sys.stderr)
        return 2
    if args.end_time is not None and not (math.isfinite(args.end_time) and args.end_time > 0):
        print(f"error: --end-time: must be a finite number of seconds > 0, got {args.end_time}", file=sys.stderr)
        return 2
    if args.out is not None and args.out.strip() == "":
        print("error: --out: an empty path is not a folder", file=sys.stderr)
        return 2
    try:
        sim = Simulation(case, out_dir=args.out, end_time=args.end_time, threads=args.threads,
                         write_vtk=False if args.no_vtk else None, overwrite=args.overwrite, force=args.force)
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return _go(sim)


def _sphysics(args) -> int:
    from pathlib import Path
    from sphflume.io.sphysics import SPHysicsError
    from sphflume.replay import sphysics
    case = load_case(args.case, parse_overrides(args.set), _variants(args)) if args.case else None
    out = args.out or str(Path(args.folder) / "sphflume")
    return _frames_command(args.folder, out, (SPHysicsError, ValueError), ["frames"], lambda: sphysics(
        args.folder, out, case=case, extract=args.extract, nb=args.nb, nbf=args.nbf, overwrite=args.overwrite))


def _remeasure(args) -> int:
    from pathlib import Path
    from sphflume.io.results import RunFileError
    from sphflume.replay import remeasure
    if args.every < 1:
        print(f"error: --every: must be a whole number ≥ 1, got {args.every}", file=sys.stderr)
        return 2
    if args.case is None and (args.set or _variants(args)):
        print("error: --set, --resolution, --scheme and --domain apply to --case", file=sys.stderr)
        return 2
    case = load_case(args.case, parse_overrides(args.set), _variants(args)) if args.case else None
    out = args.out or str(Path(args.run_dir) / "remeasured")
    return _frames_command(args.run_dir, out, (RunFileError, ValueError), [], lambda: remeasure(
        args.run_dir, out, case=case, every=args.every, overwrite=args.overwrite))


def _frames_command(source, out, errors, written, call) -> int:
    """Run ``call`` (frames measured into ``out``): one line on what it wrote, or the error
    (``errors``) in one line with exit code 2."""
    try:
        run = call()
    except errors as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"{source}: {run.info['frames']} frames to t = {run.info['t_end']:.4g} s → {out} "
          f"({', '.join(written + run.info['measurements'])})")
    return 0


def _sweep(args) -> int:
    import tomllib
    from pathlib import Path

    from sphflume.study.plan import Plan, parse_vary, read_sweep_file
    from sphflume.study.sweep import sweep
    if args.end_time is not None and not (math.isfinite(args.end_time) and args.end_time > 0):
        print(f"error: --end-time: must be a finite number of seconds > 0, got {args.end_time}", file=sys.stderr)
        return 2
    path = Path(args.case)
    is_file = path.suffix == ".toml" and path.is_file()
    try:
        sweep_file = is_file and "vary" in tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError, OSError):
        sweep_file = False  # load_case says what is wrong with it
    if sweep_file:
        plan = read_sweep_file(path)
        for flag in ("vary", "set", "resolution", "scheme", "domain", "quantity"):
            if getattr(args, flag):
                raise CaseError(str(path), flag, f"--{flag} and a sweep file: put it in the file instead")
        plan.zip = plan.zip or args.zip
        plan.one_at_a_time = plan.one_at_a_time or args.one_at_a_time
        if args.end_time is not None:
            plan.end_time = args.end_time
    else:
        if not args.vary:
            raise CaseError(args.case, "--vary", "give at least one --vary KEY=V1,V2,… (or a sweep file)")
        plan = Plan(args.case, parse_vary(args.vary), args.zip, parse_overrides(args.set), _variants(args),
                    args.end_time, list(args.quantity or []), one_at_a_time=args.one_at_a_time)
        plan.check_keys()
    if args.list:
        from rich.console import Console
        from rich.table import Table

        from sphflume.study.sweep import listing
        rows = listing(plan)
        t = Table(title=f"{len(rows)} sweep points (nothing run)")
        for col in ("point", "fluid", "boundary", "h [m]", "c0 [m/s]", "end [s]", "steps ≈", "particle-steps ≈"):
            t.add_column(col)
        for r in rows:
            t.add_row(r["name"], f"{r['fluid']:,}", f"{r['boundary']:,}", f"{r['h']:.4g}", f"{r['c0']:.4g}",
                      f"{r['end_time']:g}", f"{r['steps']:,}", f"{r['steps'] * (r['fluid'] + r['boundary']):.3g}")
        Console(width=200).print(t)
        return 0
    try:
        table = sweep(args.case, plan=plan, out=args.out, scheduler=args.scheduler, workers=args.workers,
                      threads=args.threads, write_vtk=args.vtk, parquet=args.parquet)
    except ImportError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    bad = [ln for ln in table.lines if ln.get("status") != "completed"]
    print(f"sweep: {len(table.lines) - len(bad)} of {len(table.lines)} points completed in {table.wall_s:.0f} s; "
          f"report {table.folder / 'sweep.html'} (sweep.md, sweep.csv)")
    return 0 if not bad else 1


def _resume(args) -> int:
    from sphflume.simulation import Simulation
    if args.end_time is not None and not (math.isfinite(args.end_time) and args.end_time > 0):
        print(f"error: --end-time: must be a finite number of seconds > 0, got {args.end_time}", file=sys.stderr)
        return 2
    try:
        sim = Simulation.resume(args.run_dir, end_time=args.end_time, threads=args.threads,
                                changes=parse_overrides(args.set))
    except ValueError as err:
        print(f"error: {args.run_dir}: {err}", file=sys.stderr)
        return 2
    rc = _go(sim)
    from sphflume import experiments
    if rc == 0 and experiments.get(sim.case.name) is not None:
        return _report(sim.case.name, args.run_dir)  # a lab case ends with its report, as `validate` does
    return rc


def _go(sim) -> int:
    """Run a prepared simulation and say how it ended (the exit code says it to a script)."""
    from sphflume.engine.watch import Unstable
    case, p = sim.case, sim.particles
    again = f"resumed at t = {sim.resumed_from:.6g} s, " if sim.resumed_from is not None else ""
    again += "".join(f"{k} {a} → {b}, " for k, (a, b) in sim.changed.items())
    print(f"{case.name}: {again}{p.n_fluid} fluid + {p.n_boundary} boundary particles, h = {sim.params.h:.4g} m, "
          f"c0 = {sim.model.c0:.4g} m/s, {case.scheme.integrator}, {sim.threads} thread(s), to t = {sim.end_time} s")
    try:
        res = sim.run()
    except Unstable as err:
        print(f"error: {err.diagnosis}\nwhat was written so far is in {sim.out_dir}", file=sys.stderr)
        return EXIT_UNSTABLE
    i = res.info
    if i["status"] == "interrupted":
        sig = i["details"].get("signal", "SIGINT")
        where = f"; `sphflume resume {res.out_dir}` continues it" if (res.out_dir / "checkpoint.npz").is_file() else ""
        print(f"interrupted: {i['diagnosis']}; run.json and every file written so far are in {res.out_dir}{where}",
              file=sys.stderr)
        return 128 + int(getattr(signal, sig))
    rate = i["particle_steps_per_s"]
    print(f"{i['status']}: {i['steps']} steps to t = {i['t_end']:.4g} s in {i['wall_s']:.1f} s "
          f"({rate:.3g} particle-steps/s); results in {res.out_dir} "
          f"(particles.pvd for ParaView, run.json)" if rate else f"{i['status']}: no step taken")
    return 0 if i["status"] == "completed" else 1


def _report(case_name: str, run_dir) -> int:
    from pathlib import Path

    from sphflume import experiments
    from sphflume.io import report
    from sphflume.io.results import Run
    exp = experiments.get(case_name)
    if exp is None:
        print(f"error: {case_name}: not a laboratory case (report: {', '.join(experiments.EXPERIMENTS)})",
              file=sys.stderr)
        return 2
    run_dir = Path(run_dir)
    run = Run(run_dir)  # RunFileError (one line) for a missing or damaged run.json
    ran = run.info["case"].get("name")
    if ran != exp.CASE:
        print(f"error: {run_dir / 'run.json'}: a run of case '{ran}', not of {case_name}", file=sys.stderr)
        return 2
    run.require(exp.NEEDS)
    folder = run_dir / "report"
    folder.mkdir(exist_ok=True)
    intro, rows, figs, notes = exp.compare(run, folder)
    status = run.info["status"]
    if status != "completed":
        why = run.info.get("diagnosis") or status
        intro = [f"**This run did not complete: {status} ({why}), at t = {run.info.get('t_end', 0):.4g} s of "
                 f"{run.info.get('end_time', run.info['case']['time']['end']):.4g} s. Quantities after that "
                 "time are missing or wrong.**"] + list(intro)
        print(f"warning: {run_dir}: the run is {status} ({why})", file=sys.stderr)
    md, page = report.write(folder, exp.TITLE, intro, rows, figs, notes)
    from rich.console import Console
    from rich.table import Table
    t = Table(title=exp.TITLE)
    for col in ("quantity", "measured", "thesis SPHysics", "sphflume", "error", "target"):
        t.add_column(col)
    for r in rows:
        t.add_row(r.quantity + (f" [{r.unit}]" if r.unit else ""), report._fmt(r.measured), report._fmt(r.thesis),
                  report._fmt(r.sphflume), report._err(r), r.target)
    Console(width=160).print(t)
    print(f"report: {page} (and {md.name}, figures beside it)")
    return 0


def _compare(folders, out) -> int:
    import json
    from pathlib import Path

    from sphflume.experiments.convergence import compare_runs
    from sphflume.io import report
    for f in folders:
        if not (Path(f) / "run.json").is_file():
            print(f"error: {f}: no run.json (not a finished run's folder)", file=sys.stderr)
            return 2
    if out is None:
        out = f"sphflume_out/compare_{json.loads((Path(folders[0]) / 'run.json').read_text())['case']['name']}"
    try:
        md, page, table, labels = compare_runs(folders, Path(out))
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    from rich.console import Console
    from rich.table import Table
    t = Table(title="runs compared")
    for col in ("quantity", "measured", "thesis SPHysics", *[f"run {j + 1}" for j in range(len(labels))], "target"):
        t.add_column(col)
    for r in table:
        t.add_row(r.quantity + (f" [{r.unit}]" if r.unit else ""), report._fmt(r.measured), report._fmt(r.thesis),
                  *[report._cell(x) for x in r.runs], r.target)
    Console(width=200).print(t)
    for j, lab in enumerate(labels):
        print(f"run {j + 1}: {lab}")
    print(f"comparison: {page} (and {md.name}, figures beside it)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
