"""SPHysics 2D output read back: the PART files and the DT file of output times (SPHysics v2.2,
``poute_2D.f``), and the extraction input of the thesis' appendix A.

A run folder of SPHysics 2D holds:

- ``PART_0001``, ``PART_0002``, … (and ``IPART``, the initial state, ``EPART``, the last): one
  line per particle, boundary particles first (the nb of ``matlabin``), seven columns in Fortran
  ``7e16.8``: x, z [m], u, w [m/s], ρ [kg/m³], p [Pa], m [kg/m];
- ``DT``: a header line ``time dt1 dt2 dt_new``, then one line per PART file in order: the time
  of the output [s] and three time steps;
- ``matlabin`` (written by SPHysicsGen): np, vlx, vly, vlz, out, nb, nbf, one per line (np:
  all particles, nb: boundary particles, nbf: the fixed ones among them).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

COLUMNS = ("x", "z", "u", "w", "rho", "p", "m")
_PART = re.compile(r"^PART_(\d{4,})$")


class SPHysicsError(Exception):
    """A SPHysics file that cannot be read: ``path: reason``."""

    def __init__(self, path, reason: str):
        self.path, self.reason = str(path), reason
        super().__init__(f"{path}: {reason}")


def _numbers(path: Path, line_no: int, text: str, want: int | None = None) -> list[float]:
    try:
        vals = [float(v.replace("D", "E").replace("d", "e")) for v in text.split()]
    except ValueError:
        raise SPHysicsError(path, f"line {line_no}: not numbers: {text.strip()[:60]!r}") from None
    if want is not None and len(vals) != want:
        raise SPHysicsError(path, f"line {line_no}: {len(vals)} values, a PART line has {want} "
                            f"({', '.join(COLUMNS)})")
    if not all(np.isfinite(vals)):
        raise SPHysicsError(path, f"line {line_no}: a value is not finite: {text.strip()[:60]!r}")
    return vals


def read_part(path) -> dict[str, np.ndarray]:
    """The seven columns of one PART file as arrays (``COLUMNS``), in file order."""
    path = Path(path)
    if not path.is_file():
        raise SPHysicsError(path, "missing")
    try:
        lines = path.read_text().splitlines()
    except (OSError, UnicodeDecodeError) as err:
        raise SPHysicsError(path, f"unreadable ({err})") from None
    rows = [_numbers(path, k + 1, ln, 7) for k, ln in enumerate(lines) if ln.strip()]
    if not rows:
        raise SPHysicsError(path, "empty: no particle")
    a = np.array(rows, float)
    return {name: np.ascontiguousarray(a[:, k]) for k, name in enumerate(COLUMNS)}


def read_dt(path) -> np.ndarray:
    """Output times [s] of the PART files, from a DT file (its header line skipped)."""
    path = Path(path)
    if not path.is_file():
        raise SPHysicsError(path, "missing (SPHysics writes the output times there)")
    lines = path.read_text().splitlines()
    t = []
    for k, ln in enumerate(lines[1:], start=2):
        if ln.strip():
            t.append(_numbers(path, k, ln)[0])
    t = np.array(t)
    if t.size > 1 and np.any(np.diff(t) <= 0):
        k = int(np.flatnonzero(np.diff(t) <= 0)[0])
        raise SPHysicsError(path, f"times do not increase (line {k + 3}: {t[k + 1]} after {t[k]})")
    return t


def read_matlabin(path) -> dict:
    """np, vlx, vly, vlz, out, nb, nbf from SPHysicsGen's ``matlabin``."""
    path = Path(path)
    vals = [ln.split()[0] for ln in path.read_text().splitlines() if ln.strip()]
    names = ("np", "vlx", "vly", "vlz", "out", "nb", "nbf")
    if len(vals) < len(names):
        raise SPHysicsError(path, f"{len(vals)} values, matlabin has {len(names)} ({', '.join(names)})")
    out = {}
    for name, v in zip(names, vals):
        try:
            out[name] = int(v) if name in ("np", "nb", "nbf") else float(v.replace("D", "E"))
        except ValueError:
            raise SPHysicsError(path, f"{name}: not a number: {v!r}") from None
    return out


