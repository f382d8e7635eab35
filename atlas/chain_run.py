"""The chain atlas in one call: :func:`run_chain_atlas` (sweep, oracle sample, summary, figure, files).

The same machinery as :func:`atlas.run_atlas`: every argument checked before any work, the output
directory locked for the run (:class:`atlas.outputs.OutputLock`), every file written whole or not
at all (:func:`atlas.outputs.atomic_output`), the chunks on the atlas backends
(:func:`atlas.backends.open_backend`: a local dask cluster, a remote scheduler, or in-process, with
the no-worker watchdog) and in the chunk cache (:class:`atlas.cache.ChunkCache`), so an
interrupted run resumes.

Outputs in ``out``: ``chain_atlas.npz`` (:class:`atlas.chain_sweep.ChainAtlasResult`),
``summary.json`` (:func:`atlas.chain_analysis.summarize_chains`), the figure
(``chain_atlas.png``, :func:`atlas.chain_figures.chain_atlas_figure`) and, with an oracle sample,
``oracle.json``.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from .backends import DEFAULT_WORKER_TIMEOUT
from .cache import ChunkCache
from .chain_oracle import run_chain_oracle
from .chain_spec import ChainSweepSpec
from .chain_sweep import run_chain_sweep
from .outputs import OutputLock
from .run import AtlasRun, add_sweep_rate, check_backend_arguments, check_run_arguments, compute, write_json
from .sweep import Progress

__all__ = ["run_chain_atlas"]


def run_chain_atlas(spec: ChainSweepSpec, out: str | os.PathLike, *, cache_dir: str | os.PathLike | None = None,
                    scheduler: str | None = None, workers: int | None = None, processes: bool = True,
                    worker_timeout: float = DEFAULT_WORKER_TIMEOUT, oracle: int = 0, seed: int = 0,
                    oracle_time: float | None = None, figure: str | os.PathLike | None = None, slices: int = 6,
                    progress: Progress | None = None, command: str | None = None) -> AtlasRun:
    """Count every chain of ``spec``, optionally run :func:`planning.chain_oracle` on ``oracle`` sampled
    chains, and write the outputs (module docstring).

    Parameters
    ----------
    spec : the grid (:class:`atlas.chain_spec.ChainSweepSpec`)
    out : output directory (created; locked for the run)
    cache_dir : chunk cache root (default ``out/cache``)
    scheduler, workers, processes, worker_timeout : the backend, as :func:`atlas.run_atlas`
    oracle, seed, oracle_time : sample size, seed (0 .. 2**32 - 1) and per-run time limit (s) of the oracle
    figure : path of the PNG (default ``out/chain_atlas.png``)
    slices : three swept parameters only: panels over the third
    progress : ``progress(stage, done, total)`` with stage "sweep" (chunks) or "oracle" (chains)
    command : the command line that asked for the run (kept in the npz's metadata)

    Returns
    -------
    AtlasRun whose ``result`` is a :class:`atlas.chain_sweep.ChainAtlasResult`.

    Raises
    ------
    CuspidalError (bad arguments, before any work; a locked output directory; a lost cluster),
    AtlasInterrupted on Ctrl-C. Finished chunks stay in the cache in every case.
    """
    t0 = time.perf_counter()
    oracle, seed, oracle_time, slices = check_run_arguments(spec, ChainSweepSpec, oracle, seed, oracle_time, slices)
    workers, processes, worker_timeout = check_backend_arguments(scheduler, workers, processes, worker_timeout)
    out = Path(out)
    with OutputLock(out):
        cache = ChunkCache(Path(cache_dir) if cache_dir is not None else out / "cache", spec)
        result, records = compute(spec, cache, run_chain_sweep, run_chain_oracle, scheduler, workers, processes,
                                  worker_timeout, oracle, seed, oracle_time, progress)
        from .chain_analysis import summarize_chains

        summary = summarize_chains(result)
        add_sweep_rate(summary, result, "chains")
        if oracle:
            summary["oracle"]["seed"] = seed
        result.meta = {"command": command, "cache_key": cache.key, "summary": summary}
        run = AtlasRun(result=result, summary=summary, cache_dir=cache.dir)
        run.written.append(result.save(out / "chain_atlas.npz"))
        from .chain_figures import chain_atlas_figure

        run.written.append(chain_atlas_figure(result, Path(figure) if figure else out / "chain_atlas.png",
                                              slices=slices))
        if records is not None:
            run.written.append(write_json(out / "oracle.json", records))
        summary["seconds_total"] = round(time.perf_counter() - t0, 3)
        run.written.append(write_json(out / "summary.json", summary))
    return run
