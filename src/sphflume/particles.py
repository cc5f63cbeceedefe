"""Particle storage: one (fields × N) array so that a reorder by cell is one gather.

Rows 0…4 are x, z [m], vx, vz [m/s], ρ [kg/m³]; an integrator appends the rows it needs
(previous velocity and density for Verlet, the start-of-step state for symplectic).
``kind`` is 0 for fluid and 1 for boundary; ``pid`` is the particle's original index.
"""
from __future__ import annotations

import numpy as np

from .neighbours import gather, gather_rows

BASE_FIELDS = ("x", "z", "vx", "vz", "rho")


class ParticleSet:
    def __init__(self, x, z, vx, vz, rho, kind, dtype=np.float64, extra_fields=()):
        self.fields = BASE_FIELDS + tuple(extra_fields)
        n = x.size
        self.f = np.zeros((len(self.fields), n), dtype)
        for name, arr in zip(BASE_FIELDS, (x, z, vx, vz, rho)):
            self.f[self.fields.index(name)] = arr
        self.kind = np.ascontiguousarray(kind, np.int8)
        self.pid = np.arange(n, dtype=np.uint32)
        self._fbuf = np.empty_like(self.f)
        self._kbuf = np.empty_like(self.kind)
        self._pbuf = np.empty_like(self.pid)
        self.n_fluid = int((self.kind == 0).sum())
        self.n_boundary = n - self.n_fluid

    @property
    def n(self) -> int:
        return self.kind.size

    def row(self, name: str) -> np.ndarray:
        """A view of one field."""
        return self.f[self.fields.index(name)]

    x = property(lambda s: s.f[0])
    z = property(lambda s: s.f[1])
    vx = property(lambda s: s.f[2])
    vz = property(lambda s: s.f[3])
    rho = property(lambda s: s.f[4])

    def reorder(self, perm: np.ndarray) -> None:
        """Apply the permutation (new k ← old perm[k]) to every field."""
        gather_rows(self.f, perm, self._fbuf)
        self.f, self._fbuf = self._fbuf, self.f
        gather(self.kind, perm, self._kbuf)
        self.kind, self._kbuf = self._kbuf, self.kind
        gather(self.pid, perm, self._pbuf)
        self.pid, self._pbuf = self._pbuf, self.pid

    def in_original_order(self, name: str) -> np.ndarray:
        """A copy of a field in the particles' original order (as built from the case)."""
        out = np.empty(self.n, self.f.dtype)
        out[self.pid] = self.row(name)
        return out
