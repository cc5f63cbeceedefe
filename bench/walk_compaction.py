"""The neighbour walk's support test with and without its branch, on a stand-alone loop.

A lattice of 80,000 particles (dx 0.005, h = 2dx, cells of 2h, sorted by cell), jittered by
±a·dx, each particle given a random velocity of ±0.3 m/s; one small visit (Wendland C2 weight
and gradient with Monaghan's Π) per neighbour. Two walks:

- ``branchy``: test r² < r²max and visit in one loop (as ``engine.loops.neighbour_walk``);
- ``compact``: per grid row, write every candidate's index into the thread's scratch row and
  advance the count by the test's outcome (no branch), then visit the list.

Prints the median of 9 calls [ms] and the sum of the results (equal to round-off) for each.
Measured (bench/RESULTS.md, 2026-12-24): here the compacted walk is 18–45 % faster. In the
real pair loop of Hsiao & Lin at the thesis' spacing, the same compaction was about 33 % slower.

    python bench/walk_compaction.py
"""
import math
import time

import numba as nb
import numpy as np

nb.set_num_threads(2)
OPTS = dict(error_model="numpy", nogil=True, fastmath={"arcp", "contract", "reassoc", "nsz"})
DX = 0.005
H = 2 * DX
SUPPORT = 2 * H
X, Z = np.meshgrid(np.arange(400) * DX, np.arange(200) * DX)


def lattice(jitter):
    """Positions jittered by ±jitter·dx, sorted by cell; velocities; keys; cell starts; ncx."""
    rng = np.random.default_rng(1)
    x = X.ravel() + jitter * DX * rng.uniform(-1, 1, X.size)
    z = Z.ravel() + jitter * DX * rng.uniform(-1, 1, X.size)
    gx = gz = -2 * SUPPORT
    ncx = int((x.max() - gx) / SUPPORT) + 3
    ncz = int((z.max() - gz) / SUPPORT) + 3
    keys = np.floor((z - gz) / SUPPORT).astype(np.int64) * ncx + np.floor((x - gx) / SUPPORT).astype(np.int64)
    o = np.argsort(keys, kind="stable")
    x, z, keys = x[o], z[o], keys[o]
    starts = np.searchsorted(keys, np.arange(ncx * ncz + 1)).astype(np.int64)
    return x, z, rng.uniform(-0.3, 0.3, x.size), rng.uniform(-0.3, 0.3, x.size), keys, starts, ncx


@nb.njit(inline="always", **OPTS)
def visit(acc, j, ddx, ddz, r2, vxi, vzi, vx, vz, h):
    r = math.sqrt(r2)
    q = r / h
    t = 1 - 0.5 * q
    f = -5 * q * t * t * t / (h * h) / (r + 1e-12)
    vr = min((vxi - vx[j]) * ddx + (vzi - vz[j]) * ddz, 0.0)
    pi = vr * h / (r2 + 0.01 * h * h)
    return acc[0] + t * t * t * t * (1 + 2 * q), acc[1] + f * ddx * (1 + pi), acc[2] + f * ddz * (1 + pi)


@nb.njit(parallel=True, **OPTS)
def branchy(x, z, vx, vz, keys, starts, ncx, h, r2max, out):
    for i in nb.prange(x.size):
        cz = keys[i] // ncx
        cx = keys[i] - cz * ncx
        acc = (0.0, 0.0, 0.0)
        for rz in range(-1, 2):
            row = (cz + rz) * ncx + cx
            for j in range(starts[row - 1], starts[row + 2]):
                ddx = x[i] - x[j]
                ddz = z[i] - z[j]
                r2 = ddx * ddx + ddz * ddz
                if r2 >= r2max or j == i:
                    continue
                acc = visit(acc, j, ddx, ddz, r2, vx[i], vz[i], vx, vz, h)
        out[i] = acc[0] + acc[1] + acc[2]


@nb.njit(parallel=True, **OPTS)
def compact(x, z, vx, vz, keys, starts, ncx, h, r2max, out):
    buf = np.empty((nb.config.NUMBA_NUM_THREADS, 256), np.int64)
    for i in nb.prange(x.size):
        t = nb.get_thread_id()
        cz = keys[i] // ncx
        cx = keys[i] - cz * ncx
        acc = (0.0, 0.0, 0.0)
        for rz in range(-1, 2):
            row = (cz + rz) * ncx + cx
            n = 0
            for j in range(starts[row - 1], starts[row + 2]):
                ddx = x[i] - x[j]
                ddz = z[i] - z[j]
                buf[t, n] = j
                n += (ddx * ddx + ddz * ddz < r2max) & (j != i)
            for k in range(n):
                j = buf[t, k]
                ddx = x[i] - x[j]
                ddz = z[i] - z[j]
                acc = visit(acc, j, ddx, ddz, ddx * ddx + ddz * ddz, vx[i], vz[i], vx, vz, h)
        out[i] = acc[0] + acc[1] + acc[2]


for jitter in (0.0, 0.2):
    args = lattice(jitter)
    out = np.zeros(args[0].size)
    row = {}
    for walk in (branchy, compact):
        walk(*args, H, SUPPORT * SUPPORT, out)
        times = []
        for _ in range(9):
            t0 = time.perf_counter()
            walk(*args, H, SUPPORT * SUPPORT, out)
            times.append(time.perf_counter() - t0)
        row[walk.__name__] = (round(1e3 * sorted(times)[4], 2), float(out.sum()))
    print(f"jitter ±{jitter} dx:", row)
