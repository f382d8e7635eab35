"""``cuspidal atlas``: the parameter-space atlas (the paper's Figure 7, and volumes over r2).

Argument parsing only: every argument is checked by argparse (types from
:mod:`cuspidal.arguments`) before any work, then :func:`atlas.run_atlas`
does the work; progress bars are tqdm's, on stderr.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys

from tqdm import tqdm

from atlas.backends import DEFAULT_WORKER_TIMEOUT
from atlas.mdh import CHAIN_PARAMETERS, CHAINS, MIN_CHAIN_SAMPLES, axis_text, shown_value
from atlas.orthogonal import MIN_SAMPLES
from atlas.spec import DEFAULT_CHUNK, SweepSpec, orthogonal_grid, parse_axis, parse_base
from kinematics import CuspidalError
from kinematics.cusps import DEFAULT_SAMPLES

from ..arguments import fail, integer_at_least, optional_positive_float, positive_float, positive_int, seed

#: Memory of the chain analysis per chain and theta3 sample (bytes): measured 364-371 B for chunks of 16 and
#: 64 chains at 4,096-16,384 samples (tracemalloc peak of kinematics.chains.analyse_mdh_columns), rounded up.
BYTES_PER_CHAIN_SAMPLE = 400
#: Memory one chain task may take (bytes): --chunk x --samples x BYTES_PER_CHAIN_SAMPLE must fit in it.
CHAIN_TASK_MEMORY = 2 << 30
#: The most theta3 samples of any chain sweep (a chunk of one chain within CHAIN_TASK_MEMORY).
MAX_CHAIN_SAMPLES = CHAIN_TASK_MEMORY // BYTES_PER_CHAIN_SAMPLE

HELP = "sweep a grid of designs: numeric vs analytic domains (and topologies), Figure 7, oracle verdicts"

EPILOG = """\
ranges are LO:HI:N (N evenly spaced values, 0 < LO < HI, N >= 2); --r2 may be a single value (a section,
written as figure7.png) or a range (a volume, written with slices.png and slices/). Outputs in --out:
atlas.npz (the grid and the parameters that made it), summary.json, the PNG(s), atlas.rrd (rerun
recording with its blueprint) and, with --oracle, oracle.json. With --topology every design also gets its
workspace topology WT1..WT9, numeric (cusps, nodes, singular lines) and analytic (C1..C4 and the node
transition surfaces): atlas.npz gains numeric_topology and analytic_topology (1..9, 0 unknown), the
summary their agreement, and topology.png (section) or topology_slices.png (volume) is written. Every file is written whole or not at all,
and one run at a time may use an output directory. Finished chunks are kept under --cache (default
OUT/cache): run the same command again after an interruption or a lost cluster and it resumes; a cached
chunk that does not hold what it should (moved, truncated) is recomputed, with a warning.

