"""The whole atlas pipeline in one call: :func:`run_atlas` (sweep, oracle sample, summary, figures, files).

One pipeline for every family (:mod:`atlas.family`). Every argument is checked before any work
(:class:`AtlasOptions`: the backend, the oracle sample, the outputs). The output directory is locked
for the run (:class:`atlas.outputs.OutputLock`: a second run into it fails at once) and every file is
written under a temporary name and renamed when complete (:func:`atlas.outputs.atomic_output`), so a
failure (disk full, a lost cluster, Ctrl-C) leaves whole files or none. Finished chunks stay in the
chunk cache, so running the same sweep again resumes.

Outputs in ``out`` for the seed's designs: ``atlas.npz`` (the grid and the parameters that made it),
``summary.json``, the figure (``figure7.png`` for a section, ``slices.png`` and ``slices/r2-XXXX.png`` for
a volume), ``atlas.rrd`` (a rerun recording) and, with an oracle sample, ``oracle.json``; with topology
also ``topology.png`` (a section) or ``topology_slices.png`` (a volume). For chains: ``chain_atlas.npz``,
``summary.json``, ``chain_atlas.png`` (the cusp-count map) and ``oracle.json`` (no rerun recording).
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
from .cusp_figures import cusp_map_figure
from .figures import figure7, slice_indices, slices_figure
from .oracle_sample import MAX_SEED, run_oracle
from .outputs import OutputLock, atomic_output
from .result import AtlasResult
from .spec import SweepSpec
from .sweep import Progress, run_sweep
from .topology_figures import topology_figure, topology_slices_figure

__all__ = ["run_atlas", "AtlasRun", "AtlasInterrupted", "AtlasOptions", "BackendOptions", "OracleOptions",
           "keeping_chunks", "compute", "add_sweep_rate", "write_json", "NPZ_NAMES"]

log = logging.getLogger(__name__)

#: The npz of each family's run.
NPZ_NAMES = {"orthogonal": "atlas.npz", "chains": "chain_atlas.npz"}


class AtlasInterrupted(KeyboardInterrupt):
    """Ctrl-C during a run; ``chunks_kept`` of ``chunks`` finished chunks are in ``cache_dir``."""

    def __init__(self, chunks_kept: int, chunks: int, cache_dir: Path):
        super().__init__(f"interrupted: {chunks_kept} of {chunks} chunks are kept in {cache_dir}")
        self.chunks_kept, self.chunks, self.cache_dir = chunks_kept, chunks, cache_dir


@dataclass(frozen=True)
class BackendOptions:
    """Where the tasks run (:func:`atlas.backends.open_backend`): ``scheduler`` None (a local cluster of
    ``workers``, processes or threads), ``"in-process"``, or a scheduler address; ``worker_timeout`` (s): how
    long a distributed run waits while its cluster has no worker. Checked on construction (CuspidalError)."""

    scheduler: str | None = None
    workers: int | None = None
    processes: bool = True
    worker_timeout: float = DEFAULT_WORKER_TIMEOUT

    def __post_init__(self) -> None:
        object.__setattr__(self, "worker_timeout", as_real("worker timeout", self.worker_timeout, positive=True))
        object.__setattr__(self, "processes", as_bool("processes", self.processes))
        if self.workers is not None:
            object.__setattr__(self, "workers", as_integer("number of workers", self.workers, minimum=1))
            if self.scheduler is not None:
                raise CuspidalError("a number of workers configures the local cluster; it does not go with a "
                                    "scheduler address")


@dataclass(frozen=True)
class OracleOptions:
    """The oracle sample: ``sample`` grid points (0: none; at most the grid's size), its ``seed``
    (0 .. 2**32 - 1) and the time limit (s) of one run (None: :class:`planning.OracleBudget`'s)."""

    sample: int = 0
    seed: int = 0
    time_limit: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "sample", as_integer("oracle sample size", self.sample, minimum=0))
        object.__setattr__(self, "seed", as_integer("seed", self.seed, minimum=0, maximum=MAX_SEED))
        object.__setattr__(self, "time_limit", as_optional_real("oracle time limit", self.time_limit, positive=True))


@dataclass(frozen=True)
class AtlasOptions:
    """How :func:`run_atlas` runs: ``backend``, ``oracle``, the chunk cache root (``cache_dir``, default
    ``out/cache``), the main PNG (``figure``, default in ``out``), ``slices`` (a volume: sections drawn),
    ``recording`` (write ``atlas.rrd``, the seed's designs) and ``topology`` (None: as the spec says)."""

    backend: BackendOptions = field(default_factory=BackendOptions)
    oracle: OracleOptions = field(default_factory=OracleOptions)
    cache_dir: str | os.PathLike | None = None
    figure: str | os.PathLike | None = None
    slices: int = 6
    recording: bool = True
    topology: bool | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "slices", as_integer("number of slices", self.slices, minimum=1))
        object.__setattr__(self, "recording", as_bool("recording", self.recording))
        if self.topology is not None:
            object.__setattr__(self, "topology", as_bool("topology", self.topology))
        for name, kind in (("backend", BackendOptions), ("oracle", OracleOptions)):
            if not isinstance(getattr(self, name), kind):
                raise CuspidalError(f"{name} must be a {kind.__name__}, got {type(getattr(self, name)).__name__}")


