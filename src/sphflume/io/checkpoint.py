"""Checkpoint files: a run's whole state in one ``checkpoint.npz`` in its folder, written
atomically (a temporary file, flushed to disk, then renamed over the old one), so a run killed
at any moment — while writing one included — leaves the last complete checkpoint.

The file holds the model's arrays as they are (dtype and the particles' order) and one JSON
record (``meta``: the case, the driver's clock and schedules, each measurement's state, where
each output file stood) stored as a byte array.
"""
from __future__ import annotations

import json
import os
import zipfile
from pathlib import Path

import numpy as np

NAME = "checkpoint.npz"
FORMAT = 1  # bumped when the layout changes; an older file is refused, not misread


class CheckpointError(Exception):
    """A checkpoint that cannot be used: ``path: reason``."""

    def __init__(self, path, reason: str):
        self.path, self.reason = str(path), reason
        super().__init__(f"{path}: {reason}")


def write_checkpoint(folder: Path, arrays: dict[str, np.ndarray], meta: dict) -> Path:
    """Write ``folder/checkpoint.npz`` atomically; returns its path."""
    folder = Path(folder)
    path = folder / NAME
    tmp = folder / (NAME + ".tmp")
    record = json.dumps({"format": FORMAT, **meta}).encode()
    with open(tmp, "wb") as fh:
        np.savez(fh, __meta__=np.frombuffer(record, np.uint8), **arrays)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    try:  # the rename itself reaches the disk
        dfd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)
    except OSError:
        pass
    return path


def read_checkpoint(folder: Path) -> tuple[dict[str, np.ndarray], dict]:
    """(arrays, meta) of ``folder/checkpoint.npz``; a CheckpointError naming what is wrong."""
    path = Path(folder) / NAME
    if not path.is_file():
        raise CheckpointError(path, "no checkpoint here: the run stopped before its first one, or the "
                              "folder is not a run's")
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as err:
        raise CheckpointError(path, f"unreadable ({err})") from None
    raw = arrays.pop("__meta__", None)
    if raw is None:
        raise CheckpointError(path, "has no run record (not a sphflume checkpoint)")
    try:
        meta = json.loads(raw.tobytes().decode())
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise CheckpointError(path, f"its run record is damaged ({err})") from None
    if meta.get("format") != FORMAT:
        raise CheckpointError(path, f"format {meta.get('format')} (this version reads format {FORMAT})")
    return arrays, meta


__all__ = ["write_checkpoint", "read_checkpoint", "CheckpointError", "NAME"]
