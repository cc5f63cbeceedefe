"""Smoothing kernels (2D), one variant per module, chosen by name in the case file.

Each variant module defines plain scalar functions, free of arrays and decorators, so that
every backend can compile them (``numba.njit`` now, ``numba.cuda.jit(device=True)`` later):

- ``w(r, h)``: kernel value W(r, h) [1/m²];
- ``f(r, h)``: gradient factor F = (1/r)·dW/dr [1/m⁴], so that ∇ᵢWᵢⱼ = F·(xᵢ − xⱼ);
- ``SUPPORT``: the support radius in units of h (W = 0 for r ≥ SUPPORT·h).

SPHysics 2D's four kernels are all here: Gaussian (its 1), quadratic (2), cubic spline (3) and
Wendland C2, its "quintic" (5).
"""
from sphflume.physics.kernels import cubic_spline, gaussian, quadratic, wendland_c2

KERNELS = {
    "cubic_spline": cubic_spline,
    "wendland_c2": wendland_c2,
    "quadratic": quadratic,
    "gaussian": gaussian,
}


def get(name: str):
    """The kernel module registered as ``name``."""
    return KERNELS[name]
