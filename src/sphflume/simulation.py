"""The simulation: a validated case, its particles, the compiled loops, the integrator, and the
callbacks (writers, probes) that run on a schedule. ``Simulation(case).run()`` is the whole API.
"""
from __future__ import annotations

import math
import os
import platform
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numba
import numpy as np

from sphflume import __version__
from sphflume.physics import eos, mdbc, timestep
from sphflume.setup import geometry, wavemakers
from sphflume.engine import integrators, loops
from sphflume.setup.case import Case, CaseError
from sphflume.engine.damping import DampingZones
from sphflume.engine.neighbours import CellList, Grid, gather
from sphflume.setup.faces import check_faces
from sphflume.measure.forces import ForceLog
from sphflume.measure.gauges import PressureProbes, WaveGauges
from sphflume.measure.overtopping import OvertoppingLog
from sphflume.measure.profiles import VelocityProfiles
from sphflume.io.output import BoardLog, VtkWriter, read_pvd, read_vtu, write_json
from sphflume.engine.particles import ParticleSet
from sphflume.engine.watch import Unstable, Watch


@dataclass
class Rates:
    """Rates of the last force evaluation: acceleration [m/s²], dρ/dt [kg/m³/s]."""
    ax: np.ndarray
    az: np.ndarray
    drho: np.ndarray
    a2max: float = 0.0
    dt_cv: float = math.inf


@dataclass
class Callback:
    """``fn(sim)`` called every ``interval`` seconds of physical time (and at t = 0)."""
    fn: Callable
    interval: float
    next_t: float = 0.0


def speed_of_sound(case: Case) -> float:
    """c0 [m/s]: given, or coef_sound·√(g·H) (eq 3-33)."""
    if case.eos.c0 is not None:
        return case.eos.c0
    if case.fluid.gravity <= 0:
        raise CaseError(case.source, "eos.coef_sound", "needs gravity > 0 (c0 = coef·√(gH)); give eos.c0 instead")
    depth = case.eos.depth if case.eos.depth is not None else geometry.fluid_depth(case)
    return case.eos.coef_sound * math.sqrt(case.fluid.gravity * depth)


