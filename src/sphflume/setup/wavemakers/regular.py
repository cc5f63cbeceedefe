"""Piston wavemaker for regular waves: linear wavemaker theory (Biesel & Suquet 1951).

Dispersion ω² = g k tanh(kh); piston transfer function H/S = 2(cosh 2kh − 1)/(sinh 2kh + 2kh);
board X(t) = ½S·r(t)·sin(ωt) with a start-up ramp r(t) = ½(1 − cos(πt/t_ramp)) over t_ramp.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def wavenumber(T, h, g=9.81, tol=1e-14):
    """k [1/m] solving ω² = g k tanh(kh) for period T [s] and depth h [m] (Newton)."""
    w2 = (2 * math.pi / T) ** 2
    k = w2 / g / math.sqrt(math.tanh(w2 * h / g))  # Eckart's approximation as the start
    for _ in range(50):
        t = math.tanh(k * h)
        f = g * k * t - w2
        df = g * t + g * k * h * (1 - t * t)
        step = f / df
        k -= step
        if abs(step) < tol * k:
            break
    return k


def transfer(kh):
    """Biesel's piston transfer function H/S (wave height per stroke)."""
    return 2.0 * (math.cosh(2 * kh) - 1.0) / (math.sinh(2 * kh) + 2 * kh)


@dataclass(frozen=True)
class RegularPiston:
    """A piston making regular waves of height H [m] and period T [s] in depth h [m]."""
    H: float
    T: float
    h: float
    ramp: float
    g: float = 9.81
    t_start: float = 0.0

    @property
    def k(self) -> float:
        return wavenumber(self.T, self.h, self.g)

    @property
    def stroke(self) -> float:
        """S = H / (H/S) [m]."""
        return self.H / transfer(self.k * self.h)

    def _ramp(self, tl):
        r = np.clip(tl / self.ramp, 0.0, 1.0)
        return 0.5 * (1.0 - np.cos(np.pi * r)), np.where((tl > 0) & (tl < self.ramp),
                                                         0.5 * np.pi / self.ramp * np.sin(np.pi * r), 0.0)

    def displacement(self, t):
        """Board displacement [m] from its rest position."""
        tl = np.maximum(np.asarray(t, float) - self.t_start, 0.0)
        r, _ = self._ramp(tl)
        return 0.5 * self.stroke * r * np.sin(2 * np.pi / self.T * tl)

    def velocity(self, t):
        """Board velocity [m/s] (the exact derivative of ``displacement``)."""
        t = np.asarray(t, float)
        tl = np.maximum(t - self.t_start, 0.0)
        w = 2 * np.pi / self.T
        r, dr = self._ramp(tl)
        v = 0.5 * self.stroke * (dr * np.sin(w * tl) + r * w * np.cos(w * tl))
        return np.where(t > self.t_start, v, 0.0)

    def describe(self) -> dict:
        kh = self.k * self.h
        return {"type": "regular_piston", "H": self.H, "T": self.T, "h": self.h, "kh": kh,
                "wavelength": 2 * math.pi / self.k, "transfer_H_over_S": transfer(kh),
                "stroke": self.stroke, "ramp": self.ramp, "start": self.t_start}
