"""The fluid's energy budget: where a wave's energy goes, term by term.

Every ``energy_interval`` the fluid's kinetic, potential and internal (elastic) energy [J/m], and
the power [W/m] of each part of the equations at that instant (``Model.power_terms``): the
viscosity's, the density diffusion's, the boundary treatment's own forces' (mDBC's bed friction)
and the pressure term's with continuity (the boards' work and the walls' imbalance). Each power is
integrated over the run by the trapezoidal rule between samples into a work [J/m]; ``unaccounted``
is the change of the total energy since the first sample less the sum of those works: the share
of the time integration, particle shifting, density filters, damping zones and the density floor,
none of which is a term of the equations (and the trapezoidal rule's own error, which shrinks
with the interval).

Sampling costs five pair loops (the run's evaluation costs one or two a step), so a case asks for
it: ``energy_interval`` [s] (off by default).
"""
from __future__ import annotations

from sphflume.measure.base import Measurement

#: The powers of ``Model.power_terms`` integrated into works, in the file's column order.
TERMS = ("viscous", "diffusion", "walls", "pressure")


class EnergyLog(Measurement):
    """Writes ``energy.csv``: t [s]; ``kinetic``, ``potential``, ``internal``, ``total`` [J/m];
    ``p_{term}`` [W/m] for each of ``TERMS``; ``w_{term}`` [J/m], their integrals from the first
    sample; ``unaccounted`` [J/m] (module docstring)."""
    name = "energy"
    needs_refresh = True

    @classmethod
    def wanted(cls, case):
        return case.energy_interval is not None

    def __init__(self, model, case, folder):
        super().__init__(model, case, folder)
        self.interval = case.energy_interval
        self.log = folder.csv("energy.csv", ["kinetic", "potential", "internal", "total"]
                              + [f"p_{k}" for k in TERMS] + [f"w_{k}" for k in TERMS] + ["unaccounted"])
        self.last = None  # (t, powers) of the previous sample
        self.total0 = None
        self.works = dict.fromkeys(TERMS, 0.0)

    def sample(self, model, t: float) -> None:
        power = model.power_terms()
        e = model.energy()
        total = e["kinetic"] + e["potential"] + e["internal"]
        if self.last is None:
            self.total0 = total
        else:
            t0, p0 = self.last
            for k in TERMS:
                self.works[k] += 0.5 * (p0[k] + power[k]) * (t - t0)
        self.last = (t, {k: power[k] for k in TERMS})
        unaccounted = total - self.total0 - sum(self.works.values())
        self.log.row(t, [e["kinetic"], e["potential"], e["internal"], total]
                     + [power[k] for k in TERMS] + [self.works[k] for k in TERMS] + [unaccounted], ".9g")

    def state(self) -> dict:
        return {"last": self.last, "total0": self.total0, "works": self.works}

    def restore(self, state: dict) -> None:
        last = state.get("last")
        self.last = (last[0], dict(last[1])) if last else None
        self.total0 = state.get("total0")
        self.works = dict(state.get("works") or dict.fromkeys(TERMS, 0.0))
