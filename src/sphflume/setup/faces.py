"""Named faces of the solids: where probes and sampling columns go.

A face is a straight segment a → b [m] with the unit normal n pointing out of the solid (into
the water) and the unit tangent t = (b − a)/|b − a|. Names per shape:

- wall: front (x = x0, facing −x), back (x = x1), top; box: left, right, bottom, top;
- seawall: front, crest, back; caisson: front, top, back (of the caisson), mound_front,
  mound_crest, mound_back; beach: slope1, slope2, … (its segments, seaward first);
- polygon: edge1 … edgeN (edge k from point k to point k+1); tank: left, right, bottom, top
  (the walls it has, normal into the tank).
"""
from __future__ import annotations

import math

import numpy as np

from sphflume.setup.case import Beach, CaissonOnMound, CaseError, Seawall, SolidBox, SolidPolygon, Tank, Wall
from sphflume.setup.structures import polygons


class Face:
    """A straight face: ends a, b [m], outward unit normal n and unit tangent t."""

    def __init__(self, a, b, n):
        self.a = np.asarray(a, float)
        self.b = np.asarray(b, float)
        self.length = float(np.hypot(*(self.b - self.a)))
        self.t = (self.b - self.a) / self.length
        self.n = np.asarray(n, float)

    @property
    def angle(self) -> float:
        """φ [rad]: the face's inclination to the horizontal (thesis eqs 5-4, 5-5)."""
        return math.atan2(abs(self.t[1]), abs(self.t[0]))

    def point_at(self, s):
        """Points at distance s [m] from a along the face."""
        s = np.asarray(s, float)
        return self.a[0] + s * self.t[0], self.a[1] + s * self.t[1]


def _outward(a, b, poly) -> tuple[float, float]:
    """The normal of edge a → b that points out of the polygon."""
    from sphflume.setup.geometry import points_in_polygon
    ex, ez = b[0] - a[0], b[1] - a[1]
    L = math.hypot(ex, ez)
    n = (ez / L, -ex / L)
    mx, mz = 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])
    eps = 1e-6 * max(L, 1e-3)
    if points_in_polygon(np.array([mx + eps * n[0]]), np.array([mz + eps * n[1]]), poly)[0]:
        n = (-n[0], -n[1])
    return n


def _edge(poly, i, j) -> Face:
    a, b = poly[i], poly[j]
    return Face(a, b, _outward(a, b, poly))


def faces(solid) -> dict[str, Face]:
    """The named faces of a solid."""
    if isinstance(solid, Tank):
        (x0, x1), (z0, z1) = solid.x, solid.z
        all_ = {"left": Face((x0, z0), (x0, z1), (1, 0)), "right": Face((x1, z0), (x1, z1), (-1, 0)),
                "bottom": Face((x0, z0), (x1, z0), (0, 1)), "top": Face((x0, z1), (x1, z1), (0, -1))}
        return {k: v for k, v in all_.items() if k in solid.walls}
    if isinstance(solid, (Wall, SolidBox)):
        (x0, x1), (z0, z1) = solid.x, solid.z
        out = {"left": Face((x0, z0), (x0, z1), (-1, 0)), "right": Face((x1, z0), (x1, z1), (1, 0)),
               "bottom": Face((x0, z0), (x1, z0), (0, -1)), "top": Face((x0, z1), (x1, z1), (0, 1))}
        if isinstance(solid, Wall):
            return {"front": out["left"], "back": out["right"], "top": out["top"]}
        return out
    if isinstance(solid, Seawall):
        tx, tz = solid.toe
        back = tz if solid.back_z is None else solid.back_z
        x1 = tx + solid.front_slope * (solid.crest_z - tz)
        x2 = x1 + solid.crest_width
        x3 = x2 + solid.back_slope * (solid.crest_z - back)
        poly = polygons(solid)[0]
        pts = [(tx, tz), (x1, solid.crest_z), (x2, solid.crest_z), (x3, back)]
        return {name: Face(pts[k], pts[k + 1], _outward(pts[k], pts[k + 1], poly))
                for k, name in enumerate(("front", "crest", "back"))}
    if isinstance(solid, CaissonOnMound):
        mound, box = polygons(solid)
        # mound: toe, heel, back crest, front crest (structures.polygons); box: ccw from lower left
        return {"front": _edge(box, 0, 3), "top": _edge(box, 3, 2), "back": _edge(box, 1, 2),
                "mound_front": _edge(mound, 0, 3), "mound_crest": _edge(mound, 3, 2),
                "mound_back": _edge(mound, 2, 1)}
    if isinstance(solid, Beach):
        prof = list(solid.points)
        poly = polygons(solid)[0]
        return {f"slope{k + 1}": Face(prof[k], prof[k + 1], _outward(prof[k], prof[k + 1], poly))
                for k in range(len(prof) - 1)}
    if isinstance(solid, SolidPolygon):
        poly = list(solid.points)
        return {f"edge{k + 1}": _edge(poly, k, (k + 1) % len(poly)) for k in range(len(poly))}
    raise TypeError(type(solid).__name__)


def face_of(case, key: str, solid: int, name: str) -> Face:
    """The face ``name`` of ``case.solids[solid]``, or a CaseError naming ``key``."""
    fs = faces(case.solids[solid])
    if name not in fs:
        raise CaseError(case.source, key, f"solids[{solid}] ({case.solids[solid].type}) has no face "
                        f"'{name}' (its faces: {', '.join(fs)})")
    return fs[name]


def face_probe_points(case, k: int):
    """Names and (x, z) [m] of the probes of ``case.face_probes[k]``."""
    fp = case.face_probes[k]
    key = f"face_probes[{k}]"
    f = face_of(case, f"{key}.face", fp.solid, fp.face)
    if fp.count is not None:
        s = (np.arange(fp.count) + 0.5) * f.length / fp.count
    else:
        axis, vals = (0, fp.x) if fp.x is not None else (1, fp.z)
        if abs(f.t[axis]) < 1e-9:
            raise CaseError(case.source, f"{key}.{'xz'[axis]}", f"face '{fp.face}' does not extend along "
                            f"{'xz'[axis]}: give {'zx'[axis]} (or count) instead")
        s = (np.asarray(vals, float) - f.a[axis]) / f.t[axis]
        bad = (s < -1e-9) | (s > f.length + 1e-9)
        if bad.any():
            v = np.asarray(vals)[bad][0]
            lo, hi = sorted((f.a[axis], f.b[axis]))
            raise CaseError(case.source, f"{key}.{'xz'[axis]}", f"{v} is not on face '{fp.face}' "
                            f"({'xz'[axis]} = {lo:.6g} … {hi:.6g})")
    px, pz = f.point_at(s)
    px, pz = px + fp.offset * f.n[0], pz + fp.offset * f.n[1]
    return [f"{fp.name}{i + 1}" for i in range(s.size)], px, pz


def check_faces(case) -> None:
    """Raise a CaseError for any face a probe or a sampling force names that its solid lacks, or
    a probe position that is not on its face (so a case fails before it runs)."""
    for k in range(len(case.face_probes)):
        face_probe_points(case, k)
    for k, fp in enumerate(case.forces):
        if fp.method == "sampling":
            face_of(case, f"forces[{k}].face", fp.solid, fp.face)
