"""SPHysics 2D runs read back: their PART files become sphflume frames (ParaView,
``read_results``), and sphflume's measurements — a case's gauges, pressure probes, forces (both
methods), velocity profiles, overtopping, runup — or the thesis' appendix-A extraction run on
them, as on a run of sphflume's own (the thesis' appendix A did this with hand-written C++).

    sphysics(folder, out_dir, case=None, extract=None)  →  io.results.Run

Every measurement samples every PART file (a measurement's own interval does not apply: the
frames are what there is). With a case, the particles of each frame are put in the case's model
(``Model.load_frame``): the case must give the run's h, c0, ρ0 and γ, which is checked on the
first frame (the file's pressures against the equation of state of its densities).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from sphflume import measure
from sphflume.engine.loops import pressure_field
from sphflume.engine.model import Model
from sphflume.engine.particles import FLUID, ParticleSet
from sphflume.io.folder import RunFolder
from sphflume.io.output import write_json
from sphflume.io.results import Run
from sphflume.io.sphysics import Extraction, SPHysicsError, SPHysicsRun
from sphflume.measure import extraction
from sphflume.setup.case import Case, CaseError

#: largest relative misfit of the file's pressures to the case's equation of state
PRESSURE_MISFIT = 1e-3


def _eos_check(case: Case, model: Model, cols: dict, fluid: np.ndarray, path) -> None:
    rho, p = np.ascontiguousarray(cols["rho"][fluid]), cols["p"][fluid]
    prm = model.params
    mine = np.empty_like(rho)
    pressure_field(prm, rho, mine)
    scale = max(np.abs(p).max(), 1.0)
    misfit = np.abs(mine - p).max() / scale
    if misfit > PRESSURE_MISFIT:
        s = (rho / prm.rho0) ** prm.gamma - 1.0
        ok = np.abs(s) > 1e-6
        b = float(np.dot(s[ok], p[ok]) / np.dot(s[ok], s[ok])) if ok.any() else float("nan")
        c0 = math.sqrt(b * prm.gamma / prm.rho0) if b > 0 else float("nan")
        raise CaseError(case.source, "eos", f"the SPHysics run's pressures ({path}) are not the case's equation "
                        f"of state of their densities (misfit {misfit:.1%}); they fit c0 = {c0:.4g} m/s "
                        f"(γ = {prm.gamma:g}, ρ0 = {prm.rho0:g}): set eos.c0 = {c0:.4g}")


def remeasure(run_dir, out_dir, case: Case | None = None, every: int = 1, overwrite: bool = False) -> Run:
    """A finished sphflume run's particle frames measured again in the folder ``out_dir``, by the
    measurements of ``case`` (default: the run's own case), every ``every``-th frame: a gauge, a
    probe, a force or an overtopping line added after the run, read at the frames' interval. The
    case must have the run's particles (spacing, geometry: its particle mass is used) and a
    boundary treatment that a frame can give (dbc, repulsive, mdbc without the laminar bed
    layer, whose memories a frame does not hold). No frames are written: the
    run's are there. run.json keeps the run's steps and wall time, and takes the largest density
    variation from the frames (the run's own record has every step's)."""
    from sphflume.experiments.common import case_of
    run = Run(run_dir)
    if not run.frames:
        raise ValueError(f"{run.folder}: the run wrote no particle frames (particles.pvd) to measure")
    case = case if case is not None else case_of(run)
    out = RunFolder(out_dir)
    out.claim("overwrite" if overwrite else "new")
    model = Model(case)
    mass = model.params.mass
    d = model.describe()
    # what the run recorded of itself (steps, wall time, machine) is kept; the measurements and
    # the particles are this folder's
    kept = {k: v for k, v in run.info.items() if k in ("steps", "wall_s", "machine", "versions", "end_time")}
    info = {**kept, "status": "running", "case": case.model_dump(mode="json"), "particles": d["particles"],
            "parameters": d["parameters"], "source": {"run": str(run.folder.resolve()), "run_status":
                                                      run.info.get("status"), "frames": len(run.frames), "every": every}}
    write_json(out / "run.json", info)

    def frames():
        for k in range(0, len(run.frames), every):
            f = run.frame(k)
            pts, v = f["points"], f["velocity"]
            if pts.shape[0] != model.particles.n:
                raise ValueError(f"{run.frames[k][1]}: {pts.shape[0]} particles, the case builds "
                                 f"{model.particles.n}: not the run's resolution or geometry")
            yield run.frames[k][0], (pts[:, 0], pts[:, 2], v[:, 0], v[:, 2], f["density"], f["type"], mass, True)

    # the frames are the run's own: not written again (nor the board, whose record the run has)
    # the density peak is the frames' (a run's own record checks every step)
    return _measure_frames(model, case, out, info, frames(), {"wavemakers", "frames"}, density_peak=True)


def _measure_frames(model: Model | None, case: Case | None, out: RunFolder, info: dict, frames, skip=(),
                    extras=(), density_peak: bool = False) -> Run:
    """Load each (t, load_frame's arguments) of ``frames`` into the model and sample the case's
    measurements on it (none without a model: the frames' own side effects are the output);
    run.json says how it ended, with ``extras`` among its measurements."""
    ms = measure.build(model, case, out, skip=skip) if model is not None else []
    direct = model is not None and any(f.method == "boundary" for f in case.forces)
    n, t, worst = 0, 0.0, 0.0
    try:
        for t, state in frames:
            n += 1
            if model is None:
                continue
            x, z, vx, vz, rho, kind, mass, case_order = state
            model.load_frame(*(np.ascontiguousarray(a, np.float64) for a in (x, z, vx, vz, rho)), kind, mass,
                             t=t, case_order=case_order)
            if direct:
                model.evaluate()  # the boundary particles' reactions to this state
            model.refresh()
            # the density record of frames holds each frame's own fluid variation (no steps between),
            # read from the model's arrays: a refresh sorts them, and the frame's may be shared
            p, w = model.particles, model.watch
            fl = p.kind == FLUID
            w.since_sample = w.density_variation = float(np.abs(p.rho[fl] / w.rho0 - 1.0).max()) if fl.any() else 0.0
            if density_peak and fl.any() and w.density_variation > worst:  # run.json's, from the frames
                worst = info["max_density_variation"] = w.density_variation
                info["max_density_time"] = t
            for m in ms:
                m.sample(model, t)
    except BaseException as err:
        write_json(out / "run.json", {**info, "status": "failed", "diagnosis": f"{type(err).__name__}: {err}"})
        raise
    finally:
        for m in ms:
            m.close(model, t, "completed")
        out.release()
    info.update(status="completed", frames=n, t_end=t, measurements=[m.name for m in ms] + list(extras))
    write_json(out / "run.json", info)
    return Run(out.path)


def sphysics(folder, out_dir, case: Case | None = None, extract=None, nb: int | None = None,
             nbf: int | None = None, overwrite: bool = False) -> Run:
    """Read the SPHysics 2D run in ``folder`` into the sphflume run folder ``out_dir``: its frames,
    the case's measurements (if ``case``) and the appendix-A extraction of the input file
    ``extract`` (``extract_Cx=<centre>.csv`` per column). Returns the run."""
    run = SPHysicsRun.open(folder, nb, nbf)
    ex = Extraction.read(extract) if extract is not None else None
    if ex is not None:
        if ex.nb != run.nb:
            raise SPHysicsError(extract, f"nb = {ex.nb} boundary particles, the run's is {run.nb}")
        if ex.num_part > len(run.parts):
            raise SPHysicsError(extract, f"num_part = {ex.num_part}, the run has {len(run.parts)} PART files")
    out = RunFolder(out_dir)
    out.claim("overwrite" if overwrite else "new")
    source = {"sphysics": str(Path(folder).resolve()), "part_files": len(run.parts), "nb": run.nb, "nbf": run.nbf}
    info = {"status": "running", "source": source,
            "case": case.model_dump(mode="json") if case is not None else {"name": "sphysics"}}
    write_json(out / "run.json", info)
    model = Model(case) if case is not None else None
    writer = out.vtk() if case is None else None
    logs = []
    if ex is not None:
        logs = [out.csv(f"extract_Cx={c:g}.csv", extraction.column_names(ex)) for c in ex.centres()]

    def frames():
        """Each PART file as load_frame's arguments (with a case), its VTK frame written (without one)
        and its appendix-A extraction rows logged (with an extraction input)."""
        for k, (t, cols) in enumerate(run.frames()):
            n = cols["x"].size
            kind = run.kinds(n)
            fluid = kind == FLUID
            part_no = k if run.initial is not None else k + 1  # 0: IPART; the extraction reads PART 1…num_part
            if ex is not None and 1 <= part_no <= ex.num_part:
                rows = extraction.sample(ex, cols["x"][run.nb:], cols["z"][run.nb:], cols["u"][run.nb:],
                                         cols["p"][run.nb:])
                for log, row in zip(logs, rows):
                    log.row(t, row, ".6g")
            if model is None:
                writer.write(t, ParticleSet(cols["x"], cols["z"], cols["u"], cols["w"], cols["rho"], kind), cols["p"])
                yield t, None
                continue
            if k == 0:
                _eos_check(case, model, cols, fluid, run.initial or run.parts[0])
            yield t, (cols["x"], cols["z"], cols["u"], cols["w"], cols["rho"], kind, float(np.median(cols["m"][fluid])),
                   False)

    try:
        return _measure_frames(model, case, out, info, frames(), {"wavemakers"}, ["extraction"] * (ex is not None))
    finally:
        for log in logs:
            log.close()
