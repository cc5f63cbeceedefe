"""Cell-linked neighbour search, rebuilt every step, with particles sorted by cell.

The grid has square cells of side support/REACH and REACH empty cells of padding on each
side, so the (2·REACH + 1)² block of cells around any particle is always inside the grid. Cells
are numbered row by row (``key = iz·ncx + ix``) and the particles are physically reordered
by key (a stable counting sort, linear in N): the 2·REACH + 1 cells of one grid row are then one
contiguous run of particles, and the pair loops read neighbours straight from memory,
without an index array.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba as nb
import numpy as np

JIT = dict(cache=True, error_model="numpy", nogil=True)

#: Cells per support radius. With cells of side support/REACH, the candidates of a particle
#: are the (2·REACH + 1)² cells around it. REACH = 2 scans 25 h² of area for a 4π h² support
#: instead of 36 h², but measured 5–7 % slower on the benchmark (more, shorter runs and a
#: 4× larger grid to sort), so it stays 1.
REACH = 1


@dataclass(frozen=True)
class Grid:
    """Cell grid: origin [m], cell size [m], cell counts including REACH cells of padding."""
    x0: float
    z0: float
    cell: float
    ncx: int
    ncz: int

    @classmethod
    def covering(cls, xmin, xmax, zmin, zmax, support_radius):
        """A grid over [xmin, xmax] × [zmin, zmax] whose REACH cells span ``support_radius``."""
        cell = float(support_radius) / REACH
        ncx = int(math.ceil((xmax - xmin) / cell)) + 2 * REACH + 1
        ncz = int(math.ceil((zmax - zmin) / cell)) + 2 * REACH + 1
        return cls(xmin - REACH * cell, zmin - REACH * cell, cell, ncx, ncz)

    @property
    def ncells(self):
        return self.ncx * self.ncz


@nb.njit(parallel=True, **JIT)
def cell_keys(x, z, x0, z0, inv_cell, ncx, ncz, keys):
    """Cell key of every particle; particles outside the grid are clamped to its edge cells
    (the stability watch stops such a run; the clamp only keeps the search in bounds)."""
    for i in nb.prange(x.size):
        ix = int(math.floor((x[i] - x0) * inv_cell))
        iz = int(math.floor((z[i] - z0) * inv_cell))
        ix = min(max(ix, REACH), ncx - 1 - REACH)
        iz = min(max(iz, REACH), ncz - 1 - REACH)
        keys[i] = np.uint32(iz * ncx + ix)


@nb.njit(**JIT)
def counting_sort(keys, ncells, cell_start, perm):
    """Stable counting sort of ``keys``: ``perm`` lists particles in key order and
    ``cell_start[c]:cell_start[c+1]`` is the run of cell c in that order."""
    cell_start[:] = 0
    for i in range(keys.size):
        cell_start[keys[i] + 1] += 1
    for c in range(ncells):
        cell_start[c + 1] += cell_start[c]
    fill = cell_start[:-1].copy()
    for i in range(keys.size):
        k = keys[i]
        perm[fill[k]] = i
        fill[k] += 1


@nb.njit(parallel=True, **JIT)
def gather_rows(src, perm, dst):
    """dst[:, k] = src[:, perm[k]] for a (fields × N) array."""
    nf = src.shape[0]
    for k in nb.prange(perm.size):
        p = perm[k]
        for f in range(nf):
            dst[f, k] = src[f, p]


@nb.njit(parallel=True, **JIT)
def gather(src, perm, dst):
    """dst[k] = src[perm[k]]."""
    for k in nb.prange(perm.size):
        dst[k] = src[perm[k]]


class CellList:
    """Reusable buffers for sorting N particles into a grid."""

    def __init__(self, grid: Grid, n: int):
        self.grid = grid
        self.keys = np.empty(n, np.uint32)
        self.perm = np.empty(n, np.uint32)
        self.cell_start = np.zeros(grid.ncells + 1, np.uint32)

    def sort(self, x, z):
        """Compute the cell order of the particles at (x, z); returns the permutation."""
        g = self.grid
        cell_keys(x, z, g.x0, g.z0, 1.0 / g.cell, g.ncx, g.ncz, self.keys)
        counting_sort(self.keys, g.ncells, self.cell_start, self.perm)
        return self.perm


def brute_force_pairs(x, z, radius):
    """All pairs (i, j), i ≠ j, closer than ``radius``: a reference for the tests, O(N²)."""
    dx = x[:, None] - x[None, :]
    dz = z[:, None] - z[None, :]
    close = dx * dx + dz * dz < radius * radius
    np.fill_diagonal(close, False)
    return {(int(i), int(j)) for i, j in zip(*np.nonzero(close))}
