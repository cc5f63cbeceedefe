"""Variable time step from the CFL conditions of Monaghan & Kos (1999), thesis eqs 3-23 … 3-25."""
import math


def cfl_step(cfl, h, a_max, dt_cv_min):
    """Δt = ζ·min(Δt_f, Δt_cv) [s] (eq 3-23), with Δt_f = √(h/|f|max) (eq 3-24) and
    ``dt_cv_min`` = minᵢ h/(cᵢ + maxⱼ|h vᵢⱼ·xᵢⱼ/rᵢⱼ²|) (eq 3-25)."""
    dt_f = math.sqrt(h / a_max) if a_max > 0.0 else math.inf
    return cfl * min(dt_f, dt_cv_min)
