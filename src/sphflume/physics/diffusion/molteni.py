"""Density diffusion of Molteni & Colagrossi (2009).

Dᵢ = 2 δ h c0 Σⱼ (ρᵢ − ρⱼ) (xᵢⱼ·∇ᵢWᵢⱼ)/(rᵢⱼ² + η²) Vⱼ
"""


USES_GRADIENTS = False


def pair(prm, rho_i, rho_j, pr2_i, dx, dz, r2, ir2, fw, vol_j, gi, gj):
    """Contribution of j to dρᵢ/dt [kg/m³/s]."""
    return 2.0 * prm.delta * prm.h * prm.c0 * (rho_i - rho_j) * fw * r2 * ir2 * vol_j
