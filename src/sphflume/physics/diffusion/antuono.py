"""Density diffusion of Antuono et al. (2010), the δ-SPH scheme's renormalised term, taken on
the dynamic density as Fourtakas et al. (2019) take Molteni's: a pair's term vanishes for still
water exactly (as ``fourtakas``) and for any linear dynamic field, also where the kernel is
truncated (the free surface, the bed):

Dᵢ = δ h c0 Σⱼ ψᵢⱼ·∇ᵢWᵢⱼ Vⱼ,  ψᵢⱼ = 2(ρᵈⱼ − ρᵈᵢ) xⱼᵢ/rᵢⱼ² − (⟨∇ρᵈ⟩ᴸᵢ + ⟨∇ρᵈ⟩ᴸⱼ)   (Antuono et al. 2010, eq 9)

with ρᵈ = ρ − ρᴴ and ρᵈᵢ − ρᵈⱼ = (ρᵢ − ρⱼ) + (ρᴴⱼ − ρᴴᵢ) from i's own state
(``fourtakas.dynamic_difference``). ⟨∇ρᵈ⟩ᴸ = M⁻¹ Σⱼ Vⱼ (ρᵈⱼ − ρᵈᵢ) ∇ᵢWᵢⱼ is the gradient
pass's (Bonet & Lok's renormalisation over the fluid), with ``gradient_difference`` as its
density difference. Both parts of ψᵢⱼ·∇ᵢWᵢⱼ carry the Molteni term's close-pair factor
r²/(r² + η²): on the first part only it would leave 2a·xᵢⱼ η²/(r² + η²) of a linear field a·x.

Why on the dynamic density: Tait's still water is not linear in depth (its gradient grows 4 %
over a 0.2 m tank at c0 = 10√(g d)), so Antuono's term on the total density diffuses water at
rest (measured 0.3 kg/m³/s in the bed row, tests/test_energy.py). Why the gradients: Fourtakas'
term removes still water's gradient only; a wave's dynamic density has one of its own, and with
the support cut by the free surface the Molteni sum of a linear field is not zero: on the Hsiao
& Lin preview it moved density from the two top rows to 2–5 rows down, where the pressure is
higher, and fed the fluid +0.73 W/m (validation/RESULTS.md, the energy budget).
"""
from sphflume.physics.diffusion.fourtakas import dynamic_difference

USES_GRADIENTS = True

#: det M below which a particle's gradient is taken as zero (an isolated or splash particle).
#: A particle on a flat free surface or bed has det M ≈ ¼ (half a support: M ≈ ½I), so the
#: Riemann reconstruction's 0.3 would leave the surface row's pairs half corrected.
GRADIENT_DET_MIN = 0.1


def gradient_difference(prm, rho_i, rho_j, pr2_i, dz):
    """ρᵈⱼ − ρᵈᵢ [kg/m³], the dynamic density difference whose renormalised gradient the term
    subtracts; dz = zᵢ − zⱼ [m], pr2_i = pᵢ/ρᵢ² [Pa·m⁶/kg²]."""
    return -dynamic_difference(prm, rho_i, rho_j, pr2_i, dz)


def pair(prm, rho_i, rho_j, pr2_i, dx, dz, r2, ir2, fw, vol_j, gi, gj):
    """Contribution of j to dρᵢ/dt [kg/m³/s]; gi, gj: the corrected gradients (∂ρᵈ/∂x, ∂ρᵈ/∂z,
    …) of i and j [kg/m⁴]; dx, dz = xᵢ − xⱼ [m]."""
    lin = (gi[0] + gj[0]) * dx + (gi[1] + gj[1]) * dz   # (⟨∇ρᵈ⟩ᵢ + ⟨∇ρᵈ⟩ⱼ)·xᵢⱼ
    return (prm.delta * prm.h * prm.c0 * (2.0 * dynamic_difference(prm, rho_i, rho_j, pr2_i, dz) - lin)
            * fw * r2 * ir2 * vol_j)
