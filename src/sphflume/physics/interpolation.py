"""First-order consistent kernel interpolation (Liu & Liu 2006; English et al. 2021 eqs 9–12).

At a point g, with neighbours j (dⱼ = xⱼ − x_g, Wⱼ = W(|x_g − xⱼ|), ∇Wⱼ = ∇_g W), the value
f_g and gradient ∇f_g that reproduce any linear field exactly solve

    | Σ VⱼWⱼ      Σ VⱼdⱼₓWⱼ      Σ VⱼdⱼzWⱼ    | | f_g    |   | Σ VⱼfⱼWⱼ   |
    | Σ Vⱼ∂ₓWⱼ    Σ Vⱼdⱼₓ∂ₓWⱼ    Σ Vⱼdⱼz∂ₓWⱼ  | | ∂ₓf_g  | = | Σ Vⱼfⱼ∂ₓWⱼ |
    | Σ Vⱼ∂zWⱼ    Σ Vⱼdⱼₓ∂zWⱼ    Σ Vⱼdⱼz∂zWⱼ  | | ∂zf_g  |   | Σ Vⱼfⱼ∂zWⱼ |

even where the support is cut by a wall or the free surface (Shepard's zeroth-order ratio
Σ VⱼfⱼWⱼ / Σ VⱼWⱼ is then biased by the field's gradient across the missing part).
"""

#: |det| (dimensionless: 1 for a full support) below which the gradient is not trusted and
#: the Shepard value is used instead, as DualSPHysics does.
DET_MIN = 1e-3


def first_order(a00, a01, a02, a10, a11, a12, a20, a21, a22, r0, r1, r2, ox, oz):
    """f at g + (ox, oz) [m], from the sums above (a: matrix row-major, r: right-hand side):
    f_g + (ox, oz)·∇f_g; the Shepard value r0/a00 where the system is ill-conditioned."""
    det = (a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20)
           + a02 * (a10 * a21 - a11 * a20))
    if abs(det) < DET_MIN:
        return r0 / a00
    inv = 1.0 / det
    f = (r0 * (a11 * a22 - a12 * a21) - a01 * (r1 * a22 - a12 * r2)
         + a02 * (r1 * a21 - a11 * r2)) * inv
    gx = (a00 * (r1 * a22 - a12 * r2) - r0 * (a10 * a22 - a12 * a20)
          + a02 * (a10 * r2 - r1 * a20)) * inv
    gz = (a00 * (a11 * r2 - r1 * a21) - a01 * (a10 * r2 - r1 * a20)
          + r0 * (a10 * a21 - a11 * a20)) * inv
    return f + ox * gx + oz * gz
