"""Board motion read from a file: rows of time [s], displacement [m] and, optionally, velocity
[m/s] — SPHysics' paddle motion file (whitespace-separated) or CSV (a header line is allowed).
Between rows the displacement and velocity are interpolated linearly; before the first row
and after the last the board rests at the end values. Without a velocity column the velocity
is the slope of the displacement between rows.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np


class MotionFileError(ValueError):
    pass


def read_motion(path) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """(t, X, U or None) from a motion file; a clear error for anything malformed."""
    path = Path(path)
    if not path.is_file():
        raise MotionFileError(f"{path}: no such motion file")
    try:
        text_all = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise MotionFileError(f"{path}: not a text file (t, X[, U] rows of numbers)") from None
    except OSError as err:
        raise MotionFileError(f"{path}: cannot read: {err.strerror}") from None
    rows = []
    for n, line in enumerate(text_all.splitlines(), 1):
        text = line.split("#", 1)[0].strip()
        if not text:
            continue
        parts = text.replace(",", " ").split()
        try:
            rows.append([float(v) for v in parts])
        except ValueError:
            if not rows and n == 1:
                continue  # a CSV header
            raise MotionFileError(f"{path}: line {n}: not numbers: {line!r}") from None
        if len(parts) not in (2, 3):
            raise MotionFileError(f"{path}: line {n}: expected 2 or 3 columns (t, X[, U]), got {len(parts)}")
    if len(rows) < 2:
        raise MotionFileError(f"{path}: needs at least two rows of t, X[, U]")
    if len({len(r) for r in rows}) != 1:
        raise MotionFileError(f"{path}: rows have different numbers of columns")
    a = np.array(rows)
    if not np.all(np.diff(a[:, 0]) > 0):
        k = int(np.argmin(np.diff(a[:, 0]) > 0)) + 2
        raise MotionFileError(f"{path}: time must increase strictly (row {k})")
    if not np.isfinite(a).all():
        raise MotionFileError(f"{path}: non-finite values")
    return a[:, 0], a[:, 1], (a[:, 2] if a.shape[1] == 3 else None)


@dataclass(frozen=True)
class FileMotion:
    """Board displacement and velocity interpolated from a table (relative to the first row)."""
    t: np.ndarray
    X: np.ndarray
    U: np.ndarray | None
    source: str = ""

    @classmethod
    def from_file(cls, path):
        t, X, U = read_motion(path)
        return cls(t, X, U, str(path))

    def displacement(self, t):
        return np.interp(t, self.t, self.X) - self.X[0]

    def velocity(self, t):
        t = np.asarray(t, float)
        if self.U is not None:
            u = np.interp(t, self.t, self.U)
        else:
            slope = np.diff(self.X) / np.diff(self.t)
            k = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, slope.size - 1)
            u = slope[k]
        return np.where((t < self.t[0]) | (t > self.t[-1]), 0.0, u)

    def describe(self) -> dict:
        return {"type": "motion_file", "file": self.source, "rows": int(self.t.size),
                "stroke": float(self.X.max() - self.X.min()), "duration": float(self.t[-1] - self.t[0])}
