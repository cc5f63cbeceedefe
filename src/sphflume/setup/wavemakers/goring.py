"""Piston wavemaker for a solitary wave after Goring (1978), thesis eqs 5-6 … 5-11.

The board follows X(t) with X = (H/(κh)) tanh[κ(C t − X)] (eq 5-9), t measured from the
moment the crest leaves the board, so that the generated free surface is
η = H sech²[κ(C t − X)] (eq 5-6), with C = √(g(h + H)) (eq 5-7) and κ = √(3H/(4h³)) (eq 5-8).

Eq 5-9 is the board moving with the wave's depth-mean velocity, dX/dt = Cη/(h + η), at the
phase ξ = C t − X it stands at; integrated for any profile η(ξ) it reads
X = P(C t − X), P(ξ) = (1/h)∫₀^ξ η dξ', so the board pushes exactly the wave's volume. Three
profiles (``theory``):
- "boussinesq": Boussinesq's (1871) sech², Goring's procedure and the thesis';
- "rayleigh": Rayleigh's (1876) sech², κ = √(3H/(4h²(h + H))): Guizien & Barthélemy (2002,
  J. Hydraul. Res. 40(3)); a wider wave, 22 % more volume at H/h = 0.5;
- "grimshaw": Grimshaw's (1971, J. Fluid Mech. 46) third-order solitary wave,
  η/h = ε s² − ¾ε² s²t² + ε³(⅝ s²t² − 101/80 s⁴t²), s = sech αξ, t = tanh αξ,
  αh = √(3ε/4)(1 − ⅝ε + 71/128 ε²), C² = gh(1 + ε − ε²/20 − 3ε³/70), ε = H/h: the profile
  closest to the exact wave (7 % more volume than Boussinesq's at H/h = 0.5).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

THEORIES = ("boussinesq", "rayleigh", "grimshaw")


def _check(theory):
    if theory not in THEORIES:
        raise ValueError(f"solitary-wave theory {theory!r}: expected one of {THEORIES}")


def celerity(H, h, g=9.81, theory="boussinesq"):
    """C [m/s]: √(g(h + H)) (eq 5-7), or Grimshaw's √(gh(1 + ε − ε²/20 − 3ε³/70))."""
    _check(theory)
    if theory == "grimshaw":
        e = H / h
        return math.sqrt(g * h * (1.0 + e - e * e / 20.0 - 3.0 * e ** 3 / 70.0))
    return math.sqrt(g * (h + H))


def wavenumber(H, h, theory="boussinesq"):
    """κ [1/m]: Boussinesq's √(3H/(4h³)) (eq 5-8), Rayleigh's √(3H/(4h²(h + H))) or
    Grimshaw's √(3ε/4)(1 − 5ε/8 + 71ε²/128)/h."""
    _check(theory)
    if theory == "boussinesq":
        return math.sqrt(3.0 * H / (4.0 * h ** 3))
    if theory == "rayleigh":
        return math.sqrt(3.0 * H / (4.0 * h ** 2 * (h + H)))
    e = H / h
    return math.sqrt(0.75 * e) * (1.0 - 5.0 * e / 8.0 + 71.0 * e * e / 128.0) / h


def surface(xi, H, h, theory="boussinesq"):
    """Free-surface elevation η [m] at phase ξ [m] from the crest."""
    k = wavenumber(H, h, theory)
    s2 = 1.0 / np.cosh(k * np.asarray(xi, float)) ** 2
    if theory != "grimshaw":
        return H * s2
    e = H / h
    t2 = 1.0 - s2
    return h * (e * s2 - 0.75 * e * e * s2 * t2 + e ** 3 * (0.625 * s2 * t2 - 101.0 / 80.0 * s2 * s2 * t2))


def pushed(xi, H, h, theory="boussinesq"):
    """P(ξ) = (1/h)∫₀^ξ η dξ' [m]: the board's displacement from mid-stroke at phase ξ."""
    k = wavenumber(H, h, theory)
    u = np.tanh(k * np.asarray(xi, float))
    e = H / h
    if theory != "grimshaw":
        return e / k * u  # (H/(κh)) tanh κξ, eq 5-9
    u3 = u ** 3
    return (e * u - 0.25 * e * e * u3 + e ** 3 * (5.0 / 24.0 * u3 - 101.0 / 80.0 * (u3 / 3.0 - u ** 5 / 5.0))) / k


