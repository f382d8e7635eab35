"""``cuspidal oracle``: the empirical cuspidality oracle (a certified witness, or evidence)."""

from __future__ import annotations

import argparse

from kinematics import Design
from planning.oracle import OracleBudget, OracleResult, cuspidality_oracle

from ._io import add_design_arguments, csv_source, design_from_args, dump_json, run_csv_batch

HELP = "decide empirically whether a design is cuspidal (certified posture-change witness or evidence)"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("oracle", help=HELP, description=HELP)
    add_design_arguments(p)
    p.add_argument("--seed", type=int, default=0, help="seed of the planner and of the evidence sample (default 0)")
    p.add_argument("--time-limit", type=float, default=10.0, metavar="S",
                   help="wall-clock limit per design in seconds (default 10)")
    p.add_argument("--json", action="store_true", help="one JSON object per design (JSON Lines with --csv)")
    p.set_defaults(run=run)


def summary(r: OracleResult) -> str:
    d = r.design
    lines = [f"design   d2={d.d2:g} d3={d.d3:g} d4={d.d4:g} r2={d.r2:g}", f"verdict  {r.verdict}"]
    ev = r.evidence
    lines.append(f"cusps    {ev['cusps']}   aspects {ev['aspects']['count']} (signs {ev['aspects']['signs']})")
    w = r.witness
    if w is not None:

        def fmt(v):
            return "[" + ", ".join(f"{x:.6g}" for x in v) + "]"

        lines += [
            f"witness  point {fmt(w.point)}",
            f"         start {fmt(w.start)}",
            f"         goal  {fmt(w.goal)}",
            f"         {len(w.path)} waypoints, det sign {w.det_sign:+d}, min |det J| {w.min_abs_det:.3g}, "
            f"certified {w.certified} ({ev['certificate']['reason']})",
            f"         found at the {w.source}",
        ]
    else:
        s = ev.get("sample", {})
        if s:
            lines.append(f"sample   {s['points_examined']} points, {s['solutions_examined']} IK solutions, "
                         f"{s['points_with_two_solutions_in_one_aspect']} with two solutions in one aspect, "
                         f"{s['planner_attempts']} planner attempts, {s['planner_successes']} successes")
        lines.append(f"reason   {ev.get('reason', '')}")
    return "\n".join(lines)


def _budget(args: argparse.Namespace) -> OracleBudget:
    return OracleBudget(time_limit=args.time_limit)


def run(args: argparse.Namespace) -> int:
    if args.seed < 0:
        raise ValueError(f"--seed must be >= 0, got {args.seed}")
    budget = _budget(args)
    path = csv_source(args)
    if path is not None:
        def record(design: Design) -> dict:
            return cuspidality_oracle(design, seed=args.seed, budget=budget).as_dict()

        return run_csv_batch(path, record)
    r = cuspidality_oracle(design_from_args(args), seed=args.seed, budget=budget)
    if args.json:
        dump_json(r.as_dict())
    else:
        print(summary(r))
    return 0
