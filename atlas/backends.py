"""Where the tasks of an atlas run: in the calling thread, or on a dask.distributed cluster.

A :class:`DistributedBackend` watches its cluster while tasks are pending:
with no worker for ``worker_timeout`` seconds it stops with
:class:`ClusterLostError` (a worker that joins within that time lets the run go
on); a scheduler that goes away also ends in :class:`ClusterLostError`. The
caller has stored every result received before, so a rerun resumes.
"""

from __future__ import annotations

import logging
import os
import signal
import threading
import time
import warnings
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager

from kinematics import CuspidalError
from kinematics.validation import as_integer, as_real

__all__ = ["InProcessBackend", "DistributedBackend", "ClusterLostError", "open_backend", "DEFAULT_WORKER_TIMEOUT"]

log = logging.getLogger(__name__)

#: Seconds a distributed run waits for a worker when its cluster has none.
DEFAULT_WORKER_TIMEOUT = 60.0
#: Seconds to wait for an external scheduler's handshake (a silent peer would block for ever).
CONNECT_TIMEOUT = 15.0


class ClusterLostError(CuspidalError):
    """The dask cluster can no longer run the tasks (no worker for too long, or no scheduler)."""


class InProcessBackend:
    """Runs the tasks one after another in the calling thread (the reference run)."""

    name = "in-process"

    def map_unordered(self, fn: Callable, args: Iterable[tuple]) -> Iterator[tuple[tuple, object]]:
        for a in args:
            yield a, fn(*a)


class DistributedBackend:
    """Runs the tasks on a ``dask.distributed`` client, yielding (args, result) as they complete.

    Leaving the iteration early (an error, Ctrl-C) cancels the tasks not yet done.
    """

    def __init__(self, client, name: str = "dask.distributed", worker_timeout: float = DEFAULT_WORKER_TIMEOUT):
        self.client = client
        self.name = name
        self.worker_timeout = as_real("worker timeout", worker_timeout, positive=True)

    def _watch(self, pending: dict, stop: threading.Event, lost: dict) -> None:
        """Until ``stop``: count the cluster's workers; with none for worker_timeout s (or no scheduler),
        record why in ``lost`` and cancel the pending tasks, which ends the iteration."""
        poll = min(1.0, self.worker_timeout / 5)
        alone_since = None
        while not stop.wait(poll):
            try:
                n = len(self.client.nthreads())
            except Exception as exc:  # any failure to reach the scheduler means the cluster is gone
                lost["why"] = f"the dask scheduler does not answer ({type(exc).__name__})"
                break
            if n:
                alone_since = None
                continue
            alone_since = alone_since if alone_since is not None else time.monotonic()
            if time.monotonic() - alone_since >= self.worker_timeout:
                lost["why"] = f"the dask cluster has had no worker for {self.worker_timeout:g} s"
                break
        else:
            return
        try:
            self.client.cancel(list(pending))
        except Exception as exc:  # noqa: BLE001  the lost connection cancels the futures anyway
            log.debug("cancelling the pending tasks failed: %s", exc)

    def map_unordered(self, fn: Callable, args: Iterable[tuple]) -> Iterator[tuple[tuple, object]]:
        from distributed import CancelledError, as_completed

        pending = {}
        for a in args:
            pending[self.client.submit(fn, *a, pure=False)] = a
        if not pending:
            return
        stop = threading.Event()
        lost: dict = {}
        watchdog = threading.Thread(target=self._watch, args=(pending, stop, lost), name="atlas-watchdog",
                                    daemon=True)
        watchdog.start()
        try:
            for fut in as_completed(list(pending)):
                if fut.status == "error":
                    fut.result()  # the task's own exception, as raised on the worker
                try:
                    if fut.status == "cancelled":
                        raise CancelledError(fut.key)
                    result = fut.result()
                except (CancelledError, OSError) as exc:  # OSError: dask's CommClosedError on a lost scheduler
                    why = lost.get("why", f"lost the dask scheduler (its tasks were cancelled: {type(exc).__name__})")
                    raise ClusterLostError(why) from None
                a = pending.pop(fut)
                yield a, result
        finally:
            stop.set()
            if pending and "why" not in lost:
                try:
                    self.client.cancel(list(pending))
                except Exception as exc:  # noqa: BLE001  a cluster that is gone holds no tasks to cancel
                    log.debug("cancelling the pending tasks failed: %s", exc)
            watchdog.join(timeout=5.0)  # a daemon: a call stuck on a dead scheduler does not hold the run


