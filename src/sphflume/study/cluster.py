"""Where a sweep's points run: a Dask ``LocalCluster`` sized to this machine's cores, or an
existing Dask cluster (``dask scheduler`` and ``dask worker`` processes on other machines)
reached by its scheduler's address.

A point is one 2D run; Numba runs it on ``threads`` cores of its worker. So a local cluster
has ``workers`` processes of one Dask thread each, with ``workers × threads ≤ cores``, and
the workers of a remote cluster should be started with ``--nthreads 1`` (a worker with more
Dask threads runs that many points at once, each on ``threads`` cores).
"""
from __future__ import annotations

import logging
import os
from dataclasses import dataclass

from distributed import WorkerPlugin

from sphflume.setup.case import CaseError


@dataclass
class Engine:
    """An open Dask client and, for a local cluster, the cluster it owns (closed by ``close``)."""
    client: object
    cluster: object | None
    workers: int
    threads: int

    @property
    def dashboard(self) -> str | None:
        """The Dask dashboard's address (None where the scheduler has none)."""
        try:
            return self.client.dashboard_link
        except Exception:  # noqa: BLE001 - no dashboard (bokeh missing on the scheduler)
            return None

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def cores() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def sizes(workers: int | None, threads: int | None) -> tuple[int, int]:
    """(workers, threads per run) for a local cluster: by default one thread per run and a
    worker per core; ``workers × threads`` above the cores is refused (the runs would share
    cores and each go slower than alone: a 2-thread Numba run beside another slows far more
    than twice)."""
    n = cores()
    threads = 1 if threads is None else threads
    if threads < 1:
        raise CaseError("--threads", "threads", f"must be ≥ 1, got {threads}")
    if workers is None:
        workers = max(1, n // threads)
    if workers < 1:
        raise CaseError("--workers", "workers", f"must be ≥ 1, got {workers}")
    if workers * threads > n:
        raise CaseError("--workers", "workers", f"{workers} workers × {threads} thread(s) per run need "
                        f"{workers * threads} cores; this machine has {n}")
    return workers, threads


def open_engine(scheduler: str | None = None, workers: int | None = None, threads: int | None = None,
                client=None) -> Engine:
    """A client for the sweep: ``client`` as given; or one connected to ``scheduler``
    (``tcp://host:8786``); or a new ``LocalCluster`` of ``workers`` processes."""
    from distributed import Client, LocalCluster
    if client is not None:
        return Engine(client, None, len(client.scheduler_info().get("workers", {})), threads or 1)
    if scheduler is not None:
        if threads is not None and threads < 1:
            raise CaseError("--threads", "threads", f"must be ≥ 1, got {threads}")
        try:
            c = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as err:
            raise CaseError("--scheduler", scheduler, f"no Dask scheduler answers there ({err})") from None
        return Engine(c, None, len(c.scheduler_info().get("workers", {})), threads or 1)
    workers, threads = sizes(workers, threads)
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                           silence_logs=logging.ERROR)
    client = Client(cluster)
    client.register_plugin(_NoTerminalInterrupt(), name="sphflume-no-sigint")
    return Engine(client, cluster, workers, threads)


class _NoTerminalInterrupt(WorkerPlugin):
    """A Dask worker plugin for the local cluster's workers: Ctrl-C in the terminal reaches
    every process of the sweep; the workers ignore it, and the client stops the points cleanly
    (each checkpoints at its next step) before it closes the cluster."""

    def setup(self, worker):
        import signal
        import threading
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            worker.sphflume_sigint_ignored = True
