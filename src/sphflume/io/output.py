"""Output: ParaView files (one VTU per output time, collected by a PVD) and their reader.

The PVD is rewritten after every frame, so a run that stops early leaves a collection that
ParaView opens as it stands.
"""
from __future__ import annotations

import json
import re
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
from pyevtk.hl import pointsToVTK


_VTK_TYPES = {"Float64": np.float64, "Float32": np.float32, "Int8": np.int8, "UInt8": np.uint8,
              "Int32": np.int32, "UInt32": np.uint32, "Int64": np.int64}


class VtkWriter:
    """Writes particles as ``<folder>/particles_NNNN.vtu`` and ``<folder>/particles.pvd``."""

    def __init__(self, folder: Path, frames: list | None = None):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.frames: list[tuple[float, str]] = [(float(t), str(f)) for t, f in (frames or [])]
        if frames is not None:
            self._write_pvd()  # resuming: the collection lists only the checkpoint's frames

    def write(self, t: float, particles, pressure: np.ndarray, extra: dict | None = None) -> Path:
        """Write one frame at time ``t`` [s]: position, velocity, density, pressure [Pa] (given
        per particle in the particles' current order), type, id, and the scalar fields of
        ``extra`` (name → array in the same order; e.g. vorticity [1/s])."""
        p = particles
        order = np.argsort(p.pid, kind="stable")  # frames in the case's particle order
        x = np.ascontiguousarray(p.x[order], np.float64)
        z = np.ascontiguousarray(p.z[order], np.float64)
        rho = np.ascontiguousarray(p.rho[order], np.float64)
        y = np.zeros_like(x)
        vx = np.ascontiguousarray(p.vx[order], np.float64)
        vz = np.ascontiguousarray(p.vz[order], np.float64)
        pressure = np.ascontiguousarray(pressure[order], np.float64)
        name = f"particles_{len(self.frames):04d}"
        pointsToVTK(str(self.folder / name), x, y, z, data={
            "velocity": (vx, y.copy(), vz),
            "density": rho,
            "pressure": np.ascontiguousarray(pressure),
            "type": np.ascontiguousarray(p.kind[order]),
            "id": np.ascontiguousarray(p.pid[order]),
            **{k: np.ascontiguousarray(v[order], np.float64) for k, v in (extra or {}).items()},
        })
        self.frames.append((t, name + ".vtu"))
        self._write_pvd()
        return self.folder / (name + ".vtu")

    def _write_pvd(self):
        rows = "\n".join(f'    <DataSet timestep="{t:.9g}" group="" part="0" file={quoteattr(f)}/>'
                         for t, f in self.frames)
        text = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" '
                'byte_order="LittleEndian">\n  <Collection>\n' + rows + "\n  </Collection>\n</VTKFile>\n")
        tmp = self.folder / "particles.pvd.tmp"
        tmp.write_text(text)
        tmp.replace(self.folder / "particles.pvd")


class CsvLog:
    """A time series written row by row and flushed, so a run that stops keeps every row.

    ``resume_at`` [bytes]: continue an existing file from that length (a checkpoint's), cutting
    off whatever was written after it."""

    def __init__(self, path: Path, columns: list[str], resume_at: int | None = None):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        header = ",".join(["t"] + list(columns)) + "\n"
        if resume_at is None:
            self._fh = open(self.path, "w", newline="")
            self._fh.write(header)
            self._fh.flush()  # a run stopped before its first row still leaves the header
            return
        if not (self.path.is_file() and self.path.stat().st_size >= resume_at):
            raise ValueError(f"missing or shorter than at the checkpoint ({resume_at} bytes); cannot resume it")
        self._fh = open(self.path, "r+", newline="")
        if self._fh.readline() != header:
            self._fh.close()
            raise ValueError("its columns are not this run's; cannot resume it")
        self._fh.seek(resume_at)
        self._fh.truncate()

    def row(self, t: float, values, fmt: str = ".6g") -> None:
        self._fh.write(",".join([f"{t:.6f}"] + [format(float(v), fmt) for v in values]) + "\n")
        self._fh.flush()

    def tell(self) -> int:
        """Bytes written so far (every row is flushed)."""
        return self._fh.tell()

    def close(self) -> None:
        self._fh.close()


def read_series(path) -> tuple[list[str], np.ndarray]:
    """(column names after t, rows t, v1, v2, …) of a CSV time series written by ``CsvLog``."""
    with open(path) as fh:
        names = fh.readline().strip().split(",")[1:]
    return names, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def read_vtu(path: str | Path) -> dict[str, np.ndarray]:
    """Read a VTU written by :class:`VtkWriter` into arrays (``points`` is N × 3)."""
    raw = Path(path).read_bytes()
    marker = raw.index(b'<AppendedData encoding="raw">')
    header = raw[:marker].decode()
    start = raw.index(b"_", marker) + 1
    out = {}
    for m in re.finditer(r'<DataArray Name="([^"]+)" NumberOfComponents="(\d+)" type="(\w+)" '
                         r'format="appended" offset="(\d+)"', header):
        name, ncomp, typ, off = m.group(1), int(m.group(2)), m.group(3), int(m.group(4))
        pos = start + off
        nbytes = int(np.frombuffer(raw, np.uint64, 1, pos)[0])
        arr = np.frombuffer(raw, _VTK_TYPES[typ], nbytes // np.dtype(_VTK_TYPES[typ]).itemsize, pos + 8)
        out[name] = arr.reshape(-1, ncomp) if ncomp > 1 else arr.copy()
    return out


def read_pvd(path: str | Path) -> list[tuple[float, Path]]:
    """(time [s], VTU path) of every frame listed in a PVD collection."""
    path = Path(path)
    rows = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', path.read_text())
    return [(float(t), path.parent / f) for t, f in rows]


def write_json(path: Path, data: dict) -> None:
    """Write JSON atomically (a crash never leaves half a file)."""
    tmp = Path(str(path) + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, default=str))
    tmp.replace(path)
