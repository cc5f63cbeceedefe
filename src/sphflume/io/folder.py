"""A run's output folder: claimed by one run at a time, never mixed with another run's files,
and reopened where a checkpoint left it.

- ``claim(mode)``: "new" refuses a folder that holds anything; "overwrite" clears a folder that
  holds a run (and only then); "resume" takes a run's folder as it is. A lock (``run.lock``,
  ``flock``: released by the system however the process ends, kill -9 included) stops two
  runs writing into one folder.
- ``csv(name, columns)`` and ``vtk()`` open the measurements' files; on a resume each is cut
  back to the length the checkpoint recorded and appended to, so its rows continue with no gap
  and no duplicate.
"""
from __future__ import annotations

import errno
import fcntl
import os
import shutil
from pathlib import Path

from sphflume.io.output import CsvLog, VtkWriter

#: Files that mark a folder as a sphflume run's (what ``overwrite`` may clear).
RUN_MARKERS = ("run.json", "checkpoint.npz", "particles.pvd")
LOCK = "run.lock"


class RunFolderError(Exception):
    """An output folder that cannot be used: ``path: reason``."""

    def __init__(self, path, reason: str):
        self.path, self.reason = str(path), reason
        super().__init__(f"{path}: {reason}")


class RunFolder:
    """The folder ``path`` and the files a run writes into it. ``offsets`` (name → bytes) and
    ``frames`` ((t, file) rows) come from a checkpoint when the run resumes."""

    def __init__(self, path, offsets: dict[str, int] | None = None, frames: list | None = None):
        if str(path).strip() == "":
            raise RunFolderError(repr(str(path)), "an empty path is not a folder (give --out DIR)")
        self.path = Path(path)
        self.resuming = offsets is not None
        self.offsets = dict(offsets or {})
        self.frames = [tuple(f) for f in (frames or [])]
        self.logs: dict[str, CsvLog] = {}
        self.writer: VtkWriter | None = None
        self._lock = None

    def __truediv__(self, name):
        return self.path / name

    # ------------------------------------------------------------------ claiming

    def claim(self, mode: str = "new") -> None:
        """Create (or take) the folder for a run and lock it; ``mode`` new, overwrite or resume."""
        p = self.path
        try:
            if p.exists() and not p.is_dir():
                raise RunFolderError(p, "is a file, not a folder")
            p.mkdir(parents=True, exist_ok=True)
        except FileExistsError:
            raise RunFolderError(p, "a part of the path is a file, not a folder") from None
        except OSError as err:
            raise RunFolderError(p, f"cannot create the folder: {_why(err)}") from None
        if not os.access(p, os.W_OK | os.X_OK):
            raise RunFolderError(p, "the folder is not writable")
        self._take_lock()
        entries = sorted(e.name for e in p.iterdir() if e.name != LOCK)
        is_run = any(m in entries for m in RUN_MARKERS)
        if mode == "resume" or not entries:
            return
        if mode == "overwrite" and is_run:
            for name in entries:
                target = p / name
                shutil.rmtree(target) if target.is_dir() and not target.is_symlink() else target.unlink()
            return
        self.release()
        if is_run:
            raise RunFolderError(p, "holds another run (run.json); give --overwrite to replace it, "
                                 "`sphflume resume` to continue it, or another --out")
        raise RunFolderError(p, f"is not empty and holds no run ({', '.join(entries[:3])}"
                             f"{', …' if len(entries) > 3 else ''}); choose an empty or new folder")

    def _take_lock(self) -> None:
        try:
            fh = open(self.path / LOCK, "a+")
        except OSError as err:
            raise RunFolderError(self.path, f"cannot write into the folder: {_why(err)}") from None
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.seek(0)
            other = fh.read().strip() or "?"
            fh.close()
            raise RunFolderError(self.path, f"another run (pid {other}) is writing into this folder") from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"{os.getpid()}\n")
        fh.flush()
        self._lock = fh

    def release(self) -> None:
        """Unlock the folder (the lock file stays; an unlocked one means nothing)."""
        if self._lock is not None:
            fcntl.flock(self._lock, fcntl.LOCK_UN)
            self._lock.close()
            self._lock = None

    # ------------------------------------------------------------------ files

    def csv(self, name: str, columns: list[str], rebuilt: bool = False) -> CsvLog:
        """The time series ``name``: a new file, or, resuming, the old one cut back to the
        checkpoint — unless ``rebuilt`` (its measurement rewrites it from its own state)."""
        try:
            log = CsvLog(self.path / name, columns, resume_at=None if rebuilt else self.offsets.get(name))
        except ValueError as err:  # a resumed folder whose file was cut or replaced since
            raise RunFolderError(self.path / name, str(err)) from None
        self.logs[name] = log
        return log

    def vtk(self) -> VtkWriter:
        """The particle frame writer (resuming: numbering on from the checkpoint's frames)."""
        self.writer = VtkWriter(self.path, frames=self.frames if self.resuming else None)
        return self.writer

    def positions(self) -> dict:
        """Where every file stands now, for a checkpoint: CSV lengths and the frame list."""
        return {"offsets": {name: log.tell() for name, log in self.logs.items()},
                "frames": list(self.writer.frames) if self.writer is not None else []}


def lock_holder(path) -> str | None:
    """The pid (as text) of the process writing into the run folder ``path``, or None when no
    process holds its lock (no run, or one that has ended, however it ended)."""
    try:
        fh = open(Path(path) / LOCK, "r")
    except OSError:
        return None
    with fh:
        try:
            fcntl.flock(fh, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except OSError:
            return fh.read().strip() or "?"
        fcntl.flock(fh, fcntl.LOCK_UN)
        return None


def _why(err: OSError) -> str:
    if err.errno == errno.ENOTDIR:
        return "a part of the path is a file, not a folder"
    if err.errno == errno.ENAMETOOLONG:
        return "the name is too long"
    if err.errno in (errno.EACCES, errno.EPERM):
        return "permission denied"
    if err.errno == errno.EROFS:
        return "read-only file system"
    if err.errno == errno.ENOSPC:
        return "no space left on the device"
    return err.strerror or str(err)


__all__ = ["RunFolder", "RunFolderError", "RUN_MARKERS", "lock_holder"]
