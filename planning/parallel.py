"""One parallel map over worker processes, results in input order (oracle batches, scenarios).

Processes, not threads: OMPL's random number generator is global to a process,
so two planners in threads of one process are not reproducible; one process
per task is. Workers are started with ``spawn`` (the parent holds BLAS and
rerun threads that ``fork`` would not copy) and ignore SIGINT: Ctrl-C reaches
the parent only, which then terminates every worker at once instead of
letting them finish their tasks. A worker that dies (killed, out of memory)
breaks the map with ``BrokenProcessPool`` at once, never a silent wait for a
result that will not come (``multiprocessing.Pool`` would wait forever).
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections import deque
from concurrent.futures import ProcessPoolExecutor
from collections.abc import Callable, Iterable, Iterator
from typing import TypeVar

from kinematics.validation import as_integer

__all__ = ["default_workers", "parallel_map"]

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    """The number of CPUs this process may use (at least 1)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def parallel_map(fn: Callable[[T], R], items: Iterable[T], *, workers: int | None = None,
                 window: int | None = None) -> Iterator[R]:
    """Yield ``fn(item)`` for each item, in the order of ``items``, as soon as each is ready.

    Parameters
    ----------
    fn : a picklable function of one argument (defined at module level).
    items : any iterable, consumed lazily: at most ``window`` items are in flight, so an
        endless or 10-million-row source runs in constant memory.
    workers : worker processes (default :func:`default_workers`); 1 runs ``fn`` in this
        process, with no pool (the same results, for debugging and small batches).
    window : tasks in flight (default 4 per worker).

    An exception raised by ``fn`` propagates at its item's turn (catch inside ``fn`` to
    keep a batch going). On any exception, KeyboardInterrupt or when the consumer stops
    early (the generator is closed), the workers are terminated at once.
    """
    n = default_workers() if workers is None else as_integer("workers", workers, minimum=1)
    w = 4 * n if window is None else as_integer("window", window, minimum=1)
    if n == 1:
        for item in items:
            yield fn(item)
        return
    pool = ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn"), initializer=_ignore_sigint)
    try:
        pending: deque = deque()
        source = iter(items)
        exhausted = False
        while True:
            while not exhausted and len(pending) < w:
                try:
                    item = next(source)
                except StopIteration:
                    exhausted = True
                    break
                pending.append(pool.submit(fn, item))
            if not pending:
                break
            yield pending.popleft().result()
        pool.shutdown(wait=True)
    finally:
        _terminate(pool)


def _terminate(pool: ProcessPoolExecutor) -> None:
    """Stop every worker of ``pool`` now (their running tasks are abandoned) and reap them.

    ``ProcessPoolExecutor`` has no public way to stop busy workers before Python 3.14
    (``terminate_workers``); its ``_processes`` map (pid -> Process) is used instead.
    """
    handles = list((getattr(pool, "_processes", None) or {}).values())
    for proc in handles:
        if proc.is_alive():
            proc.terminate()
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in handles:
        proc.join(timeout=5)
        if proc.is_alive():  # ignored SIGTERM: a worker blocked in C code
            proc.kill()
            proc.join(timeout=5)
