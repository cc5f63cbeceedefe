"""The moving boards' trajectories, as the thesis' figs 6-1 and 6-13 show them."""
from __future__ import annotations

from sphflume.measure.base import Measurement


class BoardLog(Measurement):
    """``wavemakers.csv``: t [s], then X [m] and U [m/s] of each board and gate, every
    min(0.01 s, time.output_interval)."""
    name = "wavemakers"

    @classmethod
    def wanted(cls, case):
        return bool(case.wavemakers or case.gates)

    def __init__(self, model, case, folder):
        super().__init__(model, case, folder)
        self.interval = min(0.01, case.time.output_interval)
        self.laws = model.boards
        self.log = folder.csv("wavemakers.csv",
                          [f"{c}{k}" for k in range(len(self.laws)) for c in ("X", "U")])

    def sample(self, model, t: float) -> None:
        vals = []
        for law in self.laws:
            vals += [law.displacement(t), law.velocity(t)]
        self.log.row(t, vals, ".7f")

    def close(self, model, t, status) -> None:
        self.log.close()
