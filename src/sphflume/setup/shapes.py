"""Plane shapes the solids are made of: polygons, their point tests and distances, and the
straight named faces probes stand on. Pure geometry [m]: nothing here knows the case file; each
solid of the schema (``setup.case.schema``) gives its own polygons and faces from these.
"""
from __future__ import annotations

import math

import numpy as np


def box(x0, x1, z0, z1) -> list[tuple[float, float]]:
    """The rectangle [x0, x1] × [z0, z1], counter-clockwise from its lower-left corner."""
    return [(x0, z0), (x1, z0), (x1, z1), (x0, z1)]


def signed_area(pts) -> float:
    """Signed area [m²] (shoelace), positive counter-clockwise."""
    return 0.5 * sum(x0 * z1 - x1 * z0 for (x0, z0), (x1, z1) in zip(pts, pts[1:] + pts[:1]))


def _orientation(a, b, c) -> float:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def segments_cross(a, b, c, d) -> bool:
    """Whether the closed segments ab and cd share a point (touching counts)."""
    o1, o2, o3, o4 = _orientation(a, b, c), _orientation(a, b, d), _orientation(c, d, a), _orientation(c, d, b)
    if ((o1 > 0) != (o2 > 0)) and o1 != 0 and o2 != 0 and ((o3 > 0) != (o4 > 0)) and o3 != 0 and o4 != 0:
        return True

    def on(p, q, r):  # r on segment pq, given collinear
        return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(p[1], q[1])
    return ((o1 == 0 and on(a, b, c)) or (o2 == 0 and on(a, b, d)) or (o3 == 0 and on(c, d, a))
            or (o4 == 0 and on(c, d, b)))


def self_intersection(pts) -> tuple[int, int] | None:
    """The first pair of edges (i, j) of a closed polygon that meet other than at the corner
    they share, or None for a simple polygon. Edge i runs from point i to point i+1."""
    n = len(pts)
    for i in range(n):
        a, b = pts[i], pts[(i + 1) % n]
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):  # neighbours share a corner
                c, d = pts[j], pts[(j + 1) % n]
                # a neighbour folding back along the edge overlaps it: collinear and pointing back
                shared, other_a, other_b = (b, a, d) if j == i + 1 else (a, b, c)
                if _orientation(other_a, shared, other_b) == 0 and \
                        (other_a[0] - shared[0]) * (other_b[0] - shared[0]) + \
                        (other_a[1] - shared[1]) * (other_b[1] - shared[1]) > 0:
                    return i, j
                continue
            if segments_cross(a, b, pts[j], pts[(j + 1) % n]):
                return i, j
    return None


def counter_clockwise(pts) -> list:
    """The polygon in counter-clockwise order."""
    return pts[::-1] if signed_area(pts) < 0 else pts


def points_in_polygon(x: np.ndarray, z: np.ndarray, poly) -> np.ndarray:
    """Even-odd ray casting, vectorised over points; points on an edge count as inside."""
    p = np.asarray(poly, dtype=float)
    inside = np.zeros(x.shape, bool)
    on_edge = np.zeros(x.shape, bool)
    for (xa, za), (xb, zb) in zip(p, np.roll(p, -1, axis=0)):
        crosses = ((za > z) != (zb > z))
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = xa + (z - za) * (xb - xa) / (zb - za)
        inside ^= crosses & (x < xc)
        on_edge |= dist_segment(x, z, xa, za, xb, zb) < 1e-9
    return inside | on_edge


def dist_segment(x, z, xa, za, xb, zb):
    """Distance [m] from points to the segment (xa, za)–(xb, zb)."""
    ex, ez = xb - xa, zb - za
    L2 = ex * ex + ez * ez
    t = np.clip(((x - xa) * ex + (z - za) * ez) / L2, 0.0, 1.0) if L2 > 0 else 0.0
    return np.hypot(x - (xa + t * ex), z - (za + t * ez))


def dist_to_polygon_edges(x, z, poly) -> np.ndarray:
    """Distance [m] from points to the nearest edge of a polygon."""
    p = np.asarray(poly, dtype=float)
    d = np.full(x.shape, np.inf)
    for (xa, za), (xb, zb) in zip(p, np.roll(p, -1, axis=0)):
        d = np.minimum(d, dist_segment(x, z, xa, za, xb, zb))
    return d


def polygon_segments(poly):
    """(a, b, n) edges of a counter-clockwise polygon, n the outward unit normal."""
    p = [tuple(map(float, v)) for v in poly]
    segs = []
    for a, b in zip(p, p[1:] + p[:1]):
        ex, ez = b[0] - a[0], b[1] - a[1]
        L = np.hypot(ex, ez)
        if L > 0:
            segs.append((a, b, (ez / L, -ex / L)))
    return segs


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


def outward(a, b, poly) -> tuple[float, float]:
    """The normal of edge a → b that points out of the polygon."""
    ex, ez = b[0] - a[0], b[1] - a[1]
    L = math.hypot(ex, ez)
    n = (ez / L, -ex / L)
    mx, mz = 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])
    eps = 1e-6 * max(L, 1e-3)
    if points_in_polygon(np.array([mx + eps * n[0]]), np.array([mz + eps * n[1]]), poly)[0]:
        n = (-n[0], -n[1])
    return n


def edge_face(poly, i, j) -> Face:
    """The face along the polygon's edge from point i to point j, normal outward."""
    a, b = poly[i], poly[j]
    return Face(a, b, outward(a, b, poly))
