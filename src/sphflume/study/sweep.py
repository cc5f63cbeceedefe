"""A sensitivity study in one call: every point of a plan run on Dask, each an ordinary run in
its own folder, then the study's table and report.

    table = sphflume.sweep("hsiao_lin2010", vary={"resolution.coef_h": [0.92, 1.0, 1.3]},
                           variants={"domains": "short"})

A point whose folder holds a completed run is not run again (its line is read from its
folder), so a stopped sweep picks up where it left; a point that went unstable is recorded as
such and not rerun; a point whose worker died is run again by Dask (resumed from its last
checkpoint where it has one).
"""
from __future__ import annotations

import json
import secrets
import sys
import time
from pathlib import Path

from sphflume.setup.case import CaseError
from sphflume.study.cluster import open_engine
from sphflume.study.plan import Plan, Point
from sphflume.study.point import TOKEN, run_point, state, summary, unpack, zip_folder
from sphflume.study.table import Table, write_report

#: How often the progress line asks the scheduler what runs [s].
POLL_S = 0.5


def sweep(case: str, vary: dict | None = None, *, plan: Plan | None = None, zip: bool = False,
          one_at_a_time: bool = False,
          overrides: dict | None = None, variants: dict | None = None, end_time: float | None = None,
          out: str | Path | None = None, client=None, scheduler: str | None = None, workers: int | None = None,
          threads: int | None = None, write_vtk: bool = False, quantities: list[str] | None = None,
          parquet: bool = False, progress: bool | None = None, say=None) -> Table:
    """Run a sweep and return its :class:`~sphflume.study.table.Table` (``.records()``,
    ``.to_pandas()``); the table, report and figures are written into ``out`` (default
    ``sphflume_out/sweep_<case>``), each point's run in ``out/<point>``.

    ``vary``: key → values (a dotted case key, or ``resolution``/``scheme``/``domain`` for a
    variant name); ``zip``: pair the lists; ``one_at_a_time``: the base point (first values)
    and each key varied alone from it; ``overrides``/``variants``: for every point;
    ``end_time`` [s]: every point's (default its case's). Where the points run: ``client`` (a
    ``distributed.Client``), else ``scheduler`` (an address), else a local cluster of
    ``workers`` processes; each point on ``threads`` cores (default 1). ``write_vtk``: particle
    frames too (default: records only — a sweep compares records, and frames are most of a
    run's bytes, which a worker without the shared folder ships back). ``quantities``: substrings of the report rows to tabulate.
    ``say``: where progress lines go (default: stderr)."""
    if plan is None:
        plan = Plan(case, dict(vary or {}), zip, dict(overrides or {}), dict(variants or {}), end_time,
                    list(quantities or []), one_at_a_time=one_at_a_time)
        plan.check_keys()
    if not plan.vary:
        raise CaseError(plan.source, "vary", "nothing varied: give at least one key and its values")
    cases = checked(plan)  # every point validated before anything runs
    name = cases[0][1].name
    out = Path(out if out is not None else f"sphflume_out/sweep_{name}").absolute()
    out.mkdir(parents=True, exist_ok=True)
    say = say or (lambda text: print(text, file=sys.stderr))
    token = _token(out)
    t0 = time.perf_counter()
    started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    lines: dict[str, dict] = {}
    todo: list[tuple[Point, float]] = []
    for p, c in cases:
        end = plan.end_time if plan.end_time is not None else c.time.end
        how = state(out / p.name, end)
        if how == "done":
            lines[p.name] = dict(summary(out / p.name, plan.quantities), attempt="finished before")
        elif how in ("busy", "foreign"):
            why = "a live process is running it" if how == "busy" else "its folder holds files of no run"
            raise CaseError(str(out / p.name), "", f"cannot run this point: {why}")
        else:
            todo.append((p, end))
    say(f"sweep of {name}: {len(cases)} points, {len(lines)} finished before, {len(todo)} to run → {out}")
    engine = open_engine(scheduler, workers, threads, client) if todo else None  # a bad address stops here
    try:
        if engine is not None:
            if engine.dashboard:
                say(f"Dask dashboard: {engine.dashboard}")
            say(f"{engine.workers} Dask worker(s), {engine.threads} thread(s) per run")
            _run_all(engine, plan, todo, out, token, write_vtk, lines, say, progress)
    finally:
        if engine is not None and client is None:
            engine.close()
        sittings = _sittings(out, started, time.perf_counter() - t0, engine, todo, lines)
        # a stopped sweep still writes the table of what it has (the rest: "not run")
        table = Table(list(plan.vary), [dict(lines.get(p.name, dict(status="not run", rows=[])), settings=p.settings,
                                             name=p.name, folder=str(out / p.name)) for p, _ in cases],
                      sum(st["wall_s"] for st in sittings), out,
                      dict(zip=plan.zip, one_at_a_time=plan.one_at_a_time, case=plan.case, sittings=sittings))
        _write(table, plan, out, parquet)
    return table


