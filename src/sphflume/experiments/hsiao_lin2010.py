"""Hsiao & Lin (2010): solitary wave H/h = 0.35 over a 1:20 beach onto a trapezoidal seawall
(thesis §4.3, §6.1.3). Measured records: ``data/hsiao_lin_2010`` (digitized from the paper's
Fig. 8 by the Basilisk project; t = 0 when the crest passes WG1).
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np

from sphflume.io.report import Figure, Row, plot_series, plot_snapshots
from sphflume.io.results import Run, peak
from sphflume.setup.faces import face_probe_points
from sphflume.experiments.common import (REST_NOTE, REST_WINDOW, bed_z, case_of, density_rows, draw_records,
                                         face_probe_force, lowest_sampled_peak, peak_at_instants, record_zero,
                                         rest_levels, run_line, snapshot_figures, still_water_level)

CASE = "hsiao_lin2010"
TITLE = "Hsiao & Lin (2010) — solitary wave on a seawall"
#: The run's time series this report reads (``Run.require``); the others it uses if present.
NEEDS = ("gauges", "forces", "pressure", "overtopping")
# figures the thesis quotes (§6.1.3): its reading of the paper, and its own SPHysics results
THESIS_READING = {"WG1": 0.062, "WG3": 0.070, "WG10": 0.082}
THESIS_SPH = {"WG1": 0.057, "WG3": 0.052, "WG10": 0.060}
# The peak forces as quoted (thesis §6.1.3: "horizontal 148 N/m, vertical 40 N/m"; its own SPHysics
# 70 and 19) cannot be a horizontal and a vertical force on this seawall: a pressure normal to
# the 1:3.95 front face pushes with F_h/F_v = tan φ = 0.076/0.30 = 0.25, and the quoted pairs
# have the inverse ratio (3.7 and 3.7 against 1/tan φ = 3.95). Read as F_v = 148 and F_h = 40,
# both fit the measured water on the face: 148 N/m over the 0.31 m face is a mean 480 Pa, the
# hydrostatic pressure under 4.9 cm of water (WG28 on the face peaks at 5.8 cm), while 148 N/m
# over its 0.076 m height would need 1,950 Pa, 20 cm of water, twice the deepest bore there.
# The comparison uses that reading: the labels are taken as swapped (QUOTED keeps them as printed).
QUOTED_FORCE = {"Fh": 148.0, "Fv": 40.0}     # N/m, as printed
MEASURED_FORCE = {"Fh": 40.0, "Fv": 148.0}   # N/m, as compared (swapped: see above)
THESIS_FORCE = {"Fh": 19.0, "Fv": 70.0}      # the thesis' 70 / 19, swapped alike
TAW_Q = 0.00042  # m³/s per m: the thesis' TAW estimate (eqs 6-3, 6-4, ξm = 1.36, all γ = 1)


#: [m] of water on the front face under which a force peak is read as a draining film's ringing
FILM = 0.005

#: a thickness gauge beside a surface gauge, read as that gauge's water (the bore at WG22 breaks)
WATER_GAUGES = {"WG22": "T13.462"}


def measured() -> dict[str, np.ndarray]:
    """Measured records: gauge name → (t [s] from the crest at WG1, η or depth [m])."""
    folder = resources.files("sphflume.experiments") / "data" / "hsiao_lin_2010"
    out = {}
    for name in ("wg1", "wg3", "wg10", "wg22", "wg28", "wg37", "wg40"):
        a = np.loadtxt(str(folder / name))
        out[name.upper()] = a
    return out


def _outlines(run: Run):
    case = case_of(run)
    return [list(map(tuple, p)) for s in case.solids for p in s.polygons()]


def _aligned(run: Run):
    """(case, still-water level, the level each record is taken from — a wet gauge's own level
    at rest, the bed under a gauge on or behind the seawall (0 for one reading the water's
    thickness) —, the names of the latter, t of the simulated crest at WG1 [s])."""
    g = run.series("gauges")
    case = case_of(run)
    h = still_water_level(case)
    # the gauges on or behind the seawall (solids[0]) record the local depth: the water's
    # thickness, or the surface over the bed there
    toe = case.solids[0].toe[0]
    base = {q.name: 0.0 if q.reading == "thickness" else float(bed_z(case, q.x))
            for q in case.gauges if q.x >= toe}
    on_structure = set(base)
    base.update(rest_levels(g, [n for n in g.names if n not in on_structure], h))
    t_wg1, _ = peak(g.t, g["WG1"] - base["WG1"])
    return case, h, base, on_structure, t_wg1


def face_forces(f) -> dict:
    """The force records the report reads from a forces.csv series ``f`` [N/m]: on the front face
    — the face whose pressure the lab integrated (thesis §6.1.3) — by the sampling volumes and by
    the front face's boundary particles (``seawall_front``; a run made before the case had it
    gives the whole seawall's there, and says so), and, for information, both faces' sampling
    volumes and the whole seawall's boundary particles."""
    has_front = "seawall_front_Fx" in f.names
    return dict(
        sampling=(f["front_sampling_Fx"], -f["front_sampling_Fz"]),
        boundary=(f["seawall_front_Fx"], -f["seawall_front_Fz"]) if has_front else (f["seawall_Fx"], -f["seawall_Fz"]),
        boundary_what="boundary particles of the front face" if has_front else
        "boundary particles of the whole seawall: this run has no front-face record",
        both=(f["front_sampling_Fx"] + f["back_sampling_Fx"], -(f["front_sampling_Fz"] + f["back_sampling_Fz"])),
        whole=(f["seawall_Fx"], -f["seawall_Fz"]))


