"""Density diffusion of Fourtakas et al. (2019): the Molteni–Colagrossi term applied to the
total minus the hydrostatic density difference, so that still water is not diffused towards
uniform density (which would make it sink at the bottom and bulge at the surface).

Dᵢ = 2 δ h c0 Σⱼ [(ρᵢ − ρⱼ) + (ρᴴⱼ − ρᴴᵢ)] (xᵢⱼ·∇ᵢWᵢⱼ)/(rᵢⱼ² + η²) Vⱼ

The hydrostatic difference is taken from i's own state, not from the surface's:

ρᴴⱼ − ρᴴᵢ = ρᵢ [(1 + ρ0 g (zᵢ − zⱼ)/(B + pᵢ))^(1/γ) − 1]   (Tait eq 3-31 with p = pᵢ + ρ0 g (zᵢ − zⱼ))

which is exact for still water at any depth (p = ρ0 g × depth, the cases' initial state). The
paper's ρ0[(1 + ρ0 g (zᵢ − zⱼ)/B)^(1/γ) − 1] is the same at the surface (pᵢ = 0) but takes the
water's compressibility there at every depth: at depth d it overstates the hydrostatic
difference by (1 − 1/γ)ρ0 g d/B, 5.7 % at the bed of a case with c0 = 10√(g d). Between fluid
particles the two cancel to that residual's curvature, but at the bed (the term sums over fluid
only, so the bed row has neighbours on one side) the residual's first-order part is left: still
water at rest gained 5 kg/m³/s in its bottom row, the δ-term fed it 2.1 W/m (Hsiao & Lin
preview, ``measure.energy``) and the water rose 0.36 mm in 5 s at the thesis' spacing
(validation/RESULTS.md).
"""
import math


USES_GRADIENTS = False  # the pair needs no corrected gradients

SERIES_S_MAX = 0.05  # |s| below which the series is used (see hydrostatic_difference)


def hydrostatic_difference(prm, rho_i, p_i, dz):
    """ρᴴⱼ − ρᴴᵢ [kg/m³] for zᵢ − zⱼ = dz [m] from i's density ρᵢ [kg/m³] and pressure pᵢ [Pa]:
    ρᵢ[(1 + s)^(1/γ) − 1], s = ρ0 g dz/(B + pᵢ).

    Within a kernel support |s| ≤ γ g |dz|/c0² ≤ 2γ g h/c0²: 0.014 at h = 2dx and c0 = 10√(g d)
    with 10 particles over the depth d (a lab preview), less at finer spacing. Below
    ``SERIES_S_MAX`` the binomial series to s⁸ (Horner form) replaces the two transcendental
    calls per pair; its truncation is below 3e-12 relative at |s| = 0.05 (the next term over the
    first, |Π (k−n)/(n+1)| s⁸ ≈ 0.07 s⁸). A two-term series with a bound of 1e-3 sent every lab
    case's pairs to expm1/log1p and made its pair loop 2.5× as costly as the dam break's."""
    s = prm.rho0 * prm.g * dz / (prm.b + p_i)
    if abs(s) < SERIES_S_MAX:
        k = 1.0 / prm.gamma
        t = 1.0 + (k - 7.0) * 0.125 * s
        t = 1.0 + (k - 6.0) * (1.0 / 7.0) * s * t
        t = 1.0 + (k - 5.0) * (1.0 / 6.0) * s * t
        t = 1.0 + (k - 4.0) * 0.2 * s * t
        t = 1.0 + (k - 3.0) * 0.25 * s * t
        t = 1.0 + (k - 2.0) * (1.0 / 3.0) * s * t
        t = 1.0 + (k - 1.0) * 0.5 * s * t
        return rho_i * k * s * t
    return rho_i * math.expm1(math.log1p(s) / prm.gamma)


def dynamic_difference(prm, rho_i, rho_j, pr2_i, dz):
    """ρᵈᵢ − ρᵈⱼ = (ρᵢ − ρⱼ) + (ρᴴⱼ − ρᴴᵢ) [kg/m³], the difference of the densities less their
    hydrostatic parts, from i's state (pr2_i = pᵢ/ρᵢ² [Pa·m⁶/kg²], dz = zᵢ − zⱼ [m])."""
    return (rho_i - rho_j) + hydrostatic_difference(prm, rho_i, pr2_i * rho_i * rho_i, dz)


def pair(prm, rho_i, rho_j, pr2_i, dx, dz, r2, ir2, fw, vol_j, gi, gj):
    """Contribution of j to dρᵢ/dt [kg/m³/s]."""
    return (2.0 * prm.delta * prm.h * prm.c0 * dynamic_difference(prm, rho_i, rho_j, pr2_i, dz)
            * fw * r2 * ir2 * vol_j)
