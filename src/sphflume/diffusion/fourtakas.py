"""Density diffusion of Fourtakas et al. (2019): the Molteni–Colagrossi term applied to the
total minus the hydrostatic density difference, so that still water is not diffused towards
uniform density (which would make it sink at the bottom and bulge at the surface).

ρᴴⱼ − ρᴴᵢ = ρ0 [(1 + ρ0 g (zᵢ − zⱼ)/B)^(1/γ) − 1]   (Tait eq 3-31 inverted)
Dᵢ = 2 δ h c0 Σⱼ [(ρᵢ − ρⱼ) + (ρᴴⱼ − ρᴴᵢ)] (xᵢⱼ·∇ᵢWᵢⱼ)/(rᵢⱼ² + η²) Vⱼ
"""
import math


def pair(prm, rho_i, rho_j, dz, r2, fw, vol_j):
    """Contribution of j to dρᵢ/dt [kg/m³/s]."""
    drho_h = prm.rho0 * math.expm1(math.log1p(prm.rho0 * prm.g * dz / prm.b) / prm.gamma)
    return (2.0 * prm.delta * prm.h * prm.c0 * ((rho_i - rho_j) + drho_h)
            * fw * r2 / (r2 + prm.eta2) * vol_j)