def _sittings(out: Path, started: str, wall: float, engine, todo, lines) -> list[dict]:
    """The sweep's sittings (``sittings.json``), this one added if it ran any point: when it
    started, its wall time [s], its workers × threads, the points it submitted and the completed among them. A
    rerun that finds every point finished adds none, so the study's wall time stays its own."""
    path = out / "sittings.json"
    try:
        old = json.loads(path.read_text(encoding="utf-8")) if path.is_file() else []
    except (ValueError, OSError):
        old = []  # damaged: this sitting starts the record again
    if todo:
        ran = [p.name for p, _ in todo]
        old.append(dict(started=started, wall_s=wall, workers=getattr(engine, "workers", None),
                        threads=getattr(engine, "threads", None), points_submitted=len(ran),
                        points_completed=sum(lines.get(n, {}).get("status") == "completed" for n in ran)))
        path.write_text(json.dumps(old, indent=1), encoding="utf-8")
    return old


def checked(plan: Plan) -> list:
    """The plan's (point, case) pairs, each case through the checks a run makes before its
    first particle (faces, motion files, board travel, memory): a ``CaseError`` names the key
    and the point."""
    from sphflume.setup.preflight import preflight
    out = plan.cases()
    for p, c in out:
        try:
            preflight(c, plan.end_time)
        except CaseError as err:
            raise p.refused(err) from None
    return out


def listing(plan: Plan) -> list[dict]:
    """Each point's particles and an estimate of its steps, end · c0 / (CFL · h) (the acoustic
    step; viscous and force limits only add steps), without running anything."""
    from sphflume.simulation import check
    rows = []
    for p, c in checked(plan):
        end = plan.end_time if plan.end_time is not None else c.time.end
        k = check(c, end)
        rows.append(dict(name=p.name, settings=p.settings, fluid=k["fluid"], boundary=k["boundary"], h=k["h"],
                         c0=k["c0"], end_time=end, steps=int(end * k["c0"] / (c.scheme.cfl * k["h"]))))
    return rows


def _token(out: Path) -> str:
    """The sweep folder's token (made once): a worker that reads the same one sees this folder."""
    f = out / TOKEN
    if f.is_file():
        return f.read_text().strip()
    tok = secrets.token_hex(16)
    f.write_text(tok + "\n")
    return tok


#: How long a stopped sweep waits for its running points to checkpoint and return [s].
STOP_WAIT_S = 120.0


def _run_all(engine, plan: Plan, todo, out: Path, token: str, write_vtk, lines: dict, say, progress) -> None:
    """Submit the points and collect them as they finish. Stopped (Ctrl-C, SIGTERM), it sets the
    sweep's stop event, so that every running point checkpoints at its next step and returns
    (the next sweep resumes them), waits for them, then lets the stop go on."""
    from distributed import Event
    client = engine.client
    stop_name = f"sphflume-stop-{token[:8]}-{secrets.token_hex(4)}"
    futures = {}
    for p, end in todo:
        task = dict(case=plan.case, overrides=p.overrides, variants=p.variants, end_time=end, threads=engine.threads,
                    write_vtk=write_vtk, folder=str(out / p.name), token=token, quantities=plan.quantities,
                    files=zip_folder(out / p.name), stop_event=stop_name)
        f = client.submit(run_point, task, key=f"sphflume-{token[:8]}-{p.name}", pure=False)
        futures[f] = p
    counts = dict(failed=0)
    with _Progress(progress, len(todo)) as bar:
        pending = set(futures)
        try:
            while pending:
                _collect(futures, pending, out, lines, say, counts)
                bar.update(len(todo) - len(pending), _running(client, {f.key for f in pending}), counts["failed"])
                if pending:
                    time.sleep(POLL_S)
        except BaseException:  # KeyboardInterrupt, the CLI's SIGTERM: stop the points cleanly first
            say(f"sweep stopped: the running points checkpoint and return (up to {STOP_WAIT_S:.0f} s; "
                "stop again to leave at once); the same command picks the sweep up")
            Event(stop_name, client=client).set()
            running = {f.key for f in pending} & _processing(client)
            for f in list(pending):
                if f.key not in running:
                    f.cancel()
                    pending.discard(f)
            deadline = time.time() + STOP_WAIT_S
            while pending and time.time() < deadline:
                _collect(futures, pending, out, lines, say, counts)
                time.sleep(POLL_S)
            raise


