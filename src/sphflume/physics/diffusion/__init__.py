"""δ-SPH density diffusion terms, one per module, chosen by ``scheme.density_diffusion``.

Each module defines ``pair(prm, rho_i, rho_j, pr2_i, dz, r2, ir2, fw, vol_j)``, the contribution
of a fluid neighbour j to dρᵢ/dt [kg/m³/s]; pr2_i = pᵢ/ρᵢ² [Pa·m⁶/kg²], dz = zᵢ − zⱼ,
ir2 = 1/(r² + η²), vol_j = mⱼ/ρⱼ. The terms act between fluid particles only (as DualSPHysics'
DDT and DDT2): boundary particles are excluded.
``none`` is a null object whose term is zero, so the loop has no ``if enabled`` branch.
"""
from sphflume.physics.diffusion import fourtakas, molteni, none

MODELS = {
    "none": none,
    "molteni": molteni,
    "fourtakas": fourtakas,
}


def get(name: str):
    """The density diffusion module registered as ``name``."""
    return MODELS[name]
