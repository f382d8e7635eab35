"""``python -m scenarios``: run every scenario, write the paper figures, print the summary table.

Writes ``<out>/<scenario>.rrd`` for the five design scenarios and the two chain scenarios (a
non-orthogonal cuspidal chain, a Puma-like chain), ``<out>/figures/<scenario>.png`` (design scenarios),
the paper figures ``<out>/figures/fig*.png``, the nine workspace topologies WT1..WT9
(``<out>/workspace_topologies.rrd``, ``<out>/figures/workspace_topologies.png``) and, in a run without
``--only``, the joint-limits scenario (``<out>/limits_posture_change.rrd`` and its figure,
:mod:`scenarios.limits_posture_change`) and the tracking scenario, then
prints one row per scenario (design, analytic domain, numeric cusps, oracle verdict,
certification, path length, certified min |det(J)|, recording file), one table of the chain scenarios,
and one of the joint-limits scenario (narrow limits, wide limits, the IRB 2400 within its URDF limits).

Exit status: 0 if every scenario agrees with the analytic classification
(a certified nonsingular posture change in domains 2-4; no witness, no
aspect holding two IK solutions of a sampled point and no successful planner
attempt in domains 1 and 5; numeric domain = analytic domain; for a chain, the
same against its numeric verdict, a cusp or none; within joint limits, the
verdicts the joint-limits scenario states), 1 if one does not, 2 on bad input, 130 when interrupted (Ctrl-C or SIGTERM: every worker
stops at once, and only whole files are left in the output folder).
"""

from __future__ import annotations

import argparse
import sys
import time

from cuspidal.arguments import OneLineParser, positive_int

from ._cli import add_budget_arguments, budget_from_args, guarded
from .catalogue import NAMES

PROG = "python -m scenarios"


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_budget_arguments(parser)
    parser.add_argument("--only", action="append", choices=NAMES, metavar="NAME",
                        help="run only this scenario (repeatable); choices: " + ", ".join(NAMES))
    parser.add_argument("--no-paper-figures", action="store_true", help="skip the figures fig2a ... fig7")
    parser.add_argument("--no-topologies", action="store_true",
                        help="skip workspace_topologies.rrd and figures/workspace_topologies.png")
    parser.add_argument("--jobs", type=positive_int, default=2,
                        help="worker processes (default 2; 1: run in this process)")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(None if argv is None else list(argv))

    def run() -> int:
        from .report import summary_table  # deferred: --help stays fast (the report imports matplotlib)
        from .runner import run_suite  # deferred: --help stays fast (the runner imports OMPL, CasADi, matplotlib)

        t0 = time.perf_counter()
        names = [name for name in NAMES if not args.only or name in args.only]
        results, figs, topo = run_suite(names, args.out, args.seed, budget_from_args(args), jobs=args.jobs,
                                        paper_figures=not args.no_paper_figures, topologies=not args.no_topologies,
                                        limits=args.only is None, figure_pixels=max(args.grid, 240))
        if results:
            print(summary_table(results))
        for r in results:
            for note in r.notes:
                print(f"note: {r.name}: {note}")
            for p in r.problems:
                print(f"CONTRADICTION: {r.name}: {p}")
        n_figs = len(figs) + len(topo[1:]) + len({r.figure for r in results if r.figure is not None})
        if topo:
            print(f"the nine workspace topologies: {topo[0]} and {topo[1]}")
        from .track_posture_change import run_scenario as run_tracking  # issue 18's scenario, self-contained

        tracked = args.only is not None or run_tracking(args.out, seed=args.seed) == 0
        n_recordings = len({r.recording for r in results}) + len(topo[:1]) + (args.only is None)
        print(f"{n_recordings} recordings and {n_figs} figures in {args.out} ({time.perf_counter() - t0:.1f} s); "
              f"open one with: rerun {results[0].recording}")
        return 0 if all(r.consistent for r in results) and tracked else 1

    return guarded(PROG, run)


if __name__ == "__main__":
    sys.exit(main())
