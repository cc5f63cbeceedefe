"""Dynamic boundary particles (DBC; Crespo, Gómez-Gesteira & Dalrymple 2007; thesis §3.4.1).

Boundary particles obey continuity with the fluid around them (``loops``: their dρ/dt comes from
the pair loop) and are moved only by their solid; their pressure from the EoS repels the fluid.
Their density is not allowed below ρ0, as in DualSPHysics, so a wall never pulls fluid onto it.
"""
from __future__ import annotations

from sphflume.engine.boundaries import BoundaryTreatment, register


@register("dbc")
class DBC(BoundaryTreatment):
    def setup(self, model, built):
        self.density_floor = model.params.rho0
