"""``cuspidal posture-change``: plan, optimise and certify one nonsingular posture change."""

from __future__ import annotations

import argparse
import importlib
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ..arguments import finite_float, positive_float, seed
from .designs import add_design_arguments, design_from_args
from .limits import add_limits_argument, limits_text
from .oracle import add_chain_argument, chain_from_args, chain_head, oracle_limits
from .urdf import urdf_fields, urdf_head
from .output import det_text, write_json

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
    add_design_arguments(p, csv_batch=False)
    add_limits_argument(p)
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
    add_chain_argument(p)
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

    chain = chain_from_args(args, also=())
    system = chain[1] if chain is not None else design_from_args(args)
    document, limits = oracle_limits(args, None if chain is None else chain[0])
    r = posture_change(system, args.point, objective=args.objective, seed=args.seed, planner=args.planner,
                       time_limit=args.time_limit, limits=limits)
    record, head = r.as_dict(), None
    if chain is not None:  # the chain as its document gave it
        record, head = {**record, "chain": document, **urdf_fields(args)}, chain_head(document)
        head = head if urdf_head(args) is None else urdf_head(args) + "\n" + head
    if args.json:
        write_json({**record, "limits": limits})
    else:
        tail = "" if limits is None else "\n" + limits_text(limits) + "  (the path stays within them)"
        print(summary(r, head) + tail)
    return 0 if r.success else 1  # the reason is in the output above (text or JSON), once