def stroke(H, h, theory="boussinesq"):
    """Board stroke S = 2P(∞) [m]: √(16 H h / 3) for Boussinesq's profile (eq 5-10)."""
    return 2.0 * float(pushed(np.inf, H, h, theory))


def duration(H, h, g=9.81, theory="boussinesq"):
    """Stroke duration t_f = 2(3.80 + H/h)/(κ C) [s] (eq 5-11)."""
    return 2.0 * (3.80 + H / h) / (wavenumber(H, h, theory) * celerity(H, h, g, theory))


def residual(X, t, H, h, g=9.81, theory="boussinesq"):
    """X − P(C t − X) [m]: zero on the trajectory (eq 5-9: X − (H/(κh)) tanh[κ(C t − X)])."""
    C = celerity(H, h, g, theory)
    return X - pushed(C * np.asarray(t, float) - X, H, h, theory)


def board_position(t, H, h, g=9.81, tol=1e-14, max_iter=50, theory="boussinesq"):
    """Board displacement X(t) [m] about its mid-stroke, solving eq 5-9 by Newton's method.

    ``t`` [s] may be an array; t = 0 is mid-stroke, t = ±t_f/2 the ends (eq 5-11).
    """
    t = np.asarray(t, float)
    C = celerity(H, h, g, theory)
    X = pushed(C * t, H, h, theory)  # start from the small-amplitude trajectory
    for _ in range(max_iter):
        xi = C * t - X
        f = X - pushed(xi, H, h, theory)
        df = 1.0 + surface(xi, H, h, theory) / h  # d/dX of the residual: always ≥ 1, Newton is safe
        step = f / df
        X = X - step
        if np.max(np.abs(step)) < tol:
            break
    return X


def board_velocity(t, H, h, g=9.81, theory="boussinesq"):
    """Board velocity dX/dt = Cη/(h + η) [m/s] at the phase ξ = C t − X the board stands at
    (eq 5-9 differentiated in time)."""
    C = celerity(H, h, g, theory)
    X = board_position(t, H, h, g, theory=theory)
    eta = surface(C * np.asarray(t, float) - X, H, h, theory)
    return C * eta / (h + eta)


@dataclass(frozen=True)
class GoringPiston:
    """A piston generating a solitary wave of height H [m] in depth h [m].

    Motion starts at t_start [s] with the board at rest at x_rest (its start position) and
    ends a stroke later; ``displacement(t)`` and ``velocity(t)`` are relative to x_rest.
    ``theory`` picks the profile the board makes: "boussinesq" (Goring), "rayleigh"
    (Guizien & Barthélemy) or "grimshaw" (third order).
    """
    H: float
    h: float
    g: float = 9.81
    t_start: float = 0.0
    theory: str = "boussinesq"

    def __post_init__(self):
        _check(self.theory)  # an unknown theory fails here, not mid-run

    @property
    def stroke(self) -> float:
        return stroke(self.H, self.h, self.theory)

    @property
    def duration(self) -> float:
        return duration(self.H, self.h, self.g, self.theory)

    def describe(self) -> dict:
        """Stroke (eq 5-10 and as travelled), duration (eq 5-11), celerity (eq 5-7)."""
        return {"type": "goring_piston", "theory": self.theory, "H": self.H, "h": self.h,
                "start": self.t_start, "stroke_theory": self.stroke,
                "stroke_travelled": float(self.displacement(self.t_start + self.duration)),
                "duration": self.duration, "celerity": celerity(self.H, self.h, self.g, self.theory)}

    def _local(self, t):
        tf = self.duration
        return np.clip(np.asarray(t, float) - self.t_start - 0.5 * tf, -0.5 * tf, 0.5 * tf)

    def displacement(self, t):
        """Board displacement from its rest position [m]."""
        tl = self._local(t)
        x0 = board_position(-0.5 * self.duration, self.H, self.h, self.g, theory=self.theory)
        return board_position(tl, self.H, self.h, self.g, theory=self.theory) - x0

    def velocity(self, t):
        """Board velocity [m/s] (zero before and after the stroke)."""
        t = np.asarray(t, float)
        tl = t - self.t_start - 0.5 * self.duration
        inside = np.abs(tl) <= 0.5 * self.duration
        return np.where(inside, board_velocity(np.clip(tl, -0.5 * self.duration, 0.5 * self.duration),
                                               self.H, self.h, self.g, self.theory), 0.0)
