"""Density diffusion of Fourtakas et al. (2019): the Molteni–Colagrossi term applied to the
total minus the hydrostatic density difference, so that still water is not diffused towards
uniform density (which would make it sink at the bottom and bulge at the surface).

ρᴴⱼ − ρᴴᵢ = ρ0 [(1 + ρ0 g (zᵢ − zⱼ)/B)^(1/γ) − 1]   (Tait eq 3-31 inverted)
Dᵢ = 2 δ h c0 Σⱼ [(ρᵢ − ρⱼ) + (ρᴴⱼ − ρᴴᵢ)] (xᵢⱼ·∇ᵢWᵢⱼ)/(rᵢⱼ² + η²) Vⱼ
"""
import math


def hydrostatic_difference(prm, dz):
    """ρᴴⱼ − ρᴴᵢ [kg/m³] for zᵢ − zⱼ = dz. Within a kernel support |s| = ρ0 g |dz|/B ≲ 1e-4,
    where the two-term series of ρ0[(1 + s)^(1/γ) − 1] is exact to ~s³ ≈ 1e-12 relative:
    it saves two transcendental calls per pair."""
    s = prm.rho0 * prm.g * dz / prm.b
    if abs(s) < 1e-3:
        k = 1.0 / prm.gamma
        return prm.rho0 * s * k * (1.0 + 0.5 * (k - 1.0) * s)
    return prm.rho0 * math.expm1(math.log1p(s) / prm.gamma)


def pair(prm, rho_i, rho_j, dz, r2, ir2, fw, vol_j):
    """Contribution of j to dρᵢ/dt [kg/m³/s]."""
    drho_h = hydrostatic_difference(prm, dz)
    return (2.0 * prm.delta * prm.h * prm.c0 * ((rho_i - rho_j) + drho_h)
            * fw * r2 * ir2 * vol_j)
