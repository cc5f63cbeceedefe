"""Density filters (thesis §3.3.3), applied every N steps to the fluid's density: pure formulas
on the neighbour sums the loops gather (``engine.loops.filter_pass``).

- Shepard (zeroth order): ρᵢ = Σⱼ mⱼ Wᵢⱼ / Σⱼ Vⱼ Wᵢⱼ, Vⱼ = mⱼ/ρⱼ, the sums including j = i;
- MLS (first order; Dilts 1999, Colagrossi & Landrini 2003): ρᵢ = Σⱼ mⱼ Wᵢⱼᴹᴸˢ with
  Wᵢⱼᴹᴸˢ = (β₀ + β₁ xᵢⱼ + β₂ zᵢⱼ) Wᵢⱼ, β = A⁻¹(1, 0, 0)ᵀ, A = Σⱼ Vⱼ Wᵢⱼ (1, xᵢⱼ, zᵢⱼ)ᵀ(1, xᵢⱼ, zᵢⱼ):
  a linear density field is reproduced exactly, at a wall or the free surface too.

Both take the sums (s0 = Σ VW, s1 = Σ V x W, s2 = Σ V z W, s11 = Σ V x² W, s12 = Σ V x z W,
s22 = Σ V z² W, m0 = Σ m W, m1 = Σ m x W, m2 = Σ m z W) with xᵢⱼ = xᵢ − xⱼ [m].
"""

#: det A / s0³ (dimensionless after scaling by h⁴) below which MLS falls back to Shepard.
MLS_DET_MIN = 1e-6

#: Filter names a case may give in ``scheme.density_filter``; 0 = none.
FILTERS = {"none": 0, "shepard": 1, "mls": 2}


def shepard(s0, m0):
    """ρ [kg/m³] = Σ m W / Σ V W."""
    return m0 / s0


def mls(s0, s1, s2, s11, s12, s22, m0, m1, m2, h):
    """ρ [kg/m³] by the first-order MLS kernel; Shepard where A is near singular. h [m] scales
    the moments so that the singularity test is dimensionless."""
    # A = [[s0, s1, s2], [s1, s11, s12], [s2, s12, s22]] (symmetric); β = first column of A⁻¹
    c0 = s11 * s22 - s12 * s12
    c1 = s2 * s12 - s1 * s22
    c2 = s1 * s12 - s2 * s11
    det = s0 * c0 + s1 * c1 + s2 * c2
    if abs(det) < MLS_DET_MIN * s0 * s0 * s0 * h ** 4:
        return m0 / s0
    return (c0 * m0 + c1 * m1 + c2 * m2) / det
