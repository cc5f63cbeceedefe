"""Repulsive wall force of Monaghan & Kos (1999) (thesis §3.3.2; SPHysics' boundary type 1, its
guide's eqs 2.12–2.16), as pure formulas.

A fluid particle at distance ψ in front of a wall (unit normal n towards the fluid) feels, per
unit mass, f = n R(ψ) ε(z, u⊥) with

    R(ψ) = A (1 − q)/√q,  q = ψ/(2h) < 1,   A = 0.01 c²/h   (c: the particle's sound speed)

and the scaling ε = ε(z) + ε(u⊥): ε(z) = 0.02 + (z_swl − z_w)/d below the still-water level (1
at the bed, so that the force follows the hydrostatic pressure it must hold), 0.02 + the
dynamic head |v_w|²/(2 g d) above it; ε(u⊥) = min(40 |u⊥|/c0, 1) while the particle approaches
the wall (u⊥ < 0, relative to the wall), else 0, and then A is lowered by c u⊥/h (SPHysics').

Monaghan & Kos sum this over boundary particles spaced Δb along the wall, each weighted by
P(ξ) = ½(1 + cos(πξ/Δb)), a partition of unity along a straight wall; here the sum is taken in
its continuous limit — the wall itself, piece by piece — so that the force does not ripple
where a sloping wall's lattice particles are unevenly spaced along it.
"""
import math

#: ε(z) floor near and above the still-water level (SPHysics: eps_min)
EPS_MIN = 0.02


def depth_factor(z_wall, z_swl, depth, wall_speed2, g):
    """ε(z) [-] at a wall point of height z_wall [m] under a still-water level z_swl [m] of
    depth ``depth`` [m]; wall_speed2 = |v_w|² [m²/s²]."""
    dyn = wall_speed2 / (2.0 * g * depth)
    e = (z_swl - z_wall) / depth
    if e >= 1.0 - EPS_MIN:
        return 1.0
    if e <= 0.0:
        return EPS_MIN + dyn
    return EPS_MIN + e + dyn


def acceleration(psi, h, c, u_normal, eps_z, c0):
    """|f| [m/s²] towards the fluid on a particle ψ [m] in front of a wall; c [m/s] its sound
    speed, u_normal [m/s] its velocity along the normal relative to the wall (< 0: approaching)."""
    q = psi / (2.0 * h)
    if q >= 1.0 or psi <= 0.0:
        return 0.0
    q = max(q, 1e-3 * 0.5)  # ψ → 0: SPHysics' floor of h·1e-3 on the distance
    if u_normal > 0.0:
        a = max(0.01 * c * c - c * u_normal, 0.0) / h  # never attractive (SPHysics' is, beyond u⊥ = c/100)
        eps_u = 0.0
    else:
        a = 0.01 * c * c / h
        eps_u = min(40.0 * abs(u_normal) / c0, 1.0)
    return a * (eps_z + eps_u) * (1.0 - q) / math.sqrt(q)