def records(run: Run) -> list[dict]:
    """The run's records beside the measured ones (``common.records`` groups), on the measured
    time axis t − t(crest at WG1): gauges, forces, runup."""
    case, h, base, bed, t_wg1 = _aligned(run)
    g, f = run.series("gauges"), run.series("forces")
    meas = measured()
    rec_end = max(a[-1, 0] for a in meas.values())
    x_of = {q.name: q.x for q in case.gauges}
    gauges, forces = [], []
    for name, a in meas.items():
        gauges.append(dict(title=f"{name} (x = {x_of[name]} m)", ylabel="depth [m]" if name in bed else "η [m]",
                           xlim=(a[0, 0] - 0.5, rec_end + 0.5), ref=[(a[:, 0], a[:, 1], "measured", "k.-")],
                           sim=(g.t - t_wg1, g[name] - base[name])))
    ft = f.t - t_wg1
    ff = face_forces(f)
    for what, sim, meas_peak in (
            ("F_h on the front face, sampling volumes", ff["sampling"][0], MEASURED_FORCE["Fh"]),
            ("F_v downward on the front face, sampling volumes", ff["sampling"][1], MEASURED_FORCE["Fv"]),
            (f"F_h, {ff['boundary_what']}", ff["boundary"][0], MEASURED_FORCE["Fh"]),
            (f"F_v downward, {ff['boundary_what']}", ff["boundary"][1], MEASURED_FORCE["Fv"])):
        forces.append(dict(title=what, ylabel="F [N/m]", xlim=(ft[0], ft[-1]),
                           ref=[(ft[[0, -1]], [meas_peak] * 2, "measured peak (labels swapped, see notes)", "k--")], sim=(ft, sim)))
    xl = "t − t(crest at WG1) [s]"
    out = [dict(name="gauges", xlabel=xl, panels=gauges,
                caption="Free surface at the gauges against the measured records (time from the crest passing "
                        "WG1; on and behind the seawall: local depth)"),
           dict(name="forces", xlabel=xl, panels=forces, caption="Force histories on the seawall, per metre width")]
    r = run.series("runup")
    if r is not None and "seawall_z" in r.names:
        out.append(dict(name="runup", xlabel=xl, caption="Runup on the seawall: the highest wet point above the "
                        "still water (front face, crest, back face)", panels=[dict(
                            title="runup on the seawall", ylabel="R [m]", xlim=(ft[0], ft[-1]),
                            ref=[(ft[[0, -1]], [case.solids[0].crest_z - h] * 2, "crest", "k:")],
                            sim=(r.t - t_wg1, r["seawall_z"] - h))]))
    return out


