"""Rows every laboratory report shares."""
from __future__ import annotations

import math

import numpy as np

from sphflume.engine.particles import FLUID
from sphflume.io.report import Row
from sphflume.io.results import Run
from sphflume.measure.density import BULK_FRACTION
from sphflume.setup.case import Case, case_from_dict
from sphflume.setup.faces import face_of, face_probe_points


def case_of(run: Run) -> Case:
    """The validated case a run was made from (as its run.json records it): the comparisons
    read geometry, water level and wave from it, not from copies of the case file's numbers."""
    raw = dict(run.info["case"])
    raw.pop("source", None)
    return case_from_dict(raw, f"{run.folder / 'run.json'}")


def still_water_level(case: Case) -> float:
    """Level [m] of the case's still water (its first ``still_water`` region)."""
    return next(r.level for r in case.fluid_regions if r.type == "still_water")


def bed_z(case: Case, x):
    """Top of the solids [m] at x (a float for a float, an array for an array): the highest z, below the domain's top, at which a point
    lies in a solid (a tank's bed, a beach, a structure), found to 1e-9 m by bisection."""
    z0, z1 = case.domain.z
    zs = np.linspace(z1, z0 - 0.1 * (z1 - z0), 4001)  # top down, past the bed

    def solid(xv, z):
        X = np.full(np.shape(z), xv)
        return np.any([s.inside(X, z) for s in case.solids], axis=0)

    out = []
    for xv in np.atleast_1d(np.asarray(x, float)):
        hit = np.flatnonzero(solid(xv, zs))
        if hit.size == 0 or hit[0] == 0:
            out.append(np.nan)
            continue
        lo, hi = zs[hit[0]], zs[hit[0] - 1]  # solid, free
        while hi - lo > 1e-9:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if solid(xv, np.array([mid]))[0] else (lo, mid)
        out.append(lo)
    return np.array(out) if np.ndim(x) else out[0]


#: The window [s] over which a wet gauge's level at rest is read: after the first settling of
#: the particles, before any wave can reach a gauge (the board starts slowly from t = 0).
REST_WINDOW = (0.25, 0.75)
#: A gauge whose level at rest is further than this [m] from the still water is said so in the
#: report (repulsive walls float the water by about h − dx/2).
REST_NOTE = 0.001


def rest_levels(series, names, still: float, window=REST_WINDOW) -> dict[str, float]:
    """Each wet gauge's surface at rest [m]: the median of its record in ``window`` [s], or the
    still-water level ``still`` where the record has no finite value there (or does not reach
    it). A laboratory zeroes its gauges so; here it takes out the level at which the wall
    treatment holds the water (DBC: within 0.1 mm of the still level; repulsive walls float it
    about h − dx/2 higher, a 2 cm offset at preview), so that η is the wave's, not the wall's."""
    inside = (series.t >= window[0]) & (series.t <= window[1])
    out = {}
    for n in names:
        v = series[n][inside]
        v = v[np.isfinite(v)]
        out[n] = float(np.median(v)) if v.size else still
    return out


#: a record's points this long [s] before its wave first rises by a fifth of its peak are before
#: the wave: there the Hsiao & Lin wave's sech² front (kc ≈ 4.1 /s) stands about 0.3 mm up
BEFORE_THE_WAVE = 0.5


def record_zero(record: np.ndarray, lead: float = BEFORE_THE_WAVE) -> float | None:
    """The level [m] a measured record (t [s], v [m]) stands at before its wave arrives: the
    median of its points more than ``lead`` [s] before it first reaches a fifth of its peak, or
    None where it has fewer than two such points (it starts as the wave arrives). A gauge zeroed
    at still water — or standing dry on a structure — reads 0 there; a digitized record that
    does not has an offset, which a comparison of the wave's rise must take out."""
    t, v = record[:, 0], record[:, 1]
    rise = t[np.argmax(v >= 0.2 * v.max())]
    before = v[t < rise - lead]
    return float(np.median(before)) if before.size >= 2 else None


def peak_at_instants(t: np.ndarray, v: np.ndarray, instants: np.ndarray) -> float:
    """The largest value of the record (t [s], v) read, by linear interpolation, at the given
    instants [s] only (those within its span; NaN samples skipped): the peak a record sampled at
    those instants — a digitized curve, a slow logger — would show of it."""
    ok = np.isfinite(v)
    t, v = t[ok], v[ok]
    inside = instants[(instants >= t[0]) & (instants <= t[-1])] if t.size else instants[:0]
    return float(np.interp(inside, t, v).max()) if inside.size else float("nan")


