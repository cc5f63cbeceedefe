"""Ramsden (1993): solitary wave breaking on a 1:50 beach, bore impact on a vertical wall
(thesis §4.1, §6.1.1; table 4-1). The measurements are the figures of table 4-1 and the
4.5 N peak force on the 4.95 cm instrumented section of the wall."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from sphflume.io.report import Figure, Row, plot_series
from sphflume.io.results import Run, peak
from sphflume.experiments.common import (air_test, bed_z, case_of, density_rows, draw_records, fluid_frames,
                                         run_line, running_mean_peak, snapshot_figures, still_water_level)
from sphflume.measure.breaking import Onset, Vertical, onset, vertical_onset
from sphflume.physics.analytic import solitary_breaking_index

CASE = "ramsden1993"
TITLE = "Ramsden (1993) — solitary wave, breaking, bore impact on a wall"
#: The run's time series this report reads (``Run.require``); the others it uses if present.
NEEDS = ("gauges", "forces")
TABLE_4_1 = {"H0/h0": 0.288, "H_b": 0.203, "H_b/h_b": 1.21, "x_b": 15.6, "H": 0.049, "c_w": 1.26}
THESIS = {"H0/h0": 0.290, "x_b": 15.0, "H_b/h_b": 1.2, "F": 4.6}  # §6.1.1, high resolution
F_MEASURED = 4.5  # N on the instrumented section
#: The window [s] of the force reading compared with Ramsden's 4.5 N. His transducers could not
#: record the first contact's impulse (its rise time was about 11 % of the wall's natural period:
#: thesis §6.1.1), and the model's is a weakly compressible water hammer one 0.01 s sample wide
#: that scales with the artificial c0. 30 ms is the shortest mean that takes it out (thesis
#: spacing: 20 ms reads 4.26 N, 30 / 50 / 100 ms 3.40 / 3.30 / 3.19 N) and it leaves the bore's own
#: rise (preview: 1.25 N raw, 1.21 N over 30 ms); validation/RESULTS.md, "Ramsden's wall force".
TRANSDUCER_WINDOW = 0.03


def _gauges(run: Run):
    """(series, x [m], surface z [m] per sample and gauge) of the surface gauges ``G<x>``."""
    g = run.series("gauges")
    names = [n for n in g.names if re.fullmatch(r"G[0-9.]+", n)]
    xs = np.array([float(n[1:]) for n in names])
    return g, xs, np.stack([g[n] for n in names], 1)


def _crest(run: Run):
    """(gauge x [m], highest η reached at each gauge [m])."""
    g, xs, zs = _gauges(run)
    eta = zs - still_water_level(case_of(run))
    with np.errstate(all="ignore"):
        return xs, np.array([np.nanmax(c) if np.isfinite(c).any() else np.nan for c in eta.T])


#: The beach stretch [m] where the incident wave is looked for breaking (the gauges' 14–21 m and
#: the frames' search).
BEACH = (10.0, 21.0)


def breaking_onset(run: Run) -> Onset | None:
    """Where and when the incident wave's front first overturns on the beach, from the run's
    frames (``measure.breaking.onset``); None without frames or without an overturning there."""
    if not run.frames:
        return None
    dx = run.info["case"]["resolution"]["dx"]
    # look up to 1 m shoreward of the crest: the jet of a 0.2 m breaker lands within a wave height
    return onset(fluid_frames(run), dx, BEACH[0], BEACH[1], reach=1.0, **air_test(run))


def front_vertical(run: Run, until: float | None = None) -> Vertical | None:
    """Where and when the incident wave's front first stands vertical on the beach (its upper
    half at 90°, ``measure.breaking.vertical_onset``), from the run's frames up to ``until`` [s]
    (the overturning's frame: only a front that stands up before it overturns is read); None
    without frames or where it does not stand vertical by then."""
    if not run.frames:
        return None
    dx = run.info["case"]["resolution"]["dx"]
    return vertical_onset(fluid_frames(run, until), dx, BEACH[0], BEACH[1], reach=1.0)


def records(run: Run) -> list[dict]:
    """The run's records (``common.records`` groups): the crest along the flume against
    Ramsden's breaking point, the surface at six gauges, the section force against its peak."""
    g = run.series("gauges")
    f = run.series("forces")
    xs, crest = _crest(run)
    sel = [n for n in ("G2", "G10", "G15.5", "G21.5", "G23.37", "G23.76") if n in g.names]
    return [
        dict(name="crest", xlabel="x [m]", caption="Highest surface elevation reached at each gauge; breaking point",
             panels=[dict(title="crest along the flume (breaking where it peaks)", ylabel="η max [m]",
                          ref=[([TABLE_4_1["x_b"]], [TABLE_4_1["H_b"]], "Ramsden: x_b, H_b", "ks")], sim=(xs, crest))]),
        dict(name="gauges", xlabel="t [s]", caption="Surface elevation at gauges along the flume",
             panels=[dict(title=n, ylabel="z surface [m]", ref=[], sim=(g.t, g[n])) for n in sel]),
        dict(name="force", xlabel="t [s]", caption="Wall force history (thesis fig 6-6): boundary particles; "
             "sampling volumes in the single-run report",
             panels=[dict(title="force on the instrumented 4.95 cm section (boundary particles)", ylabel="F [N]",
                          ref=[(f.t[[0, -1]], [F_MEASURED] * 2, "Ramsden peak 4.5 N", "k--")],
                          sim=(f.t, f["section_Fx"]))])]


def compare(run: Run, figdir: Path):
    g, xs, zs = _gauges(run)
    case = case_of(run)
    h0 = still_water_level(case)
    WALL = float(case.solids[0].faces()["front"].a[0])  # the instrumented wall's face [m]

    def bed(x):
        return bed_z(case, x)

    eta = zs - h0
    rows, figs, notes = [], [], []
    # H0/h0: the crest at the gauge nearest the board. The assumed bed has no flat stretch past
    # the board's stroke (the 1:50 slope starts at x = 0.52 m), so farther gauges read a wave
    # already shoaling (Green's law, H ∝ d^(−1/4): +7 % by x = 6 m, +1.6 % at x = 2 m)
    k0 = int(np.argmin(xs))
    H0 = float(np.nanmax(eta[:, k0]))
    rows.append(Row(f"H0/h0 (crest at G{xs[k0]:g}, {h0 - float(bed(xs[k0])):.3g} m deep)", "", TABLE_4_1["H0/h0"],
                    THESIS["H0/h0"], H0 / h0, "±0.5 %", reference=TABLE_4_1["H0/h0"], tolerance=0.005))
    # breaking: where the front overturns (the frames), and where the crest (highest surface
    # over time at each gauge) is greatest; the first is the breaking point, judged on target
    _, crest = _crest(run)
    on_beach = (xs >= BEACH[0]) & (xs <= BEACH[1])
    k = np.flatnonzero(on_beach)[np.nanargmax(crest[on_beach])]
    x_top, H_top = float(xs[k]), float(crest[k])
    ons = breaking_onset(run)
    if ons is not None:
        x_b = ons.x_b
        k_b = int(np.argmin(abs(xs - x_b)))  # the gauge nearest the breaking point reads H_b
        H_b, h_b = float(crest[k_b]), float(h0 - bed(x_b))
        rows += [Row("breaking point x_b (the front overturns)", "m", TABLE_4_1["x_b"], THESIS["x_b"], x_b, "±0.3 m",
                     reference=TABLE_4_1["x_b"], tolerance=0.3, absolute=True),
                 Row("breaking time t_b (the front overturns)", "s", None, "≈8.0–8.4", ons.t_b, ""),
                 Row("breaking height H_b (crest at the gauge nearest x_b)", "m", TABLE_4_1["H_b"], None, H_b, "",
                     reference=TABLE_4_1["H_b"]),
                 Row("H_b/h_b", "", TABLE_4_1["H_b/h_b"], THESIS["H_b/h_b"], H_b / h_b, "±5 %",
                     reference=TABLE_4_1["H_b/h_b"], tolerance=0.05),
                 Row("largest crest along the beach: its x", "m", None, None, x_top, "", reference=TABLE_4_1["x_b"],
                     absolute=True),
                 Row("largest crest along the beach: its height", "m", None, None, H_top, "")]
    else:  # no frames, or none overturned on the beach: the gauges' largest crest stands in for it
        h_b = float(h0 - bed(x_top))
        rows += [Row("breaking point x_b (largest crest; no overturning seen in the frames)", "m", TABLE_4_1["x_b"],
                     THESIS["x_b"], x_top, "±0.3 m", reference=TABLE_4_1["x_b"], tolerance=0.3, absolute=True),
                 Row("breaking height H_b", "m", TABLE_4_1["H_b"], None, H_top, "", reference=TABLE_4_1["H_b"]),
                 Row("H_b/h_b", "", TABLE_4_1["H_b/h_b"], THESIS["H_b/h_b"], H_top / h_b, "±5 %",
                     reference=TABLE_4_1["H_b/h_b"], tolerance=0.05)]
    # the front standing vertical: the shoaling studies' breaking point, read up to the overturning
    # (a crest that curls over at its top overturns first: Ramsden's at the thesis' spacing)
    vert = front_vertical(run, until=ons.t1 if ons is not None else None)
    # potential flow's breaking index for the case's slope and the lab's wave
    (xa, za), (xe, ze) = next(sol for sol in case.solids if sol.type == "beach").points
    grilli = solitary_breaking_index((ze - za) / (xe - xa), TABLE_4_1["H0/h0"])
    if vert is not None:
        k_v = int(np.argmin(abs(xs - vert.x_v)))
        H_v, h_v = float(crest[k_v]), float(h0 - bed(vert.x_v))
        rows += [Row("the front stands vertical: the crest's x_v", "m", TABLE_4_1["x_b"], THESIS["x_b"], vert.x_v, "",
                     reference=TABLE_4_1["x_b"], absolute=True),
                 Row("the front stands vertical: t_v", "s", None, None, vert.t_v, ""),
                 Row(f"H/h where the front stands vertical (Grilli et al. 1997: {grilli:.2f})", "", TABLE_4_1["H_b/h_b"],
                     None, H_v / h_v, "", reference=TABLE_4_1["H_b/h_b"])]
    # bore: depth 0.4 m from the wall, celerity between x = 21.5 and 23.37 m (first arrival)
    depth = zs - bed(xs)[None, :]
    i_near = int(np.argmin(abs(xs - 23.37)))
    i_far = int(np.argmin(abs(xs - 21.5)))
    t = g.t
    d_near = depth[:, i_near]

    def still_depth(i):
        # the gauge's depth before the wave; where the spacing holds no water there (0.4 m from
        # the wall the still water is 1.3 cm deep, under one preview spacing), the still water's
        # depth over the case's bed
        rest = depth[t < 2.0, i]
        return float(np.nanmedian(rest)) if np.isfinite(rest).any() else max(0.0, h0 - float(bed(xs[i])))

    arrive = lambda d, s: t[np.flatnonzero(d > s + 0.01)[0]] if (d > s + 0.01).any() else np.nan  # noqa: E731
    t_near = arrive(d_near, still_depth(i_near))
    t_far = arrive(depth[:, i_far], still_depth(i_far))
    c_w = float((xs[i_near] - xs[i_far]) / (t_near - t_far)) if np.isfinite(t_near) and t_near > t_far else np.nan
    # bore height: the depth just behind its front (the first 0.3 s after arrival)
    Hbore = float(np.nanmax(d_near[(t >= t_near) & (t <= t_near + 0.3)])) if np.isfinite(t_near) else np.nan
    rows.append(Row("bore height H 0.4 m from the wall", "m", TABLE_4_1["H"], "≈0.05", Hbore, "±10 %",
                    reference=TABLE_4_1["H"], tolerance=0.10))
    if "T23.37" in g.names:
        # the water the bore carries there, in the same window: broken SPH water holds empty
        # space between its particles (not air: the model has none) that its surface counts
        T = g["T23.37"]
        Tbore = float(np.nanmax(T[(t >= t_near) & (t <= t_near + 0.3)])) if np.isfinite(t_near) else np.nan
        rows.append(Row("… the bore's water there: thickness ∫φ dz (its surface less the voids between particles)", "m",
                        TABLE_4_1["H"], None, Tbore, "±10 %", reference=TABLE_4_1["H"], tolerance=0.10))
    rows.append(Row("bore celerity c_w (x = 21.5 → 23.37 m)", "m/s", TABLE_4_1["c_w"], None, c_w, "±10 %",
                    reference=TABLE_4_1["c_w"], tolerance=0.10))
    # force on the instrumented section, and Ramsden's eq 2-2 with the simulated bore height
    f = run.series("forces")
    t_F, F = peak(f.t, f["section_Fx"])
    _, Fs = peak(f.t, f["section_sampling_Fx"])
    _, Fm = running_mean_peak(f.t, f["section_Fx"], TRANSDUCER_WINDOW)
    _, Fms = running_mean_peak(f.t, f["section_sampling_Fx"], TRANSDUCER_WINDOW)
    B_SECTION = next(p.width for p in case.forces if p.name == "section")  # the instrumented width [m]
    h_w = h0 - float(bed(WALL - 1e-6))  # still water at the wall's foot (5 mm in the case file)
    F22 = 0.5 * 9810 * B_SECTION * (2 * TABLE_4_1["H"] + h_w) ** 2
    win = f"{TRANSDUCER_WINDOW * 1000:.0f} ms"
    rows += [Row(f"peak force on the 4.95 cm section, {win} mean (boundary particles)", "N", F_MEASURED, THESIS["F"],
                 Fm, "±15 %", reference=F_MEASURED, tolerance=0.15),
             Row(f"peak force on the section, {win} mean (sampling volumes)", "N", F_MEASURED, THESIS["F"], Fms,
                 "±15 %", reference=F_MEASURED, tolerance=0.15),
             Row("raw peak, one sample (boundary particles; with the first contact's water hammer)", "N", F_MEASURED,
                 THESIS["F"], F, "", reference=F_MEASURED),
             Row("raw peak, one sample (sampling volumes)", "N", F_MEASURED, THESIS["F"], Fs, "", reference=F_MEASURED),
             Row("Ramsden eq 2-2 ½γb(2H + h_w)², H = 4.9 cm (theory)", "N", f"{F22:.3g}", None, Fm, "",
                 reference=F22)]
    # runup: the highest fluid particle within 3 spacings of the wall, over the frames, above
    # the still-water level (a sheet on the wall is too thin for a fluid-fraction gauge)
    dx = run.info["case"]["resolution"]["dx"]
    tops = []
    for _, x, z in fluid_frames(run):
        near = x > WALL - 3 * dx
        if near.any():
            tops.append(z[near].max())
    runup = float(max(tops) - h0) if tops else float("nan")
    rows.append(Row("highest runup on the wall above SWL (fluid particles, frames every output interval)", "m",
                    "≈0.06–0.07 (first runup)", "0.08 (high res.)", runup, "", reference=0.065))
    rows += density_rows(run, (t_F, "force on the wall"))

    groups = records(run)
    figs += [draw_records(figdir, grp) for grp in groups[:2]]
    plot_series(figdir / "force.png", [dict(title="force on the instrumented 4.95 cm section", ylabel="F [N]",
                lines=[(f.t, f["section_Fx"], "boundary particles", "b-"),
                       (f.t, f["section_sampling_Fx"], "sampling volumes", "r-"),
                       (f.t[[0, -1]], [F_MEASURED] * 2, "Ramsden peak 4.5 N", "k--")])])
    figs.append(Figure("force.png", "Wall force history (thesis fig 6-6)"))
    t_f, _ = peak(f.t, f["section_Fx"])
    k_t = int(np.nanargmax(eta[:, k]))
    t_br = (ons.t0, ons.t1) if ons is not None else (t[k_t] - 0.4, t[k_t])
    figs += snapshot_figures(run, figdir, (*t_br, t_f - 0.3, t_f), (12.0, 24.0), (0.0, 0.8),
                             "before and at breaking, before and at the peak wall force")
    intro = [run_line(run),
             "Measured: Ramsden (1993) as tabulated in the thesis (table 4-1) and its §6.1.1; thesis SPHysics: "
             "§6.1.1 (high resolution)."]
    notes = ["x_b: where the front turns over, read from the frames (measure.breaking: the first frame in which "
             "a column shoreward of the crest holds water over air over water; x_b the crest's position midway "
             "between that frame and the one before). The seed does not say how Ramsden located breaking; this "
             "is the shoaling studies' breaking point (the front turning vertical). The gauges' largest crest "
             "(every 0.25 m from 14 to 21 m) is shown beside it; where the front never overturns (a spacing too "
             "coarse for a jet) it stands in for x_b. H_b: the crest over the still water at the gauge nearest x_b; h_b the still-water "
             "depth at x_b (bed of the case file).",
             "Bore: first arrival where the depth rises 1 cm above its still value; height = the highest "
             "depth in the following 0.3 s.",
             f"Force: the judged reading is the peak of the force's {TRANSDUCER_WINDOW * 1000:.0f} ms running mean. "
             "Ramsden's transducers could not record the first contact's impulse (thesis §6.1.1: its rise time was "
             "about 11 % of the wall's natural period), so his 4.5 N is the force after it; the model's impulse is "
             "a weakly compressible water hammer about one 0.01 s sample wide, which scales with the artificial "
             "sound speed. The raw one-sample peaks are given beside it."]
    notes.append("x_v: where the front's upper half (40–90 % of its height over the water ahead) first stands at 90° "
                 "(measure.breaking.front_angle: the least-squares lean of the water ahead of the crest, two frames in a "
                 "row at or above 90°), the crest's position interpolated between the frames either side. "
                 + (f"Between t = {vert.t0:.3f} s ({vert.a0:.0f}°) and {vert.t1:.3f} s ({vert.a1:.0f}°). "
                    if vert is not None else "The front's upper half did not stand vertical in the frames up to the overturning: a "
                    "crest that curls over at its top leaves the face below it leaning. ")
                 + f"Grilli, Svendsen & Subramanya (1997)'s fit to fully nonlinear potential flow puts the front "
                   f"vertical at H/h = {grilli:.3f} for this slope and H0/h0 = {TABLE_4_1['H0/h0']}, the lab's "
                   f"H_b/h_b = {TABLE_4_1['H_b/h_b']}.")
    if ons is not None:
        notes.append(f"Breaking onset between the frames at t = {ons.t0:.2f} s (crest at x = {ons.x0:.2f} m, upright) "
                     f"and t = {ons.t1:.2f} s (x = {ons.x1:.2f} m, overturned at x = {ons.overturn.x_column:.2f} m): "
                     f"x_b = {ons.x_b:.2f} ± {ons.dx_b:.2f} m.")
    return intro, rows, figs, notes