With --chains the atlas sweeps any 3R chain instead (modified DH, the --chains-csv columns alpha2, d2, r2,
alpha3, d3, r3, d4, r4; joint 1 on the base z axis, the point (d4, 0, r4) in frame 3): two or three
--axis NAME=LO:HI:N around a base chain (--base NAME=VALUE,...; default the orthogonal seed family at
d2 = 1, d3 = 2, r2 = 1, d4 = 3: alpha2 = -90, alpha3 = 90, r3 = r4 = 0). ANGLES (alpha2, alpha3) ARE IN
DEGREES on this command line (radians in the library and in the npz). Per chain: cusps, nodes, max IKS,
aspects, cuspidal, generic (kinematics.chains.analyse_mdh_columns); outputs chain_atlas.npz,
summary.json (with the seed-family chains checked against the seed's classification), chain_atlas.png
and, with --oracle N, oracle.json (planning.cuspidality_oracle on N chains sampled by cusp count, against the
numeric verdict). Default axes: alpha3=60:120:201 and d4=0.05:5:200. With --topology every chain also gets
seed_topology (its WT1..WT9 label where it is in the seed's orthogonal family, -1 elsewhere: no label is
defined there) and the summary a topology part (nodes and exact aspects of every analysed chain, the WT
labels; holes and tree codes null with the reason). No rerun recording is written for chains (--no-rerun
has no effect there).

examples:
  cuspidal atlas --chains --axis alpha3=60:120:201 --axis d4=0.05:5:200 --oracle 40 --out atlas-out/chains
  cuspidal atlas --chains --base d3=0.5 --axis r3=-1:1:101 --axis d4=0.05:5:100 --out atlas-out/r3
  cuspidal atlas --r2 1 --d3 0.05:4:400 --d4 0.05:5:400 --oracle 40 --out atlas-out/fig7
  cuspidal atlas --d3 0.05:4:64 --d4 0.05:5:64 --r2 0.1:3:64 --out atlas-out/volume
  cuspidal atlas --topology --r2 1 --d3 0.05:4:400 --d4 0.05:5:400 --out atlas-out/topology
  cuspidal atlas --scheduler tcp://SCHEDULER-HOST:8786 ...   (an existing dask.distributed cluster)
"""


def _axis(name: str, allow_single: bool):
    def parse(text: str):
        try:
            return parse_axis(name, text, allow_single=allow_single)
        except CuspidalError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = f"{name} range"
    return parse


def _chain_axis(text: str):
    name, eq, rng = text.partition("=")
    try:
        if not eq:
            raise CuspidalError(f"expected NAME=LO:HI:N, got {text!r}")
        return parse_axis(name.strip(), rng, family=CHAINS, allow_single=False, degrees=True)
    except CuspidalError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _base(text: str):
    try:
        return parse_base(text, degrees=True)
    except CuspidalError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


_chain_axis.__name__ = "chain axis"
_base.__name__ = "base chain"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("atlas", help=HELP, description=HELP, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    g = p.add_argument_group("grid (lengths in units of d2)")
    g.add_argument("--d2", type=positive_float, default=None, help="link length d2 (default 1, the paper's unit)")
    g.add_argument("--d3", type=_axis("d3", False), default=None, help="d3 range LO:HI:N (default 0.05:4:400)")
    g.add_argument("--d4", type=_axis("d4", False), default=None, help="d4 range LO:HI:N (default 0.05:5:400)")
    g.add_argument("--r2", type=_axis("r2", True), default=None, help="r2 value, or range LO:HI:N for a volume (default 1)")
    g.add_argument("--samples", type=integer_at_least(MIN_SAMPLES, maximum=MAX_CHAIN_SAMPLES), default=None,
                   help=f"samples of theta2 per singular curve (default {DEFAULT_SAMPLES}); with --chains samples of "
                        f"theta3 (at least {MIN_CHAIN_SAMPLES}, default {CHAINS.default_samples}"
                        f"; a task takes ~{BYTES_PER_CHAIN_SAMPLE} B per chain and sample, so --chunk x --samples is at "
                        f"most {CHAIN_TASK_MEMORY // BYTES_PER_CHAIN_SAMPLE} ({CHAIN_TASK_MEMORY >> 30} GiB): "
                        f"{CHAIN_TASK_MEMORY // BYTES_PER_CHAIN_SAMPLE // DEFAULT_CHUNK} samples at the default chunk)")
    g.add_argument("--topology", action="store_true",
                   help="also compute the workspace topology WT1..WT9 of every design (numeric and analytic); with "
                        "--chains the WT label of the chains in the seed's family (none elsewhere)")
    c = p.add_argument_group("chains (any 3R chain; angles in DEGREES on this command line, unlike the radians of "
                             "cuspidal classify --chains-csv and of chain documents)")
    c.add_argument("--chains", action="store_true", help="sweep chain parameters around a base chain (see below)")
    c.add_argument("--axis", metavar="NAME=LO:HI:N", type=_chain_axis, action="append", default=None,
                   help=f"a swept chain parameter, two or three times; NAME in {', '.join(CHAIN_PARAMETERS)}")
    c.add_argument("--base", metavar="NAME=VALUE,...", type=_base, action="append", default=None,
                   help="base chain values (default alpha2=-90,d2=1,r2=1,alpha3=90,d3=2,r3=0,d4=3,r4=0)")
    o = p.add_argument_group("oracle")
    o.add_argument("--oracle", metavar="N", type=integer_at_least(0), default=0,
                   help="run the planning oracle on N sampled designs")
    o.add_argument("--seed", type=seed, default=0, help="seed of the oracle sample and runs (default 0)")
    o.add_argument("--oracle-time", metavar="S", type=optional_positive_float, default=None,
                   help="time limit of one oracle run in s (default: planning.oracle.OracleBudget's)")
    r = p.add_argument_group("execution")
    r.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="address of a dask.distributed scheduler; default: a local cluster on this machine's "
                        "cores; 'in-process': no dask, the calling thread")
    r.add_argument("--workers", type=positive_int, default=None,
                   help="workers of the local cluster (default: number of CPUs)")
    r.add_argument("--threads", action="store_true",
                   help="local cluster of threads instead of processes: starts faster; the oracle then runs "
                        "one design at a time (its planner's RNG is per process)")
    r.add_argument("--worker-timeout", metavar="S", type=positive_float, default=DEFAULT_WORKER_TIMEOUT,
                   help=f"stop when the dask cluster has had no worker for S seconds (default {DEFAULT_WORKER_TIMEOUT:g}); "
                        "a worker that joins within that time lets the run go on")
    r.add_argument("--chunk", type=positive_int, default=DEFAULT_CHUNK,
                   help=f"designs per chunk / task (default {DEFAULT_CHUNK})")
    r.add_argument("--cache", metavar="DIR", default=None, help="chunk cache directory (default OUT/cache)")
    r.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    w = p.add_argument_group("outputs")
    w.add_argument("--out", metavar="DIR", default="atlas-out", help="output directory (default ./atlas-out)")
    w.add_argument("--figure", metavar="PNG", default=None,
                   help="path of the main PNG (default OUT/figure7.png for a section, OUT/slices.png for a volume)")
    w.add_argument("--slices", metavar="K", type=positive_int, default=6,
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
    sys.exit(fail("cuspidal", f"atlas: {message}"))


class TqdmProgress:
    """The library's ``progress(stage, done, total)`` callback drawn as one tqdm bar per stage, on stderr."""

    UNITS = {"sweep": "chunk", "oracle": "design"}

    def __init__(self, enabled: bool = True, oracle_unit: str = "design"):
        self.enabled = enabled
        self.UNITS = {**self.UNITS, "oracle": oracle_unit}
        self.stage: str | None = None
        self.bar: tqdm | None = None

    def __call__(self, stage: str, done: int, total: int) -> None:
        if not self.enabled:
            return
        if stage != self.stage:
            self.close()
            self.stage = stage
            self.bar = tqdm(total=total, initial=done, desc=f"atlas {stage}", unit=self.UNITS.get(stage, "it"),
                            file=sys.stderr, dynamic_ncols=True, leave=True)
        else:
            self.bar.update(done - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        self.bar = None
        self.stage = None


def run(args: argparse.Namespace) -> int:
    if args.scheduler is not None and (args.workers is not None or args.threads):
        return fail("cuspidal", "--workers and --threads configure the local cluster; they do not go with --scheduler")
    if args.chains:
        return _run_chains(args)
    if args.axis is not None or args.base is not None:
        return fail("cuspidal", "--axis and --base sweep chains: they go with --chains")
    args.d2 = 1.0 if args.d2 is None else args.d2
    args.d3 = args.d3 or parse_axis("d3", "0.05:4:400", allow_single=False)
    args.d4 = args.d4 or parse_axis("d4", "0.05:5:400", allow_single=False)
    args.r2 = args.r2 or parse_axis("r2", "1")
    args.samples = DEFAULT_SAMPLES if args.samples is None else args.samples
    if args.oracle > args.d3.n * args.d4.n * args.r2.n:
        return fail("cuspidal", f"--oracle {args.oracle}: the grid has only {args.d3.n * args.d4.n * args.r2.n} designs")
    spec = orthogonal_grid(args.d3, args.d4, args.r2, d2=args.d2, samples=args.samples, chunk=args.chunk,
                           topology=args.topology)
    return _run(args, spec, _command(args, spec))


def _run_chains(args: argparse.Namespace) -> int:
    """``cuspidal atlas --chains``: the atlas of chains (:func:`atlas.run_atlas` of a grid of :data:`atlas.mdh.CHAINS`)."""
    given = [f"--{k}" for k in ("d2", "d3", "d4", "r2") if getattr(args, k) is not None]
    if given:
        return fail("cuspidal", f"{' '.join(given)} (the design atlas' options) do not go with --chains: use --axis "
                                "and --base")
    if args.samples is not None and args.chunk * args.samples > CHAIN_TASK_MEMORY // BYTES_PER_CHAIN_SAMPLE:
        need = args.chunk * args.samples * BYTES_PER_CHAIN_SAMPLE
        return fail("cuspidal", f"--samples {args.samples} with --chunk {args.chunk} needs about {need / 2**30:.3g} GiB "
                                f"per task (~{BYTES_PER_CHAIN_SAMPLE} B per chain and sample), more than "
                                f"{CHAIN_TASK_MEMORY >> 30} GiB: use --samples <= "
                                f"{CHAIN_TASK_MEMORY // BYTES_PER_CHAIN_SAMPLE // args.chunk} or a smaller --chunk")
    axes = args.axis or [parse_axis("alpha3", "60:120:201", family=CHAINS, allow_single=False, degrees=True),
                         parse_axis("d4", "0.05:5:200", family=CHAINS, allow_single=False)]
    base: dict[str, float] = {}
    for part in args.base or []:
        twice = sorted(set(base) & set(part))
        if twice:
            return fail("cuspidal", f"atlas: argument --base: {', '.join(twice)} given twice")
        base.update(part)
    try:
        spec = SweepSpec(family=CHAINS, axes=tuple(axes), base=base, chunk=args.chunk, samples=args.samples,
                         topology=args.topology)
    except CuspidalError as exc:
        return fail("cuspidal", f"atlas: {exc}")
    if args.oracle > spec.size:
        return fail("cuspidal", f"--oracle {args.oracle}: the grid has only {spec.size} chains")
    return _run(args, spec, _chain_command(args, spec))


def _run(args: argparse.Namespace, spec: SweepSpec, command: str) -> int:
    """:func:`atlas.run_atlas` of ``spec`` with the options of ``args``; its summary printed."""
    from atlas.analysis import format_summary  # the planning oracle and matplotlib load only for a run
    from atlas.run import run_atlas

    done = _execute(args, spec, lambda progress: run_atlas(spec, args.out, _run_options(args), progress=progress,
                                                           command=command), unit=spec.family.what[:-1])
    return _report(args, done, format_summary, spec.family.what)


def _execute(args: argparse.Namespace, spec, call, unit: str = "design"):
    """``call(progress)`` with the progress bars and the library's warnings on stderr; an int (exit status)
    when interrupted."""
    from atlas.run import AtlasInterrupted

    if not getattr(args, "verbose", False):
        _quiet_distributed()
    sys.stderr.write(f"atlas: {spec.describe()}\n")
    progress = TqdmProgress(enabled=not args.no_progress, oracle_unit=unit)
    warnings = _WarningsToStderr(verbose=getattr(args, "verbose", False))
    try:
        return call(progress)
    except AtlasInterrupted as exc:
        progress.close()
        return fail("cuspidal", f"{exc}; run the same command again to resume", 130)
    finally:
        progress.close()
        warnings.close()


def _run_options(args: argparse.Namespace):
    """The :class:`atlas.run.AtlasOptions` the options give (backend, oracle, cache, outputs)."""
    from atlas.run import AtlasOptions, BackendOptions, OracleOptions  # atlas.run loads matplotlib and planning

    return AtlasOptions(backend=BackendOptions(scheduler=args.scheduler, workers=args.workers,
                                               processes=not args.threads, worker_timeout=args.worker_timeout),
                        oracle=OracleOptions(sample=args.oracle, seed=args.seed, time_limit=args.oracle_time),
                        cache_dir=args.cache, figure=args.figure, slices=args.slices, recording=not args.no_rerun)


def _report(args: argparse.Namespace, done, format_summary, what: str) -> int:
    """The exit status of a finished run (``done``: an AtlasRun, or the exit status of an interrupted one);
    its summary printed as JSON (--json) or as ``format_summary``'s text and the files and times."""
    if isinstance(done, int):
        return done
    s = done.summary
    if args.json:
        sys.stdout.write(json.dumps(s, allow_nan=False) + "\n")
        return 0
    print(format_summary(s))
    _print_tail(done, what)
    return 0


def _print_tail(done, what: str) -> None:
    s = done.summary
    print("wrote     " + "  ".join(str(w) for w in done.written)
          + (f"  ({len(done.sections)} sections in {done.sections[0].parent})" if done.sections else ""))
    sw = s["sweep"]
    rate = sw[f"{what}_per_second"]
    print(f"time      {s['seconds_total']:.2f} s total, sweep {sw['seconds']:.2f} s ("
          + (f"{sw[what + '_computed']} {what} computed, {rate:.0f} {what}/s)" if rate else "all chunks from the cache)"))


class _WarningsToStderr:
    """The atlas library's warnings (e.g. a cached chunk recomputed) as ``atlas: ...`` lines on
    stderr while the command runs, whatever the root logger's configuration."""

    def __init__(self, verbose: bool):
        self.logger = logging.getLogger("atlas")
        self.handler = logging.StreamHandler(sys.stderr)
        self.handler.setFormatter(logging.Formatter("atlas: %(message)s"))
        self.handler.setLevel(logging.INFO if verbose else logging.WARNING)
        self.saved = (self.logger.propagate, self.logger.level)
        self.logger.addHandler(self.handler)
        self.logger.propagate = False
        self.logger.setLevel(logging.INFO if verbose else logging.WARNING)

    def close(self) -> None:
        self.logger.removeHandler(self.handler)
        self.logger.propagate, level = self.saved
        self.logger.setLevel(level)


def _quiet_distributed() -> None:
    """dask.distributed logs every scheduler and worker event at INFO: keep its warnings only."""
    import distributed  # noqa: F401  (configures its loggers on import)

    for name in list(logging.root.manager.loggerDict):
        if name == "distributed" or name.startswith("distributed."):
            logging.getLogger(name).setLevel(logging.WARNING)


def _command(args: argparse.Namespace, spec: SweepSpec) -> str:
    out = [f"cuspidal atlas --d2 {spec.d2:g} --d3 {spec.d3.text()} --d4 {spec.d4.text()} --r2 {spec.r2.text()}",
           f"--samples {spec.samples}"]
    if spec.topology:
        out.append("--topology")
    return " ".join(out + _oracle_options(args))


def _chain_command(args: argparse.Namespace, spec: SweepSpec) -> str:
    out = ["cuspidal atlas --chains"] + [f"--axis {a.name}={axis_text(a)}" for a in spec.axes]
    swept = set(spec.names)
    base = ",".join(f"{k}={shown_value(k, spec.base_value(k))}" for k in CHAIN_PARAMETERS if k not in swept)
    out.append(f"--base {base} --samples {spec.samples}")
    if spec.topology:
        out.append("--topology")
    return " ".join(out + _oracle_options(args))


def _oracle_options(args: argparse.Namespace) -> list[str]:
    """The oracle's part of a run's command line (none without --oracle)."""
    if not args.oracle:
        return []
    return [f"--oracle {args.oracle} --seed {args.seed}"] + ([] if args.oracle_time is None
                                                             else [f"--oracle-time {args.oracle_time:g}"])