class Simulation:
    """A run of one case.

    Parameters: ``case`` (validated), ``out_dir`` (default: the case's output folder),
    ``end_time`` [s] (default: the case's), ``threads`` (default: all cores),
    ``write_vtk`` (default: the case's ``output.vtk``), ``progress`` (None: when on a terminal).
    """

    def __init__(self, case: Case, out_dir: str | Path | None = None, end_time: float | None = None,
                 threads: int | None = None, write_vtk: bool | None = None, progress: bool | None = None):
        self.case = case
        if threads is not None:
            if not 1 <= threads <= numba.config.NUMBA_NUM_THREADS:
                raise ValueError(f"threads must be 1…{numba.config.NUMBA_NUM_THREADS}, got {threads}")
            numba.set_num_threads(threads)
        self.threads = numba.get_num_threads()
        self.end_time = float(end_time if end_time is not None else case.time.end)
        if not self.end_time > 0:
            raise ValueError(f"end time must be > 0 s, got {self.end_time}")
        self.out_dir = Path(out_dir if out_dir is not None else case.output.folder)
        self.write_vtk = case.output.vtk if write_vtk is None else write_vtk
        self.progress = progress

        sch, fl, res = case.scheme, case.fluid, case.resolution
        check_faces(case)  # a probe on a face that does not exist fails here, before any work
        self.loops = loops.build(sch.kernel, sch.viscosity, sch.density_diffusion)
        self.c0 = speed_of_sound(case)
        b = eos.tait_b(fl.rho0, self.c0, fl.gamma)
        built = geometry.build_particles(case, self.loops.support, b)
        self.layers = built["layers"]
        dtype = np.float32 if sch.precision == "float32" else np.float64
        self.integrator = integrators.get(sch)
        self.mdbc = sch.boundary == "mdbc"
        self._slip = mdbc.SLIP_MODES[sch.wall_velocity]
        ghost_rows = ("ghost_x", "ghost_z") if self.mdbc else ()
        self.particles = ParticleSet(built["x"], built["z"], built["vx"], built["vz"], built["rho"],
                                     built["kind"], built["body"], built["solid"], dtype,
                                     self.integrator.extra_fields + ghost_rows)
        for name in ghost_rows:  # offsets to the ghost nodes travel with their particles
            self.particles.row(name)[:] = built[name]
        laws = []
        for k, spec in enumerate([*case.wavemakers, *case.gates]):
            try:
                laws.append(wavemakers.from_case(spec, fl.gravity, case.source))
            except wavemakers.MotionFileError as err:
                raise CaseError(case.source, f"wavemakers[{k}].file", str(err)) from None
        self.boards = [law for law, _ in laws]
        self._board_axis = [axis for _, axis in laws]
        nb_ = max(1, len(self.boards))
        # rows: disp_x, disp_z, vel_x, vel_z, theta, omega, hinge_x, hinge_z (rigid motions)
        self._board_motion = np.zeros((8, nb_))
        self.integrator.init_state(self.particles)
        self.damping = DampingZones(case.damping, self.integrator.velocity_rows) if case.damping else None
        h = res.h
        self.params = loops.Params(
            h=h, mass=fl.rho0 * res.dx * res.spacing_z, rho0=fl.rho0, b=b, gamma=fl.gamma,
            c0=self.c0, g=fl.gravity, alpha=sch.alpha_value, nu=fl.nu, eta2=0.01 * h * h,
            delta=sch.delta_value if sch.density_diffusion != "none" else 0.0,
            cs_sps=sch.smagorinsky, ci_sps=sch.blending, dp=min(res.dx, res.spacing_z),
            r2max=(self.loops.support * h) ** 2)
        p = self.particles
        (x0, x1), (z0, z1) = case.domain.x, case.domain.z
        grid = Grid.covering(min(x0, p.x.min()), max(x1, p.x.max()), min(z0, p.z.min()),
                             max(z1, p.z.max()), self.loops.support * h)
        self.cells = CellList(grid, p.n)
        n = p.n
        self.rates = Rates(np.zeros(n, dtype), np.zeros(n, dtype), np.zeros(n, dtype))
        self._pr2 = np.zeros(n, dtype)
        self._cs = np.zeros(n, dtype)
        self._vol = np.zeros(n, dtype)
        m = n if self.loops.uses_sps else 1
        self._tau = [np.zeros(m, dtype) for _ in range(3)]
        self._keys_sorted = np.empty(n, np.uint32)
        self.dt_cfl0 = sch.cfl * h / self.c0
        st = case.stability
        # a fluid particle has left only once it is past the boundary band: a wall that is not on
        # a lattice line has its first layer up to dx beyond the domain edge, and water next to
        # it may drift past the edge without going through anything
        band = self.layers * max(res.dx, res.spacing_z)
        self.watch = Watch(x0 - band, x1 + band, z0 - band, z1 + band, st.rho_min * fl.rho0, st.rho_max * fl.rho0,
                           st.dt_min if st.dt_min is not None else 1e-3 * self.dt_cfl0, rho0=fl.rho0,
                           fluid_density_only=self.mdbc)
        self.t = 0.0
        self.steps = 0
        self._fresh_at = -1  # the step count at the last refresh (−1: none since the last step)
        self.evaluations = 0
        self.callbacks: list[Callback] = []
        self.dt_min_seen, self.dt_max_seen = math.inf, 0.0

    # ------------------------------------------------------------------ physics of one evaluation

    def refresh(self) -> None:
        """Sort the particles by cell and compute their pressure, sound speed and volume, for
        probes between steps. The last evaluation's rates are reordered with the particles, so
        whatever reads them afterwards (force probes) still sees each particle's own values.
        Several measurements sampling at the same instant share one refresh."""
        if self._fresh_at == self.steps:
            return
        perm = self._sort()
        r, buf = self.rates, self._pr2  # _pr2 is recomputed below: free as a buffer
        for name in ("ax", "az", "drho"):
            gather(getattr(r, name), perm, buf)
            getattr(r, name)[:] = buf
        loops.state_pass(self.params, self.particles.rho, self._pr2, self._cs, self._vol)
        self._wall_density()
        self._fresh_at = self.steps

    def _wall_density(self) -> None:
        """mDBC: boundary densities (and their p/ρ², c, V) from the fluid at the ghost nodes."""
        if not self.mdbc:
            return
        p, c, g = self.particles, self.cells, self.cells.grid
        self.loops.mdbc_pass(self.params, p.x, p.z, p.vx, p.vz, p.row("ghost_x"), p.row("ghost_z"), p.rho,
                             p.kind, p.body, self._board_motion[4], self._pr2, self._cs, self._vol, c.cell_start,
                             g.x0, g.z0, 1.0 / g.cell, g.ncx, g.ncz, self._slip)

    def _sort(self) -> np.ndarray:
        p, c = self.particles, self.cells
        perm = c.sort(p.x, p.z)
        p.reorder(perm)
        gather(c.keys, perm, self._keys_sorted)  # cell keys in the new order
        return perm

    def volumes(self) -> np.ndarray:
        """Particle volumes m/ρ [m² per m width] as of the last refresh."""
        return self._vol

    def evaluate(self) -> Rates:
        """Sort the particles by cell, then compute every particle's rates."""
        p, c, prm, r = self.particles, self.cells, self.params, self.rates
        self._sort()  # the rates are about to be recomputed: no need to carry them along
        self._fresh_at = -1  # positions move after this: the next refresh must sort again
        loops.state_pass(prm, p.rho, self._pr2, self._cs, self._vol)
        self._wall_density()
        keys = self._keys_sorted
        txx, txz, tzz = self._tau
        if self.loops.uses_sps:
            self.loops.sps_pass(prm, p.x, p.z, p.vx, p.vz, p.rho, p.kind, c.cell_start, keys,
                                c.grid.ncx, txx, txz, tzz)
        r.a2max, r.dt_cv = self.loops.interact(prm, p.x, p.z, p.vx, p.vz, p.rho, p.kind, self._pr2,
                                               self._cs, self._vol, txx, txz, tzz, c.cell_start, keys,
                                               c.grid.ncx, r.ax, r.az, r.drho)
        self.evaluations += 1
        return r

    def move_boards(self, t: float) -> None:
        """Put every wavemaker board where its law has it at time t [s]."""
        if not self.boards:
            return
        m = self._board_motion
        for k, law in enumerate(self.boards):
            m[:, k] = 0.0
            if self._board_axis[k] == "flap":
                m[4, k] = law.angle(t)
                m[5, k] = law.angular_velocity(t)
                m[6, k], m[7, k] = law.hinge
            else:
                axis = 1 if self._board_axis[k] == "z" else 0  # row offset: x or z
                m[axis, k] = law.displacement(t)
                m[2 + axis, k] = law.velocity(t)
        p = self.particles
        integrators.move_boards(p.f, p.kind, p.body, *m)

    def time_step(self) -> float:
        """Δt from the last evaluation (eq 3-23) [s]."""
        return timestep.cfl_step(self.case.scheme.cfl, self.params.h, math.sqrt(self.rates.a2max),
                                 self.rates.dt_cv)

    # ------------------------------------------------------------------ schedule and run

    def add_callback(self, fn: Callable, interval: float) -> None:
        """Call ``fn(sim)`` at t = 0 and then every ``interval`` seconds of physical time."""
        if not interval > 0:
            raise ValueError(f"callback interval must be > 0 s, got {interval}")
        self.callbacks.append(Callback(fn, interval))

    def _due(self):
        for cb in self.callbacks:
            if self.t >= cb.next_t - 1e-12:
                cb.fn(self)
                while cb.next_t <= self.t + 1e-12:
                    cb.next_t += cb.interval

    def fluid_mass(self) -> float:
        """Total fluid mass [kg per m width]."""
        return self.particles.n_fluid * self.params.mass

    def run(self) -> "RunResult":
        """Advance to the end time, writing frames and calling callbacks; returns a summary.

        An unstable run stops at once: the state it reached is written as a last frame,
        ``run.json`` records the diagnosis, and :class:`~sphflume.watch.Unstable` is raised.
        """
        self.out_dir.mkdir(parents=True, exist_ok=True)
        writer = VtkWriter(self.out_dir) if self.write_vtk else None
        if writer:
            self.add_callback(lambda s: writer.write(s.t, s.particles, s.params), self.case.time.output_interval)
        gauges = WaveGauges(self, self.case.gauges, self.out_dir) if self.case.gauges else None
        if gauges:
            self.add_callback(gauges, self.case.interval("gauges"))
        c = self.case
        probes = PressureProbes(self, c.pressure_probes, self.out_dir) if c.pressure_probes or c.face_probes else None
        if probes:
            self.add_callback(probes, c.interval("pressure"))
        forces = ForceLog(self, c.forces, self.out_dir) if c.forces else None
        if forces:
            self.add_callback(forces, c.interval("force"))
        profiles = VelocityProfiles(self, c.velocity_profiles, self.out_dir) if c.velocity_profiles else None
        if profiles:
            self.add_callback(profiles, c.interval("velocity"))
        overtop = OvertoppingLog(self, c.overtopping, self.out_dir) if c.overtopping else None
        if overtop:
            self.add_callback(overtop, c.interval("overtopping"))
        boards = BoardLog(self.boards, self.out_dir) if self.boards else None
        if boards:
            self.add_callback(boards, min(0.01, self.case.time.output_interval))
        t_compile = time.perf_counter()
        self.evaluate()  # compiles the loops, outside the timed stepping
        compile_s = time.perf_counter() - t_compile
        status, diagnosis, details = "completed", "", {}
        wall0 = time.perf_counter()
        with _progress(self.progress, self.case.name, self.end_time) as bar:
            last_bar = 0.0
            try:
                self.watch.check(self.particles, 0.0, 0, math.inf)  # the initial state itself
                self._due()
                while self.t < self.end_time - 1e-12:
                    dt = self.integrator.step(self)
                    if self.damping:
                        self.damping(self.particles, dt)
                    self.t += dt
                    self.steps += 1
                    self.dt_min_seen = min(self.dt_min_seen, dt)
                    self.dt_max_seen = max(self.dt_max_seen, dt)
                    self.watch.check(self.particles, self.t, self.steps, dt)
                    self._due()
                    now = time.perf_counter()
                    if bar is not None and now - last_bar > 0.25:
                        last_bar = now
                        rate = self.steps / max(now - wall0, 1e-9)
                        bar.update(min(self.t, self.end_time), rate=f"{rate:,.0f} steps/s")
            except Unstable as err:
                status, diagnosis, details = "unstable", err.diagnosis, err.details
                if writer:
                    writer.write(self.t, self.particles, self.params)
            except KeyboardInterrupt:
                status, diagnosis = "interrupted", "stopped by the user"
            if bar is not None:
                bar.update(min(self.t, self.end_time), rate="")
        wall = time.perf_counter() - wall0
        for log in (gauges, probes, forces, boards, profiles, overtop):
            if log:
                log.close()
        if status == "completed" and writer and writer.frames[-1][0] < self.t - 1e-12 and \
                self.t - writer.frames[-1][0] > 0.5 * self.case.time.output_interval:
            writer.write(self.t, self.particles, self.params)
        result = RunResult(self._summary(status, diagnosis, details, wall, compile_s), self.out_dir)
        write_json(self.out_dir / "run.json", result.info)
        if status == "unstable":
            raise Unstable(diagnosis, details)
        return result

    def _summary(self, status, diagnosis, details, wall, compile_s) -> dict:
        p = self.particles
        return {
            "status": status,
            "diagnosis": diagnosis,
            "details": details,
            "case": self.case.model_dump(mode="json"),
            "versions": {"sphflume": __version__, "numba": numba.__version__, "numpy": np.__version__,
                         "python": sys.version.split()[0]},
            "machine": {"platform": platform.platform(), "cpus": os.cpu_count(), "threads": self.threads},
            "particles": {"fluid": p.n_fluid, "boundary": p.n_boundary, "total": p.n,
                          "boundary_layers": self.layers},
            "parameters": self.params._asdict(),
            "wavemakers": [b.describe() for b in self.boards],
            "gauges": [g.model_dump() for g in self.case.gauges],
            "pressure_probes": [g.model_dump() for g in self.case.pressure_probes],
            "forces": [g.model_dump() for g in self.case.forces],
            "t_end": self.t,
            "steps": self.steps,
            "force_evaluations": self.evaluations - 1,
            "dt": {"min": self.dt_min_seen if self.steps else None, "max": self.dt_max_seen if self.steps else None,
                   "mean": self.t / self.steps if self.steps else None},
            "max_density_variation": self.watch.max_density_variation,
            "compile_s": compile_s,
            "wall_s": wall,
            "particle_steps_per_s": p.n * self.steps / wall if wall > 0 else None,
        }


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


@dataclass
class RunResult:
    """What a run wrote: ``info`` (the run.json content) and the output folder."""
    info: dict
    out_dir: Path
    frames: list = field(default_factory=list)

    def __post_init__(self):
        pvd = self.out_dir / "particles.pvd"
        self.frames = read_pvd(pvd) if pvd.exists() else []

    def frame(self, k: int) -> dict:
        """Arrays of frame k (negative counts from the end)."""
        return read_vtu(self.frames[k][1])


def read_results(out_dir: str | Path) -> RunResult:
    """Open the results a run left in ``out_dir``."""
    import json
    out_dir = Path(out_dir)
    return RunResult(json.loads((out_dir / "run.json").read_text()), out_dir)
