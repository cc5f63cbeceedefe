"""Runup gauges: how far up a slope or a wall the water reaches, sampled during the run.

A runup gauge is a chain of named faces of one solid, seaward first (``setup.faces.runup_chain``).
A point of the chain is wet where a fluid particle lies within ``wet`` [m] of it (measured along
the face's normal, from a spacing behind the wall line out to ``wet``, and projecting inside the
face). The wet run starts at the lowest wet point of the chain and goes on along it while no dry
stretch is longer than ``gap`` [m] (a film that misses one particle is still a film; a drop
thrown ahead of the tongue is not runup). Its far end is the wet tip; the runup elevation is the
highest point of the chain inside the run, so a wave that overtops a seawall's crest and runs
down the back reads the crest.

Particle positions alone decide it (no interpolation): a sample needs no sort.
"""
from __future__ import annotations


import numpy as np

from sphflume.engine.particles import FLUID
from sphflume.measure.base import Measurement
from sphflume.setup.faces import runup_chain


def wet_run(s: np.ndarray, gap: float) -> tuple[float, float]:
    """(start, end) [m along the chain] of the wet run: from the smallest wet abscissa in ``s``
    on while successive wet abscissae are at most ``gap`` apart; (NaN, NaN) when none is wet."""
    if s.size == 0:
        return float("nan"), float("nan")
    s = np.sort(s)
    breaks = np.flatnonzero(np.diff(s) > gap)
    return float(s[0]), float(s[breaks[0]] if breaks.size else s[-1])


def chain_abscissae(chain, x: np.ndarray, z: np.ndarray, wet: float, behind: float) -> np.ndarray:
    """Arc lengths [m] along ``chain`` (a list of ``Face``) of the points (x, z) that wet it:
    within ``wet`` in front of a face, or ``behind`` behind it, and projecting onto it."""
    out, s0 = [], 0.0
    for f in chain:
        rx, rz = x - f.a[0], z - f.a[1]
        along = rx * f.t[0] + rz * f.t[1]
        off = rx * f.n[0] + rz * f.n[1]
        on = (along >= 0.0) & (along <= f.length) & (off <= wet) & (off >= -behind)
        out.append(s0 + along[on])
        s0 += f.length
    return np.concatenate(out) if out else np.zeros(0)


def chain_point(chain, s: float) -> tuple[float, float]:
    """(x, z) [m] at arc length s along the chain."""
    for f in chain:
        if s <= f.length + 1e-12:
            px, pz = f.point_at(s)
            return float(px), float(pz)
        s -= f.length
    return float(chain[-1].b[0]), float(chain[-1].b[1])


def highest_on(chain, s0: float, s1: float) -> float:
    """Highest z [m] of the chain between arc lengths s0 and s1 (at an end or a vertex)."""
    zs = [chain_point(chain, s0)[1], chain_point(chain, s1)[1]]
    acc = 0.0
    for f in chain[:-1]:
        acc += f.length
        if s0 < acc < s1:
            zs.append(float(f.b[1]))
    return max(zs)


class RunupLog(Measurement):
    """Writes ``runup.csv``: t [s], then ``{name}_z`` (elevation of the highest wet point [m])
    and ``{name}_x`` (x of the wet tip [m]) per gauge; NaN while the chain is dry."""
    name = "runup"

    @classmethod
    def wanted(cls, case):
        return bool(case.runup)

    def __init__(self, model, case, folder):
        super().__init__(model, case, folder)
        self.interval = case.interval("runup")
        dx = case.resolution.dx
        self.names = [g.name for g in case.runup]
        self.chains = [runup_chain(case, k) for k in range(len(case.runup))]
        # DBC holds the water about 1.2 h off the wall (measured: a runup film 2.4 dx off a 1:2
        # slope at h = 2dx), mDBC half a spacing: 2h counts both as wet
        self.wet = [g.wet if g.wet is not None else 2.0 * case.resolution.h for g in case.runup]
        self.gap = [g.gap if g.gap is not None else 2.0 * dx for g in case.runup]
        self.behind = dx  # a particle pressed a little through the wall line still wets it
        self.log = folder.csv("runup.csv", [f"{n}_{c}" for n in self.names for c in ("z", "x")])

    def tips(self, model) -> np.ndarray:
        """[z, x] of every gauge's wet tip now, as one flat array (NaN where dry)."""
        p = model.particles
        fl = p.kind == FLUID
        x, z = p.x[fl], p.z[fl]
        out = []
        for chain, wet, gap in zip(self.chains, self.wet, self.gap):
            s = chain_abscissae(chain, x, z, wet, self.behind)
            s0, s1 = wet_run(s, gap)
            if np.isnan(s0):
                out += [np.nan, np.nan]
            else:
                out += [highest_on(chain, s0, s1), chain_point(chain, s1)[0]]
        return np.array(out)

    def sample(self, model, t: float) -> None:
        self.log.row(t, self.tips(model), ".6g")

    def close(self, model, t, status) -> None:
        self.log.close()
