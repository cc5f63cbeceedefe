"""Particle storage: one (fields × N) array so that a reorder by cell is one gather.

Rows 0…4 are x, z [m], vx, vz [m/s], ρ [kg/m³]; an integrator appends the rows it needs
(previous velocity and density for Verlet, the start-of-step state for symplectic).
``kind`` is a :class:`Kind` (fluid, fixed or moving boundary); ``body`` is the wavemaker a
moving particle belongs to (else −1); ``solid`` the case solid a fixed boundary particle
belongs to (else −1); ``pid`` is the particle's original index. Rows x_ref,
z_ref keep each particle's initial position (a moving board's particles are placed from it).
"""
from __future__ import annotations

from enum import IntEnum

import numpy as np

from sphflume.engine.neighbours import gather, gather_rows

class Kind(IntEnum):
    """What a particle is. Stored as int8 in ``ParticleSet.kind``; the compiled loops compare
    against the plain ints ``FLUID``, ``FIXED``, ``MOVING`` below (Numba freezes them)."""
    FLUID = 0   # water
    FIXED = 1   # boundary particle of a fixed solid (tank, structure, beach)
    MOVING = 2  # boundary particle whose motion is prescribed (wavemaker board, gate)


FLUID, FIXED, MOVING = int(Kind.FLUID), int(Kind.FIXED), int(Kind.MOVING)

BASE_FIELDS = ("x", "z", "vx", "vz", "rho", "x_ref", "z_ref")
#: Rows of the base fields in ``ParticleSet.f``, and the first row of the extra fields (the
#: integrator's first, then the boundary treatment's): compile-time constants for the loops
#: that index f[row, i], derived from the layout, never written as numbers.
X, Z, VX, VZ, RHO, XREF, ZREF = (BASE_FIELDS.index(n) for n in ("x", "z", "vx", "vz", "rho", "x_ref", "z_ref"))
EXTRA0 = len(BASE_FIELDS)


class ParticleSet:
    def __init__(self, x, z, vx, vz, rho, kind, body=None, solid=None, dtype=np.float64, extra_fields=()):
        self.fields = BASE_FIELDS + tuple(extra_fields)
        n = x.size
        self.f = np.zeros((len(self.fields), n), dtype)
        for name, arr in zip(BASE_FIELDS, (x, z, vx, vz, rho, x, z)):
            self.f[self.fields.index(name)] = arr
        self.kind = np.ascontiguousarray(kind, np.int8)
        self.body = np.full(n, -1, np.int16) if body is None else np.ascontiguousarray(body, np.int16)
        self._bbuf = np.empty_like(self.body)
        self.solid = np.full(n, -1, np.int16) if solid is None else np.ascontiguousarray(solid, np.int16)
        self._sbuf = np.empty_like(self.solid)
        self.pid = np.arange(n, dtype=np.uint32)
        self._fbuf = np.empty_like(self.f)
        self._kbuf = np.empty_like(self.kind)
        self._pbuf = np.empty_like(self.pid)
        self.n_fluid = int((self.kind == FLUID).sum())
        self.n_boundary = n - self.n_fluid

    @property
    def n(self) -> int:
        return self.kind.size

    def row(self, name: str) -> np.ndarray:
        """A view of one field."""
        return self.f[self.index(name)]

    def index(self, name: str) -> int:
        """The row number of field ``name`` in ``f`` (for the compiled loops, which index rows)."""
        try:
            return self.fields.index(name)
        except ValueError:
            raise KeyError(f"no particle field '{name}' (fields: {', '.join(self.fields)})") from None

    @property
    def fluid(self) -> np.ndarray:
        """Mask of the fluid particles (in the current order)."""
        return self.kind == FLUID

    x = property(lambda s: s.f[X])
    z = property(lambda s: s.f[Z])
    vx = property(lambda s: s.f[VX])
    vz = property(lambda s: s.f[VZ])
    rho = property(lambda s: s.f[RHO])

    def reorder(self, perm: np.ndarray) -> None:
        """Apply the permutation (new k ← old perm[k]) to every field."""
        gather_rows(self.f, perm, self._fbuf)
        self.f, self._fbuf = self._fbuf, self.f
        gather(self.kind, perm, self._kbuf)
        self.kind, self._kbuf = self._kbuf, self.kind
        gather(self.pid, perm, self._pbuf)
        self.pid, self._pbuf = self._pbuf, self.pid
        gather(self.body, perm, self._bbuf)
        self.body, self._bbuf = self._bbuf, self.body
        gather(self.solid, perm, self._sbuf)
        self.solid, self._sbuf = self._sbuf, self.solid

    def in_original_order(self, name: str) -> np.ndarray:
        """A copy of a field in the particles' original order (as built from the case)."""
        out = np.empty(self.n, self.f.dtype)
        out[self.pid] = self.row(name)
        return out
