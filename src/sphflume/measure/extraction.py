"""The thesis' appendix-A extraction (its C++ ``data_analysis.cpp``) on particle frames: columns
of sampling areas read for the mean pressure, the mean x-velocity or the highest water particle
(``io.sphysics.Extraction`` describes the input)."""
from __future__ import annotations

import numpy as np

from sphflume.measure.sampling import bin_means


def sample(ex, x, z, u, p) -> list[np.ndarray]:
    """One row per column of ``ex``: the mean pressure [Pa] (PRESSURE) or x-velocity [m/s]
    (VELOCITY, X_VELOCITY) of the water particles (x, z [m], u [m/s], p [Pa]) in each area
    (NaN where an area is empty), or for Z_POS the highest water particle within the column's
    width [m] (z2 on a slope; NaN if none)."""
    x2, z2 = ex.axes(x, z)
    lv = ex.levels()
    edges = np.concatenate([lv - 0.5 * ex.z_dim, [lv[-1] + 0.5 * ex.z_dim]])
    value = p if ex.prop == "PRESSURE" else u
    out = []
    for c in ex.centres():
        sel = np.abs(x2 - c) <= 0.5 * ex.x_dim
        if ex.prop == "Z_POS":
            inside = sel & (z2 >= ex.z_min) & (z2 < ex.z_max)
            out.append(np.array([z2[inside].max() if inside.any() else np.nan]))
        else:
            out.append(bin_means(sel, z2, edges, value)[0])
    return out


def column_names(ex) -> list[str]:
    """CSV column names of one extraction column: the areas' centres, or max_z."""
    if ex.prop == "Z_POS":
        return ["max_z"]
    return [f"z{z:.4f}" for z in ex.levels()]
