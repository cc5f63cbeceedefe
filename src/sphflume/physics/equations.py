"""The SPH conservation equations as pair terms (thesis §3.2), reused by every backend.

Convention: dx = xᵢ − xⱼ, dv = vᵢ − vⱼ, ∇ᵢWᵢⱼ = fw·(dx, dz), r2 = rᵢⱼ², and
ir2 = 1/(rᵢⱼ² + η²) with η² = 0.01h² (computed once per pair by the loop and shared).
"""


def continuity_pair(rho_i, vol_j, dvx, dvz, dx, dz, fw):
    """Contribution of j to dρᵢ/dt [kg/m³/s]: ρᵢ Vⱼ vᵢⱼ·∇ᵢWᵢⱼ (eq 3-12)."""
    return rho_i * vol_j * (dvx * dx + dvz * dz) * fw


def pressure_pair(pr2_i, pr2_j, dx, dz, fw):
    """Acceleration of i per unit mⱼ [m/s²/kg]: −(pᵢ/ρᵢ² + pⱼ/ρⱼ²)∇ᵢWᵢⱼ (eq 3-13)."""
    s = -(pr2_i + pr2_j) * fw
    return s * dx, s * dz


def courant_viscous_rate(h, dvx, dvz, dx, dz, ir2):
    """|h vᵢⱼ·xᵢⱼ / rᵢⱼ²| [m/s], the pair part of the Courant–viscous step (eq 3-25);
    ir2 = 1/(rᵢⱼ² + η²)."""
    return abs(h * (dvx * dx + dvz * dz) * ir2)
