"""The driver: time, the sampling schedules, the measurements and writers, callbacks, the
progress bar and the run summary, around a :class:`~sphflume.engine.model.Model`.

``Simulation(case).run()`` is the whole API. Every sampling instant (k × interval of each
measurement, callback and frame writer, and the end time) is landed on exactly: the step that
would pass it is shortened to end there (or, where it would overshoot by less than a step, two
equal steps are taken), as Oceananigans' schedules do. All that is due at one instant shares
one model refresh.
"""
from __future__ import annotations

import gc
import math
import os
import platform
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numba
import numpy as np

from sphflume import __version__, measure
from sphflume.engine.model import Model
from sphflume.engine.watch import Unstable
from sphflume.io.checkpoint import CheckpointError, read_checkpoint, write_checkpoint
from sphflume.io.folder import RunFolder
from sphflume.io.output import write_json
from sphflume.io.results import Run
from sphflume.setup.case import Case, CaseError, case_from_dict
from sphflume.setup.preflight import preflight

#: The case keys a resume may change (``sphflume resume --set``): those that change neither the
#: particles built nor any state a checkpoint holds. The CFL number ζ is one: the step is set
#: from the state at every step (eq 3-23), so a run can take a wave's approach at a larger ζ
#: and its impact at the case's (validation/RESULTS.md, the thirty-first session's section).
RESUME_KEYS = ("scheme.cfl",)

#: Two instants closer than this [s] are one instant (k·0.01 and j·0.025 differ in the last bit).
SAME_INSTANT = 1e-9


@dataclass
class Callback:
    """``fn(sim)`` called at t = 0 and every ``interval`` seconds of physical time: scheduled
    like a measurement, but handed the driver (its ``t``, ``particles``, ``model``)."""
    fn: Callable
    interval: float
    sim: "Simulation"
    name: str = "callback"
    needs_refresh: bool = False

    def sample(self, model, t):
        self.fn(self.sim)


@dataclass
class Schedule:
    """Items due every ``interval`` [s], at k·interval exactly (no drift)."""
    interval: float
    items: list = field(default_factory=list)
    k: int = 0

    @property
    def next_t(self) -> float:
        return self.k * self.interval

    def passed(self, t: float) -> None:
        while self.next_t <= t + SAME_INSTANT:
            self.k += 1


def landing_rule(gap: float) -> Callable[[float], float]:
    """The step [s] to take, from the CFL step, with ``gap`` [s] left to the next instant:
    the gap itself if the CFL step reaches it, half the gap if the CFL step would leave less
    than itself to go (no sliver of a step), else the CFL step."""
    def clip(dt_cfl: float) -> float:
        if dt_cfl >= gap:
            return gap
        if dt_cfl > 0.5 * gap:
            return 0.5 * gap
        return dt_cfl
    return clip


def check(case: Case, end_time: float | None = None, force: bool = False) -> dict:
    """Everything ``sphflume check`` does: the preflight checks (faces, motion files, board
    travel, memory) and the particles built, without running. Raises only ``CaseError``;
    returns {fluid, boundary, layers, h [m], c0 [m/s]}."""
    from sphflume.engine.model import speed_of_sound
    from sphflume.physics import eos, kernels
    from sphflume.setup.geometry import build_particles
    preflight(case, end_time, force)
    c0 = speed_of_sound(case)
    built = build_particles(case, kernels.get(case.scheme.kernel).SUPPORT, eos.tait_b(case.fluid.rho0, c0, case.fluid.gamma))
    nf = int((built["kind"] == 0).sum())
    return {"fluid": nf, "boundary": int(built["kind"].size - nf), "layers": built["layers"],
            "h": case.resolution.h, "c0": c0}


