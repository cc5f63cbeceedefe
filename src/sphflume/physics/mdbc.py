"""Modified dynamic boundary condition (mDBC; English, Domínguez, Vacondio, Crespo, Stansby,
Lind, Chiapponi & Gómez-Gesteira 2021, Comp. Part. Mech. 9:1–15).

A boundary particle b no longer integrates continuity: its density is the fluid density at its
ghost node g (its mirror image through the wall, ``walls``), interpolated there with
first-order consistency (``interpolation``) and extrapolated back along g → b with the
interpolated gradient:

    ρ_b = ρ_g + (x_b − x_g)·∇ρ_g                                   (English et al. eq 13)

so the wall carries the fluid's own pressure field (hydrostatic: linear, hence exact),
instead of DBC's continuity-driven density, which leaves a gap of about h and low pressure in
the first fluid layer (thesis fig 5-7).
"""
from sphflume.physics.interpolation import first_order

#: Slip modes: the velocity a fixed boundary particle shows the fluid (viscous and continuity
#: terms). WALL: the wall's own, zero (English et al. 2021). FREE_SLIP: the fluid velocity at
#: the ghost mirrored in the wall, normal part reversed, tangential kept — no penetration and
#: no wall shear. NO_SLIP: the ghost's velocity reversed (English et al. 2022).
WALL, FREE_SLIP, NO_SLIP = 0, 1, 2
SLIP_MODES = {"wall": WALL, "free_slip": FREE_SLIP, "no_slip": NO_SLIP}

#: Kernel sum Σ VⱼWⱼ at the ghost below which the wall is dry there: the particle takes ρ0.
WET_MIN = 0.05


def boundary_density(a00, a01, a02, a10, a11, a12, a20, a21, a22, r0, r1, r2, obx, obz, rho0):
    """ρ_b [kg/m³] from the sums of ``interpolation`` at the ghost node, with fⱼ = ρⱼ (so the
    right-hand side is Σ mⱼWⱼ, Σ mⱼ∇Wⱼ), and (obx, obz) = x_b − x_g [m]; never below ρ0 (a
    wall does not pull the fluid, as DBC's clamp)."""
    if a00 < WET_MIN:
        return rho0
    return max(first_order(a00, a01, a02, a10, a11, a12, a20, a21, a22, r0, r1, r2, obx, obz), rho0)


def wall_velocity(mode, su, sw, a00, ox, oz):
    """Velocity [m/s] of a fixed boundary particle, from the Shepard sums at its ghost
    (su, sw = Σ Vⱼ vⱼ Wⱼ, a00 = Σ Vⱼ Wⱼ) and the offset (ox, oz) from it to the ghost [m]."""
    if a00 < WET_MIN:
        return 0.0, 0.0
    ux = su / a00
    uz = sw / a00
    if mode == NO_SLIP:
        return -ux, -uz
    L = (ox * ox + oz * oz) ** 0.5
    if L == 0.0:
        return 0.0, 0.0
    nx = ox / L
    nz = oz / L
    un = ux * nx + uz * nz
    return ux - 2.0 * un * nx, uz - 2.0 * un * nz


#: What a fixed wall particle shows a fluid particle in the pair terms. GHOST: its own state,
#: the fluid's at its ghost node (above; English et al. 2021). PAIRWISE: the fluid particle's
#: own state carried to the wall particle (``image_velocity``, ``image_pr2``), so that each
#: fluid–wall pair is half of the pair of the particle with its mirror image (the mirror
#: particles of Colagrossi & Landrini 2003, evaluated at the wall particles): the pair's pressure
#: work then cancels as it does between a particle and its image. A ghost state does not: where
#: the ghost node holds little water (a jet landing, a film in a corner) it shows the full
#: mirrored Shepard velocity with an extrapolated pressure, and the walls feed the water
#: energy at an impact (validation/RESULTS.md, the twenty-first session). Measured on the Hsiao &
#: Lin preview (free slip, h = 2.5dx) PAIRWISE feeds more, not less (+14.2 against +1.08 J/m from
#: 2.4 to 7.5 s): the cancellation holds pair by pair only without gravity's term ρg dz and for
#: motion normal to the wall (tests/test_wall_state.py). The twenty-third session located the gain:
#: on the beach, whose lattice staircase the image pressure's term works on (gone where the beach's
#: layers are laid along the slope), and gravity's term, no potential force on a face the water
#: climbs (validation/RESULTS.md, "Where the walls feed the water").
GHOST, PAIRWISE = 0, 1
WALL_STATES = {"ghost": GHOST, "pairwise": PAIRWISE}


def image_velocity(mode, vx, vz, ox, oz):
    """Velocity [m/s] a fixed wall particle with ghost offset (ox, oz) [m] (the wall's normal
    along it) shows a fluid particle of velocity (vx, vz) [m/s] under ``PAIRWISE``: its mirror
    image's — FREE_SLIP the normal part reversed, NO_SLIP all of it reversed, WALL zero."""
    if mode == WALL:
        return 0.0, 0.0
    if mode == NO_SLIP:
        return -vx, -vz
    L = (ox * ox + oz * oz) ** 0.5
    nx = ox / L
    nz = oz / L
    un = vx * nx + vz * nz
    return vx - 2.0 * un * nx, vz - 2.0 * un * nz


def image_pr2(pr2, rho, g, dz):
    """p/ρ² [m⁵/(kg·s²)] a fixed wall particle dz [m] below a fluid particle (p/ρ² = pr2, density
    rho [kg/m³]) carries for it under ``PAIRWISE``: the particle's pressure plus the hydrostatic
    difference ρ g dz (the linear extrapolation of English et al. eq 13, exact in still water),
    never below 0 (a wall does not pull the fluid, as ``boundary_density``), over the particle's ρ²."""
    return max(pr2 + g * dz / rho, 0.0)
