"""δ-SPH density diffusion terms, one per module, chosen by ``scheme.density_diffusion``.

Each module defines ``pair(prm, rho_i, rho_j, pr2_i, dx, dz, r2, ir2, fw, vol_j, gi, gj)``, the
contribution of a fluid neighbour j to dρᵢ/dt [kg/m³/s]; pr2_i = pᵢ/ρᵢ² [Pa·m⁶/kg²],
dx, dz = xᵢ − xⱼ, ir2 = 1/(r² + η²), vol_j = mⱼ/ρⱼ, gi, gj the corrected gradients of i and j
(∂ρ/∂x, ∂ρ/∂z, ∂u/∂x, ∂u/∂z, ∂w/∂x, ∂w/∂z), computed only for a module whose
``USES_GRADIENTS`` is true (else zeros). The terms act between fluid particles only (as DualSPHysics'
DDT and DDT2): boundary particles are excluded.
``none`` is a null object whose term is zero, so the loop has no ``if enabled`` branch.
"""
from sphflume.physics.diffusion import antuono, fourtakas, molteni, none

MODELS = {
    "none": none,
    "molteni": molteni,
    "fourtakas": fourtakas,
    "antuono": antuono,
}


def get(name: str):
    """The density diffusion module registered as ``name``."""
    return MODELS[name]
