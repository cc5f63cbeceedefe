"""Gaussian kernel, 2D (Gingold & Monaghan 1977; SPHysics' kernel 1), cut at q = 3.

W(q) = αD [e^(−q²) − e^(−9) (10 − q²)]   for 0 ≤ q ≤ 3,   q = r/h,
αD = 1/(π h² (1 − 50.5 e^(−9)))

SPHysics cuts the Gaussian at q = 2, where it still holds 1.8 % of its mass (∫W = 0.982, a
density sum 1.8 % low). Here it is cut at q = 3 less the quadratic that makes both W and dW/dr
vanish there (a 1e-4 change inside), so that it is smooth at the edge, positive, monotone and
integrates to 1 exactly. The wider support means about 2.25 times the neighbours of the
q ≤ 2 kernels.
"""
import math

SUPPORT = 3.0
_E9 = math.exp(-9.0)
_NORM = 1.0 / (math.pi * (1.0 - 50.5 * _E9))


def w(r, h):
    """Kernel value W(r, h) [1/m²]."""
    q = r / h
    if q >= 3.0:
        return 0.0
    return _NORM / (h * h) * (math.exp(-q * q) - _E9 * (10.0 - q * q))


def f(r, h):
    """Gradient factor (1/r)·dW/dr [1/m⁴]; dW/dr = −2 αD q (e^(−q²) − e^(−9))/h³."""
    q = r / h
    if q >= 3.0:
        return 0.0
    return -2.0 * _NORM / (h * h * h * h) * (math.exp(-q * q) - _E9)
