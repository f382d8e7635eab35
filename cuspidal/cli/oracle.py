"""``cuspidal oracle``: the empirical cuspidality oracle (a certified witness, or evidence)."""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

from kinematics import CuspidalError
from kinematics.chains.documents import in_unit

from ..arguments import positive_float, positive_int, seed
from .batch import Block, error_record, one_line, require_json, run_batch
from .csv_rows import Row
from .limits import limits_text
from .output import det_text, write_json
from .subject import Batch, RowKind, add_manipulator_arguments, read_manipulator

__all__ = ["add_parser", "OracleRun", "summary", "oracle_row", "run", "in_unit"]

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
    add_manipulator_arguments(p, chain_help="a chain as a JSON document: convention mdh, dh or poe (see cuspidal "
                              "classify --chain)", chains_csv_help=", one JSON line per chain")
    p.add_argument("--seed", type=seed, default=0, help="seed of the planner and of the evidence sample (default 0)")
    p.add_argument("--time-limit", type=positive_float, default=10.0, metavar="S",
                   help="wall-clock limit per design in seconds (default 10)")
    p.add_argument("--optimize", action="store_true",
                   help="optimise the witness path with CasADi (default: the certified planner path)")
    p.add_argument("--workers", type=positive_int, default=DEFAULT_WORKERS, metavar="N",
                   help="with --csv: worker processes, one design each at a time (default "
                        f"{DEFAULT_WORKERS}: starting a pool costs ~2-3 s, a row 30-250 ms)")
    p.add_argument("--json", action="store_true", help="one JSON object per design (JSON Lines with --csv / --chains-csv, which require it)")
    p.set_defaults(run=run)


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


@dataclass(frozen=True)
class OracleRun:
    """The oracle's settings of one command line, the same for the one manipulator and for every row of a batch
    (picklable: a worker process gets it with each row). ``limits``: ``[[lo, hi] or None] x 3`` rad, or None."""

    seed: int
    time_limit: float
    limits: list | None = None
    optimize: bool = False

    @classmethod
    def of(cls, args: argparse.Namespace, limits: list | None) -> "OracleRun":
        return cls(seed=args.seed, time_limit=args.time_limit, limits=limits, optimize=args.optimize)

    def answer(self, system: object, echo: dict) -> tuple[OracleResult, dict]:
        """(the oracle's result for ``system``, its JSON record with ``echo`` and the limits)."""
        from planning.oracle import OracleBudget, cuspidality_oracle  # OMPL, CasADi: imported when the oracle runs

        r = cuspidality_oracle(system, seed=self.seed, budget=OracleBudget(time_limit=self.time_limit, optimize=self.optimize),
                               limits=self.limits)
        return r, {**r.as_dict(), **echo, "limits": self.limits}


def oracle_row(task: tuple[RowKind, Row, OracleRun]) -> Block:
    """The oracle's record of one CSV row (run in a worker process), or the row's error record.

    ``task`` = (kind, row, settings), kind :data:`cuspidal.cli.subject.DESIGN_ROWS` (``--csv``) or
    :data:`~cuspidal.cli.subject.CHAIN_ROWS` (``--chains-csv``: the record has the row's columns as its
    ``chain``). Every error of the row's design or chain is caught here, so that a bad row costs only its own
    result.
    """
    kind, row, settings = task
    if row.lengths is None:
        return [(row.number, error_record(row))]
    try:
        return [(row.number, settings.answer(kind.system(row.lengths), kind.echo(row.lengths))[1])]
    except (CuspidalError, ValueError, ArithmeticError) as exc:
        return [(row.number, {"error": one_line(exc)})]


def _run_batch(args: argparse.Namespace, batch: Batch) -> int:
    """``--csv`` or ``--chains-csv``: rows in input order over the workers."""
    from planning.parallel import parallel_map  # planning (OMPL, CasADi) is imported when the command runs

    settings = OracleRun.of(args, batch.limits)

    def process(rows: Iterator[Row]) -> Iterator[Block]:
        return parallel_map(oracle_row, ((batch.kind, row, settings) for row in rows), workers=args.workers)

    return run_batch(batch.path, process, batch.kind.columns)


def run(args: argparse.Namespace) -> int:
    source = read_manipulator(args)
    if isinstance(source, Batch):
        require_json(source.kind.flag, args.json)
        return _run_batch(args, source)
    r, record = OracleRun.of(args, source.limits).answer(source.system, source.echo)
    if args.json:
        write_json(record)
    else:
        print(summary(r, source.title, source.limits))
    return 0
