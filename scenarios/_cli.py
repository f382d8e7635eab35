"""Command-line plumbing of the scenario scripts (argparse, errors, exit codes).

Every number is parsed by :mod:`cuspidal.arguments`, the one number-parsing
module of every command. Each script also takes rerun's standard options
(``rr.script_add_args``): ``--connect [--url URL]`` streams to a running
viewer, ``--serve`` hosts a web viewer, ``--stdout`` writes the stream to
standard output, ``--save PATH`` writes the recording to PATH; with none of
these (or with ``--headless``) the recording is written to
``<out>/<name>.rrd``, as rerun's examples do with ``--save``: no viewer is
spawned. Files are renamed to their final name only when whole.

One script per row of the catalogue, for any manipulator (:func:`scenario_main`): a design row takes the
lengths ``--d2 --d3 --d4 --r2`` as overrides, a chain row ``--chain FILE`` (a chain document, read by
:func:`read_chain`). A run with overrides (a design length or ``--seed`` other than the default, or
``--chain``) is not the catalogue's scenario: its recording and figure are named after them (:func:`run_name`,
e.g. ``domain2_posture_change-d4_1.8.rrd``), so the default recording is never replaced silently.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Callable, Sequence
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import rerun as rr

from cuspidal.arguments import OneLineParser, fail, finite_float, positive_float, positive_int, seed
from kinematics import CuspidalError, Design
from kinematics.chains import DHChain, MDHChain, POEChain
from kinematics.chains.documents import DOCUMENT_KEYS, read_chain_document

from atlas.outputs import remove_stale_temporaries, remove_temporaries

from .catalogue import DEFAULT_SEED, Scenario, run_name, scenario

__all__ = ["DEFAULT_OUT", "add_budget_arguments", "budget_from_args", "build_parser", "guarded", "read_chain",
           "run_name", "scenario_main"]

#: Default output folder (relative to the working directory: run from the repository root).
DEFAULT_OUT = Path("recordings")


#: The budget options of every scenario: flag, argparse type, default, help.
_BUDGET_OPTIONS = (
    ("--time-limit", positive_float, 1.0, "OMPL time budget per planning attempt, s (default 1)"),
    ("--planner-iterations", positive_int, 20_000, "OMPL iterations per attempt in domains 1 and 5 (default 20000)"),
    ("--oracle-budget", positive_float, 5.0, "time budget of the cuspidality oracle, s (default 5)"),
    ("--waypoints", positive_int, None,
     "waypoints of the CasADi-optimised path (default: enough for the certified step bound)"),
    ("--grid", positive_int, 160, "pixels across the half-section image of IK-solution counts (default 160)"),
    ("--aspect-resolution", positive_int, 256, "grid per angle of the aspect labelling (default 256)"),
    ("--points", positive_int, 400, "workspace points sampled for the aspect evidence (domains 1, 5; default 400)"),
)


def add_budget_arguments(parser: argparse.ArgumentParser) -> None:
    """--out, --seed and the (small) budgets every scenario takes."""
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT,
                        help="output folder for <name>.rrd and figures/ (default: ./recordings)")
    parser.add_argument("--seed", type=seed, default=DEFAULT_SEED, help="seed of every random choice (default 0)")
    b = parser.add_argument_group("budgets (small values make quick test runs)")
    for flag, kind, default, text in _BUDGET_OPTIONS:
        b.add_argument(flag, type=kind, default=default, help=text)
    b.add_argument("--objective", choices=("clearance", "length"), default="clearance",
                   help="CasADi objective: largest min |det(J)| or shortest path (default clearance)")
    parser.add_argument("--no-figure", action="store_true",
                        help="do not write the PNG figure of the scenario (design scenarios; a chain scenario writes none)")


#: The lengths a design row's script takes as overrides.
LENGTHS = ("d2", "d3", "d4", "r2")


def build_parser(name: str) -> argparse.ArgumentParser:
    """The parser of the script of the catalogue's scenario ``name`` (its overrides follow its manipulator)."""
    row = scenario(name)
    parser = OneLineParser(prog=f"python -m scenarios.{name}", description=f"{row.title}.\n\n{row.description}",
                           formatter_class=argparse.RawDescriptionHelpFormatter)
    if row.is_design:
        g = parser.add_argument_group("design overrides (modified DH, any consistent length unit)")
        for length in LENGTHS:
            g.add_argument(f"--{length}", type=finite_float, default=None,
                           help=f"default {getattr(row.manipulator, length):g}")
    else:
        parser.add_argument("--chain", metavar="FILE", help="another chain, as a JSON document (convention mdh, dh "
                            "or poe; see cuspidal classify --chain); default: the scenario's chain")
    add_budget_arguments(parser)
    parser.set_defaults(seed=None)  # None: not given (the run keeps the scenario's name); 0 is used
    rr.script_add_args(parser)
    return parser


