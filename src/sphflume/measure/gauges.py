"""Wave gauges and pressure probes, sampled during the run and written as CSV time series.

Pressure probes: first-order consistent kernel interpolation of the particles' pressures
(``interpolation``: reproduces a linear field exactly even where the support is cut by a wall
or the free surface, where a Shepard ratio reads the mean of the part it sees). Where the
boundary treatment says so (mDBC) the sum runs over the boundary particles too (their pressure
is the fluid's field extrapolated through the wall); with DBC over the fluid only. A probe with Σ Vⱼ W < 0.05 (dry)
reads NaN. Points come from ``pressure_probes`` and from ``face_probes`` (``faces``).

Wave gauges: free-surface elevation or water thickness at a given x.
Method: along the vertical through the gauge, the kernel-interpolated fluid fraction
φ(z) = Σⱼ Vⱼ W(|r − rⱼ|, h) over fluid particles is 1 inside the water and falls to 0 across
the free surface over about one smoothing length; the surface is the highest z where φ ≥ ½,
found on a grid of spacing dz/4 and refined by linear interpolation between its two points.
The thickness is ∫ φ dz over the whole vertical (the grid reaches a kernel support below the
domain, so the bed cuts no particle's kernel): Σⱼ Vⱼ ∫W dz, the fluid volume per unit area over
the gauge — the depth of a whole column, and no more than the water itself where a jet passes over
air (the surface reading then gives the jet's top).
"""
from __future__ import annotations


import numpy as np

from sphflume.io.output import read_series
from sphflume.measure.base import Measurement
from sphflume.setup.case import CaseError


class WaveGauges(Measurement):
    """Gauges of a case, writing ``gauges.csv``: t [s], then the surface z [m] at each gauge."""
    name = "gauges"
    needs_refresh = True

    @classmethod
    def wanted(cls, case):
        return bool(case.gauges)

    def __init__(self, model, case, folder):
        super().__init__(model, case, folder)
        self.interval = case.interval("gauges")
        gauges = case.gauges
        self.names = [g.name for g in gauges]
        self.x = np.array([g.x for g in gauges], float)
        self.thickness = np.array([g.reading == "thickness" for g in gauges], bool)
        dz = case.resolution.spacing_z
        z0, z1 = case.domain.z
        if self.thickness.any():  # a particle's kernel below the domain's floor still counts
            z0 -= model.loops.support * model.params.h
        self.zs = np.arange(z0, z1 + 0.25 * dz, 0.25 * dz)
        nz = self.zs.size
        self.px = np.repeat(self.x, nz)
        self.pz = np.tile(self.zs, self.x.size)
        self.log = folder.csv("gauges.csv", self.names)

    def surface(self, model) -> np.ndarray:
        """Every gauge's reading now [m]: its surface elevation (NaN where it is dry) or its water
        thickness (0 where it is dry)."""
        phi = model.interpolate(self.px, self.pz, ("fraction",))["fraction"].reshape(self.x.size, self.zs.size)
        out = np.full(self.x.size, np.nan)
        for k in range(self.x.size):
            if self.thickness[k]:
                out[k] = np.trapezoid(phi[k], self.zs)
                continue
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

    def sample(self, model, t: float) -> None:
        """Sample every gauge and append the row (flushed: a run that stops keeps it)."""
        self.log.row(t, self.surface(model), ".6f")

    def close(self, model, t, status) -> None:
        self.log.close()


class PressureProbes(Measurement):
    """Pressure probes of a case, writing ``pressure.csv``: t [s], then p [Pa] at each probe."""
    name = "pressure"
    needs_refresh = True

    @classmethod
    def wanted(cls, case):
        return bool(case.pressure_probes or case.face_probes)

    def __init__(self, model, case, folder):
        from sphflume.setup.faces import face_probe_points
        super().__init__(model, case, folder)
        self.interval = case.interval("pressure")
        probes = case.pressure_probes
        self.names = [pr.name for pr in probes]
        px, pz = [pr.x for pr in probes], [pr.z for pr in probes]
        for k in range(len(case.face_probes)):
            names, fx, fz = face_probe_points(case, k)
            self.names += names
            px += list(fx)
            pz += list(fz)
        (x0, x1), (z0, z1) = case.domain.x, case.domain.z
        for name, x, z in zip(self.names, px, pz):
            if not (x0 <= x <= x1 and z0 <= z <= z1):
                raise CaseError(case.source, "face_probes", f"probe {name} at ({x:.4g}, {z:.4g}) is outside the domain")
        self.px = np.array(px, float)
        self.pz = np.array(pz, float)
        self.log = folder.csv("pressure.csv", self.names)

    def pressure(self, model) -> np.ndarray:
        """Pressure [Pa] at every probe now."""
        return model.interpolate(self.px, self.pz, ("pressure",))["pressure"]

    def sample(self, model, t: float) -> None:
        """Sample every probe and append the row (flushed)."""
        self.log.row(t, self.pressure(model), ".3f")

    def close(self, model, t, status) -> None:
        self.log.close()


def read_gauges(path) -> tuple[list[str], np.ndarray]:
    """(gauge or probe names, rows t, v_1, v_2, …) from a gauges.csv or pressure.csv."""
    return read_series(path)
