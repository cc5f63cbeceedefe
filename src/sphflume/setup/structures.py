"""Named structures → polygons (x, z) [m], counter-clockwise, for the particle generator.

Each shape of the case file (wall, seawall, beach, caisson on a mound, box, polygon) is one or
more closed polygons; a tank is not a polygon (its walls are bands outside a box) and is handled
by ``geometry`` itself.
"""
from __future__ import annotations

from sphflume.setup.case import Beach, CaissonOnMound, Seawall, SolidBox, SolidPolygon, Wall


def _box(x0, x1, z0, z1):
    return [(x0, z0), (x1, z0), (x1, z1), (x0, z1)]


def polygons(solid) -> list[list[tuple[float, float]]]:
    """The polygons that make up a (non-tank) solid."""
    if isinstance(solid, (SolidBox, Wall)):
        return [_box(solid.x[0], solid.x[1], solid.z[0], solid.z[1])]
    if isinstance(solid, SolidPolygon):
        return [list(solid.points)]
    if isinstance(solid, Seawall):
        tx, tz = solid.toe
        back = tz if solid.back_z is None else solid.back_z
        base = min(tz, back) if solid.base_z is None else solid.base_z
        x1 = tx + solid.front_slope * (solid.crest_z - tz)       # top of the front face
        x2 = x1 + solid.crest_width                               # end of the crest
        x3 = x2 + solid.back_slope * (solid.crest_z - back)       # foot of the back face
        pts = [(tx, tz), (x1, solid.crest_z), (x2, solid.crest_z), (x3, back)]
        if base < back - 1e-12:
            pts.append((x3, base))
        if base < tz - 1e-12:
            pts.append((tx, base))
        return [pts[::-1] if _area(pts) < 0 else pts]
    if isinstance(solid, Beach):
        prof = list(solid.points)
        pts = [(prof[0][0], solid.base_z), (prof[-1][0], solid.base_z)] + prof[::-1]
        return [pts[::-1] if _area(pts) < 0 else pts]
    if isinstance(solid, CaissonOnMound):
        m, c = solid.mound, solid.caisson
        top = m.base_z + m.height
        c0 = m.toe_x + m.front_slope * m.height
        c1 = c0 + m.crest_width
        mound = [(m.toe_x, m.base_z), (c1 + m.back_slope * m.height, m.base_z), (c1, top), (c0, top)]
        return [mound, _box(c.x, c.x + c.width, top, top + c.height)]
    raise TypeError(f"not a polygon solid: {type(solid).__name__}")


def _area(pts) -> float:
    """Signed area [m²] (shoelace), positive counter-clockwise."""
    return 0.5 * sum(x0 * z1 - x1 * z0 for (x0, z0), (x1, z1) in zip(pts, pts[1:] + pts[:1]))


def area(solid) -> float:
    """Area of a solid's cross-section [m²] (its polygons do not overlap)."""
    return sum(abs(_area(p)) for p in polygons(solid))