@dataclass
class AtlasRun:
    """What :func:`run_atlas` made: the result, its summary (as in summary.json) and the files written."""

    result: AtlasResult
    summary: dict
    written: list[Path] = field(default_factory=list)
    sections: list[Path] = field(default_factory=list)
    cache_dir: Path | None = None


def run_atlas(spec: SweepSpec, out: str | os.PathLike, options: AtlasOptions | None = None, *,
              progress: Progress | None = None, command: str | None = None) -> AtlasRun:
    """Sweep ``spec`` (any family), optionally run the planning oracle on a sample, and write the outputs.

    Parameters
    ----------
    spec : the grid (:class:`atlas.spec.SweepSpec`)
    out : output directory (created; locked for the run)
    options : :class:`AtlasOptions` (default: a local cluster, no oracle, the default outputs)
    progress : ``progress(stage, done, total)`` with stage "sweep" (chunks) or "oracle" (grid points)
    command : the command line that asked for the run (kept in the npz's metadata)

    Raises
    ------
    CuspidalError (bad arguments, before any work; a locked output directory; a lost cluster),
    AtlasInterrupted on Ctrl-C. Finished chunks stay in the cache in every case.
    """
    t0 = time.perf_counter()
    options = AtlasOptions() if options is None else options
    if not isinstance(spec, SweepSpec):
        raise CuspidalError(f"spec must be a SweepSpec, got {type(spec).__name__}")
    if not isinstance(options, AtlasOptions):
        raise CuspidalError(f"options must be AtlasOptions, got {type(options).__name__}")
    if options.topology is not None:
        spec = replace(spec, topology=options.topology)
    as_integer("oracle sample size", options.oracle.sample, minimum=0, maximum=spec.size)
    out = Path(out)
    with OutputLock(out):
        cache = ChunkCache(Path(options.cache_dir) if options.cache_dir is not None else out / "cache", spec)
        result, records = compute(spec, cache, options, progress)
        summary = summarize(result)
        add_sweep_rate(summary, result, spec.family.what)
        result.meta = {"command": command, "cache_key": cache.key, "summary": summary}
        run = AtlasRun(result=result, summary=summary, cache_dir=cache.dir)
        run.written.append(result.save(out / NPZ_NAMES[spec.family.name]))
        _write_figures(run, out, options.figure, options.slices)
        if records is not None:
            run.written.append(write_json(out / "oracle.json", records))
        if options.recording and spec.family.name == "orthogonal":
            from .recording import write_recording  # defers rerun (a heavy optional import) to runs that record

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


def compute(spec: SweepSpec, cache: ChunkCache, options: AtlasOptions, progress) -> tuple:
    """(result, oracle records or None): :func:`atlas.sweep.run_sweep` on the backend, then, with an oracle
    sample, :func:`atlas.oracle_sample.run_oracle` on the same backend; Ctrl-C and a lost cluster as
    :func:`keeping_chunks` says."""
    records = None
    b, o = options.backend, options.oracle
    with keeping_chunks(spec, cache), open_backend(b.scheduler, workers=b.workers, processes=b.processes,
                                                   worker_timeout=b.worker_timeout) as backend:
        log.info("running on %s; chunk cache %s", backend.name, cache.dir)
        result = run_sweep(spec, cache, backend, progress=progress)
        if o.sample:
            result.oracle, records = run_oracle(result, o.sample, o.seed, backend, time_limit=o.time_limit,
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
    result = run.result
    spec = result.spec
    if spec.family.name == "chains":
        run.written.append(cusp_map_figure(result, Path(figure) if figure else out / "chain_atlas.png", slices=slices))
        return
    if spec.is_volume:
        idx = slice_indices(spec.r2.n, slices)
        run.written.append(slices_figure(result, Path(figure) if figure else out / "slices.png", idx))
        run.sections = [figure7(result, out / "slices" / f"r2-{ir:04d}.png", ir=ir, dpi=80) for ir in idx]
    else:
        run.written.append(figure7(result, Path(figure) if figure else out / "figure7.png"))
    if spec.topology:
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