class Interrupted(BaseException):
    """SIGINT or SIGTERM, raised where the run cannot stop cleanly at once (setting up,
    compiling). A BaseException, as KeyboardInterrupt is, so that no ``except Exception`` on the
    way (Numba's compiler has some) turns it into another error."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


class _StopRequests:
    """SIGINT and SIGTERM while a run is on: raised at once (``Interrupted``) until ``defer``
    is set; then, during stepping, only noted in ``signum`` and honoured between steps, where the
    state is whole and can be checkpointed. A second signal while one waits raises at once."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.defer = False
        self.signum: int | None = None
        self.received: int | None = None  # the last signal raised at once (see ``raise_missed``)
        self._old = {}

    def _handler(self, signum, frame):
        if self.defer and self.signum is None:
            self.signum = signum
            return
        self.received = signum
        raise Interrupted(signum)

    def raise_missed(self) -> None:
        """Raise a signal that was raised at once but swallowed on the way: one that landed in
        a ctypes callback of the compiler (llvmlite's object-cache notice), whose exceptions
        Python prints and ignores. Called once setting up is over."""
        if self.received is not None:
            raise Interrupted(self.received)

    def _unraisable(self, info):
        # an Interrupted swallowed by a callback: raise_missed re-raises it; no traceback printed.
        # Once a signal was raised at once, an llvmlite finalizer's error is its consequence too
        if isinstance(info.exc_value, Interrupted) or (self.received is not None and _from_llvmlite(info)):
            return
        self._old_hook(info)

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():  # handlers live in the main thread
            for sig in self.SIGNALS:
                self._old[sig] = signal.signal(sig, self._handler)
        self._old_hook = sys.unraisablehook
        sys.unraisablehook = self._unraisable
        return self

    def __exit__(self, *exc):
        for sig, old in self._old.items():
            signal.signal(sig, old)
        sys.unraisablehook = self._old_hook
        if self.received is not None:
            # a signal raised inside the compiler can leave an llvmlite object half built (its
            # __init__ cut before it holds a pointer); its finalizer then fails when collected,
            # now or at exit: keep those finalizers quiet, and collect what is garbage already
            quiet_llvmlite_finalizers()
            gc.collect()
        return False


def _from_llvmlite(info) -> bool:
    """Whether an unraisable exception was raised in llvmlite's code (its objects' finalizers)."""
    return str(getattr(info.object, "__module__", "")).startswith("llvmlite")


def quiet_llvmlite_finalizers() -> None:
    """From now on, drop the errors of llvmlite's finalizers (objects left half built by a signal
    while compiling: a consequence of the signal, not a fault) and pass every other unraisable
    exception to the hook that was in place. Installed once per process."""
    old = sys.unraisablehook
    if getattr(old, "quiet_llvmlite", False):
        return

    def hook(info, _old=old, _from_llvmlite=_from_llvmlite):
        if not _from_llvmlite(info):
            _old(info)

    hook.quiet_llvmlite = True
    sys.unraisablehook = hook


def _particle_count(arrays: dict[str, np.ndarray]) -> str:
    """How many particles a checkpoint's arrays hold, in words."""
    kind = arrays.get("kind")
    return f"{kind.size:,}" if kind is not None else "an unknown number"


def _interrupted(signum: int, t: float | None) -> tuple[str, str, dict]:
    """(status, diagnosis, details) of a run stopped by a signal at time ``t`` [s] (None: while
    setting up)."""
    name = signal.Signals(signum).name
    when = f"at t = {t:.6g} s" if t is not None else "while setting up (compiling)"
    return "interrupted", f"stopped by {name} {when}", {"signal": name}


