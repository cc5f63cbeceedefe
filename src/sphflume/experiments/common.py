"""Rows every laboratory report shares."""
from __future__ import annotations

from sphflume.io.report import Row
from sphflume.io.results import Run


def density_rows(run: Run) -> list[Row]:
    """The thesis' table 6-1 check (max |ρ−ρ0|/ρ0 < 1 %, Monaghan), with the part of it the water
    has at rest at its deepest (1 + ρ0 g d/B)^(1/γ) − 1 ≈ 1/coef_sound², for scale."""
    prm = run.info["parameters"]
    d = run.info["case"]["eos"].get("depth") or 0.0
    static = (1 + prm["rho0"] * prm["g"] * d / prm["b"]) ** (1 / prm["gamma"]) - 1 if d else float("nan")
    return [Row("max density variation ∣ρ−ρ0∣/ρ0", "", "< 0.01 (Monaghan)", None, run.info["max_density_variation"],
                "< 1 %", reference=0.0, tolerance=0.01, absolute=True),
            Row("  of which hydrostatic at rest, (1 + ρ0 g d/B)^(1/γ) − 1", "", None, None, static, "")]


def run_line(run: Run) -> str:
    """One sentence on the run: particles, spacing, variants, steps, wall time, machine."""
    i = run.info
    return (f"Run: {i['particles']['fluid']} fluid + {i['particles']['boundary']} boundary particles, "
            f"dx = {i['case']['resolution']['dx']} m, variants {i['case'].get('variants', {})}, "
            f"{i['steps']} steps to t = {i['t_end']:.3g} s in {i['wall_s']:.0f} s "
            f"on {i['machine']['threads']} thread(s) ({i['machine']['platform']}).")


def snapshot_figures(run: Run, figdir, instants, xlim, zlim, caption: str, outlines=()) -> list:
    """Snapshots of the frames nearest ``instants`` [s], coloured by velocity and by pressure."""
    from sphflume.io.report import Figure, plot_snapshots
    if not run.frames:
        return []
    frames = [run.frame_near(t) for t in instants]
    out = []
    for field in ("velocity", "pressure"):
        plot_snapshots(figdir / f"snapshots_{field}.png", frames, field, xlim, zlim, outlines)
        out.append(Figure(f"snapshots_{field}.png", f"Coloured by {field}: {caption}"))
    return out
