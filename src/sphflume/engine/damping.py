"""Damping zones: a numerical absorbing beach at the end of a flume.

Inside a zone the fluid's velocity relaxes towards rest at a rate that grows with the square of
the distance into it (the passive absorption of Altomare et al. 2017, Coastal Eng. 127, as
DualSPHysics' damping zones):

    v ← v · max(0, 1 − Δt β ξ²),   ξ = clamp((x − x_start)/(x_end − x_start), 0, 1)

β [1/s] is the full rate reached at x_end (and beyond it). A zone may point either way along
the flume: x_end < x_start damps towards the left. Waves entering a zone of one to two
wavelengths are taken up with a few per cent reflected; the zone removes momentum, not mass,
so the water in it stays where it is.
"""
from __future__ import annotations

import numba as nb
import numpy as np
from sphflume.engine.particles import FLUID, X

OPTS = dict(error_model="numpy", nogil=True, cache=True)


def factor(x, x_start, x_end, beta, dt):
    """Velocity factor [-] for a particle at x [m] over a step dt [s]."""
    xi = (x - x_start) / (x_end - x_start)
    if xi <= 0.0:
        return 1.0
    if xi > 1.0:
        xi = 1.0
    return max(0.0, 1.0 - dt * beta * xi * xi)


_factor = nb.njit(**OPTS)(factor)


@nb.njit(parallel=True, **OPTS)
def apply(f, rows, kind, x_start, x_end, beta, dt):
    """Damp the velocity rows ``rows`` [m/s] of the state f (row X: x [m]) of the fluid particles
    in every zone k (x_start[k] → x_end[k] [m], rate beta[k] [1/s]) over one step dt [s]."""
    for i in nb.prange(kind.size):
        if kind[i] != FLUID:
            continue
        c = 1.0
        for k in range(x_start.size):
            c *= _factor(f[X, i], x_start[k], x_end[k], beta[k], dt)
        if c != 1.0:
            for r in rows:
                f[r, i] *= c


class DampingZones:
    """The case's damping zones, applied after every time step to the velocity rows ``rows``
    of the particle state (the current velocity, and the leapfrog's previous one with Verlet,
    which would otherwise carry the undamped velocity into the next step)."""

    def __init__(self, zones, rows):
        self.rows = np.array(rows, np.int64)
        self.x_start = np.array([z.x[0] for z in zones], float)
        self.x_end = np.array([z.x[1] for z in zones], float)
        self.beta = np.array([z.strength for z in zones], float)

    def __call__(self, particles, dt: float) -> None:
        apply(particles.f, self.rows, particles.kind, self.x_start, self.x_end, self.beta, dt)
