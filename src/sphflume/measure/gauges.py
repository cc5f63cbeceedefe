"""Wave gauges and pressure probes, sampled during the run and written as CSV time series.

Pressure probes: first-order consistent kernel interpolation of the particles' pressures
(``interpolation``: reproduces a linear field exactly even where the support is cut by a wall
or the free surface, where a Shepard ratio reads the mean of the part it sees). With mDBC
the sum runs over the boundary particles too (their pressure is the fluid's field extrapolated
through the wall, ``mdbc``); with DBC over the fluid only. A probe with Σ Vⱼ W < 0.05 (dry)
reads NaN. Points come from ``pressure_probes`` and from ``face_probes`` (``faces``).

Wave gauges: free-surface elevation at a given x.
Method: along the vertical through the gauge, the kernel-interpolated fluid fraction
φ(z) = Σⱼ Vⱼ W(|r − rⱼ|, h) over fluid particles is 1 inside the water and falls to 0 across
the free surface over about one smoothing length; the surface is the highest z where φ ≥ ½,
found on a grid of spacing dz/4 and refined by linear interpolation between its two points.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from sphflume.setup.case import CaseError
from sphflume.physics.mdbc import WET_MIN
from sphflume.io.output import CsvLog, read_series


class WaveGauges:
    """Gauges of a case, writing ``gauges.csv``: t [s], then the surface z [m] at each gauge."""

    def __init__(self, sim, gauges, folder: Path):
        self.names = [g.name for g in gauges]
        self.x = np.array([g.x for g in gauges], float)
        dz = sim.case.resolution.spacing_z
        z0, z1 = sim.case.domain.z
        self.zs = np.arange(z0, z1 + 0.25 * dz, 0.25 * dz)
        nz = self.zs.size
        self.px = np.repeat(self.x, nz)
        self.pz = np.tile(self.zs, self.x.size)
        self._w = np.zeros(self.px.size)
        self._wf = np.zeros(self.px.size)
        self.log = CsvLog(Path(folder) / "gauges.csv", self.names)

    def surface(self, sim) -> np.ndarray:
        """Surface elevation [m] at every gauge now (NaN where the gauge is dry)."""
        sim.refresh()  # cell order and volumes of the particles as they are now
        p, c, g = sim.particles, sim.cells, sim.cells.grid
        sim.loops.interpolate(sim.params, self.px, self.pz, p.x, p.z, p.kind, sim.volumes(),
                              p.rho, c.cell_start, g.x0, g.z0, 1.0 / g.cell, g.ncx, g.ncz,
                              self._w, self._wf)
        phi = self._w.reshape(self.x.size, self.zs.size)
        out = np.full(self.x.size, np.nan)
        for k in range(self.x.size):
            wet = np.nonzero(phi[k] >= 0.5)[0]
            if wet.size == 0:
                continue
            i = wet[-1]
            if i + 1 < self.zs.size:  # φ crosses ½ between zs[i] and zs[i+1]
                a, b = phi[k, i], phi[k, i + 1]
                out[k] = self.zs[i] + (a - 0.5) / (a - b) * (self.zs[i + 1] - self.zs[i])
            else:
                out[k] = self.zs[i]
        return out

    def __call__(self, sim) -> None:
        """Sample every gauge and append the row (flushed: a run that stops keeps it)."""
        self.log.row(sim.t, self.surface(sim), ".6f")

    def close(self) -> None:
        self.log.close()


class PressureProbes:
    """Pressure probes of a case, writing ``pressure.csv``: t [s], then p [Pa] at each probe."""

    def __init__(self, sim, probes, folder: Path):
        from sphflume.setup.faces import face_probe_points
        self.names = [pr.name for pr in probes]
        px, pz = [pr.x for pr in probes], [pr.z for pr in probes]
        for k in range(len(sim.case.face_probes)):
            names, fx, fz = face_probe_points(sim.case, k)
            self.names += names
            px += list(fx)
            pz += list(fz)
        (x0, x1), (z0, z1) = sim.case.domain.x, sim.case.domain.z
        for name, x, z in zip(self.names, px, pz):
            if not (x0 <= x <= x1 and z0 <= z <= z1):
                raise CaseError(sim.case.source, "face_probes", f"probe {name} at ({x:.4g}, {z:.4g}) is outside the domain")
        self.px = np.array(px, float)
        self.pz = np.array(pz, float)
        self.with_boundary = sim.mdbc
        self._out = np.zeros(self.px.size)
        self._p = np.zeros(sim.particles.n)
        self.log = CsvLog(Path(folder) / "pressure.csv", self.names)

    def pressure(self, sim) -> np.ndarray:
        """Pressure [Pa] at every probe now."""
        sim.refresh()
        p, c, g = sim.particles, sim.cells, sim.cells.grid
        sim.loops.pressure_field(sim.params, p.rho, self._p)
        sim.loops.interpolate_linear(sim.params, self.px, self.pz, p.x, p.z, p.kind, sim.volumes(),
                                     self._p, p.vx, p.vz, c.cell_start, g.x0, g.z0, 1.0 / g.cell, g.ncx,
                                     g.ncz, self.with_boundary, WET_MIN, self._out)
        return self._out.copy()

    def __call__(self, sim) -> None:
        """Sample every probe and append the row (flushed)."""
        self.log.row(sim.t, self.pressure(sim), ".3f")

    def close(self) -> None:
        self.log.close()


def read_gauges(path) -> tuple[list[str], np.ndarray]:
    """(gauge or probe names, rows t, v_1, v_2, …) from a gauges.csv or pressure.csv."""
    return read_series(path)
