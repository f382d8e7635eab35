"""Where the tasks of an atlas run: in the calling thread, or on a dask.distributed cluster."""

from __future__ import annotations

import os
import signal
import threading
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager

from kinematics import CuspidalError

__all__ = ["InProcessBackend", "DistributedBackend", "open_backend"]


class InProcessBackend:
    """Runs the tasks one after another in the calling thread (the reference run)."""

    name = "in-process"

    def map_unordered(self, fn: Callable, args: Iterable[tuple]) -> Iterator[tuple[tuple, object]]:
        for a in args:
            yield a, fn(*a)


class DistributedBackend:
    """Runs the tasks on a ``dask.distributed`` client, yielding results as they complete.

    Leaving the iteration early (an error, Ctrl-C) cancels the tasks not yet done.
    """

    def __init__(self, client, name: str = "dask.distributed"):
        self.client = client
        self.name = name

    def map_unordered(self, fn: Callable, args: Iterable[tuple]) -> Iterator[tuple[tuple, object]]:
        from distributed import as_completed

        pending = {}
        for a in args:
            pending[self.client.submit(fn, *a, pure=False)] = a
        if not pending:
            return
        try:
            for fut, result in as_completed(list(pending), with_results=True):
                a = pending.pop(fut)
                yield a, result
        finally:
            if pending:
                self.client.cancel(list(pending))


#: Seconds to wait for an external scheduler's handshake (a silent peer would block for ever).
CONNECT_TIMEOUT = 15.0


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
def open_backend(scheduler: str | None = None, workers: int | None = None, processes: bool = False):
    """The backend of a sweep (a context manager).

    scheduler
        None: a ``dask.distributed.LocalCluster`` of ``workers`` single-threaded
        workers (default: one per CPU), closed on exit: worker processes on
        127.0.0.1 if ``processes`` (what ``cuspidal atlas`` uses), else threads
        of this process; ``"in-process"``: :class:`InProcessBackend`; otherwise
        the address of an existing scheduler (``tcp://host:8786``), left running.
    processes
        The classification is numpy code that releases the GIL, so threads run
        the sweep as fast as processes, start in ~0.2 s instead of ~1.5 s and
        need no ``if __name__ == "__main__"`` guard in the calling script
        (spawned processes re-import it); processes are the choice when
        GIL-bound work runs too (the planning oracle).
    """
    if scheduler == "in-process":
        yield InProcessBackend()
        return
    import dask
    from distributed import Client, LocalCluster

    if scheduler is None:
        n = int(workers or os.cpu_count() or 1)
        if n < 1:
            raise CuspidalError(f"--workers must be >= 1, got {n}")
        where = {"host": "127.0.0.1"} if processes else {}
        # The nanny sets MALLOC_TRIM_THRESHOLD_ in the worker processes it spawns; that freezes glibc's
        # mmap threshold, so every large numpy temporary is mmap'ed and faulted in anew (chunks ran
        # 1.6x slower). Unset it for the clusters we start.
        unset = {"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}
        with dask.config.set(unset), _workers_ignore_sigint(processes):
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=processes,
                                   dashboard_address=None, **where)
        with cluster, Client(cluster) as client:
            kind = "processes" if processes else "threads"
            yield DistributedBackend(client, name=f"local dask.distributed cluster ({n} {kind})")
        return
    client = _connect(Client, scheduler)
    try:
        yield DistributedBackend(client, name=f"dask.distributed scheduler {scheduler}")
    finally:
        client.close()
