"""A saved run's state for the validation reads (``particle_scale.py``, ``wall_work.py``): its
checkpoint's model, optionally with the positions, velocities and densities of its frame nearest
a time put back by particle id, and the rows of fluid above the bed."""
import argparse
import math

import numba
import numpy as np

from sphflume.engine.model import Model
from sphflume.io.checkpoint import read_checkpoint
from sphflume.io.results import Run
from sphflume.setup.case import Case


def arguments(doc: str) -> argparse.Namespace:
    """RUN [--at T] [--x0 X0 --x1 X1] [--threads N], parsed; the thread count set."""
    ap = argparse.ArgumentParser(description=doc)
    ap.add_argument("run")
    ap.add_argument("--x0", type=float, default=-math.inf, help="window start [m]")
    ap.add_argument("--x1", type=float, default=math.inf, help="window end [m]")
    ap.add_argument("--at", type=float, help="the frame nearest this time [s] instead of the checkpoint")
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args()
    numba.set_num_threads(a.threads)
    return a


def load(run: str, at: float | None = None) -> tuple[Case, Model, float]:
    """(case, model, t [s]): the run's checkpoint restored, or with ``at`` its frame nearest that
    time put into it (the model is then marked moved: sorted and refreshed when next asked)."""
    arrays, meta = read_checkpoint(run)
    case = Case.model_validate(meta["case"])
    model = Model(case)
    model.restore(arrays, meta["model"])
    t = meta["driver"]["t"]
    if at is not None:
        p = model.particles
        t, frame = Run(run).frame_near(at)
        pid = p.pid
        p.x[:], p.z[:] = frame["points"][pid, 0], frame["points"][pid, 2]
        p.vx[:], p.vz[:] = frame["velocity"][pid, 0], frame["velocity"][pid, 2]
        p.rho[:] = frame["density"][pid]
        model.moved()
    return case, model, t


def rows_above_bed(x: np.ndarray, z: np.ndarray, dx: float) -> np.ndarray:
    """Each fluid particle's row above the lowest fluid particle of its dx-wide column."""
    col = np.floor((x - x.min()) / dx).astype(int)
    bed = np.full(col.max() + 1, np.inf)
    np.minimum.at(bed, col, z)
    return np.rint((z - bed[col]) / dx).astype(int)