class Simulation:
    """A run of one case.

    Parameters: ``case`` (validated), ``out_dir`` (default: the case's output folder),
    ``end_time`` [s] (default: the case's), ``threads`` (default: all cores),
    ``write_vtk`` (default: the case's ``output.vtk``), ``progress`` (None: when on a terminal),
    ``measurements`` (False: none of the case's measurements, for timing the bare model),
    ``overwrite`` (clear a folder that holds another run; otherwise such a folder is refused),
    ``force`` (run even where the particles are estimated not to fit in memory).

    A run checkpoints its whole state every ``output.checkpoint_interval`` seconds of wall time
    and whenever it stops on a signal; ``Simulation.resume(folder)`` continues it.
    """

    def __init__(self, case: Case, out_dir: str | Path | None = None, end_time: float | None = None,
                 threads: int | None = None, write_vtk: bool | None = None, progress: bool | None = None,
                 measurements: bool = True, overwrite: bool = False, force: bool = False):
        self.case = case
        if threads is not None and not 1 <= threads <= numba.config.NUMBA_NUM_THREADS:
            raise ValueError(f"threads must be 1…{numba.config.NUMBA_NUM_THREADS}, got {threads}")
        # this run's thread count, set only while it works (``_threads``): a run with one thread
        # must not leave the whole process on one
        self.threads = threads if threads is not None else numba.get_num_threads()
        self.end_time = float(end_time if end_time is not None else case.time.end)
        if not (math.isfinite(self.end_time) and self.end_time > 0):
            raise ValueError(f"end time must be a finite number of seconds > 0, got {self.end_time}")
        self.out_dir = Path(out_dir if out_dir is not None else case.output.folder)
        self.folder = RunFolder(self.out_dir)  # checks the path is not empty
        self.write_vtk = case.output.vtk if write_vtk is None else write_vtk
        self.with_measurements = measurements
        self.progress = progress
        self.overwrite = overwrite
        # faces, motion files, board travel, memory: refused here, before any particle is made
        self.estimate = preflight(case, self.end_time, force)
        with _threads(self.threads):
            self.model = Model(case)
        self.t = 0.0
        self.steps = 0
        self.landings = 0  # steps shortened to land on an instant
        self.callbacks: list[Callback] = []
        self.measurements: list = []
        self.dt_min_seen, self.dt_max_seen = math.inf, 0.0
        self.dt_cfl_min = math.inf
        self.sample_s: dict[str, float] = {}
        self.segments: list[dict] = []  # earlier sittings of a resumed run
        self.checkpoints = 0
        self.checkpoint_s = 0.0         # wall time spent writing checkpoints [s]
        self._resume: tuple[dict, dict] | None = None
        self.changed: dict[str, list] = {}  # this sitting's changed keys: {key: [before, now]}
        self._stop_request: str | None = None

    @classmethod
    def resume(cls, folder: str | Path, end_time: float | None = None, threads: int | None = None,
               progress: bool | None = None, changes: dict | None = None) -> "Simulation":
        """The run whose checkpoint is in ``folder``, ready to ``run()`` on from it to its end
        time (or a later ``end_time`` [s]: a run can be extended). With the same threads it
        continues bit for bit as the uninterrupted run would have.

        ``changes`` ({dotted key: value}, only the keys of :data:`RESUME_KEYS`) take effect from
        the checkpoint on; each sitting records what it changed (``run.json``'s ``sittings``)."""
        folder = Path(folder)
        arrays, meta = read_checkpoint(folder)
        raw = dict(meta["case"])
        src = raw.get("source", "")
        if src and not src.startswith("<") and not Path(src).is_absolute():
            raw["source"] = str(Path(meta["cwd"]) / src)  # motion files are found beside it
        case = Case.model_validate(raw)
        changed = {}
        if changes:
            case, changed = _changed_case(raw, case, changes)
        end = meta["end_time"] if end_time is None else end_time
        if end <= meta["driver"]["t"] + SAME_INSTANT:
            raise CheckpointError(folder / "checkpoint.npz", f"the run already reached t = {meta['driver']['t']:.6g} s "
                                  f"(its end time {meta['end_time']:g} s); give a later end time to extend it")
        if threads is None:
            threads = min(meta["threads"], numba.config.NUMBA_NUM_THREADS)
        sim = cls(case, out_dir=folder, end_time=end, threads=threads, write_vtk=meta["write_vtk"],
                  progress=progress, measurements=meta["with_measurements"], force=True)
        why = sim.model.misfit(arrays)
        if why is not None:
            # the case's file is the checkpoint's own, so what differs is how it is built: a
            # checkpoint written before a change to the build (since 2026-12-24 the boundary
            # particles no water can reach are not built) belongs to the sphflume that wrote it
            raise CheckpointError(folder / "checkpoint.npz", f"{why}: the case as this sphflume builds it has "
                                  f"{sim.particles.n:,} particles, the checkpoint {_particle_count(arrays)}; it was "
                                  "written by a version that built this case otherwise: resume it with that version")
        sim._resume = (arrays, meta)
        sim.changed = changed
        return sim

    @property
    def resumed_from(self) -> float | None:
        """The time [s] of the checkpoint this run continues from, or None for a new run."""
        return self._resume[1]["driver"]["t"] if self._resume is not None else None

    def request_stop(self, why: str = "a stop was requested") -> None:
        """Stop the run at the next step boundary, checkpointed (status ``interrupted``), as a
        signal would: for a run in a thread where no signal arrives (a Dask worker's), asked from
        another thread."""
        self._stop_request = why

    # the model's state, for callbacks and scripts
    particles = property(lambda s: s.model.particles)
    params = property(lambda s: s.model.params)

    def fluid_mass(self) -> float:
        """Total fluid mass [kg per m width]."""
        return self.model.fluid_mass()

    def add_callback(self, fn: Callable, interval: float) -> None:
        """Call ``fn(sim)`` at t = 0 and then every ``interval`` seconds of physical time
        (landed on exactly)."""
        if not interval > 0:
            raise ValueError(f"callback interval must be > 0 s, got {interval}")
        self.callbacks.append(Callback(fn, interval, self))

    # ------------------------------------------------------------------ schedule

    def _schedules(self) -> list[Schedule]:
        by_interval: dict[float, Schedule] = {}
        for item in [*self.measurements, *self.callbacks]:
            by_interval.setdefault(item.interval, Schedule(item.interval)).items.append(item)
        return list(by_interval.values())

    def _sample_due(self, schedules: list[Schedule]) -> None:
        due = [s for s in schedules if s.next_t <= self.t + SAME_INSTANT]
        if not due:
            return
        items = [it for s in due for it in s.items]
        if any(it.needs_refresh for it in items):
            self.model.refresh()  # one sort and state pass for all that sample now
        for it in items:
            w0 = time.perf_counter()
            it.sample(self.model, self.t)
            self.sample_s[it.name] = self.sample_s.get(it.name, 0.0) + time.perf_counter() - w0
        for s in due:
            s.passed(self.t)

    # ------------------------------------------------------------------ checkpoint

    def _driver_state(self, schedules) -> dict:
        return {"t": self.t, "steps": self.steps, "landings": self.landings, "dt_min": self.dt_min_seen,
                "dt_max": self.dt_max_seen, "dt_cfl_min": self.dt_cfl_min,
                "schedules": [[s.interval, s.k] for s in schedules]}

    def _restore_driver(self, d: dict, schedules) -> None:
        self.t, self.steps, self.landings = d["t"], d["steps"], d["landings"]
        self.dt_min_seen, self.dt_max_seen, self.dt_cfl_min = d["dt_min"], d["dt_max"], d["dt_cfl_min"]
        ks = {interval: k for interval, k in d["schedules"]}
        for s in schedules:
            if s.interval in ks:
                s.k = ks[s.interval]
            else:  # a callback added on resume: due from the next instant on
                s.passed(self.t)

    def _checkpoint(self, schedules, wall_s: float, status: str) -> None:
        w0 = time.perf_counter()
        arrays, scalars = self.model.state()
        meta = {"status": status, "sphflume": __version__, "case": self.case.model_dump(mode="json"),
                "cwd": os.getcwd(), "end_time": self.end_time, "threads": self.threads,
                "write_vtk": self.write_vtk, "with_measurements": self.with_measurements,
                "model": scalars, "driver": self._driver_state(schedules),
                "measurements": {m.name: m.state() for m in self.measurements},
                "files": self.folder.positions(), "segments": self.segments + [self._segment(wall_s, status)],
                "sample_s": self.sample_s, "checkpoints": self.checkpoints + 1}
        write_checkpoint(self.out_dir, arrays, meta)
        self.checkpoints += 1
        self.checkpoint_s += time.perf_counter() - w0

    def _segment(self, wall_s: float, status: str) -> dict:
        seg = {"from_t": self._t_start, "to_t": self.t, "steps": self.steps - self._steps_start,
               "wall_s": wall_s, "status": status, "started": self._started}
        if self.changed:
            seg["changed"] = self.changed
        return seg

    # ------------------------------------------------------------------ run

    def run(self, max_steps: int | None = None) -> Run:
        """Advance to the end time, writing frames and measurements and calling callbacks;
        returns the run's results (:class:`~sphflume.io.results.Run`).

        ``run.json`` is written at the start (status ``running``), at every checkpoint and at
        the end: ``completed``; ``interrupted`` (SIGINT/SIGTERM, checkpointed: resumable);
        ``paused`` (``max_steps`` steps taken, checkpointed); ``unstable`` (the state it reached
        is written as a last frame, the diagnosis recorded, and
        :class:`~sphflume.engine.watch.Unstable` raised); ``failed`` (an error, re-raised).
        """
        model = self.model
        resume = self._resume
        if resume is not None:
            files = resume[1]["files"]
            self.folder = RunFolder(self.out_dir, files["offsets"], files["frames"])
        self.folder.claim("resume" if resume else ("overwrite" if self.overwrite else "new"))
        self._started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
        status, diagnosis, details = "running", "", {}
        compile_s, wall, wall0 = 0.0, 0.0, None
        counts0 = (model.evaluations, model.sorts, model.refreshes)
        schedules: list[Schedule] = []
        whole = True  # the state is between steps (a checkpoint of it is good)
        error = None
        with _StopRequests() as stop, _threads(self.threads):
            try:
                self._t_start, self._steps_start = self.t, self.steps
                write_json(self.out_dir / "run.json", {"status": "running", "case": self.case.model_dump(mode="json"),
                                                       "started": self._started, "pid": os.getpid(),
                                                       "resumed_from": self.resumed_from})
                skip = set() if self.write_vtk else {"frames"}
                if not self.with_measurements:
                    skip |= {cls.name for cls in measure.TABLE if cls.name != "frames"}
                self.measurements = measure.build(model, self.case, self.folder, skip)
                schedules = self._schedules()
                t_compile = time.perf_counter()
                model.evaluate()  # compiles the loops, outside the timed stepping
                if resume is not None:
                    self._restore(resume, schedules)
                counts0 = (model.evaluations, model.sorts, model.refreshes)  # the samples at t = 0 count
                if resume is None:
                    model.check(0.0, 0, math.inf)  # the initial state itself
                    self._sample_due(schedules)  # t = 0, which also compiles the measurements' loops
                compile_s = time.perf_counter() - t_compile
                stop.raise_missed()
                self.sample_s = dict(resume[1]["sample_s"]) if resume else {}
                status = "completed"
                wall0 = last_checkpoint = time.perf_counter()
                every = self.case.output.checkpoint_interval
                with _progress(self.progress, self.case.name, self.end_time) as bar:
                    last_bar = 0.0
                    stop.defer = True
                    while self.t < self.end_time - SAME_INSTANT and self._stop_request is None:
                        whole = False
                        target = min([self.end_time] + [s.next_t for s in schedules])
                        gap = target - self.t
                        dt, dt_cfl = model.advance(self.t, landing_rule(gap))
                        if dt == gap:
                            self.t = target  # exactly, not t + dt rounded
                            self.landings += 1
                        else:
                            self.t += dt
                        self.steps += 1
                        self.dt_min_seen = min(self.dt_min_seen, dt)
                        self.dt_max_seen = max(self.dt_max_seen, dt)
                        self.dt_cfl_min = min(self.dt_cfl_min, dt_cfl)
                        model.check(self.t, self.steps, dt_cfl)  # the CFL step is what collapses
                        self._sample_due(schedules)
                        whole = True
                        now = time.perf_counter()
                        if stop.signum is not None:
                            status, diagnosis, details = _interrupted(stop.signum, self.t)
                            break
                        if max_steps is not None and self.steps - self._steps_start >= max_steps:
                            status, diagnosis = "paused", f"paused after {max_steps} steps, at t = {self.t:.6g} s"
                            break
                        if now - last_checkpoint >= every:
                            self._checkpoint(schedules, now - wall0, "running")
                            write_json(self.out_dir / "run.json",
                                       self._summary("running", "", {}, now - wall0, compile_s, counts0))
                            last_checkpoint = time.perf_counter()
                        if bar is not None and now - last_bar > 0.25:
                            last_bar = now
                            rate = (self.steps - self._steps_start) / max(now - wall0, 1e-9)
                            bar.update(min(self.t, self.end_time), rate=f"{rate:,.0f} steps/s")
                    stop.defer = False
                    if self._stop_request is not None and status == "completed":
                        status = "interrupted"
                        diagnosis = f"stopped: {self._stop_request}, at t = {self.t:.6g} s"
                        details = {"request": self._stop_request}
                    if bar is not None:
                        bar.update(min(self.t, self.end_time), rate="")
            except Unstable as err:
                status, diagnosis, details = "unstable", err.diagnosis, err.details
                whole = False  # keep the last good checkpoint, not this state
            except (Interrupted, KeyboardInterrupt) as err:
                signum = err.signum if isinstance(err, Interrupted) else signal.SIGINT
                status, diagnosis, details = _interrupted(signum, self.t if wall0 is not None else None)
            except Exception as err:
                if stop.received is not None:
                    # the signal landed in a compiler callback that swallowed it, and the compiler
                    # then failed on the half-built library (Numba's cache: "no compiled object
                    # yet"): the signal's consequence, not a fault
                    status, diagnosis, details = _interrupted(stop.received, self.t if wall0 is not None else None)
                    whole = False
                else:  # a fault of ours or of the machine: recorded, then raised
                    status, diagnosis, details = "failed", f"{type(err).__name__}: {err}", {}
                    whole, error = False, err
            wall = time.perf_counter() - wall0 if wall0 is not None else 0.0
            stop.defer = False
            try:
                if whole and wall0 is not None and status in ("completed", "interrupted", "paused"):
                    self._checkpoint(schedules, wall, status)
                for m in self.measurements:
                    m.close(model, self.t, status)
                counts = (model.evaluations, model.sorts, model.refreshes)
                info = self._summary(status, diagnosis, details, wall, compile_s, counts0, counts)
                write_json(self.out_dir / "run.json", info)
            finally:
                self.folder.release()
        if error is not None:
            raise error
        if status == "unstable":
            raise Unstable(diagnosis, details)
        return Run(self.out_dir, info)

    def _restore(self, resume, schedules) -> None:
        arrays, meta = resume
        self.model.restore(arrays, meta["model"])
        self._restore_driver(meta["driver"], schedules)
        states = meta["measurements"]
        for m in self.measurements:
            if m.name in states:
                m.restore(states[m.name])
        self.segments = list(meta["segments"])
        self.checkpoints = meta["checkpoints"]
        self._t_start, self._steps_start = self.t, self.steps

    def _summary(self, status, diagnosis, details, wall, compile_s, counts0, counts=None) -> dict:
        model, p = self.model, self.model.particles
        d = model.describe()
        counts = counts or (model.evaluations, model.sorts, model.refreshes)
        sampling = sum(self.sample_s.values())
        segments = self.segments + [self._segment(wall, status)]
        wall_total = sum(s["wall_s"] for s in segments)
        return {
            "status": status,
            "diagnosis": diagnosis,
            "details": details,
            "case": self.case.model_dump(mode="json"),
            "versions": {"sphflume": __version__, "numba": numba.__version__, "numpy": np.__version__,
                         "python": sys.version.split()[0]},
            "machine": {"platform": platform.platform(), "cpus": os.cpu_count(), "threads": self.threads},
            "particles": d["particles"],
            "parameters": d["parameters"],
            "boundary": d["boundary"],
            "no_penetration": d["no_penetration"],
            "wavemakers": d["wavemakers"],
            "measurements": [m.name for m in self.measurements],
            "gauges": [g.model_dump() for g in self.case.gauges],
            "pressure_probes": [g.model_dump() for g in self.case.pressure_probes],
            "forces": [g.model_dump() for g in self.case.forces],
            "end_time": self.end_time,
            "resumed_from": self.resumed_from,  # this sitting's start [s], None for a new run
            "t_end": self.t,
            "steps": self.steps,
            "landed_steps": self.landings,
            "force_evaluations": counts[0] - counts0[0],  # this sitting's
            "sorts": counts[1] - counts0[1],
            "refreshes": counts[2] - counts0[2],
            "dt": {"min": self.dt_min_seen if self.steps else None, "max": self.dt_max_seen if self.steps else None,
                   "mean": self.t / self.steps if self.steps else None,
                   "cfl_min": self.dt_cfl_min if self.steps else None},
            "max_density_variation": model.watch.max_density_variation,  # fluid particles, every step
            "max_density_time": model.watch.max_density_time,
            "compile_s": compile_s,  # the first evaluation and the samples at t = 0 (compiling their loops)
            "wall_s": wall_total,    # every sitting's stepping, a resumed run's earlier ones too
            "sittings": segments,
            "checkpoints": {"written": self.checkpoints, "interval_s": self.case.output.checkpoint_interval,
                            "this_sitting_s": self.checkpoint_s},
            # where the wall time went: sampling (each measurement, callback and writer) and the rest
            "timing_s": {"sampling": sampling, "stepping": wall_total - sampling,
                         **{f"sample_{k}": v for k, v in self.sample_s.items()}},
            "particle_steps_per_s": p.n * self.steps / wall_total if wall_total > 0 else None,
        }


