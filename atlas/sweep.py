"""The sweep of an atlas: compute every grid point of a :class:`~atlas.spec.SweepSpec`, chunk by chunk, resumably.

Each chunk is computed by :func:`compute_chunk` (the family's fields of its designs,
:meth:`atlas.family.Family.chunk`), on whatever *backend* runs the tasks (:mod:`atlas.backends`:
the calling thread, or a ``dask.distributed`` client, local or remote). Finished chunks are written
by the calling process to an :class:`atlas.cache.ChunkCache`, so an interrupted sweep resumes where
it stopped; a cached chunk that does not hold what it should (another chunk, another sweep, a
truncated file) is recomputed. The sweep is the same for every family.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable

import numpy as np

from kinematics import CuspidalError

from .backends import InProcessBackend
from .result import AtlasResult, SweepStats
from .spec import SweepSpec

__all__ = ["compute_chunk", "run_sweep", "Progress"]

log = logging.getLogger(__name__)

#: ``progress(stage, done, total)``: called when a stage starts (done = items already cached) and after each item.
Progress = Callable[[str, int, int], None]


def compute_chunk(spec: SweepSpec, index: int) -> dict:
    """The fields of one chunk (the unit of work of a task).

    Returns a dict with the ``spec.fields`` arrays (each of shape ``(spec.chunk_rows(index),)``, of the
    family's :meth:`~atlas.family.Family.chunk`), ``index`` and ``fingerprint`` (of the code that ran,
    so a client can refuse results of other code).
    """
    fields = spec.fields
    out = {k: np.asarray(v).astype(fields[k]) for k, v in spec.family.chunk(spec, index).items()}
    out["index"] = int(index)
    out["fingerprint"] = spec.fingerprint()
    return out


def run_sweep(spec: SweepSpec, cache=None, backend=None, progress: Progress | None = None, *,
              task: Callable[[object, int], dict] | None = None) -> AtlasResult:
    """Classify every design of the grid, reusing the cached chunks.

    Parameters
    ----------
    spec : the sweep (a :class:`SweepSpec` of any family)
    cache : a :class:`atlas.cache.ChunkCache` keeping the finished chunks (None: none kept)
    backend : :class:`atlas.backends.InProcessBackend` (default) or ``DistributedBackend``
    task : ``task(spec, index)``, the chunk's fields (a module-level function, sent to the workers);
        default :func:`compute_chunk` (the family's fields)
    progress : ``progress("sweep", done, total)`` in chunks, once at the start (done = chunks
        found in the cache) and after each computed chunk is stored; an exception it raises
        (e.g. KeyboardInterrupt) stops the sweep, and the chunks stored so far stay in the cache

    Returns
    -------
    AtlasResult with ``stats`` saying which chunks were computed, reused, and refused
    (cached files that did not hold their chunk: recomputed, and logged as one warning).
    """
    t0 = time.perf_counter()
    if backend is None:
        backend = InProcessBackend()
    if cache is not None and cache.spec != spec:
        raise CuspidalError("the chunk cache belongs to another sweep")
    fingerprint = cache.fingerprint if cache is not None else spec.fingerprint()
    task = compute_chunk if task is None else task
    fields = spec.fields
    flat = {k: np.empty(spec.size, dtype=dt) for k, dt in fields.items()}
    stats = SweepStats(total=spec.n_chunks, backend=backend.name)

    def store(index: int, part: dict) -> None:
        sl = spec.chunk_slice(index)
        for k in fields:
            flat[k][sl] = part[k]

    todo = []
    for i in range(spec.n_chunks):
        part = None
        if cache is not None:
            part, why = cache.load(i)
            if why is not None:
                stats.rejected[i] = why
        if part is None:
            todo.append(i)
        else:
            store(i, part)
            stats.reused.append(i)
    if stats.rejected:
        shown = "; ".join(f"chunk {i}: {why}" for i, why in list(stats.rejected.items())[:3])
        more = f"; and {len(stats.rejected) - 3} more" if len(stats.rejected) > 3 else ""
        log.warning("%d cached chunk(s) did not hold what they should and are recomputed (%s%s)",
                    len(stats.rejected), shown, more)
    if progress is not None:
        progress("sweep", len(stats.reused), spec.n_chunks)
    for (_, i), part in backend.map_unordered(task, [(spec, i) for i in todo]):
        if part["fingerprint"] != fingerprint:
            raise CuspidalError(f"a worker runs other classification code (fingerprint {part['fingerprint']}, "
                                f"expected {fingerprint}): install the same cuspidal3r on every worker")
        if cache is not None:
            cache.save(i, part)
        store(i, part)
        stats.computed.append(i)
        if progress is not None:
            progress("sweep", len(stats.reused) + len(stats.computed), spec.n_chunks)
    stats.seconds = time.perf_counter() - t0
    return AtlasResult(spec=spec, fields={k: v.reshape(spec.shape) for k, v in flat.items()}, stats=stats)