def lowest_sampled_peak(t: np.ndarray, v: np.ndarray, step: float, phases: int = 32) -> float:
    """The lowest peak [same unit as v] that the record (t [s], v) shows when sampled every
    ``step`` [s], over ``phases`` evenly spaced phases of the sampling: how much a sampling that
    coarse can cut a short crest, whatever its timing (NaN for a record with no finite value)."""
    ok = np.isfinite(v)
    t, v = t[ok], v[ok]
    if not t.size:
        return float("nan")
    return float(np.nanmin([peak_at_instants(t, v, np.arange(t[0] + step * k / phases, t[-1], step))
                            for k in range(phases)]))


def running_mean_peak(t: np.ndarray, v: np.ndarray, window: float) -> tuple[float, float]:
    """(time [s], value) of the largest mean of the record (t [s], v) over ``window`` [s] (a
    whole number of its samples, at least one; NaN samples count 0): the peak an instrument that
    cannot follow anything shorter than ``window`` shows of it. The time is the window's middle."""
    t = np.asarray(t, float)
    v = np.nan_to_num(np.asarray(v, float))
    if t.size < 2:
        return (float(t[0]), float(v[0])) if t.size else (float("nan"), float("nan"))
    n = min(t.size, max(1, int(round(window / float(np.median(np.diff(t)))))))
    m = np.convolve(v, np.ones(n) / n, mode="valid")
    i = int(np.argmax(m))
    return float(0.5 * (t[i] + t[i + n - 1])), float(m[i])


def face_probe_force(case: Case, k: int, series) -> tuple[np.ndarray, np.ndarray]:
    """The force of the water on a face from the pressures of its probes ``case.face_probes[k]``
    (a pressure.csv series): each probe's pressure over its share of the face — from the face's
    end or the midpoint to the previous probe, to the midpoint to the next or the face's other end
    (a laboratory's transducers integrated so) —, a dry probe (NaN) counting 0. Returns (F_x,
    F_z) [N/m] per metre width, the push along −n, n the face's outward normal."""
    names, px, pz = face_probe_points(case, k)
    fp = case.face_probes[k]
    f = face_of(case, f"face_probes[{k}].face", fp.solid, fp.face)
    s = (px - f.a[0]) * f.t[0] + (pz - f.a[1]) * f.t[1]  # along the face from its end a [m]
    order = np.argsort(s)
    s = s[order]
    edges = np.concatenate([[0.0], 0.5 * (s[1:] + s[:-1]), [f.length]])
    share = np.diff(edges)
    p = np.stack([np.nan_to_num(series[names[i]], nan=0.0) for i in order], axis=1)
    fn = p @ share  # ∫ p ds [N/m]
    return -fn * f.n[0], -fn * f.n[1]


def density_rows(run: Run, impact: tuple[float, str] | None = None, window: float = 0.5) -> list[Row]:
    """The thesis' table 6-1 check (max |ρ−ρ0|/ρ0 < 1 %, Monaghan) over the run, and, given
    ``impact`` = (t [s], what peaks then), over ``window`` [s] either side of the impact, read from
    the run's density record (the fluid's largest variation between samples); with the part the
    water has at rest at its deepest, (1 + ρ0 g d/B)^(1/γ) − 1 ≈ 1/coef_sound², for scale."""
    prm = run.info["parameters"]
    d = run.info["case"]["eos"].get("depth") or 0.0
    static = (1 + prm["rho0"] * prm["g"] * d / prm["b"]) ** (1 / prm["gamma"]) - 1 if d else float("nan")
    when = run.info.get("max_density_time")
    at = f" (fluid, at t = {when:.3g} s)" if when is not None and math.isfinite(when) else ""
    rows = [Row(f"max density variation ∣ρ−ρ0∣/ρ0{at}", "", "< 0.01 (Monaghan)", None, run.info["max_density_variation"],
                "< 1 %", reference=0.0, tolerance=0.01, absolute=True)]
    rec = run.series("density")
    if impact is not None and rec is not None and math.isfinite(impact[0]):
        t0, what = impact
        sel = (rec.t >= t0 - window) & (rec.t <= t0 + window)
        v = float(np.max(rec["max_variation"][sel])) if sel.any() else float("nan")
        rows.append(Row(f"  at the impact (±{window:g} s of the peak {what}, t = {t0:.3g} s)", "", "< 0.01", None, v,
                        "< 1 % (the thesis' c0)", reference=0.0, tolerance=0.01, absolute=True))
        if "bulk_variation" in rec:  # the water only: films, sheets and drops left out (measure.density)
            b = rec["bulk_variation"][sel]
            b = float(np.nanmax(b)) if np.isfinite(b).any() else float("nan")
            rows.append(Row(f"  at the impact, the water only (fluid fraction ≥ {BULK_FRACTION:g}: no film, sheet or drop)", "",
                            "< 0.01", None, b, "< 1 % (the thesis' c0)", reference=0.0, tolerance=0.01,
                            absolute=True))
    rows.append(Row("  of which hydrostatic at rest, (1 + ρ0 g d/B)^(1/γ) − 1", "", None, None, static, ""))
    return rows