def _connect(client_class, scheduler: str):
    """A dask Client for ``scheduler``, or CuspidalError within CONNECT_TIMEOUT.

    The handshake runs in a daemon thread: a peer that accepts the connection and stays
    silent (not a dask scheduler) blocks ``Client`` past its own timeout, and a peer
    that answers garbage makes it fail with arbitrary exceptions (a 3 EiB allocation
    from an HTTP reply); both become one clear error.
    """
    outcome: dict = {}

    def attempt() -> None:
        try:
            outcome["client"] = client_class(scheduler, timeout=10)
        except Exception as exc:  # any failure of the foreign peer becomes the error below
            outcome["error"] = exc

    thread = threading.Thread(target=attempt, name="dask-connect", daemon=True)
    thread.start()
    thread.join(CONNECT_TIMEOUT)
    if "client" in outcome:
        return outcome["client"]
    why = (f"{type(outcome['error']).__name__}: {outcome['error']}" if "error" in outcome
           else f"no dask scheduler answered within {CONNECT_TIMEOUT:g} s")
    raise CuspidalError(f"cannot connect to the dask scheduler at {scheduler!r} (is one listening there?): {why}")


@contextmanager
def _silenced(*names: str):
    """Disable the named loggers for the duration of the block."""
    loggers = [logging.getLogger(n) for n in names]
    saved = [lg.disabled for lg in loggers]
    for lg in loggers:
        lg.disabled = True
    try:
        yield
    finally:
        for lg, was in zip(loggers, saved):
            lg.disabled = was


@contextmanager
def _workers_ignore_sigint(processes: bool):
    """Start worker processes with SIGINT ignored (inherited through spawn).

    Ctrl-C in a terminal reaches the whole process group; the calling process
    turns it into KeyboardInterrupt and closes the cluster, so the workers need
    not (and would otherwise each print a traceback).
    """
    if not processes or threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@contextmanager
def open_backend(scheduler: str | None = None, workers: int | None = None, processes: bool = False,
                 worker_timeout: float = DEFAULT_WORKER_TIMEOUT):
    """The backend of a sweep (a context manager).

    scheduler
        None: a ``dask.distributed.LocalCluster`` of ``workers`` single-threaded
        workers (default: one per CPU), closed on exit: worker processes on
        127.0.0.1 if ``processes``, else threads of this process;
        ``"in-process"``: :class:`InProcessBackend`; otherwise the address of an
        existing scheduler (``tcp://host:8786``), left running.
    processes
        The classification is numpy code that releases the GIL, so threads run
        the sweep as fast as processes, start in ~0.2 s instead of ~1.5 s and
        need no ``if __name__ == "__main__"`` guard in the calling script
        (spawned processes re-import it); processes are the choice when
        GIL-bound work runs too (the planning oracle).
    worker_timeout
        Seconds a distributed run waits while its cluster has no worker before
        it stops with :class:`ClusterLostError`.
    """
    worker_timeout = as_real("worker timeout", worker_timeout, positive=True)
    if scheduler == "in-process":
        yield InProcessBackend()
        return
    import dask
    from distributed import Client, LocalCluster

    if scheduler is None:
        n = as_integer("number of workers", workers if workers is not None else (os.cpu_count() or 1), minimum=1)
        where = {"host": "127.0.0.1"} if processes else {}
        # The nanny sets MALLOC_TRIM_THRESHOLD_ in the worker processes it spawns; that freezes glibc's
        # mmap threshold, so every large numpy temporary is mmap'ed and faulted in anew (chunks ran
        # 1.6x slower). Unset it for the clusters we start.
        unset = {"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}
        with dask.config.set(unset), _workers_ignore_sigint(processes), warnings.catch_warnings():
            # with the dashboard off the scheduler still serves its HTTP routes, on 8787 if free, else on
            # another port with a UserWarning (another cluster on this machine): nothing the user must act on
            warnings.filterwarnings("ignore", message=r"Port \d+ is already in use", category=UserWarning)
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=processes,
                                   dashboard_address=None, **where)
        with cluster, Client(cluster) as client:
            kind = "processes" if processes else "threads"
            yield DistributedBackend(client, name=f"local dask.distributed cluster ({n} {kind})",
                                     worker_timeout=worker_timeout)
        return
    client = _connect(Client, scheduler)
    try:
        yield DistributedBackend(client, name=f"dask.distributed scheduler {scheduler}", worker_timeout=worker_timeout)
    finally:
        # closing a client whose scheduler went away cancels its reconnection, which dask logs as an
        # error with a traceback; the run has already said what happened (ClusterLostError)
        with _silenced("distributed.client", "distributed.comm", "distributed.core"):
            client.close()
