"""Flap wavemaker: a rigid board turning about a hinge, driven by the horizontal displacement
X(t) [m] of the board at a height ``arm`` [m] above the hinge (as a lab's flap is logged).

Angle from the vertical θ = atan(X/arm), positive when the top moves towards +x, which is a
clockwise turn: the counter-clockwise angle the particle mover uses is −θ, and
dθ/dt = (U/arm)/(1 + (X/arm)²).
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Flap:
    motion: object          # a law with displacement(t), velocity(t) at the reference height
    hinge: tuple[float, float]
    arm: float

    def displacement(self, t):
        return self.motion.displacement(t)

    def velocity(self, t):
        return self.motion.velocity(t)

    def angle(self, t) -> float:
        """Counter-clockwise angle [rad] of the board from its rest position."""
        return -math.atan(float(self.motion.displacement(t)) / self.arm)

    def angular_velocity(self, t) -> float:
        """Counter-clockwise angular velocity [rad/s]."""
        q = float(self.motion.displacement(t)) / self.arm
        return -(float(self.motion.velocity(t)) / self.arm) / (1.0 + q * q)

    def describe(self) -> dict:
        d = dict(self.motion.describe())
        d.update(type="flap", hinge=list(self.hinge), arm=self.arm)
        return d
