"""Laminar viscosity plus the sub-particle-scale (SPS) turbulence stress, thesis eq 3-28
(Gotoh et al. 2001; Dalrymple & Rogers 2006; constants as SPHysics: Cs = 0.12, CI = 0.0066).

τ/ρ = 2νₜ (S − ⅓ tr S · I) − ⅔ CI Δ² |S|² I,   νₜ = (Cs Δ)² |S|,   |S| = √(2 S:S),  Δ = dp;
aᵢ += Σⱼ mⱼ (τᵢ/ρᵢ² + τⱼ/ρⱼ²)·∇ᵢWᵢⱼ.
"""
import math

from sphflume.physics.viscosity.laminar import pair  # noqa: F401  (the laminar part of eq 3-28 is eq 3-27)

USES_SPS = True


def stress(prm, rho, dudx, dudz, dwdx, dwdz):
    """SPS stress (τxx, τxz, τzz) [Pa] from the velocity gradient [1/s] at a particle."""
    sxx = dudx
    szz = dwdz
    sxz = 0.5 * (dudz + dwdx)
    s_mag2 = 2.0 * (sxx * sxx + szz * szz + 2.0 * sxz * sxz)
    delta2 = prm.dp * prm.dp
    nu_t = prm.cs_sps * prm.cs_sps * delta2 * math.sqrt(s_mag2)
    trace3 = (sxx + szz) / 3.0
    iso = (2.0 / 3.0) * prm.ci_sps * delta2 * s_mag2
    txx = rho * (2.0 * nu_t * (sxx - trace3) - iso)
    tzz = rho * (2.0 * nu_t * (szz - trace3) - iso)
    txz = rho * 2.0 * nu_t * sxz
    return txx, txz, tzz


def stress_pair(txx_i, txz_i, tzz_i, txx_j, txz_j, tzz_j, rho_i, rho_j, fw, dx, dz):
    """(ax, az) on i per unit mⱼ [m/s²/kg] from the SPS stress divergence (eq 3-28)."""
    ri = 1.0 / (rho_i * rho_i)
    rj = 1.0 / (rho_j * rho_j)
    sxx = txx_i * ri + txx_j * rj
    sxz = txz_i * ri + txz_j * rj
    szz = tzz_i * ri + tzz_j * rj
    return (sxx * dx + sxz * dz) * fw, (sxz * dx + szz * dz) * fw