@dataclass
class SPHysicsRun:
    """The output of one SPHysics 2D run: its PART files with their times, and nb / nbf."""
    folder: Path
    parts: list[Path]
    times: np.ndarray
    nb: int
    nbf: int
    initial: Path | None   # IPART, at t = 0, if there

    @classmethod
    def open(cls, folder, nb: int | None = None, nbf: int | None = None) -> "SPHysicsRun":
        """Read a SPHysics run folder; ``nb``/``nbf`` override (or stand in for) ``matlabin``."""
        folder = Path(folder)
        if not folder.is_dir():
            raise SPHysicsError(folder, "not a folder")
        parts = sorted((p for p in folder.iterdir() if _PART.match(p.name)), key=lambda p: int(p.name[5:]))
        if not parts:
            raise SPHysicsError(folder, "holds no PART_NNNN file (not a SPHysics 2D run folder?)")
        numbers = [int(p.name[5:]) for p in parts]
        if numbers != list(range(1, len(parts) + 1)):
            gap = next(k + 1 for k, n in enumerate(numbers) if n != k + 1)
            raise SPHysicsError(folder / f"PART_{gap:04d}", "missing: the PART files must run 1, 2, 3, … with no gap")
        times = read_dt(folder / "DT")
        if times.size < len(parts):
            raise SPHysicsError(folder / "DT", f"lists {times.size} output times for {len(parts)} PART files")
        mat = folder / "matlabin"
        info = read_matlabin(mat) if mat.is_file() else {}
        nb = nb if nb is not None else info.get("nb")
        if nb is None:
            raise SPHysicsError(mat, "missing: give the number of boundary particles (--nb), which the PART "
                                "files do not say")
        nbf = nbf if nbf is not None else info.get("nbf", nb)
        if not 0 <= nbf <= nb:
            raise SPHysicsError(mat, f"nbf = {nbf} fixed boundary particles, out of nb = {nb}")
        ini = folder / "IPART"
        return cls(folder, parts, times[:len(parts)], int(nb), int(nbf), ini if ini.is_file() else None)

    def frames(self):
        """(t [s], columns) of every PART file in time order (IPART first, at t = 0, if there)."""
        if self.initial is not None:
            yield 0.0, self._checked(self.initial)
        for t, p in zip(self.times, self.parts):
            yield float(t), self._checked(p)

    def _checked(self, path) -> dict:
        a = read_part(path)
        n = a["x"].size
        if n <= self.nb:
            raise SPHysicsError(path, f"{n} particles, no more than the nb = {self.nb} boundary ones")
        return a

    def kinds(self, n: int) -> np.ndarray:
        """Particle kinds of an n-particle PART file: nbf fixed, nb − nbf moving, then fluid."""
        from sphflume.engine.particles import FIXED, FLUID, MOVING
        k = np.full(n, FLUID, np.int8)
        k[:self.nbf] = FIXED
        k[self.nbf:self.nb] = MOVING
        return k


# ---------------------------------------------------------------------------- appendix A

@dataclass
class Extraction:
    """The thesis' appendix-A extraction input (A.1: a vertical wall; A.2: a sloping one, with
    the angle and the rotated origin): columns of sampling areas x_dim × z_dim from z_min to
    z_max, centred at ini_center + k·increment (k < iterations), and the property to read."""
    num_part: int
    np: int
    nb: int
    iterations: int
    direction: str
    increment: float
    center: float
    z_min: float
    z_max: float
    x_dim: float
    z_dim: float
    prop: str
    angle: float | None = None      # [deg] the slope of the rotated axes (A.2)
    origin: tuple[float, float] | None = None

    PROPERTIES = ("PRESSURE", "VELOCITY", "X_VELOCITY", "Z_POS")

    @classmethod
    def read(cls, path) -> "Extraction":
        path = Path(path)
        if not path.is_file():
            raise SPHysicsError(path, "missing")
        tok = path.read_text().split()
        names12 = ("num_part", "np", "nb", "iterations", "direction", "increment", "center", "z_min",
                   "z_max", "x_dim", "z_dim")
        if len(tok) not in (12, 15):
            raise SPHysicsError(path, f"{len(tok)} entries: the appendix-A input has 12 (A.1: num_part, np, "
                                "nb, iterations, direction, increment, center, z_min, z_max, x_dim, z_dim, "
                                "property) or 15 (A.2: angle, origin_x, origin_z before the property)")
        vals = {}
        for name, v in zip(names12, tok[:11]):
            if name == "direction":
                if v.upper() != "CX":
                    raise SPHysicsError(path, f"direction: {v!r}; in 2D the columns step along x (CX)")
                vals[name] = "CX"
                continue
            try:
                vals[name] = int(v) if name in ("num_part", "np", "nb", "iterations") else float(v)
            except ValueError:
                raise SPHysicsError(path, f"{name}: not a number: {v!r}") from None
        angle = origin = None
        rest = tok[11:]
        if len(rest) == 4:
            try:
                angle, ox, oz = (float(v) for v in rest[:3])
            except ValueError:
                raise SPHysicsError(path, f"angle, origin_x, origin_z: not numbers: {rest[:3]}") from None
            origin = (ox, oz)
        prop = rest[-1].upper()
        if prop not in cls.PROPERTIES:
            raise SPHysicsError(path, f"property: {rest[-1]!r} (one of {', '.join(cls.PROPERTIES)})")
        ex = cls(**vals, prop=prop, angle=angle, origin=origin)
        for name in ("x_dim", "z_dim"):
            if getattr(ex, name) <= 0:
                raise SPHysicsError(path, f"{name}: must be > 0, got {getattr(ex, name)}")
        if ex.z_max <= ex.z_min:
            raise SPHysicsError(path, f"z_max = {ex.z_max} is not above z_min = {ex.z_min}")
        return ex

    def centres(self) -> np.ndarray:
        """The columns' centres along x (x2 on a slope) [m]."""
        return self.center + self.increment * np.arange(self.iterations)

    def levels(self) -> np.ndarray:
        """The sampling areas' centres along z (z2) [m], as the thesis' loop z = z_min; z < z_max;
        z += z_dim places them."""
        n = int(np.ceil((self.z_max - self.z_min) / self.z_dim - 1e-9))
        return self.z_min + self.z_dim * (np.arange(n) + 0.5)

    def axes(self, x, z):
        """Particle coordinates in the sampling axes: (x, z), or on a slope (A.2) the rotated
        x2 = −(x − ox) sin α + (z − oz) cos α, z2 = (x − ox) cos α + (z − oz) sin α."""
        if self.angle is None:
            return x, z
        a = np.radians(self.angle)
        dx, dz = x - self.origin[0], z - self.origin[1]
        return -dx * np.sin(a) + dz * np.cos(a), dx * np.cos(a) + dz * np.sin(a)
