"""A finished run's files, opened for analysis: the time series a run writes and its frames.

The end of the data chain (run folder → report): nothing here runs or changes a simulation.
"""
from __future__ import annotations

import json
from functools import cached_property
from pathlib import Path

import numpy as np

from sphflume.io.output import read_pvd, read_series, read_vtu


class RunFileError(Exception):
    """A file of a run folder that cannot be read: ``path: reason``."""

    def __init__(self, path, reason: str):
        self.path, self.reason = str(path), reason
        super().__init__(f"{path}: {reason}")


class Series:
    """A CSV time series: ``t`` [s] and one column per name."""

    def __init__(self, path: Path):
        self.path = path
        try:
            self.names, a = read_series(path)
        except (OSError, ValueError, IndexError) as err:
            raise RunFileError(path, f"not a readable time series ({_first_line(err)})") from None
        if a.size and a.shape[1] != len(self.names) + 1:
            raise RunFileError(path, f"rows have {a.shape[1]} columns, the header {len(self.names) + 1}")
        self.t = a[:, 0]
        self._a = a

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.names:
            raise RunFileError(self.path, f"has no column '{name}' (its columns: {', '.join(self.names)})")
        return self._a[:, 1 + self.names.index(name)]

    def __contains__(self, name: str) -> bool:
        return name in self.names


class Run:
    """The files of one run folder: ``info`` (run.json), whichever series it wrote, its frames.
    What ``Simulation.run()`` returns and ``sphflume.read_results(folder)`` opens."""

    def __init__(self, folder: str | Path, info: dict | None = None):
        self.folder = Path(folder)
        if info is None:
            path = self.folder / "run.json"
            if not path.is_file():
                raise RunFileError(path, "missing: not a run's folder (a run writes run.json when it starts)")
            try:
                info = json.loads(path.read_text())
            except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
                raise RunFileError(path, f"damaged or cut short ({_first_line(err)})") from None
            if not isinstance(info, dict) or "status" not in info or "case" not in info:
                raise RunFileError(path, "not a sphflume run record (no status or case)")
        self.info = info

    @property
    def out_dir(self) -> Path:
        """The run folder (the name ``RunResult`` had for it)."""
        return self.folder

    def series(self, name: str) -> Series | None:
        """``gauges``, ``pressure``, ``forces``, ``overtopping``, ``runup``, ``velocity``, ``wavemakers``."""
        p = self.folder / f"{name}.csv"
        return Series(p) if p.exists() else None

    def require(self, names) -> None:
        """Raise RunFileError for the first of the series ``names`` the folder lacks or cannot read."""
        for name in names:
            path = self.folder / f"{name}.csv"
            if not path.is_file():
                raise RunFileError(path, "missing (this report needs it)")
            Series(path)

    @cached_property
    def frames(self) -> list[tuple[float, Path]]:
        pvd = self.folder / "particles.pvd"
        return read_pvd(pvd) if pvd.exists() else []

    def frame(self, k: int) -> dict:
        """Arrays of frame k (negative counts from the end): points (N × 3), velocity, density,
        pressure, type, id."""
        return _frame(self.frames[k][1])

    def frame_near(self, t: float) -> tuple[float, dict] | None:
        """The frame closest to time t [s]: (its time, its arrays), or None without frames."""
        if not self.frames:
            return None
        k = int(np.argmin([abs(tf - t) for tf, _ in self.frames]))
        return self.frames[k][0], _frame(self.frames[k][1])


def _frame(path: Path) -> dict:
    if not path.is_file():
        raise RunFileError(path, "missing (listed in particles.pvd)")
    try:
        out = read_vtu(path)
    except (OSError, ValueError, IndexError, KeyError) as err:
        raise RunFileError(path, f"damaged or cut short ({_first_line(err)})") from None
    sizes = {k: len(v) for k, v in out.items()}
    if "points" not in out or len(set(sizes.values())) != 1:
        raise RunFileError(path, f"damaged or cut short (arrays of sizes {sizes})")
    return out


def _first_line(err: Exception) -> str:
    return (str(err).strip().splitlines() or [type(err).__name__])[0]


def peak(t: np.ndarray, v: np.ndarray, t0: float = -np.inf, t1: float = np.inf) -> tuple[float, float]:
    """(time, value) of the maximum of v within [t0, t1], ignoring NaN."""
    sel = (t >= t0) & (t <= t1) & np.isfinite(v)
    if not sel.any():
        return float("nan"), float("nan")
    i = np.flatnonzero(sel)[np.argmax(v[sel])]
    return float(t[i]), float(v[i])