def run_line(run: Run) -> str:
    """One sentence on the run: particles, spacing, variants, steps, wall time, machine."""
    i = run.info
    src = i.get("source", {})
    how = (f"{i['steps']} steps to t = {i['t_end']:.3g} s in {i['wall_s']:.0f} s on {i['machine']['threads']} "
           f"thread(s) ({i['machine']['platform']})" if "steps" in i and "wall_s" in i and "machine" in i
           else f"to t = {i['t_end']:.3g} s (steps and wall time not recorded)")
    if "run" in src:  # measured again from a run's frames (replay.remeasure)
        how += (f"; measured from {i.get('frames')} of its {src['frames']} particle frames ({src['run']}, "
                f"{src.get('run_status')}): every record at the frames' interval")
    # a key changed at a resume (ζ for an impact): the run line says from when
    for seg in i.get("sittings", []):
        for key, (before, now) in seg.get("changed", {}).items():
            how += f"; {key} {before} until t = {seg['from_t']:.4g} s, {now} from then on"
    sch = i["case"].get("scheme", {})
    # the walls change what a lab case reads (DBC's drag, mDBC's free slip): say which they were
    walls = sch.get("boundary", "?") + ("" if sch.get("wall_friction", "none") == "none"
                                         else f" with wall friction {sch['wall_friction']}")
    return (f"Run: {i['particles']['fluid']} fluid + {i['particles']['boundary']} boundary particles, "
            f"dx = {i['case']['resolution']['dx']} m, walls {walls}, variants {i['case'].get('variants', {})}, {how}.")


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


def draw_records(figdir, group: dict, runs=None):
    """Draw one ``records`` group into ``figdir/{name}.png`` and return its Figure.

    A group is {name, caption, xlabel, panels}; a panel {title, ylabel, xlim, ref: [(t, v,
    label, style)], sim: (t, v)}. With ``runs`` = [(label, panels of that run)] every run's
    record is overlaid (``sphflume compare``); otherwise the group's own run is drawn."""
    from sphflume.io.report import Figure, plot_series
    styles = ["r-", "b-", "g-", "m-", "c-", "y-"]
    out = []
    for k, panel in enumerate(group["panels"]):
        sims = [(*panel["sim"], "sphflume", "r-")] if runs is None else \
            [(*pan[k]["sim"], label, styles[j % len(styles)]) for j, (label, pan) in enumerate(runs)]
        out.append(dict(panel, lines=list(panel["ref"]) + sims))
    plot_series(figdir / f"{group['name']}.png", out, xlabel=group["xlabel"])
    return Figure(f"{group['name']}.png", group["caption"])


def fluid_frames(run: Run, until: float | None = None, since: float = -math.inf, velocity: bool = False):
    """(t [s], x, z [m] of the fluid particles[, their horizontal velocity u [m/s] with
    ``velocity``]) of each of the run's frames from ``since`` up to ``until`` [s]."""
    for k, (t, _) in enumerate(run.frames):
        if until is not None and t > until:
            return
        if t < since:
            continue
        fr = run.frame(k)
        fl = fr["type"] == FLUID
        pts = fr["points"][fl]
        yield (t, pts[:, 0], pts[:, 2], fr["velocity"][fl, 0]) if velocity else (t, pts[:, 0], pts[:, 2])


def air_test(run: Run) -> dict:
    """The keyword arguments of ``measure.breaking.overturned`` that make a gap in a column air
    only where the run's kernel sees air too (its h, particle volume and kernel); none for a run
    that did not record them."""
    prm = run.info.get("parameters", {})
    if "h" not in prm:
        return {}
    return dict(h=prm["h"], volume=prm["mass"] / prm["rho0"], kernel=run.info["case"]["scheme"]["kernel"])
