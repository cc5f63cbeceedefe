"""Wall friction: the shear stress a solid wall puts on the water sliding along it, from the
velocity law of the turbulent boundary layer (a wall function; Launder & Spalding 1974), for
walls that are otherwise free-slip (mDBC ``wall_velocity = "free_slip"``).

Why: a wall particle's no-slip viscous term brakes the water by an amount set by the spacing
(DBC's friction falls as dx falls, validation/RESULTS.md), and a free-slip wall brakes it not at
all. The laboratory's bed brakes it by the boundary layer's stress, τ = ρ u_τ², which depends on
the flow, the water's viscosity and the wall's roughness, not on the particles.

The law, at height y [m] above the wall, for the velocity u [m/s] along it:

    u / u_τ = (1/κ) ln(y / y0),   y0 = ν/(9 u_τ) + k_s/30        (Christoffersen & Jonsson 1985)

κ = 0.4 (von Kármán); k_s the Nikuradse sand roughness [m] (0: hydraulically smooth, where
y0 = ν/(9u_τ) is the smooth wall's log law u⁺ = 2.5 ln(9y⁺)). Below the crossing with the viscous
sublayer (u⁺ = y⁺, at y⁺ = 11.63, i.e. u y/ν = 11.63²) the stress is the laminar ρνu/y.

The stress acts on the fluid particles within a band δ = 2 particle spacings of the wall,
weighted by w(y) = (2/δ) sin²(πy/δ): its integral over the band is 1, and so is its sum times dp
over any two layers dp apart (sin² + cos² = 1), wherever they sit in the band; so the band as a
whole takes τ per unit wall area, as the water does, and no particle's share jumps as it moves.
Where the water is thinner than the band (a sheet one or two particles thick: a bore's tongue,
the film of a return flow) the particles over a wall element hold only part of that sum, its
fill; their shares are then divided by the fill, so that a sheet takes the whole stress too.
"""
import math

#: von Kármán's constant.
KAPPA = 0.4
#: u y/ν at which the log law meets the viscous sublayer: y⁺ = 2.5 ln(9y⁺) at y⁺ = 11.63.
RE_SUBLAYER = 11.63 * 11.63
#: the band of fluid that takes the wall's stress, in particle spacings.
BAND_LAYERS = 2.0
#: the least fill a wall element's band is taken to have: a lone particle near the band's top is
#: not handed the whole element's stress (4× its share at most).
FILL_MIN = 0.25


def friction_velocity(u, y, nu, ks):
    """u_τ [m/s] of the wall law for the speed u [m/s] along the wall at height y [m] above it,
    kinematic viscosity nu [m²/s] and roughness ks [m] (module docstring)."""
    u = abs(u)
    if u == 0.0:
        return 0.0
    lam = math.sqrt(nu * u / y)  # the viscous sublayer's u_τ² = νu/y
    if u * y < RE_SUBLAYER * nu:
        return lam
    ut = max(lam, 0.05 * u)  # a start above 0 (ν = 0 has no sublayer)
    for _ in range(30):  # fixed point; the law depends on u_τ only through a logarithm
        y0 = nu / (9.0 * ut) + ks / 30.0
        if y0 <= 0.0:
            return 0.0  # an inviscid smooth wall takes no stress
        q = y / y0
        ut_new = KAPPA * u / math.log(max(q, math.e))  # q < e: roughness ≥ 11 y, beyond the law's range
        if abs(ut_new - ut) <= 1e-10 * ut_new:
            ut = ut_new
            break
        ut = ut_new
    return max(ut, lam)


def band_weight(y, dp):
    """w(y) [1/m] of a fluid particle at height y [m] above the wall, for particle spacing dp
    [m]: (2/δ) sin²(πy/δ) inside the band δ = BAND_LAYERS·dp, 0 outside it."""
    d = BAND_LAYERS * dp
    if y <= 0.0 or y >= d:
        return 0.0
    s = math.sin(math.pi * y / d)
    return 2.0 * s * s / d


def friction_acceleration(ut_x, ut_z, y, w, dp, nu, ks):
    """Acceleration [m/s²] (x, z) of a fluid particle at height y [m] above a wall, with band
    weight w = band_weight(y, dp) [1/m], moving along it at (ut_x, ut_z) [m/s] relative to the
    wall: −u_τ² w along the motion. The law is read at max(y, dp/4): a particle closer than that
    is no closer in the law's sense (the particle stands for a slab of water dp thick)."""
    u = math.sqrt(ut_x * ut_x + ut_z * ut_z)
    if w == 0.0 or u == 0.0:
        return 0.0, 0.0
    ut = friction_velocity(u, max(y, 0.25 * dp), nu, ks)
    a = ut * ut * w / u
    return -a * ut_x, -a * ut_z


def sheet_factor(fill):
    """The factor on the band shares of the particles over one wall element whose weights w·dx·dz
    sum to ``fill`` wall lengths per element length (1: the band full of water; ½: one layer at
    y = ½dp): 1/fill, at most 1/FILL_MIN."""
    return 1.0 / max(fill, FILL_MIN)
