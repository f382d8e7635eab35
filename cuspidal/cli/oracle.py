"""``cuspidal oracle``: the empirical cuspidality oracle (a certified witness, or evidence)."""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from typing import TYPE_CHECKING

from kinematics import CuspidalError, Design
from kinematics.chains import DHChain, MDHChain, POEChain
from kinematics.errors import InvalidDesignError

from ..arguments import positive_float, positive_int, seed
from .batch import Block, error_record, one_line, require_json, run_batch
from .chains import CHAIN_COLUMNS, column_chain, read_chain_document
from .csv_rows import CSV_COLUMNS, Row
from .designs import add_design_arguments, csv_source, design_from_args
from .limits import add_limits_argument, limits_from_args, limits_text
from .output import det_text, write_json
from .urdf import add_urdf_arguments, urdf_document, urdf_fields, urdf_head

if TYPE_CHECKING:  # planning is imported when the command runs, not when any command starts
    from planning.oracle import OracleResult

#: Worker processes of ``oracle --csv`` without --workers. One: each spawned worker imports planning (OMPL,
#: CasADi; a pool of 2 gives its first result after 1.9 s idle, 2.8-3.5 s on the shared machine) while a row
#: takes 30-250 ms, and on the shared 2-core machine a pool of 2 was slower at every size measured
#: (wall, 1 vs 2 workers: 20 rows 3.6 vs 5.8 s, 80 rows 9.5-11.5 vs 11.8 s, 300 rows 15.0 vs 25.5 s). --workers N for a long
#: batch on idle cores.
DEFAULT_WORKERS = 1

HELP = "decide empirically whether a design is cuspidal (certified posture-change witness or evidence)"


