"""Esteban et al. (2008): dam-break bore up a 1:10 slope onto a caisson (thesis §4.2, §6.1.2).
The measurements are the gauge peaks and times the thesis reads from the paper's figures."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from sphflume.io.report import Figure, Row, plot_series
from sphflume.io.results import Run, peak
from sphflume.experiments.common import case_of, density_rows, draw_records, run_line, snapshot_figures, still_water_level

CASE = "esteban2008"
TITLE = "Esteban et al. (2008) — dam-break bore onto a caisson"
#: The run's time series this report reads (``Run.require``); the others it uses if present.
NEEDS = ("gauges", "forces")
MEASURED = {"mid_peak": 0.078, "mid_reflected": 0.102, "inc_peak": 0.20, "inc_time": 4.35}
THESIS = {"mid_peak": 0.10, "mid_reflected": 0.086, "inc_peak": 0.20}


def records(run: Run) -> list[dict]:
    """The run's records (``common.records`` groups): the two gauges against the measured
    crests, the caisson force."""
    g, f = run.series("gauges"), run.series("forces")
    SWL = still_water_level(case_of(run))
    return [
        dict(name="gauges", xlabel="t [s]", caption="Surface elevation at the two gauges", panels=[
            dict(title="mid-tank gauge (thesis fig 6-9)", ylabel="η [m]", sim=(g.t, g["mid_tank"] - SWL),
                 ref=[(g.t[[0, -1]], [MEASURED["mid_peak"]] * 2, "measured crest", "k--")]),
            dict(title="0.25 m off the caisson (thesis fig 6-10)", ylabel="η [m]", sim=(g.t, g["incident"] - SWL),
                 ref=[([MEASURED["inc_time"]], [MEASURED["inc_peak"]], "measured crest", "ks")])]),
        dict(name="force_records", xlabel="t [s]", caption="Horizontal force on the caisson (boundary particles)",
             panels=[dict(title="horizontal force on the caisson", ylabel="F [N/m]", ref=[],
                          sim=(f.t, f["caisson_Fx"]))])]


def compare(run: Run, figdir: Path):
    g = run.series("gauges")
    SWL = still_water_level(case_of(run))
    mid, inc = g["mid_tank"] - SWL, g["incident"] - SWL
    rows = []
    t_mid, m_peak = peak(g.t, mid, 0.0, 5.0)
    # the reflected wave passes the mid-tank gauge after the incident one: peak after it by > 1.5 s
    _, m_ref = peak(g.t, mid, t_mid + 1.5)
    t_inc, i_peak = peak(g.t, inc)
    rows += [Row("mid-tank gauge: incident crest η", "m", MEASURED["mid_peak"], THESIS["mid_peak"], m_peak, "±10 %",
                 reference=MEASURED["mid_peak"], tolerance=0.10),
             Row("mid-tank gauge: reflected crest η", "m", MEASURED["mid_reflected"], THESIS["mid_reflected"], m_ref,
                 "±10 %", reference=MEASURED["mid_reflected"], tolerance=0.10),
             Row("gauge 0.25 m off the caisson: crest η", "m", MEASURED["inc_peak"], THESIS["inc_peak"], i_peak, "±10 %",
                 reference=MEASURED["inc_peak"], tolerance=0.10),
             Row("arrival of that crest", "s", MEASURED["inc_time"], "earlier", t_inc, "",
                 reference=MEASURED["inc_time"], absolute=True)]
    f = run.series("forces")
    _, fx = peak(f.t, f["caisson_Fx"])
    _, fs = peak(f.t, f["front_sampling_Fx"])
    rows += [Row("peak horizontal force on the caisson (boundary particles)", "N/m", None, None, fx, ""),
             Row("peak horizontal force on the caisson face (sampling volumes)", "N/m", None, None, fs, "")]
    rows += density_rows(run)
    figs = []
    figs.append(draw_records(figdir, records(run)[0]))
    p = run.series("pressure")
    if p is not None:
        k = int(np.nanargmax(np.nansum(np.nan_to_num(np.stack([p[n] for n in p.names], 1)), axis=1)))
        z = np.array([float(x) for x in run.info["case"]["face_probes"][0]["z"]])
        prof = np.array([p[n][k] for n in p.names])
        plot_series(figdir / "pressure_profile.png", [dict(title=f"pressure on the caisson face at t = {p.t[k]:.2f} s "
                    "(thesis fig 6-11)", ylabel="z [m]", lines=[(prof, z, "sphflume", "bo-")])], xlabel="p [Pa]")
        figs.append(Figure("pressure_profile.png", "Pressure up the caisson's front face at the instant of the largest total"))
    plot_series(figdir / "force.png", [dict(title="horizontal force on the caisson", ylabel="F [N/m]",
                lines=[(f.t, f["caisson_Fx"], "boundary particles", "b-"),
                       (f.t, f["front_sampling_Fx"], "sampling volumes", "r-")])])
    figs.append(Figure("force.png", "Force on the caisson per metre width"))
    figs += snapshot_figures(run, figdir, (4.05, 4.25, 4.5, 4.95), (7.0, 10.5), (0.0, 0.6),
                             "the thesis' instants 4.05, 4.25, 4.5, 4.95 s (figs 6-7, 6-8)")
    intro = [run_line(run),
             "Measured: Esteban et al. (2008) as read in the thesis §6.1.2 (crests 7.8 cm mid-tank, 10.2 cm "
             "reflected, ≈20 cm off the caisson at 4.35 s). The flume's dimensions are assumptions stated in "
             "the case file: the comparison is of a plausible reconstruction, not of the lab flume."]
    return intro, rows, figs, [f"Incident crest reaches the caisson gauge at t = {t_inc:.2f} s."]
