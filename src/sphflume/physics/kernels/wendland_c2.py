"""Wendland C2 kernel, 2D (Wendland 1995; the quintic kernel of SPHysics and DualSPHysics).

W(q) = αD (1 − q/2)⁴ (2q + 1)   for 0 ≤ q ≤ 2,   q = r/h,  αD = 7/(4π h²)
"""
import math

SUPPORT = 2.0


def w(r, h):
    """Kernel value W(r, h) [1/m²]."""
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return 7.0 / (4.0 * math.pi * h * h) * t * t * t * t * (2.0 * q + 1.0)


def f(r, h):
    """Gradient factor (1/r)·dW/dr [1/m⁴]; dW/dr = −5 αD/h q (1 − q/2)³."""
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return -5.0 * 7.0 / (4.0 * math.pi * h * h * h * h) * t * t * t
