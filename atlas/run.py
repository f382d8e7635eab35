"""The whole atlas pipeline in one call: :func:`run_atlas` (sweep, oracle sample, summary, figures, files).

Every argument is checked before any work. The output directory is locked for
the run (:class:`atlas.outputs.OutputLock`: a second run into it fails at
once) and every file is written under a temporary name and renamed when
complete (:func:`atlas.outputs.atomic_output`), so a failure (disk full, a
lost cluster, Ctrl-C) leaves whole files or none. Finished chunks stay in the
chunk cache, so running the same sweep again resumes.

Outputs in ``out``: ``atlas.npz`` (the grid and the parameters that made it),
``summary.json``, the figure (``figure7.png`` for a section, ``slices.png``
and ``slices/r2-XXXX.png`` for a volume), ``atlas.rrd`` (a rerun recording)
and, with an oracle sample, ``oracle.json``. A sweep with topology also writes
``topology.png`` (a section) or ``topology_slices.png`` (a volume), and its
summary has a ``topology`` part (:func:`atlas.topology.summarize_topology`).
"""

from __future__ import annotations

import json
import logging
import os
import time
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path

from kinematics import CuspidalError
from kinematics.validation import as_bool, as_integer, as_optional_real, as_real

from .analysis import summarize
from .backends import DEFAULT_WORKER_TIMEOUT, ClusterLostError, open_backend
from .cache import ChunkCache
from .oracle_sample import MAX_SEED, run_oracle
from .outputs import OutputLock, atomic_output
from .result import AtlasResult
from .spec import SweepSpec
from .sweep import Progress, run_sweep

__all__ = ["run_atlas", "AtlasRun", "AtlasInterrupted", "keeping_chunks", "check_backend_arguments", "check_run_arguments",
           "compute", "add_sweep_rate", "write_json"]

log = logging.getLogger(__name__)


class AtlasInterrupted(KeyboardInterrupt):
    """Ctrl-C during a run; ``chunks_kept`` of ``chunks`` finished chunks are in ``cache_dir``."""

    def __init__(self, chunks_kept: int, chunks: int, cache_dir: Path):
        super().__init__(f"interrupted: {chunks_kept} of {chunks} chunks are kept in {cache_dir}")
        self.chunks_kept, self.chunks, self.cache_dir = chunks_kept, chunks, cache_dir


@dataclass
class AtlasRun:
    """What :func:`run_atlas` made: the result, its summary (as in summary.json) and the files written."""

    result: AtlasResult
    summary: dict
    written: list[Path] = field(default_factory=list)
    sections: list[Path] = field(default_factory=list)
    cache_dir: Path | None = None


def run_atlas(spec: SweepSpec, out: str | os.PathLike, *, cache_dir: str | os.PathLike | None = None,
              scheduler: str | None = None, workers: int | None = None, processes: bool = True,
              worker_timeout: float = DEFAULT_WORKER_TIMEOUT, oracle: int = 0, seed: int = 0,
              oracle_time: float | None = None, figure: str | os.PathLike | None = None, slices: int = 6,
              recording: bool = True, progress: Progress | None = None, command: str | None = None,
              topology: bool | None = None) -> AtlasRun:
    """Sweep ``spec``, optionally run the planning oracle on ``oracle`` sampled designs, and write the outputs.

    Parameters
    ----------
    spec : the grid (:class:`atlas.spec.SweepSpec`)
    out : output directory (created; locked for the run)
    cache_dir : chunk cache root (default ``out/cache``)
    scheduler, workers, processes, worker_timeout : the backend (:func:`atlas.backends.open_backend`);
        ``worker_timeout`` (s): how long a distributed run waits while its cluster has no worker
    oracle, seed, oracle_time : sample size, seed (0 .. 2**32 - 1) and per-run time limit (s) of the oracle
    figure : path of the main PNG (default ``out/figure7.png``, or ``out/slices.png`` for a volume)
    slices : volume only: sections drawn in slices.png and slices/
    recording : write ``atlas.rrd``
    progress : ``progress(stage, done, total)`` with stage "sweep" (chunks) or "oracle" (designs)
    command : the command line that asked for the run (kept in the npz's metadata)
    topology : also compute the workspace topologies WT1..WT9 (numeric and analytic) of every design;
        None: as ``spec.topology`` says

    Raises
    ------
    CuspidalError (bad arguments, before any work; a locked output directory; a lost cluster),
    AtlasInterrupted on Ctrl-C. Finished chunks stay in the cache in every case.
    """
    t0 = time.perf_counter()
    oracle, seed, oracle_time, slices = check_run_arguments(spec, SweepSpec, oracle, seed, oracle_time, slices)
    recording = as_bool("recording", recording)
    if topology is not None:
        spec = replace(spec, topology=as_bool("topology", topology))
    workers, processes, worker_timeout = check_backend_arguments(scheduler, workers, processes, worker_timeout)
    out = Path(out)
    with OutputLock(out):
        cache = ChunkCache(Path(cache_dir) if cache_dir is not None else out / "cache", spec)
        result, records = compute(spec, cache, run_sweep, run_oracle, scheduler, workers, processes, worker_timeout,
                                  oracle, seed, oracle_time, progress)
        summary = summarize(result)
        if spec.topology:
            from .topology import summarize_topology

            summary["topology"] = summarize_topology(result)
        add_sweep_rate(summary, result, "designs")
        result.meta = {"command": command, "cache_key": cache.key, "summary": summary}
        run = AtlasRun(result=result, summary=summary, cache_dir=cache.dir)
        run.written.append(result.save(out / "atlas.npz"))
        _write_figures(run, out, figure, slices)
        if records is not None:
            run.written.append(write_json(out / "oracle.json", records))
        if recording:
            from .recording import write_recording

            run.written.append(write_recording(result, out / "atlas.rrd", summary))
        summary["seconds_total"] = round(time.perf_counter() - t0, 3)
        run.written.append(write_json(out / "summary.json", summary))
    return run


