"""Particle shifting (Lind et al. 2012, in the form of Skillen et al. 2013 that DualSPHysics
uses): after each step a fluid particle is moved down the gradient of the particle
concentration, δrᵢ = −Dᵢ ∇Cᵢ with Dᵢ = A h |vᵢ| Δt, so that the particles stay evenly spread
where the flow stretches them (the tensile clumping and voids of long wave runs). A particle at
the free surface, where ∇C points out of the water only because the support is cut, is not
shifted: it is recognised by the divergence of position ∇·rᵢ below a threshold (2 inside the
water in 2D, about 1 at the surface; DualSPHysics' default threshold is 1.5).
"""
import math


def at_free_surface(divr, div_min):
    """Whether a fluid particle with divergence of position ∇·r = divr is at the free surface."""
    return divr < div_min


def displacement(a_coef, h, vx, vz, dt, gcx, gcz, divr, div_min):
    """(δx, δz) [m] of one fluid particle: −A h |v| Δt ∇C, or 0 at the free surface."""
    if at_free_surface(divr, div_min):
        return 0.0, 0.0
    d = a_coef * h * math.sqrt(vx * vx + vz * vz) * dt
    return -d * gcx, -d * gcz
