"""``cuspidal atlas``: the parameter-space atlas (the paper's Figure 7, and volumes over r2)."""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys
import time
from pathlib import Path

from kinematics import CuspidalError

from .arguments import fail
from .output import write_json as dump_json
from ._progress import ProgressBar

HELP = "sweep a grid of designs: numeric vs analytic domains, Figure 7, oracle verdicts"

EPILOG = """\
ranges are LO:HI:N (N evenly spaced values, LO < HI, N >= 2); --r2 may be a single value (a section,
written as figure7.png) or a range (a volume, written with slices.png and slices/). Outputs in --out:
atlas.npz (the grid and the parameters that made it), summary.json, the PNG(s), atlas.rrd (rerun
recording with its blueprint) and, with --oracle, oracle.json. Finished chunks are kept under --cache
(default OUT/cache): run the same command again after an interruption and it resumes.

examples:
  cuspidal atlas --r2 1 --d3 0.05:4:400 --d4 0.05:5:400 --oracle 40 --out atlas-out/fig7
  cuspidal atlas --d3 0.05:4:64 --d4 0.05:5:64 --r2 0.1:3:64 --out atlas-out/volume
  cuspidal atlas --scheduler tcp://SCHEDULER-HOST:8786 ...   (an existing dask.distributed cluster)
"""


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("atlas", help=HELP, description=HELP, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    g = p.add_argument_group("grid (lengths in units of d2)")
    g.add_argument("--d2", default="1", help="link length d2 (default 1, the paper's unit)")
    g.add_argument("--d3", default="0.05:4:400", help="d3 range LO:HI:N (default 0.05:4:400)")
    g.add_argument("--d4", default="0.05:5:400", help="d4 range LO:HI:N (default 0.05:5:400)")
    g.add_argument("--r2", default="1", help="r2 value, or range LO:HI:N for a volume (default 1)")
    g.add_argument("--samples", default="128", help="samples of theta2 per singular curve (default 128)")
    o = p.add_argument_group("oracle")
    o.add_argument("--oracle", metavar="N", default="0", help="run the planning oracle on N sampled designs")
    o.add_argument("--seed", default="0", help="seed of the oracle sample and runs (default 0)")
    o.add_argument("--oracle-time", metavar="S", default=None,
                   help="time limit of one oracle run in s (default: planning.oracle.OracleBudget's)")
    r = p.add_argument_group("execution")
    r.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="address of a dask.distributed scheduler; default: a local cluster on this machine's "
                        "cores; 'in-process': no dask, the calling thread")
    r.add_argument("--workers", default=None, help="workers of the local cluster (default: number of CPUs)")
    r.add_argument("--threads", action="store_true",
                   help="local cluster of threads instead of processes: starts faster; the oracle then runs "
                        "one design at a time (its planner's RNG is per process)")
    r.add_argument("--chunk", default="1024", help="designs per chunk / task (default 1024)")
    r.add_argument("--cache", metavar="DIR", default=None, help="chunk cache directory (default OUT/cache)")
    r.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    w = p.add_argument_group("outputs")
    w.add_argument("--out", metavar="DIR", default="atlas-out", help="output directory (default ./atlas-out)")
    w.add_argument("--figure", metavar="PNG", default=None,
                   help="path of the main PNG (default OUT/figure7.png for a section, OUT/slices.png for a volume)")
    w.add_argument("--slices", metavar="K", default="6",
                   help="volume: sections drawn in slices.png and slices/ (default 6, spread over r2)")
    w.add_argument("--no-rerun", action="store_true", help="do not write atlas.rrd")
    w.add_argument("--json", action="store_true", help="print the summary as JSON instead of text")
    p.set_defaults(run=run)
    p.error = _one_line_error


def _one_line_error(message: str) -> None:
    """argparse errors of ``atlas`` as one line (not usage + message), exit status 2."""
    if message.startswith("argument --") and message.endswith("expected one argument"):
        opt = message.split()[1].rstrip(":")
        message += f" (a value starting with '-' is written {opt}=VALUE)"
    sys.stderr.write(f"cuspidal: error: atlas: {message}\n")
    sys.exit(2)


def _int(name: str, text: str, lo: int) -> int:
    try:
        v = int(text)
    except (TypeError, ValueError):
        raise CuspidalError(f"--{name} must be an integer, got {text!r}") from None
    if v < lo:
        raise CuspidalError(f"--{name} must be >= {lo}, got {v}")
    return v


def _float(name: str, text: str, positive: bool = False) -> float:
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise CuspidalError(f"--{name} must be a number, got {text!r}") from None
    if not math.isfinite(v) or (positive and v <= 0):
        raise CuspidalError(f"--{name} must be a finite number{' > 0' if positive else ''}, got {text!r}")
    return v


def _spec(args):
    from atlas.sweep import SweepSpec, parse_axis

    return SweepSpec(d2=_float("d2", args.d2, positive=True),
                     d3=parse_axis("d3", args.d3, allow_single=False),
                     d4=parse_axis("d4", args.d4, allow_single=False),
                     r2=parse_axis("r2", args.r2, allow_single=True),
                     samples=_int("samples", args.samples, 16), chunk=_int("chunk", args.chunk, 1))