@contextmanager
def keeping_chunks(spec, cache: ChunkCache):
    """Ctrl-C and a lost cluster during the block become :class:`AtlasInterrupted` and
    :class:`ClusterLostError` saying how many finished chunks of ``spec`` are kept in ``cache``."""
    try:
        yield
    except KeyboardInterrupt:
        raise AtlasInterrupted(len(cache.present()), spec.n_chunks, cache.dir) from None
    except ClusterLostError as exc:
        raise ClusterLostError(f"{exc}; {len(cache.present())} of {spec.n_chunks} chunks are kept in {cache.dir}: "
                               "run the same sweep again to resume") from None


def check_backend_arguments(scheduler, workers, processes, worker_timeout) -> tuple:
    """(workers, processes, worker_timeout) checked (CuspidalError on a bad one)."""
    worker_timeout = as_real("worker timeout", worker_timeout, positive=True)
    processes = as_bool("processes", processes)
    if workers is not None:
        workers = as_integer("number of workers", workers, minimum=1)
        if scheduler is not None:
            raise CuspidalError("a number of workers configures the local cluster; it does not go with a "
                                "scheduler address")
    return workers, processes, worker_timeout


def check_run_arguments(spec, spec_type: type, oracle, seed, oracle_time, slices) -> tuple:
    """(oracle, seed, oracle_time, slices) of a run of ``spec`` (an instance of ``spec_type``) checked
    (CuspidalError on a bad one): the sample size at most the grid's size, the seed 0 .. 2**32 - 1,
    the time limit (s) positive or None, at least one slice."""
    if not isinstance(spec, spec_type):
        raise CuspidalError(f"spec must be a {spec_type.__name__}, got {type(spec).__name__}")
    oracle = as_integer("oracle sample size", oracle, minimum=0, maximum=spec.size)
    seed = as_integer("seed", seed, minimum=0, maximum=MAX_SEED)
    oracle_time = as_optional_real("oracle time limit", oracle_time, positive=True)
    slices = as_integer("number of slices", slices, minimum=1)
    return oracle, seed, oracle_time, slices


def compute(spec, cache: ChunkCache, sweep, sample_oracle, scheduler, workers, processes, worker_timeout, oracle,
            seed, oracle_time, progress) -> tuple:
    """(result, oracle records or None): ``sweep(spec, cache, backend, progress=...)`` on the backend, then,
    with ``oracle`` > 0, ``sample_oracle(result, oracle, seed, backend, ...)`` (:func:`atlas.run_oracle`'s
    signature) on the same backend; Ctrl-C and a lost cluster as :func:`keeping_chunks` says."""
    records = None
    with keeping_chunks(spec, cache), open_backend(scheduler, workers=workers, processes=processes,
                                                   worker_timeout=worker_timeout) as backend:
        log.info("running on %s; chunk cache %s", backend.name, cache.dir)
        result = sweep(spec, cache, backend, progress=progress)
        if oracle:
            result.oracle, records = sample_oracle(result, oracle, seed, backend, time_limit=oracle_time,
                                                   cache_root=cache.dir, progress=progress)
    return result, records


def add_sweep_rate(summary: dict, result, what: str) -> None:
    """``summary["sweep"]`` gains ``<what>_computed`` (the rows of the chunks the sweep computed, not read from
    the cache) and ``<what>_per_second`` (None when it computed none)."""
    sweep_s = result.stats.seconds
    computed = sum(result.spec.chunk_rows(i) for i in result.stats.computed)
    summary["sweep"][f"{what}_computed"] = computed
    summary["sweep"][f"{what}_per_second"] = round(computed / sweep_s, 1) if computed and sweep_s > 0 else None


def _write_figures(run: AtlasRun, out: Path, figure, slices: int) -> None:
    from .figures import figure7, slice_indices, slices_figure

    result = run.result
    spec = result.spec
    if spec.is_volume:
        idx = slice_indices(spec.r2.n, slices)
        run.written.append(slices_figure(result, Path(figure) if figure else out / "slices.png", idx))
        run.sections = [figure7(result, out / "slices" / f"r2-{ir:04d}.png", ir=ir, dpi=80) for ir in idx]
    else:
        run.written.append(figure7(result, Path(figure) if figure else out / "figure7.png"))
    if spec.topology:
        from .topology_figures import topology_figure, topology_slices_figure

        if spec.is_volume:
            run.written.append(topology_slices_figure(result, out / "topology_slices.png",
                                                      slice_indices(spec.r2.n, slices)))
        else:
            run.written.append(topology_figure(result, out / "topology.png"))


def write_json(path: Path, obj) -> Path:
    """``obj`` as indented JSON (no NaN) at ``path``, written atomically."""
    with atomic_output(path) as tmp:
        tmp.write_text(json.dumps(obj, indent=1, allow_nan=False) + "\n")
    return path
