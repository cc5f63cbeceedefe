"""Dam-break gate: at rest until ``open_at``, then lifted at ``speed`` [m/s], or removed at
once (speed None: the gate is put far above the flow, where it meets no particle)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

REMOVED_LIFT = 1.0e3  # [m]: far beyond any kernel support; cell search clamps it harmlessly


@dataclass(frozen=True)
class Gate:
    open_at: float
    speed: float | None = None

    def displacement(self, t):
        """Lift [m] above the closed position."""
        t = np.asarray(t, float)
        if self.speed is None:
            return np.where(t >= self.open_at, REMOVED_LIFT, 0.0)
        return self.speed * np.maximum(t - self.open_at, 0.0)

    def velocity(self, t):
        t = np.asarray(t, float)
        if self.speed is None:
            return np.zeros_like(t)
        return np.where(t >= self.open_at, self.speed, 0.0)

    def describe(self) -> dict:
        return {"type": "gate", "open_at": self.open_at, "lift_speed": self.speed}
