"""Sample boxes: the mean of particle values in bins along one coordinate, for the particles a
mask selects (the thesis' sampling areas: its PRESSURE and VELOCITY options, appendix A)."""
from __future__ import annotations

import numpy as np


def bin_means(sel, coord, edges, *values):
    """Means of each of ``values`` over the selected particles in the bins
    [edges[k], edges[k+1]) of ``coord`` (NaN where a bin is empty), then the counts."""
    k = np.searchsorted(edges, coord[sel], side="right") - 1
    ok = (k >= 0) & (k < edges.size - 1)
    nb = edges.size - 1
    n = np.bincount(k[ok], minlength=nb).astype(float)
    out = []
    for v in values:
        tot = np.bincount(k[ok], weights=v[sel][ok], minlength=nb)
        with np.errstate(invalid="ignore", divide="ignore"):
            out.append(np.where(n > 0, tot / n, np.nan))
    return (*out, n)
