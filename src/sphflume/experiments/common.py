"""Rows every laboratory report shares."""
from __future__ import annotations

from ..report import Row
from ..results import Run


def density_rows(run: Run) -> list[Row]:
    """The thesis' table 6-1 check (max |ρ−ρ0|/ρ0 < 1 %, Monaghan), with the part of it the water
    has at rest at its deepest (1 + ρ0 g d/B)^(1/γ) − 1 ≈ 1/coef_sound², for scale."""
    prm = run.info["parameters"]
    d = run.info["case"]["eos"].get("depth") or 0.0
    static = (1 + prm["rho0"] * prm["g"] * d / prm["b"]) ** (1 / prm["gamma"]) - 1 if d else float("nan")
    return [Row("max density variation ∣ρ−ρ0∣/ρ0", "", "< 0.01 (Monaghan)", None, run.info["max_density_variation"],
                "< 1 %", reference=0.0, tolerance=0.01, absolute=True),
            Row("  of which hydrostatic at rest, (1 + ρ0 g d/B)^(1/γ) − 1", "", None, None, static, "")]