def _collect(futures: dict, pending: set, out: Path, lines: dict, say, counts: dict) -> None:
    """Take in the points that finished: their lines (and shipped files)."""
    for f in [f for f in pending if f.done()]:
        pending.discard(f)
        p = futures[f]
        if f.status == "finished":
            res = f.result()
            files = res.pop("files", None)
            if files is not None:  # the worker could not see this folder: its files came back
                unpack(files, out / p.name)
        elif f.status == "cancelled":
            continue
        else:  # the task itself failed: its worker died too often, or it refused the folder
            err = f.exception()
            res = dict(status="failed", diagnosis=f"{type(err).__name__}: {err}", rows=[], attempt="lost")
        lines[p.name] = res
        counts["failed"] += res.get("status") not in ("completed",)
        say(f"  {p.name}: {res.get('status')}" + (f" ({res['diagnosis']})" if res.get("diagnosis") else "")
            + (f", {res['wall_s']:.0f} s" if res.get("wall_s") else "") + f" [{res.get('attempt', '')}]")
        _save_lines(out, lines)


def _processing(client) -> set:
    """The keys the workers are running now."""
    try:
        return {k for ks in client.processing().values() for k in ks}
    except Exception:  # noqa: BLE001 - for the progress line and the stop only
        return set()


def _running(client, keys: set) -> int:
    return len(keys & _processing(client))


def _save_lines(out: Path, lines: dict) -> None:
    (out / "sweep.json").write_text(json.dumps({k: {kk: vv for kk, vv in v.items() if kk != "traceback"}
                                                for k, v in lines.items()}, indent=1, default=str))


def _write(table: Table, plan: Plan, out: Path, parquet: bool) -> None:
    table.write_csv(out / "sweep.csv")
    if parquet:
        table.write_parquet(out / "sweep.parquet")
    done = [ln for ln in table.lines if ln.get("status") == "completed"]
    walls = [ln.get("wall_s") or 0.0 for ln in table.lines]
    vary = ", ".join(f"{k} ∈ {{{', '.join(map(str, v))}}}" for k, v in plan.vary.items())
    design = " (paired lists)" if plan.zip else (" (one key at a time from the first values)" if plan.one_at_a_time else "")
    intro = [f"Sweep of {plan.case}{design}: {vary}; shared settings "
             f"{plan.overrides or '—'}, variants {plan.variants or '—'}, end time "
             f"{plan.end_time if plan.end_time is not None else 'the case’s'}.",
             f"{len(table.lines)} points, {len(done)} completed; {_wall_text(table.meta.get('sittings', []))}; "
             f"the points' own wall times add to {sum(walls):.0f} s.",
             "Each quantity Q is the case's report row (legend under the table): value (error against the "
             "measurement, ✓ within its target).", "Table for pandas: sweep.csv (and sweep.parquet with --parquet), beside this page."]
    write_report(table, out, f"Sweep: {plan.case}", intro)


def _wall_text(sittings: list[dict]) -> str:
    if not sittings:
        return "no sitting of this sweep's is recorded (sittings.json)"
    each = ", ".join(f"{st['wall_s']:.0f} s ({st['points_submitted']} points submitted, {st['workers']} × {st['threads']})"
                     for st in sittings)
    return (f"the sweep's wall time {sum(st['wall_s'] for st in sittings):.0f} s in {len(sittings)} "
            f"sitting(s): {each}")


class _Progress:
    """A rich line: points done / running / failed of the total (off where stderr is no terminal)."""

    def __init__(self, enabled, total):
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.total = total

    def __enter__(self):
        if self.enabled:
            from rich.progress import BarColumn, Progress, TextColumn
            self.p = Progress(TextColumn("[bold]sweep"), BarColumn(),
                              TextColumn("{task.completed}/{task.total} done · {task.fields[running]} running · "
                                         "{task.fields[failed]} failed"))
            self.task = self.p.add_task("sweep", total=self.total, running=0, failed=0)
            self.p.start()
        return self

    def update(self, done, running, failed):
        if self.enabled:
            self.p.update(self.task, completed=done, running=running, failed=failed)

    def __exit__(self, *a):
        if self.enabled:
            self.p.stop()
        return False