def _overrides(args: argparse.Namespace, defaults: dict[str, object]) -> list[tuple[str, object]]:
    """(key, value) of each option of ``defaults`` given with another value than its default, in order; the
    options not given (None) are set to their defaults in ``args``."""
    given = []
    for key, default in defaults.items():
        value = getattr(args, key)
        if value is None:
            setattr(args, key, default)
        elif value != default:
            given.append((key, value))
    return given


#: While a module is being imported, SIGTERM's interrupt waits this long (s) and is tried again.
IMPORT_RETRY = 0.05


def _importing() -> bool:
    """Whether a module is being initialised now: importlib marks its spec while it runs (the same test
    importlib itself makes of a partly initialised module)."""
    return any(getattr(getattr(m, "__spec__", None), "_initializing", False) for m in list(sys.modules.values()))


def _terminate(signum, frame) -> None:
    """SIGTERM (and its retry, SIGALRM): KeyboardInterrupt, but never inside a module's initialisation.

    An exception raised there (OMPL's or CasADi's extension module above all, imported when first needed)
    leaves the module half made: "ImportError: initialization failed" instead of the interrupt, an import lock
    held for ever (the process then hangs and never exits), or an interrupt that escapes at exit. So while an
    import runs, the interrupt is delivered :data:`IMPORT_RETRY` s later, as often as needed.
    """
    if _importing():
        signal.setitimer(signal.ITIMER_REAL, IMPORT_RETRY)
        return
    raise KeyboardInterrupt


def guarded(prog: str, run: Callable[[], int]) -> int:
    """Run ``run()``, turning the toolkit's errors (bad input, I/O) into one error line and status 2.

    Ctrl-C and SIGTERM end the run with status 130 (``run`` removes its temporary files).
    """
    previous = signal.signal(signal.SIGTERM, _terminate)
    previous_alarm = signal.signal(signal.SIGALRM, _terminate)
    try:
        return int(run())
    except BrokenPipeError:
        # the reader went away (e.g. `--stdout | head -c 100`): stop quietly, as the cuspidal commands do
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (AttributeError, OSError, ValueError):  # no real stdout (in-process callers)
            pass
        return 141
    except RecursionError:
        return fail(prog, "the input is nested too deeply")
    except (CuspidalError, ValueError, OSError) as exc:
        return fail(prog, str(exc))
    except RuntimeError as exc:  # the recording library (rerun) reports its failures so
        return fail(prog, f"the recording failed: {exc}")
    except BrokenProcessPool:
        return fail(prog, "a worker process died (killed or out of memory); the files it was writing were not kept")
    except KeyboardInterrupt:
        return fail(prog, "interrupted", 130)
    except Exception as exc:  # noqa: BLE001 - a bug: one line, never a traceback
        return fail(prog, f"internal error ({type(exc).__name__}): {exc}", 1)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGTERM, previous)
        signal.signal(signal.SIGALRM, previous_alarm)


def budget_from_args(args: argparse.Namespace):
    """The :class:`scenarios.core.Budget` of the parsed options."""
    from .core import Budget  # deferred: --help stays fast (core imports OMPL, CasADi, matplotlib)

    return Budget(time_limit=args.time_limit, planner_iterations=args.planner_iterations,
                  oracle_budget=args.oracle_budget, waypoints=args.waypoints, grid=args.grid,
                  aspect_resolution=args.aspect_resolution, points=args.points, objective=args.objective,
                  figure=not args.no_figure)