def compare(run: Run, figdir: Path):
    """(intro lines, rows, figures, notes) of the report."""
    g = run.series("gauges")
    case, h, base, BED, t_wg1 = _aligned(run)
    meas = measured()
    rows, notes, cut, steps, zeros = [], [], [], {}, {}
    for name, a in meas.items():
        sim_t = g.t - t_wg1
        sim = g[name] - base[name]
        window = (sim_t >= a[0, 0] - 0.5) & (sim_t <= a[-1, 0] + 0.5)
        _, mp = peak(a[:, 0], a[:, 1])
        _, sp = peak(sim_t[window], sim[window])
        what = "depth on the structure" if name in BED else "crest elevation η"
        measured_txt = f"{mp:.4g}" + (f" (thesis' reading {THESIS_READING[name]})" if name in THESIS_READING else "")
        tol = 0.10 if name in ("WG1", "WG3", "WG10") else 0.15
        rows.append(Row(f"{name} peak {what}", "m", measured_txt, THESIS_SPH.get(name), sp,
                        f"±{100 * tol:.0f} %", reference=mp, tolerance=tol))
        # the record is a digitized curve, one point every `step` s: a crest shorter than that
        # falls between its points, so the run is also read at the record's own instants
        step = steps[name] = float(np.median(np.diff(a[:, 0])))
        ap = peak_at_instants(sim_t[window], sim[window], a[:, 0])
        rows.append(Row(f"  {name}, the run read at the record's {len(a)} instants (a point every {step:.2g} s)",
                        "m", f"{mp:.4g}", None, ap, f"±{100 * tol:.0f} %", reference=mp, tolerance=tol))
        z0 = record_zero(a)
        zeros[name] = z0
        if z0 is not None and abs(z0) > REST_NOTE:
            # the record stands off zero before its wave (on the seawall: before any water can be
            # there), so the wave's rise in it is its peak less that level
            rows.append(Row(f"  {name}, against the record's rise from its level before the wave "
                            f"({1000 * z0:.1f} mm)", "m", f"{mp - z0:.4g}", None, sp, f"±{100 * tol:.0f} %",
                            reference=mp - z0, tolerance=tol))
        water = WATER_GAUGES.get(name)
        if water in g.names:
            # the water under that surface, read alike: broken SPH water holds empty space between
            # its particles (not air: the model has none) that a surface reading counts as water
            _, wp = peak(sim_t[window], (g[water] - base[water])[window])
            rows.append(Row(f"  … {name}'s water: thickness ∫φ dz at {water} (its surface less the voids "
                            "between particles)", "m", f"{mp:.4g}", None, wp, f"±{100 * tol:.0f} %",
                            reference=mp, tolerance=tol))
        lo = lowest_sampled_peak(sim_t[window], sim[window], step)
        if np.isfinite(sp) and sp > 0 and lo < 0.95 * sp:
            cut.append(f"{name} {100 * (lo / sp - 1):+.0f} %")
    groups = {grp["name"]: grp for grp in records(run)}
    figs = [draw_records(figdir, groups["gauges"])]

    f = run.series("forces")
    ff = face_forces(f)
    t_fh_s, fh = peak(f.t, ff["sampling"][0])
    t_fv_s, fv = peak(f.t, ff["sampling"][1])
    t_fh, fh_d = peak(f.t, ff["boundary"][0])
    t_fv, fv_d = peak(f.t, ff["boundary"][1])
    # the water on the front face (WG28, mid-face) at each peak: a face that holds a few
    # millimetres cannot carry a load of 100 N/m and more (hydrostatically 650 Pa is 6.6 cm), so
    # a peak there is the pressure ringing of a film draining off it
    on_face = {what: float(np.interp(tp, g.t, g["WG28"] - base["WG28"]))
               for what, tp in (("F_h sampled", t_fh_s), ("F_v sampled", t_fv_s), ("F_h boundary", t_fh),
                                ("F_v boundary", t_fv)) if "WG28" in g.names and np.isfinite(tp)}
    fh_txt, fv_txt = (f"{MEASURED_FORCE[k]:g} (quoted as F_{'v' if k == 'Fh' else 'h'})" for k in ("Fh", "Fv"))
    rows += [Row("peak horizontal force F_h on the front face (sampling volumes)", "N/m", fh_txt,
                 THESIS_FORCE["Fh"], fh, "±15 %", reference=MEASURED_FORCE["Fh"], tolerance=0.15),
             Row("peak vertical force F_v on the front face (sampling volumes, downward)", "N/m", fv_txt,
                 THESIS_FORCE["Fv"], fv, "±15 %", reference=MEASURED_FORCE["Fv"], tolerance=0.15),
             Row(f"peak F_h ({ff['boundary_what']})", "N/m", fh_txt, None, fh_d, "±15 %",
                 reference=MEASURED_FORCE["Fh"], tolerance=0.15),
             Row(f"peak F_v ({ff['boundary_what']}, downward)", "N/m", fv_txt, None, fv_d, "±15 %",
                 reference=MEASURED_FORCE["Fv"], tolerance=0.15),
             *(Row(f"peak {c}, {where} (not what the lab integrated)", "N/m", None, None,
                   peak(f.t, ff[key][k])[1], "")
               for key, where in (("both", "front and back faces (sampling volumes)"),
                                  ("whole", "the whole seawall (boundary particles: front, crest, back)"))
               for k, c in enumerate(("F_h", "F_v downward")))]
    # the front face's pressure probes integrated over it, as the lab integrated its transducers
    p = run.series("pressure")  # in NEEDS: every run the report reads has it
    front = [k for k, fp in enumerate(case.face_probes) if fp.solid == 0 and fp.face == "front"]
    probes = face_probe_points(case, front[0])[0] if front else []
    if probes and all(n in p.names for n in probes):  # runs made before the face had probes lack them
        fx_p, fz_p = face_probe_force(case, front[0], p)
        what = f"the front face's {len(probes)} pressure probes, each over its share of the face (as transducers)"
        rows += [Row(f"peak F_h from {what}", "N/m", fh_txt, None, peak(p.t, fx_p)[1], "±15 %",
                     reference=MEASURED_FORCE["Fh"], tolerance=0.15),
                 Row(f"peak F_v from {what}, downward", "N/m", fv_txt, None, peak(p.t, -fz_p)[1], "±15 %",
                     reference=MEASURED_FORCE["Fv"], tolerance=0.15)]
    figs.append(draw_records(figdir, groups["forces"]))
    if "runup" in groups:
        figs.append(draw_records(figdir, groups["runup"]))

    plot_series(figdir / "pressures.png", [
        dict(title="front face (p1 at the toe … p8 near the crest)", ylabel="p [Pa]",
             lines=[(p.t - t_wg1, p[n], n, "-") for n in p.names if n.startswith("front")]),
        dict(title="back face", ylabel="p [Pa]",
             lines=[(p.t - t_wg1, p[n], n, "-") for n in p.names if n.startswith("back")])],
        xlabel="t − t(crest at WG1) [s]")
    figs.append(Figure("pressures.png", "Pressure on the seawall faces (first-order kernel interpolation at the face)"))

    o = run.series("overtopping")
    V, Q = o["crest_V"], o["crest_Q"]
    on = Q > 0.02 * max(Q.max(), 1e-12)
    t_q0, t_q1 = (o.t[on][0], o.t[on][-1]) if on.any() else (np.nan, np.nan)
    q_mean = float(V[-1] / (t_q1 - t_q0)) if on.any() and t_q1 > t_q0 else float("nan")
    rows += [Row("overtopping volume past the crest", "m³/m", None, None, float(V[-1]), "", None),
             Row("mean overtopping rate while it overtops (vs TAW eq 6-3)", "m³/s/m", f"TAW {TAW_Q}", None, q_mean,
                 "estimate", reference=TAW_Q)]
    plot_series(figdir / "overtopping.png", [
        dict(title="volume past the crest's landward edge", ylabel="V [m³/m]", lines=[(o.t - t_wg1, V, "sphflume", "b-")]),
        dict(title="overtopping discharge", ylabel="Q [m³/s/m]", lines=[(o.t - t_wg1, Q, "sphflume", "b-")])],
        xlabel="t − t(crest at WG1) [s]")
    figs.append(Figure("overtopping.png", "Overtopping volume and discharge"))

    rows += density_rows(run, (t_fv, "F_v on the seawall"))

    wm = run.series("wavemakers")
    if wm is not None:
        plot_series(figdir / "board.png", [dict(title="piston (thesis fig 6-13)", ylabel="X [m], U [m/s]",
                    lines=[(wm.t, wm["X0"], "displacement X", "b-"), (wm.t, wm["U0"], "velocity U", "r-")])])
        figs.append(Figure("board.png", "Goring piston trajectory: stroke and velocity"))

    if run.frames:
        outl = _outlines(run)
        t_q, _ = peak(o.t, Q)
        instants = [t_wg1, t_wg1 + peak(g.t - t_wg1, g["WG10"])[0], t_fh_s, t_q]
        figs += snapshot_figures(run, figdir, sorted(t for t in set(instants) if np.isfinite(t)), (11.5, 16.5),
                                 (0.0, 0.45), "crest at WG1, crest at WG10, peak horizontal force, peak overtopping",
                                 outl)
        early = [run.frame_near(t) for t in (2.0, 2.5)]
        plot_snapshots(figdir / "formation.png", early, "velocity", (0.0, 6.0), (0.0, 0.4), outl)
        figs.append(Figure("formation.png", "Wave formation at t = 2.0 and 2.5 s (thesis fig 6-12)"))

    intro = [run_line(run),
             "Measured: the paper's Fig. 8 records as digitized by the Basilisk project (t = 0 when the "
             "crest passes WG1); the thesis' own reading of the same figure is given beside them. "
             "Forces: 148 and 40 N/m (paper, via the thesis). Thesis SPHysics: §6.1.3."]
    off = {n: base[n] - h for n in g.names
           if n not in BED and n not in WATER_GAUGES.values() and abs(base[n] - h) > REST_NOTE}
    thick = [q.name for q in case.gauges if q.name in BED and q.reading == "thickness"]
    notes = [f"Simulated crest passes WG1 at t = {t_wg1:.3f} s; every record is shifted by that.",
             "The measured records are digitized curves with a point every "
             + ", ".join(f"{n} {v:.2g} s" for n, v in steps.items())
             + " (medians), so a crest shorter than that is cut between two points; each gauge's second row reads "
             "the run at the record's own instants (on the time axis above), as the digitization read the lab's "
             "curve."
             + (" Over every phase of such a sampling, this run's peaks would read as low as: " + ", ".join(cut)
                + " (the band the timing alone leaves)." if cut else ""),
             "The shipped records do not all start from zero: before its wave arrives "
             + ", ".join(f"{n} stands at {1000 * z:.1f} mm" for n, z in zeros.items() if z is not None)
             + (" (" + ", ".join(n for n, z in zeros.items() if z is None) + ": the record starts as its wave "
                "arrives)" if any(z is None for z in zeros.values()) else "")
             + ". On the seawall no water can be there yet, so that level is the record's zero, as the run's "
             "are taken from theirs; a row judges the run against each record's rise from it.",
             f"η at a wet gauge is taken from its own level at rest (the median over t = {REST_WINDOW[0]:g}–"
             f"{REST_WINDOW[1]:g} s), as a laboratory zeroes its gauges"
             + (": here " + ", ".join(f"{n} {1000 * v:+.1f} mm" for n, v in off.items()) + " from the still level "
                "(the wall treatment holds the water there; repulsive walls float it by about h − dx/2)"
                + ("." if len(thick) == len(BED) else "; the surface heights over the seawall carry such an "
                   "offset unzeroed.")
                if off else f" (every one within {1000 * REST_NOTE:g} mm of the still level in this run)."),
             "Depths on and behind the seawall: " + (
                 "the water's thickness over the vertical at the gauge (a wire gauge's wetted length: where the "
                 "overtopping jet passes over air, only its water counts)" if thick else
                 "the surface's height over the structure (where a jet passes over air, its top)")
             + (f" for {', '.join(thick)}" if thick and len(thick) < len(BED) else "") + ".",
             "F_h, F_v: the fluid force on the front face — the face whose pressure the lab integrated — by the "
             "sampling-volume method (a column of boxes off the face, extrapolated to it) and by the sum over the "
             "front face's boundary particles (those nearer it than the crest or the back), and, like the lab's "
             "transducers, by its pressure probes each over its share of the face (a dry probe counting 0; the "
             "probes stand where a RANS set-up of this experiment put them, not at the lab's unpublished "
             "places); the back face's "
             "sampling volumes and the whole seawall's particles (crest and back included: the overtopping "
             "water's load) are given for information.",
             "The quoted peak forces (148 N/m 'horizontal', 40 N/m 'vertical'; the thesis' 70 and 19) are "
             "compared with their labels swapped: a pressure normal to the 1:3.95 front face pushes with "
             "F_h/F_v = tan φ = 0.25, the quoted pairs have the inverse ratio (3.7), and 148 N/m is what the "
             "measured water on the face (WG28: 5.8 cm) can exert normal to it (480 Pa over 0.31 m), not "
             "horizontally (1,950 Pa over 0.076 m). "
             f"This run's peaks: F_v/F_h = {fv / fh:.2f} (sampling volumes), {fv_d / fh_d:.2f} (boundary particles).",
             "The water on the front face (WG28) at each force peak: "
             + ", ".join(f"{what} {1000 * d:.1f} mm" for what, d in on_face.items())
             + (f". A peak with under {1000 * FILM:g} mm of water on the face is a film's pressure ringing as it "
                "drains, not a load (validation/RESULTS.md, \"The lee of the seawall\")." if any(d < FILM for d in on_face.values())
                else ".")]
    r = run.series("runup")
    if r is not None and "seawall_z" in r.names:
        _, R = peak(r.t, r["seawall_z"] - h)
        rows.append(Row("highest runup on the seawall above SWL (runup gauge; the crest is "
                        f"{case.solids[0].crest_z - h:.3g} m)", "m", None, None, R, ""))
    return intro, rows, figs, notes
