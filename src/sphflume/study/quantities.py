"""What a sweep tabulates of each run: the report rows of a laboratory case (its quantities,
their measured values and errors), or, for any other case, the peak of every record it
wrote (each gauge's highest surface, each force component's largest magnitude, each probe's
highest pressure, the overtopped volume, the highest runup). Reads run folders only.
"""
from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np

from sphflume import experiments
from sphflume.io.report import Row
from sphflume.io.results import Run

#: Series → (what its peak is called, unit, how the peak is taken).
_PEAKS = {"gauges": ("highest surface", "m", np.nanmax),
          "forces": ("largest |F|", "N/m", lambda v: np.nanmax(np.abs(v))),
          "pressure": ("highest pressure", "Pa", np.nanmax),
          "overtopping": ("last value", "", lambda v: v[-1]),
          "runup": ("highest", "m", np.nanmax)}


def rows(run: Run, only: list[str] | None = None) -> list[Row]:
    """The run's tabulated quantities (see the module); with ``only``, the rows whose name holds
    one of those texts."""
    exp = experiments.get(run.info["case"].get("name", ""))
    if exp is not None and run.info.get("steps"):
        with tempfile.TemporaryDirectory() as tmp:  # the report's own figures are not wanted
            _, out, _, _ = exp.compare(run, Path(tmp))
    else:
        out = peaks(run)
    if only:
        out = [r for r in out if any(q in r.quantity for q in only)]
    return out


def peaks(run: Run) -> list[Row]:
    """The peak of every column of every record the run wrote."""
    out = []
    for name, (what, unit, peak) in _PEAKS.items():
        s = run.series(name)
        if s is None or not s.t.size:
            continue
        for col in s.names:
            v = s[col]
            val = float(peak(v)) if np.isfinite(v).any() else math.nan
            out.append(Row(f"{name}: {col} {what}", unit, None, None, val))
    return out


def as_dicts(rs: list[Row]) -> list[dict]:
    """Rows as plain dicts (what a worker sends back): quantity, unit, value, error, passed,
    measured, target."""
    return [dict(quantity=r.quantity.strip(), unit=r.unit, value=r.sphflume, error=r.error, passed=r.passed,
                 measured=r.measured, target=r.target, absolute=r.absolute) for r in rs]