def result_line(r) -> str:
    """``name: analysis, oracle verdict[, path ...][, min |det J| ...]; ok|CONTRADICTION: ... (s) -> where``: the
    line of a :class:`scenarios.core.ScenarioResult` in the scripts' output."""
    state = "ok" if r.consistent else "CONTRADICTION: " + "; ".join(r.problems)
    extra = "" if r.path_length is None else f", path {r.path_length:.3f} rad"
    if r.min_abs_det is not None:
        extra += f", min |det J| >= {r.min_abs_det:.3g}"
    where = "streamed" if r.recording is None else str(r.recording)
    return f"{r.name}: {r.described}, oracle {r.verdict}{extra}; {state} ({r.seconds:.1f} s) -> {where}"


def read_chain(path: str) -> object:
    """The chain of the chain document at ``path``, in the document's own length unit (InvalidInputError, one
    line, for a bad document): the scenarios' one seam to the library's document reader."""
    document, _, _ = read_chain_document(path)
    if document["convention"] == "poe":
        return POEChain(H=document["H"], P=document["P"])
    columns = {k: [joint[k] for joint in document["joints"]] for k in DOCUMENT_KEYS[document["convention"]]}
    return (MDHChain if document["convention"] == "mdh" else DHChain)(**columns, point=document["point"])


def _manipulator(row: Scenario, args: argparse.Namespace) -> tuple[object, str]:
    """(the manipulator, its source) of a run of ``row``'s script: the row's, or the overrides'."""
    if row.is_design:
        return Design(**{k: getattr(args, k) for k in LENGTHS}), row.source
    if args.chain is None:
        return row.manipulator, row.source
    return read_chain(args.chain), f"the document {args.chain}"


def scenario_main(name: str, argv: Sequence[str] | None = None) -> int:
    """main() of the script of the catalogue's scenario ``name``: 0 if the outcome agrees with the expected
    verdict (a design's analytic classification, a chain's numeric one), 1 if not, 2 on bad input (a bad length,
    a malformed --chain document), 130 when interrupted."""
    row = scenario(name)
    prog = f"python -m scenarios.{name}"
    args = build_parser(name).parse_args(None if argv is None else list(argv))
    given = {k: getattr(row.manipulator, k) for k in LENGTHS} if row.is_design else {"chain": None}
    run_as = run_name(name, _overrides(args, given | {"seed": DEFAULT_SEED}))

    def run() -> int:
        from .runner import run_scenario  # deferred: --help stays fast (the runner imports rerun, OMPL, matplotlib)

        manipulator, source = _manipulator(row, args)
        return _run_recorded(prog, run_as, args, lambda sink, token: run_scenario(
            run_as, manipulator, args.out, args.seed, budget_from_args(args), row.title, domain=row.domain,
            source=source, sink=sink, token=token))

    return guarded(prog, run)


def _run_recorded(prog: str, name: str, args: argparse.Namespace, run_with) -> int:
    """Write (or stream) one recording through ``run_with(sink, token)``, print its result line; the exit status."""
    from .recording import Sink  # deferred: --help stays fast (the recorder imports matplotlib)
    from .runner import new_token  # deferred: --help stays fast (the runner imports OMPL, CasADi, matplotlib)

    token = new_token()
    path = Path(args.save) if args.save else args.out / f"{name}.rrd"
    sink = Sink(path, script_args=args, token=token)
    for folder in {path.parent, args.out}:
        remove_stale_temporaries(folder)
    try:
        result = run_with(sink, token)
    except BaseException:
        for folder in {path.parent, args.out}:
            remove_temporaries(folder, token)
        raise
    for note in result.notes:
        sys.stderr.write(f"{prog}: note: {note}\n")
    print(result_line(result), file=sys.stderr if args.stdout else sys.stdout)  # --stdout: the stream
    rr.script_teardown(args)
    return 0 if result.consistent else 1
