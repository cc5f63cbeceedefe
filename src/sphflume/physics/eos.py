"""Tait equation of state (thesis eqs 3-31 … 3-33), written in the relative density
e = (ρ − ρ0)/ρ0 so that small pressures do not vanish by cancellation in float32.
"""
import math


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
