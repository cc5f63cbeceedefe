"""Laminar viscosity of Lo & Shao (2002) / Morris et al. (1997), thesis eq 3-27.

aᵢ = Σⱼ mⱼ 4ν (xᵢⱼ·∇ᵢWᵢⱼ) / ((ρᵢ + ρⱼ)(rᵢⱼ² + η²)) vᵢⱼ
"""
USES_SPS = False


def pair(prm, dvx, dvz, dx, dz, r2, ir2, fw, rho_i, rho_j, c_i, c_j):
    """(ax, az) on i per unit mⱼ [m/s²/kg] from the laminar viscous term (eq 3-27)."""
    s = 4.0 * prm.nu * fw * r2 * ir2 / (rho_i + rho_j)
    return s * dvx, s * dvz