def _changed_case(raw: dict, case: Case, changes: dict) -> tuple[Case, dict]:
    """The checkpoint's case with ``changes`` applied, and {key: [before, now]} for each key
    whose value differs; a :class:`CaseError` (file ``--set``) for a key a resume cannot change
    or a value the case does not take."""
    for key in changes:
        if key not in RESUME_KEYS:
            raise CaseError("--set", key, "cannot change at a resume: the checkpoint's particles and state were "
                                          f"made with it (a resume may change only {', '.join(RESUME_KEYS)})")
    raw = dict(raw)
    src = raw.pop("source", "<checkpoint>")
    try:
        new = case_from_dict(raw, src, changes)
    except CaseError as err:
        raise CaseError("--set", err.key, err.reason) from None
    before, now = case.model_dump(), new.model_dump()

    def value(d, key):
        for k in key.split("."):
            d = d[k]
        return d
    changed = {k: [value(before, k), value(now, k)] for k in changes if value(before, k) != value(now, k)}
    return new, changed


class _threads:
    """Numba's thread count set to ``n`` inside the block, the caller's again after it."""

    def __init__(self, n: int):
        self.n = n

    def __enter__(self):
        self.before = numba.get_num_threads()
        numba.set_num_threads(self.n)

    def __exit__(self, *exc):
        numba.set_num_threads(self.before)
        return False


class _NoBar:
    def __enter__(self):
        return None

    def __exit__(self, *a):
        return False


class _Bar:
    def __init__(self, name, total):
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn
        self.p = Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                          TextColumn("t = {task.completed:.3f} / {task.total:.3f} s"),
                          TextColumn("{task.fields[rate]}"), TimeRemainingColumn())
        self.task = self.p.add_task(name, total=total, rate="")

    def __enter__(self):
        self.p.start()
        return self

    def update(self, t, rate):
        self.p.update(self.task, completed=t, rate=rate)

    def __exit__(self, *a):
        self.p.stop()
        return False


def _progress(enabled, name, total):
    if enabled is None:
        enabled = sys.stderr.isatty()
    return _Bar(name, total) if enabled else _NoBar()


RunResult = Run  # the name earlier versions returned from run(): one reader, io.results.Run


def read_results(out_dir: str | Path) -> Run:
    """Open the results a run left in ``out_dir``."""
    return Run(out_dir)
