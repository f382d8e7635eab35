"""The sweep of an atlas: classify every design of a :class:`~atlas.spec.SweepSpec`, chunk by chunk, resumably.

Each chunk is classified by :func:`compute_chunk` (numeric domain from the
cusp counts, analytic domain from the surfaces, and the relative distance to
the nearest surface; with ``spec.topology`` also the workspace topologies,
:mod:`atlas.topology`), on whatever *backend* runs the tasks
(:mod:`atlas.backends`: the calling thread, or a ``dask.distributed`` client,
local or remote). Finished chunks are written by the calling process to an
:class:`atlas.cache.ChunkCache`, so an interrupted sweep resumes where it
stopped; a cached chunk that does not hold what it should (another chunk,
another sweep, a truncated file) is recomputed.

Distance to a surface (the "farther than 1 %" of the acceptance): for a design
and every surface C that exists at its (d3, r2),

    rel_C = |d4 - C(d2, d3, r2)| / C(d2, d3, r2),

and ``surface_distance`` is the smallest rel_C (``inf`` if no surface exists
there); ``nearest_surface`` is its index 1..4 (0: none). A design is *far from
every surface* when ``surface_distance > FAR_FROM_SURFACE`` (= 0.01). The
distance is measured along d4 (the paper's sections are graphs d4 = C(d3)).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable

import numpy as np

from kinematics import CuspidalError
from kinematics.classification import classify_batch
from kinematics.surfaces import surfaces

from .result import AtlasResult, SweepStats, fields_of
from .spec import SweepSpec, code_fingerprint

__all__ = ["compute_chunk", "surface_distance", "nearest_relative_distance", "run_sweep", "Progress"]

log = logging.getLogger(__name__)

#: ``progress(stage, done, total)``: called when a stage starts (done = items already cached) and after each item.
Progress = Callable[[str, int, int], None]


def nearest_relative_distance(d4: np.ndarray, curves: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Smallest |d4 - C| / C over the surface values ``curves`` (each of d4's shape, NaN where C does not exist).

    Returns (distance, inf where no surface exists; nearest, 1 + index into ``curves``, 0 if none).
    """
    rel = []
    for C in curves:
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.abs(d4 - C) / C
        rel.append(np.where(np.isfinite(r), r, np.inf))
    rel = np.stack(rel)
    best = np.argmin(rel, axis=0)
    dist = np.take_along_axis(rel, best[None], axis=0)[0]
    return dist, np.where(np.isfinite(dist), best + 1, 0)


def surface_distance(d2, d3, d4, r2) -> tuple[np.ndarray, np.ndarray]:
    """Smallest relative distance |d4 - C| / C over the surfaces C1..C4 that exist, and which (1..4, 0 none).

    d3, d4, r2: arrays of one shape (k,); returns (distance (k,) float, nearest (k,) int).
    """
    S = surfaces(d2, d3, r2)
    return nearest_relative_distance(np.asarray(d4, dtype=float), [S[name] for name in ("C1", "C2", "C3", "C4")])


def compute_chunk(spec: SweepSpec, index: int) -> dict:
    """Classify the designs of one chunk (the unit of work of a task).

    Returns a dict with the :func:`~atlas.result.fields_of` arrays (each of shape
    ``(spec.chunk_rows(index),)``; with ``spec.topology`` also the topology
    fields, :func:`atlas.topology.topology_chunk`), ``index`` and ``fingerprint``
    (of the code that ran, so a client can refuse results of other code).
    """
    d3, d4, r2 = spec.designs(spec.chunk_slice(index))
    b = classify_batch(spec.d2, d3, d4, r2, samples=spec.samples, workers=1, chunk=max(1, d3.size))
    dist, nearest = surface_distance(spec.d2, d3, d4, r2)
    out = {
        "numeric_domain": b.numeric_domain,
        "analytic_domain": b.analytic_domain,
        "inner": b.inner,
        "outer": b.outer,
        "max_iks": b.max_iks,
        "on_surface": b.on_surface,
        "surface_distance": dist,
        "nearest_surface": nearest,
    }
    if spec.topology:
        from .topology import topology_chunk

        out.update(topology_chunk(spec.d2, d3, d4, r2, spec.samples))
    fields = fields_of(spec)
    out = {k: np.asarray(v).astype(fields[k]) for k, v in out.items()}
    out["index"] = int(index)
    out["fingerprint"] = code_fingerprint()
    return out


def run_sweep(spec: SweepSpec, cache=None, backend=None, progress: Progress | None = None, *,
              task: Callable[[object, int], dict] | None = None) -> AtlasResult:
    """Classify every design of the grid, reusing the cached chunks.

    Parameters
    ----------
    spec : the sweep (a :class:`SweepSpec`, or any spec with its own ``FIELDS`` and ``fingerprint()``,
        e.g. :class:`atlas.chain_spec.ChainSweepSpec`)
    cache : a :class:`atlas.cache.ChunkCache` keeping the finished chunks (None: none kept)
    backend : :class:`atlas.backends.InProcessBackend` (default) or ``DistributedBackend``
    task : ``task(spec, index)``, the chunk's fields (a module-level function, sent to the workers);
        default :func:`compute_chunk` (the five-domain classification)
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
        from .backends import InProcessBackend

        backend = InProcessBackend()
    if cache is not None and cache.spec != spec:
        raise CuspidalError("the chunk cache belongs to another sweep")
    fingerprint = cache.fingerprint if cache is not None else spec.fingerprint()
    task = compute_chunk if task is None else task
    fields = fields_of(spec)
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
