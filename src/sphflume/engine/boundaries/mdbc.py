"""Modified dynamic boundary condition (mDBC; English et al. 2021; formulas in
``physics.mdbc``): each boundary particle's density is the fluid's at its ghost node (its mirror
image through the wall, ``setup.walls``), extrapolated back to the particle with first-order
consistency; fixed walls show the fluid the velocity of ``scheme.wall_velocity``.

The ghost offsets are particle rows that exist only under this treatment, and travel with their
particles through every reorder (a board carries its ghost nodes with it, turned with a flap).
The integrated boundary density is overwritten at every evaluation, so no density clamp applies.
"""
from __future__ import annotations

from sphflume.engine.boundaries import BoundaryTreatment, register
from sphflume.physics import mdbc


@register("mdbc")
class MDBC(BoundaryTreatment):
    extra_fields = ("ghost_x", "ghost_z")
    fluid_density_only = True      # a wall particle's extrapolated density at an impact is no instability
    pressure_over_boundary = True  # the walls carry the fluid's own pressure field

    def __init__(self, scheme):
        super().__init__(scheme)
        self.slip = mdbc.SLIP_MODES[scheme.wall_velocity]

    def setup(self, model, built):
        p = model.particles
        p.row("ghost_x")[:] = built["ghost_x"]
        p.row("ghost_z")[:] = built["ghost_z"]

    def wall_state(self, model):
        p, c, g = model.particles, model.cells, model.cells.grid
        model.loops.mdbc_pass(model.params, p.x, p.z, p.vx, p.vz, p.row("ghost_x"), p.row("ghost_z"), p.rho,
                              p.kind, p.body, model.board_motion[4], model.pr2, model.cs, model.vol,
                              c.cell_start, g.x0, g.z0, 1.0 / g.cell, g.ncx, g.ncz, self.slip)

    def describe(self):
        return {"boundary": self.name, "wall_velocity": self.scheme.wall_velocity}
