"""Cubic B-spline kernel, 2D (Monaghan & Lattanzio 1985; SPHysics' kernel 1).

W(q) = αD (1 − 3/2 q² + 3/4 q³)   for 0 ≤ q < 1
W(q) = αD ¼ (2 − q)³             for 1 ≤ q < 2,   q = r/h,  αD = 10/(7π h²)
"""
import math

SUPPORT = 2.0


def w(r, h):
    """Kernel value W(r, h) [1/m²]."""
    q = r / h
    ad = 10.0 / (7.0 * math.pi * h * h)
    if q < 1.0:
        return ad * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    if q < 2.0:
        t = 2.0 - q
        return ad * 0.25 * t * t * t
    return 0.0


def f(r, h):
    """Gradient factor (1/r)·dW/dr [1/m⁴]; ∇ᵢW = f·(xᵢ − xⱼ)."""
    q = r / h
    ad = 10.0 / (7.0 * math.pi * h * h)
    if q < 1.0:
        # dW/dr = αD/h (−3q + 9/4 q²); divided by r = q h it has no singularity at r = 0
        return ad / (h * h) * (-3.0 + 2.25 * q)
    if q < 2.0:
        t = 2.0 - q
        return -0.75 * ad * t * t / (h * r)
    return 0.0
