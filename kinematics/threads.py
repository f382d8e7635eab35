"""Threads for the vectorised batches (numpy releases the GIL inside each task): one pool rule for every batch.

A task writes its own rows of the results (or returns them), so the answers do not depend on the number of threads
or their order.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor

__all__ = ["thread_map", "run_chunks"]


def thread_map(fn: Callable, items: Iterable, workers: int | None) -> list:
    """``[fn(x) for x in items]``, on up to ``workers`` threads (default: CPUs) when there is more than one item."""
    items = list(items)
    n = min(workers or os.cpu_count() or 1, len(items))
    if n > 1:
        with ThreadPoolExecutor(n) as pool:
            return list(pool.map(fn, items))
    return [fn(x) for x in items]


def run_chunks(run, size: int, chunk: int, workers: int | None) -> None:
    """Call run(lo) for lo = 0, chunk, 2 chunk, ... below size.

    On ``workers`` threads (default: CPUs) when there is more than one chunk, else
    in order on this thread; each run(lo) writes its own slice of the results.
    """
    thread_map(run, range(0, size, chunk), workers)
