"""Checks a validated case must pass before any particle is made, shared by ``sphflume check``
and every run: the named faces exist, every wavemaker's motion (its file read and checked)
keeps the board in the domain up to the end time, the end time is finite, and the particles
fit in this machine's memory (estimated from the lattice, before allocating).

Each failure is a :class:`~sphflume.setup.case.CaseError` naming the file, the key and why.
"""
from __future__ import annotations

import math
import os

import numpy as np

from sphflume.physics import kernels
from sphflume.setup import geometry, wavemakers
from sphflume.setup.case import Case, CaseError
from sphflume.setup.faces import check_faces

#: Bytes the model holds per particle (field rows and their reorder buffer, rates, state
#: arrays, cell keys, the lattice work arrays): measured 357 B as the growth of peak resident
#: memory over building and evaluating Hsiao & Lin at dx = 2.5 mm (427k particles, float64,
#: symplectic), rounded up. The count estimate itself is high by about 1.5×.
BYTES_PER_PARTICLE = 400

#: Samples of an analytic board motion over the run when its travel is checked.
TRAVEL_SAMPLES = 4001


def _layers(case: Case) -> int:
    return geometry.boundary_layers(case, kernels.get(case.scheme.kernel).SUPPORT)


def estimate_particles(case: Case) -> tuple[int, int]:
    """(fluid, boundary) particle counts, estimated from areas and perimeters without building
    the lattice: fluid = the regions' areas / (dx·dz) (still water counted over its whole
    extent, an upper bound); boundary = the solids' and boards' outlines × layers / spacing."""
    res = case.resolution
    dx, dz = res.dx, res.spacing_z
    (x0, x1), (z0, z1) = case.domain.x, case.domain.z
    fluid = 0.0
    for region in case.fluid_regions:
        (fx0, fx1), (fz0, fz1) = region.extent(case)
        w = max(0.0, min(fx1, x1) - max(fx0, x0))
        hgt = max(0.0, min(fz1, z1) - max(fz0, z0))
        fluid += w * hgt / (dx * dz)
    layers = _layers(case)
    outline = 0.0
    for solid in case.solids:
        (sx0, sx1), (sz0, sz1) = solid.extent()
        outline += 2.0 * ((sx1 - sx0) + (sz1 - sz0))  # the box around it: ≥ its outline
    for spec in [*case.wavemakers, *case.gates]:
        outline += 2.0 * (spec.z[1] - spec.z[0])
    boundary = outline * layers / min(dx, dz)
    return int(math.ceil(fluid)), int(math.ceil(boundary))


def available_memory() -> int:
    """Bytes of memory this machine can give a new process now (MemAvailable, else total)."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def check_memory(case: Case, force: bool = False) -> tuple[int, int]:
    """Refuse a case whose particles would not fit in memory (``force``: only estimate).
    Returns the estimated (fluid, boundary) counts."""
    nf, nb = estimate_particles(case)
    need = (nf + nb) * BYTES_PER_PARTICLE
    have = available_memory()
    if need > 0.8 * have and not force:
        raise CaseError(case.source, "resolution.dx",
                        f"about {nf + nb:,} particles at dx = {case.resolution.dx:g} m would need "
                        f"about {need / 2**30:.3g} GiB; this machine has {have / 2**30:.3g} GiB available "
                        "(a coarser dx, or --force to try anyway)")
    # the neighbour grid spans the domain in cells of one kernel support (≥ 2h), 4 bytes each and
    # their padding: a domain vastly larger than its water (a typing slip in domain.x) needs it all
    (x0, x1), (z0, z1) = case.domain.x, case.domain.z
    cell = 2.0 * case.resolution.h
    grid = 4.0 * ((x1 - x0) / cell + 4) * ((z1 - z0) / cell + 4)
    if grid > 0.8 * have and not force:
        raise CaseError(case.source, "domain", f"the domain {x1 - x0:.4g} m × {z1 - z0:.4g} m in cells of "
                        f"{cell:.3g} m would need about {grid / 2**30:.3g} GiB for its neighbour grid; this "
                        f"machine has {have / 2**30:.3g} GiB available (is domain.x or domain.z right?)")
    return nf, nb


def check_board_travel(case: Case, end_time: float) -> None:
    """Every piston and flap stays inside the domain from t = 0 to ``end_time`` [s] (each
    motion file is read here, so a missing or malformed file is reported before the run)."""
    # fluid may follow a board back past the domain edge by its boundary band (engine.watch)
    band = _layers(case) * case.resolution.dx
    x0, x1 = case.domain.x[0] - band, case.domain.x[1]
    for k, spec in enumerate(case.wavemakers):
        key = f"wavemakers[{k}]"
        try:
            law, axis = wavemakers.from_case(spec, case.fluid.gravity, case.source)
        except wavemakers.MotionFileError as err:
            raise CaseError(case.source, f"{key}.file", str(err)) from None
        t = np.linspace(0.0, end_time, TRAVEL_SAMPLES)
        table = getattr(law, "motion", law)
        if hasattr(table, "t"):  # a table: its own rows too, so no reversal is stepped over
            t = np.union1d(t, table.t[(table.t >= 0) & (table.t <= end_time)])
        if axis == "flap":
            theta = np.arctan(np.asarray(law.displacement(t), float) / law.arm)
            if not np.all(np.abs(theta) < math.radians(80.0)):
                i = int(np.argmax(np.abs(theta)))
                raise CaseError(case.source, f"{key}.file", f"the flap turns {math.degrees(theta[i]):.3g}° from "
                                f"the vertical at t = {t[i]:.4g} s (at most 80°)")
            continue
        face = spec.x + np.asarray(law.displacement(t), float)
        bad = (face < x0) | (face > x1) | ~np.isfinite(face)
        if bad.any():
            i = int(np.argmax(bad))
            raise CaseError(case.source, key, f"the board's face reaches x = {face[i]:.4g} m at t = {t[i]:.4g} s, "
                            f"outside the domain x = [{case.domain.x[0]:g}, {x1:g}] (and its {band:g} m boundary band)")


def preflight(case: Case, end_time: float | None = None, force: bool = False) -> dict:
    """All the checks above for a run of ``case`` to ``end_time`` [s] (default the case's);
    returns the estimate {fluid, boundary} particles."""
    end = case.time.end if end_time is None else end_time
    if not (math.isfinite(end) and end > 0):
        raise CaseError(case.source, "time.end", f"the end time must be a finite number of seconds > 0, got {end}")
    check_faces(case)
    check_board_travel(case, end)
    nf, nb = check_memory(case, force)
    return {"fluid": nf, "boundary": nb}


__all__ = ["preflight", "estimate_particles", "check_memory", "check_board_travel", "available_memory"]