class _Bars:
    """Progress bars of one command (so an interruption can close the open one)."""

    def __init__(self, enabled: bool):
        self.enabled = enabled
        self.bar: ProgressBar | None = None

    def start(self, label: str, unit: str):
        def on_start(total: int, done: int) -> None:
            self.bar = ProgressBar(label, total, done, unit=unit, enabled=self.enabled)

        return on_start

    def advance(self, _index: int) -> None:
        if self.bar is not None:
            self.bar.advance()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def run(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    spec = _spec(args)
    n_oracle = _int("oracle", args.oracle, 0)
    if n_oracle > spec.size:
        raise CuspidalError(f"--oracle {n_oracle}: the grid has only {spec.size} designs")
    seed = _int("seed", args.seed, 0)
    time_limit = None if args.oracle_time is None else _float("oracle-time", args.oracle_time, positive=True)
    workers = None if args.workers is None else _int("workers", args.workers, 1)
    n_slices = _int("slices", args.slices, 1)
    if args.scheduler is not None and (workers is not None or args.threads):
        raise CuspidalError("--workers and --threads configure the local cluster; they do not go with --scheduler")

    from atlas.sweep import run_sweep
    from atlas.backends import open_backend
    from atlas.cache import ChunkCache
    from atlas.analysis import format_summary, summarize

    if not getattr(args, "verbose", False):
        _quiet_distributed()

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cache_root = Path(args.cache) if args.cache else out / "cache"
    cache = ChunkCache(cache_root, spec)
    bars = _Bars(enabled=not args.no_progress)
    sys.stderr.write(f"atlas: {spec.describe()}\n")
    oracle_records = None
    try:
        with open_backend(args.scheduler, workers=workers, processes=not args.threads) as backend:
            sys.stderr.write(f"atlas: running on {backend.name}; chunk cache {cache.dir}\n")
            result = run_sweep(spec, cache, backend, on_chunk=bars.advance, on_start=bars.start("atlas", "chunks"))
            bars.close()
            if n_oracle:
                from atlas.oracle_sample import run_oracle

                result.oracle, oracle_records = run_oracle(
                    result, n_oracle, seed, backend, time_limit=time_limit, cache_root=cache.dir,
                    on_start=bars.start("oracle", "designs"), on_done=bars.advance)
                bars.close()
    except KeyboardInterrupt:
        bars.close()
        done = len(cache.present())
        return fail("cuspidal", f"interrupted: {done} of {spec.n_chunks} chunks are kept in {cache.dir}; "
                    "run the same command again to resume", 130)
    sweep_seconds = result.stats.seconds
    summary = summarize(result)
    computed = sum(spec.chunk_slice(i).stop - spec.chunk_slice(i).start for i in result.stats.computed)
    summary["sweep"]["designs_computed"] = computed
    summary["sweep"]["designs_per_second"] = round(computed / sweep_seconds, 1) if computed and sweep_seconds > 0 else None
    result.meta = {"command": "cuspidal atlas " + " ".join(_argv_of(args)), "cache_key": cache.key,
                   "summary": summary}
    written = [result.save(out / "atlas.npz")]
    from atlas.figures import figure7, slice_indices, slices_figure

    if spec.is_volume:
        idx = slice_indices(spec.r2.n, n_slices)
        written.append(slices_figure(result, Path(args.figure) if args.figure else out / "slices.png", idx))
        for ir in idx:
            written.append(figure7(result, out / "slices" / f"r2-{ir:04d}.png", ir=ir, dpi=80))
    else:
        written.append(figure7(result, Path(args.figure) if args.figure else out / "figure7.png"))
    if oracle_records is not None:
        p = out / "oracle.json"
        p.write_text(json.dumps(oracle_records, indent=1, allow_nan=False) + "\n")
        written.append(p)
    if not args.no_rerun:
        from atlas.recording import write_recording

        written.append(write_recording(result, out / "atlas.rrd", summary))
    summary["seconds_total"] = round(time.perf_counter() - t0, 3)
    p = out / "summary.json"
    p.write_text(json.dumps(summary, indent=1, allow_nan=False) + "\n")
    written.append(p)
    if args.json:
        dump_json(summary)
    else:
        print(format_summary(summary))
        n_written = sum(1 for w in written if "slices/" not in str(w).replace("\\", "/"))
        print("wrote     " + "  ".join(str(w) for w in written if "slices/" not in str(w).replace("\\", "/"))
              + (f"  ({len(written) - n_written} sections in {out / 'slices'})" if len(written) > n_written else ""))
        rate = summary["sweep"]["designs_per_second"]
        print(f"time      {summary['seconds_total']:.2f} s total, sweep {sweep_seconds:.2f} s ("
              + (f"{computed} designs computed, {rate:.0f} designs/s)" if rate else "all chunks from the cache)"))
    return 0


def _quiet_distributed() -> None:
    """dask.distributed logs every scheduler and worker event at INFO: keep its warnings only."""
    import distributed  # noqa: F401  (configures its loggers on import)

    for name in list(logging.root.manager.loggerDict):
        if name == "distributed" or name.startswith("distributed."):
            logging.getLogger(name).setLevel(logging.WARNING)


def _argv_of(args: argparse.Namespace) -> list[str]:
    out = [f"--d2 {args.d2}", f"--d3 {args.d3}", f"--d4 {args.d4}", f"--r2 {args.r2}", f"--samples {args.samples}"]
    if args.oracle != "0":
        out.append(f"--oracle {args.oracle} --seed {args.seed}")
        if args.oracle_time is not None:
            out.append(f"--oracle-time {args.oracle_time}")
    return out
