"""Quadratic kernel, 2D (Johnson, Stryk & Beissel 1996; SPHysics' kernel 2).

W(q) = αD (¼ q² − q + 1)   for 0 ≤ q ≤ 2,   q = r/h,  αD = 3/(2π h²)

Its gradient never changes sign and grows monotonically towards q = 0 (unlike the cubic
spline's, which peaks at q = 2/3), which Johnson et al. chose it for in impact problems.
"""
import math

SUPPORT = 2.0


def w(r, h):
    """Kernel value W(r, h) [1/m²]."""
    q = r / h
    if q >= 2.0:
        return 0.0
    return 1.5 / (math.pi * h * h) * (0.25 * q * q - q + 1.0)


def f(r, h):
    """Gradient factor (1/r)·dW/dr [1/m⁴]; dW/dr = αD/h (q/2 − 1)."""
    q = r / h
    if q >= 2.0:
        return 0.0
    # (q/2 − 1)/r has a 1/r singularity at r = 0, where the pair term has dx = 0 anyway;
    # a particle's own term is never evaluated (the loops skip j = i)
    return 1.5 / (math.pi * h * h * h) * (0.5 * q - 1.0) / r