EPILOG = """\
examples:
  cuspidal oracle --d3 2 --d4 1.5 --r2 1                      # a design (d2 = 1)
  cuspidal oracle --csv examples/designs.csv --json           # a CSV of designs (header d2,d3,d4,r2)
  cuspidal oracle --chain examples/chain.json                 # any 3R chain: a chain document
  cuspidal oracle --chains-csv examples/chains.csv --json     # a CSV of chains"""


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("oracle", help=HELP, description=HELP, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_design_arguments(p)
    add_limits_argument(p)
    p.add_argument("--seed", type=seed, default=0, help="seed of the planner and of the evidence sample (default 0)")
    p.add_argument("--time-limit", type=positive_float, default=10.0, metavar="S",
                   help="wall-clock limit per design in seconds (default 10)")
    p.add_argument("--optimize", action="store_true",
                   help="optimise the witness path with CasADi (default: the certified planner path)")
    p.add_argument("--workers", type=positive_int, default=DEFAULT_WORKERS, metavar="N",
                   help="with --csv: worker processes, one design each at a time (default "
                        f"{DEFAULT_WORKERS}: starting a pool costs ~2-3 s, a row 30-250 ms)")
    p.add_argument("--json", action="store_true", help="one JSON object per design (JSON Lines with --csv / --chains-csv, which require it)")
    add_chain_argument(p).add_argument(
        "--chains-csv", metavar="FILE", help="batch: CSV with header " + ",".join(CHAIN_COLUMNS)
        + " (modified DH, radians; '-' for stdin), one JSON line per chain")
    p.set_defaults(run=run)


def add_chain_argument(parser: argparse.ArgumentParser) -> argparse._ArgumentGroup:
    """--chain FILE: any 3R chain as a JSON document (:mod:`cuspidal.cli.chains`) instead of a design."""
    g = parser.add_argument_group("any 3R chain (instead of a design)")
    g.add_argument("--chain", metavar="FILE",
                   help="a chain as a JSON document: convention mdh, dh or poe (see cuspidal classify --chain)")
    add_urdf_arguments(g)
    return g


def in_unit(chain: MDHChain | DHChain | POEChain, unit: float) -> MDHChain | DHChain | POEChain:
    """``chain`` (lengths in ``unit``) with its lengths in the document's unit: times ``unit``, a power of two,
    so exactly the document's numbers (:func:`cuspidal.cli.chains.unit_scale`)."""
    if unit == 1.0:
        return chain
    if isinstance(chain, POEChain):
        return POEChain(H=chain.H, P=chain.P * unit)
    if isinstance(chain, MDHChain):
        return MDHChain(alpha=chain.alpha, d=chain.d * unit, r=chain.r * unit, theta_offset=chain.theta_offset,
                        point=chain.point * unit)
    return DHChain(a=chain.a * unit, alpha=chain.alpha, d=chain.d * unit, theta_offset=chain.theta_offset,
                   point=chain.point * unit)


def chain_from_args(args: argparse.Namespace, *, also: tuple[str, ...] = ("csv",)) -> tuple[dict, object] | None:
    """(the document as given, the chain in its unit) of ``--chain FILE``, or None without --chain.

    InvalidDesignError if design flags (or ``--<also>``) are given with it; InvalidInputError for a malformed
    document (one line: exit status 2).
    """
    urdf = getattr(args, "urdf", None)
    if args.chain is None and urdf is None:
        urdf_document(args)  # --joints / --point-link without --urdf: one line
        return None
    given = [f"--{k}" for k in ("d2", "d3", "d4", "r2", *also) if getattr(args, k, None) is not None]
    if args.chain is not None and urdf is not None:
        given.append("--urdf")
    if given:
        raise InvalidDesignError(("--chain" if args.chain is not None else "--urdf") + " does not go with "
                                 + ", ".join(given))
    document, chain, unit = read_chain_document(args.chain) if urdf is None else urdf_document(args)
    return document, in_unit(chain, unit)


def oracle_limits(args: argparse.Namespace, document: dict | None = None) -> tuple[dict | None, list | None]:
    """(the chain document without its ``"limits"``, the limits of --limits or the document, None without)."""
    limits = limits_from_args(args, document)
    return (None if document is None else {k: v for k, v in document.items() if k != "limits"}), limits


def summary(r: OracleResult, head: str | None = None, limits: list | None = None) -> str:
    """The text of one result; ``head`` replaces the design line (a chain's); with ``limits`` the verdict is
    within them."""
    d = r.design
    lines = [head or f"design   d2={d.d2:g} d3={d.d3:g} d4={d.d4:g} r2={d.r2:g}", f"verdict  {r.verdict}"]
    if limits is not None:
        lines += [limits_text(limits) + "  (the verdict is within these limits)"]
    ev = r.evidence
    lines.append(f"cusps    {ev['cusps']}   aspects {ev['aspects']['count']} (signs {ev['aspects']['signs']})")
    if ev.get("structure"):
        lines.append("axes     " + "; ".join(ev["structure"]))
    w = r.witness
    if w is not None:

        def fmt(v):
            return "[" + ", ".join(f"{x:.6g}" for x in v) + "]"

        lines += [
            f"witness  point {fmt(w.point)}",
            f"         start {fmt(w.start)}",
            f"         goal  {fmt(w.goal)}",
            f"         {len(w.path)} waypoints, det sign {w.det_sign:+d}, min |det J| {det_text(w.min_abs_det)}, "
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


def _row_result(kind: str, values: tuple[float, ...], seed_: int, budget, limits: list | None = None) -> dict:
    """The oracle's JSON object of one CSV row: a design (``kind`` 'design', CSV_COLUMNS) or a chain ('chain',
    CHAIN_COLUMNS, with the row's columns as its ``chain``)."""
    from planning import cuspidality_oracle  # planning (OMPL, CasADi) is imported when a row runs

    if kind == "design":
        design = Design(**dict(zip(CSV_COLUMNS, values)))
        return {**cuspidality_oracle(design, seed=seed_, budget=budget, limits=limits).as_dict(), "limits": limits}
    result = cuspidality_oracle(column_chain(values), seed=seed_, budget=budget, limits=limits)
    return {**result.as_dict(), "chain": dict(zip(CHAIN_COLUMNS, values)), "limits": limits}


def oracle_row(task: tuple[str, Row, int, tuple[float, bool], list | None]) -> Block:
    """The oracle's record of one CSV row (run in a worker process), or the row's error record.

    ``task`` = (kind, row, seed, (time limit, optimize), limits), kind 'design' (``--csv``) or 'chain' (``--chains-csv``),
    limits None or ``[[lo, hi] or None] x 3`` (rad, every row's).
    Every error of the row's design or chain is caught here, so that a bad row costs only its own result.
    """
    from planning.oracle import OracleBudget  # planning (OMPL, CasADi) is imported when a row runs

    kind, row, seed_, (time_limit, optimize), limits = task
    if row.lengths is None:
        return [(row.number, error_record(row))]
    try:
        budget = OracleBudget(time_limit=time_limit, optimize=optimize)
        return [(row.number, _row_result(kind, row.lengths, seed_, budget, limits))]
    except (CuspidalError, ValueError, ArithmeticError) as exc:
        return [(row.number, {"error": one_line(exc)})]


def _run_csv(args: argparse.Namespace, kind: str, path: str, budget) -> int:
    """``--csv`` (kind 'design') or ``--chains-csv`` (kind 'chain'): rows in input order over the workers."""
    from planning.parallel import parallel_map  # planning (OMPL, CasADi) is imported when the command runs

    def process(rows: Iterator[Row]) -> Iterator[Block]:
        tasks = ((kind, row, args.seed, (budget.time_limit, budget.optimize), limits_from_args(args)) for row in rows)
        return parallel_map(oracle_row, tasks, workers=args.workers)

    return run_batch(path, process, CSV_COLUMNS if kind == "design" else CHAIN_COLUMNS)


def run(args: argparse.Namespace) -> int:
    from planning.oracle import OracleBudget, cuspidality_oracle  # OMPL, CasADi: imported when the command runs

    budget = OracleBudget(time_limit=args.time_limit, optimize=args.optimize)
    if getattr(args, "chains_csv", None) is not None:
        given = [f"--{k}" for k in ("d2", "d3", "d4", "r2", "csv", "chain", "urdf") if getattr(args, k, None) is not None]
        if given:
            raise InvalidDesignError("--chains-csv does not go with " + ", ".join(given))
        require_json("--chains-csv", args.json)
        return _run_csv(args, "chain", args.chains_csv, budget)
    chain = chain_from_args(args)
    if chain is not None:
        return _run_chain(args, *chain, budget)
    path = csv_source(args)
    if path is not None:
        require_json("--csv", args.json)
        return _run_csv(args, "design", path, budget)
    limits = limits_from_args(args)
    r = cuspidality_oracle(design_from_args(args), seed=args.seed, budget=budget, limits=limits)
    if args.json:
        write_json({**r.as_dict(), "limits": limits})
    else:
        print(summary(r, limits=limits))
    return 0


def chain_head(document: dict) -> str:
    """The first line of a chain's text summary: its convention and numbers as given."""
    if document["convention"] == "poe":
        numbers = f"H={document['H']} P={document['P']}"
    else:
        numbers = ("joints=[" + "; ".join(" ".join(f"{k}={v:g}" for k, v in j.items()) for j in document["joints"])
                   + f"] point={document['point']}")
    return f"chain    {document['convention']} {numbers}"


def _run_chain(args: argparse.Namespace, document: dict, chain, budget) -> int:
    from planning import cuspidality_oracle  # planning (OMPL, CasADi) is imported when the command runs

    document, limits = oracle_limits(args, document)
    r = cuspidality_oracle(chain, seed=args.seed, budget=budget, limits=limits)
    if args.json:
        write_json({**r.as_dict(), "chain": document, **urdf_fields(args), "limits": limits})
    else:
        head = urdf_head(args)
        print(summary(r, chain_head(document) if head is None else head + "\n" + chain_head(document), limits))
    return 0
