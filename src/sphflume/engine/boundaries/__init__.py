"""Boundary treatments: what a wall's particles do in the SPH equations, one class per module,
chosen by ``scheme.boundary`` through :data:`TREATMENTS` (as kernels are).

A treatment is the only place that knows how its walls work. The model asks it:

- ``extra_fields``: particle rows it carries (mDBC: the offset to each particle's ghost node);
- ``setup(model, built)``: fill those rows from what the geometry built;
- ``wall_state(model)``: after the equation-of-state pass and before the pair loop, set the
  boundary particles' density, p/ρ², sound speed and volume (and, for a slip wall, velocity);
- ``density_floor``: the integrators keep a boundary particle's integrated density at or above
  it [kg/m³] (−∞: no clamp);
- ``fluid_density_only``: the stability watch's density band applies to the fluid alone;
- ``pressure_over_boundary``: interpolated pressures (probes) may sum over boundary particles,
  whose pressure is then the fluid's own field continued through the wall;
- ``filter_with_boundary``: the density filters (Shepard, MLS) sum over the boundary particles
  too (their density is part of the SPH sums: DBC, mDBC);
- ``in_sums``: boundary particles take part in the fluid's SPH sums (DBC, mDBC; not repulsive
  walls, which act by a force of their own);
- ``pair_image``: (pairwise, slip) for ``loops.build``: whether fixed wall particles show each
  fluid particle its own mirror image in the pair loop, and with which slip mode (mDBC's
  ``wall_state = "pairwise"``; off for the rest);
- ``after_interact(model)``: after the pair loop, add the treatment's own forces to the rates;
  returns the largest fluid |a|² [m²/s⁴] after that (0: unchanged);
- ``after_step(model, dt)``: once a step, after the positions are final, advance a state of the
  treatment's own (the laminar wall layer's memories); ``state_arrays()``: that state, which a
  checkpoint keeps;
- ``solid_force(model, k, where)``: the fluid's force on fixed solid k [N/m] (or on the part ``where`` selects) (default: the reactions
  of its boundary particles in the pair loop).

A new treatment is one module with a subclass of :class:`BoundaryTreatment` and a
``@register("name")`` line; a case names it in ``scheme.boundary``.
"""
from __future__ import annotations

import math

import numpy as np

TREATMENTS: dict[str, type] = {}


def register(name: str):
    """Class decorator: make a boundary treatment available to case files as ``name``."""
    def deco(cls):
        cls.name = name
        TREATMENTS[name] = cls
        return cls
    return deco


class BoundaryTreatment:
    """The interface (see the module docstring); the defaults are a wall that does nothing."""
    name = ""
    extra_fields: tuple[str, ...] = ()
    density_floor = -math.inf
    fluid_density_only = False
    pressure_over_boundary = False
    filter_with_boundary = True
    in_sums = True
    pair_image = (False, 1)  # off, with loops.build's default slip (mdbc.FREE_SLIP)
    #: what of its state a particle frame cannot give (measuring frames again is refused), or ""
    frame_needs_history = ""

    def __init__(self, scheme):
        self.scheme = scheme

    def after_interact(self, model) -> float:
        """Add this treatment's own forces to ``model.rates`` (default: none)."""
        return 0.0

    def after_step(self, model, dt: float) -> None:
        """Advance this treatment's own state over a step dt [s] just taken (default: none)."""

    def state_arrays(self) -> dict:
        """The arrays of this treatment's own state, for checkpoints (default: none)."""
        return {}

    def solid_force(self, model, solid: int, where=None) -> tuple[float, float]:
        """(Fx, Fz) [N/m] of the fluid on ``case.solids[solid]`` at the last evaluation: the
        sum over its boundary particles of the reaction to the terms they exert (``loops``);
        with ``where(x, z)`` (a mask of points [m]), over those of its particles it selects."""
        p, r = model.particles, model.rates
        mine = np.flatnonzero(p.solid == solid)  # −1 for every particle that is not a fixed solid's
        if where is not None:
            mine = mine[where(p.x[mine], p.z[mine])]
        m = model.params.mass
        return float(m * r.ax[mine].sum()), float(m * r.az[mine].sum())

    def setup(self, model, built: dict) -> None:
        """Fill this treatment's particle rows from the geometry's output ``built``."""

    def wall_state(self, model) -> None:
        """Set the boundary particles' state after the EoS pass (default: leave it)."""

    def describe(self) -> dict:
        return {"boundary": self.name}


def get(scheme) -> BoundaryTreatment:
    """The treatment ``scheme.boundary`` names, built for that scheme."""
    return TREATMENTS[scheme.boundary](scheme)


def names() -> tuple[str, ...]:
    return tuple(TREATMENTS)


from sphflume.engine.boundaries import dbc, mdbc, repulsive  # noqa: E402,F401  (register the built-in ones)
