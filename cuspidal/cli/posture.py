"""``cuspidal posture-change``: plan, optimise and certify one nonsingular posture change."""

from __future__ import annotations

import argparse
import importlib
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ..arguments import finite_float, positive_float, seed
from .limits import limits_text
from .output import det_text, write_json
from .subject import add_manipulator_arguments, read_manipulator

if TYPE_CHECKING:
    from planning.posture import PostureChange

HELP = "plan (OMPL), optimise (CasADi) and certify a nonsingular posture change"


class PlanningNames(Sequence):
    """The names ``planning.<module>.<name>`` (e.g. the planners), imported when first read.

    argparse reads ``choices`` only to check a value given on the command line or to print
    help, so the other commands (``classify``) start without importing planning (OMPL,
    CasADi, scipy.ndimage: about 0.15 s).
    """

    def __init__(self, module: str, name: str):
        self.module, self.name = module, name

    def _names(self) -> tuple[str, ...]:
        return tuple(getattr(importlib.import_module(f"planning.{self.module}"), self.name))

    def __getitem__(self, i):
        return self._names()[i]

    def __len__(self) -> int:
        return len(self._names())


EPILOG = """\
examples:
  cuspidal posture-change --d3 2 --d4 1.5 --r2 1 --point 2.51853 0 1.70936     # a design (d2 = 1)
  cuspidal posture-change --chain examples/chain.json --point 2.6 0 -0.25      # any 3R chain: a chain document"""


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("posture-change", help=HELP, description=HELP, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_manipulator_arguments(p, batch=False, chain_help="a chain as a JSON document: convention mdh, dh or poe (see "
                              "cuspidal classify --chain)")
    p.add_argument("--point", type=finite_float, nargs=3, metavar=("X", "Y", "Z"),
                   help="operation point (default: one the oracle picks near a cusp)")
    # a metavar, so that argparse does not read the choices (and import planning) to build the parser
    p.add_argument("--objective", choices=PlanningNames("optimize", "OBJECTIVES"), default="length", metavar="NAME",
                   help="optimisation objective (%(choices)s): shortest smooth path or largest clearance "
                        "(default length)")
    p.add_argument("--planner", choices=PlanningNames("search", "PLANNERS"), default="RRTConnect", metavar="NAME",
                   help="OMPL planner, one of %(choices)s (default RRTConnect)")
    p.add_argument("--seed", type=seed, default=0, help="planner seed (default 0)")
    p.add_argument("--time-limit", type=positive_float, default=5.0, metavar="S",
                   help="time limit per search (default 5 s)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def summary(r: PostureChange, head: str | None = None) -> str:
    """The text of one result; ``head`` (a chain's first line) is printed first."""
    d = r.as_dict()

    def fmt(v):
        return "-" if v is None else "[" + ", ".join(f"{x:.6g}" for x in v) + "]"

    lines = ([head] if head else []) + [f"posture change  {'found' if r.success else 'NOT found'}: {r.reason}",
             f"point  {fmt(d['point'])}", f"start  {fmt(d['start'])}", f"goal   {fmt(d['goal'])}"]
    st = d["statistics"]
    if r.path is not None:
        lines.append(f"path   {st['waypoints']} waypoints, length {st['length']:.4g} rad, max step "
                     f"{st['max_step']:.3g} rad, det sign {d['det_sign']:+d}, min |det J| {det_text(d['min_abs_det'])}")
    if "optimization" in st:
        o = st["optimization"]
        lines.append(f"ipopt  {o['status']}, {o['iterations']} iterations, {1e3 * o['solve_time']:.1f} ms, "
                     f"length {o['initial_length']:.4g} -> {o['length']:.4g} rad ({r.objective})")
    if r.path is not None:
        lines.append("waypoints (theta1, theta2, theta3) rad:")
        lines += ["  " + " ".join(f"{x: .6f}" for x in row) for row in r.path]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from planning.posture import posture_change  # planning (OMPL, CasADi) is imported when the command runs

    subject = read_manipulator(args)
    r = posture_change(subject.system, args.point, objective=args.objective, seed=args.seed, planner=args.planner,
                       time_limit=args.time_limit, limits=subject.limits)
    if args.json:
        write_json({**r.as_dict(), **subject.echo, "limits": subject.limits})
    else:
        tail = "" if subject.limits is None else "\n" + limits_text(subject.limits) + "  (the path stays within them)"
        print(summary(r, "\n".join(subject.lines) or None) + tail)
    return 0 if r.success else 1  # the reason is in the output above (text or JSON), once
