"""Command-line plumbing shared by the scenario scripts (argparse, errors, exit codes)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from cuspidal.cli._io import OneLineParser
from kinematics import CuspidalError, Design

__all__ = ["DEFAULT_OUT", "OneLineParser", "add_budget_arguments", "budget_from_args", "build_parser",
           "design_from_args", "fail", "guarded", "scenario_main"]

#: Default output folder (relative to the working directory: run from the repository root).
DEFAULT_OUT = Path("recordings")


def _int_at_least(minimum: int, what: str) -> Callable[[str], int]:
    """An argparse type: an integer >= ``minimum`` (``what`` names it in the error message)."""

    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if n < minimum:
            raise argparse.ArgumentTypeError(f"expected {what}, got {n}")
        return n

    return parse


_positive_int = _int_at_least(1, "a positive integer")
_seed = _int_at_least(0, "a non-negative integer seed")


def _positive_float(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}") from None
    if not x > 0 or x == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a positive finite number, got {text}")
    return x


def add_budget_arguments(parser: argparse.ArgumentParser) -> None:
    """--out, --seed and the (small) budgets every scenario takes."""
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT,
                        help="output folder for <name>.rrd and figures/ (default: ./recordings)")
    parser.add_argument("--seed", type=_seed, default=0, help="seed of every random choice (default 0)")
    b = parser.add_argument_group("budgets (small values make quick test runs)")
    b.add_argument("--time-limit", type=_positive_float, default=1.0,
                   help="OMPL time budget per planning attempt, s (default 1)")
    b.add_argument("--planner-iterations", type=_positive_int, default=20_000,
                   help="OMPL iterations per attempt in domains 1 and 5 (default 20000)")
    b.add_argument("--oracle-budget", type=_positive_float, default=5.0,
                   help="time budget of the cuspidality oracle, s (default 5)")
    b.add_argument("--waypoints", type=_positive_int, default=None,
                   help="waypoints of the CasADi-optimised path (default: enough for the certified step bound)")
    b.add_argument("--objective", choices=("clearance", "length"), default="clearance",
                   help="CasADi objective: largest min |det(J)| or shortest path (default clearance)")
    b.add_argument("--grid", type=_positive_int, default=160,
                   help="pixels across the half-section image of IK-solution counts (default 160)")
    b.add_argument("--aspect-resolution", type=_positive_int, default=256,
                   help="grid per angle of the aspect labelling (default 256)")
    b.add_argument("--points", type=_positive_int, default=400,
                   help="workspace points sampled for the aspect evidence (domains 1, 5; default 400)")
    parser.add_argument("--no-figure", action="store_true", help="do not write the PNG figure of the scenario")


def build_parser(prog: str, description: str, default: Design) -> argparse.ArgumentParser:
    """The parser of a scenario script whose default design is ``default``."""
    parser = OneLineParser(prog=prog, description=description, formatter_class=argparse.RawDescriptionHelpFormatter)
    g = parser.add_argument_group("design overrides (modified DH, any consistent length unit)")
    for name in ("d2", "d3", "d4", "r2"):
        g.add_argument(f"--{name}", type=float, default=getattr(default, name),
                       help=f"default {getattr(default, name):g}")
    add_budget_arguments(parser)
    return parser


def design_from_args(args: argparse.Namespace) -> Design:
    """The Design of the parsed arguments (raises InvalidDesignError on bad lengths)."""
    return Design(d3=args.d3, d4=args.d4, r2=args.r2, d2=args.d2)


def fail(prog: str, message: str, status: int = 2) -> int:
    """One clear line on stderr; return the exit status."""
    sys.stderr.write(f"{prog}: error: {message}\n")
    return status


def guarded(prog: str, run: Callable[[], int]) -> int:
    """Run ``run()``, turning the toolkit's errors (bad input, I/O) into one error line and status 2."""
    try:
        return int(run())
    except (CuspidalError, ValueError, OSError) as exc:
        return fail(prog, str(exc))
    except KeyboardInterrupt:
        return fail(prog, "interrupted", 130)


def budget_from_args(args: argparse.Namespace):
    """The :class:`scenarios.core.Budget` of the parsed options (core is imported here, so --help stays fast)."""
    from .core import Budget

    return Budget(time_limit=args.time_limit, planner_iterations=args.planner_iterations,
                  oracle_budget=args.oracle_budget, waypoints=args.waypoints, grid=args.grid,
                  aspect_resolution=args.aspect_resolution, points=args.points, objective=args.objective,
                  figure=not args.no_figure)


def result_line(result) -> str:
    """One line per scenario for the scripts' output."""
    r = result
    state = "ok" if r.consistent else "CONTRADICTION: " + "; ".join(r.problems)
    extra = "" if r.path_length is None else f", path {r.path_length:.3f} rad"
    if r.min_abs_det is not None:
        extra += f", min |det J| >= {r.min_abs_det:.3g}"
    return (f"{r.name}: analytic domain {r.classification.analytic_domain}, oracle {r.verdict}{extra}; "
            f"{state} ({r.seconds:.1f} s) -> {r.recording}")


def scenario_main(name: str, domain: int, design: Design, title: str, doc: str | None,
                  argv: Sequence[str] | None) -> int:
    """main() of a scenario script: 0 if the outcome agrees with the analytic classification, 1 if not,
    2 on bad input."""
    prog = f"python -m scenarios.{name}"
    parser = build_parser(prog, doc or title, design)
    args = parser.parse_args(None if argv is None else list(argv))

    def run() -> int:
        from .core import run_scenario

        result = run_scenario(name, domain, design_from_args(args), args.out, args.seed, budget_from_args(args),
                              title)
        for note in result.notes:
            sys.stderr.write(f"{prog}: note: {note}\n")
        print(result_line(result))
        return 0 if result.consistent else 1

    return guarded(prog, run)
