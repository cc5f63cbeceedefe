"""Tait equation of state (thesis eqs 3-31 … 3-33), written in the relative density
e = (ρ − ρ0)/ρ0 so that small pressures do not vanish by cancellation in float32.
"""
import math

import numpy as np


def tait_b(rho0, c0, gamma):
    """B = c0² ρ0 / γ [Pa] (eq 3-32)."""
    return c0 * c0 * rho0 / gamma


def pressure(rho, rho0, b, gamma):
    """p = B[(ρ/ρ0)^γ − 1] [Pa] (eq 3-31), as B·expm1(γ·log1p(e))."""
    return b * math.expm1(gamma * math.log1p((rho - rho0) / rho0))


def sound_speed_at_pressure(p, rho, rho0, c0, b):
    """c = c0 √((1 + p/B)/(ρ/ρ0)) [m/s]: the same c as ``sound_speed`` (since
    (ρ/ρ0)^γ = 1 + p/B), from a pressure already known, with one square root."""
    return c0 * math.sqrt((1.0 + p / b) * rho0 / rho)


def density(p, rho0, b, gamma):
    """Inverse of eq 3-31: ρ = ρ0 (1 + p/B)^(1/γ) [kg/m³]."""
    return rho0 * math.exp(math.log1p(p / b) / gamma)


def sound_speed(rho, rho0, c0, gamma):
    """c = c0 (ρ/ρ0)^((γ−1)/2) [m/s], from c² = dp/dρ of eq 3-31."""
    return c0 * math.exp(0.5 * (gamma - 1.0) * math.log1p((rho - rho0) / rho0))


def hydrostatic_density(depth, rho0, g, b, gamma):
    """Density at ``depth`` [m] below a free surface at rest: eq 3-31 inverted at p = ρ0 g depth."""
    return density(rho0 * g * depth, rho0, b, gamma)


def internal_energy(rho, rho0, b, gamma):
    """Elastic energy per unit mass e(ρ) = ∫_ρ0^ρ p/ρ'² dρ' [J/kg] of eq 3-31, whose rate is
    (p/ρ²) dρ/dt: (B/ρ0)[(s^(γ−1) − 1)/(γ−1) + 1/s − 1], s = ρ/ρ0 (≈ c0² e²/2 for small e),
    with expm1/log1p so that the two nearly cancelling parts keep their digits; ρ a number or an
    array."""
    e = (rho - rho0) / rho0
    return b / rho0 * (np.expm1((gamma - 1.0) * np.log1p(e)) / (gamma - 1.0) - e / (1.0 + e))
