"""``cuspidal track``: follow a task-space path from every IK solution at its start (certified, or the graph baseline).

Exit status: 0 when at least one start follows the whole path (with ``--optimize-placement``: when the
placement was optimised and re-certified), 1 when none does (the explicit verdict is printed: each start's
s* where it meets the singular set, e.g. a path that leaves the workspace), 2 for bad input (an unreachable
start or end point, a zero-length path, a bad file: one line on stderr).
"""

from __future__ import annotations

import argparse
import csv
import io
import sys
from typing import TYPE_CHECKING

from kinematics.errors import InvalidInputError

from ..arguments import finite_float, integer_at_least, positive_int, seed
from .limits import limits_text
from .output import write_json
from .subject import add_manipulator_arguments, read_manipulator

if TYPE_CHECKING:  # planning is imported when the command runs, not when any command starts
    from planning.tracking import TrackResult

HELP = "follow a task-space path from every IK solution at its start: where each branch ends or fails"

#: The largest --path file read (bytes): far above any useful sampled path.
MAX_PATH_BYTES = 16 * 2**20
#: The header columns of --path (any order and case; other columns are ignored).
PATH_COLUMNS = ("x", "y", "z")

EPILOG = """\
paths (s in [0, 1], points in the base frame, the manipulator's length unit):
  --line X0 Y0 Z0 X1 Y1 Z1      the straight line from (X0, Y0, Z0) to (X1, Y1, Z1)
  --arc CX CY CZ SX SY SZ AX AY AZ ANGLE
                                the circular arc from the start point S about the axis through the
                                centre C with direction A, turning by ANGLE rad (right-hand rule about A;
                                |ANGLE| = 2 pi: a closed circle)
  --path FILE.csv               sampled points, header x,y,z (one point a line, at least 2), joined by
                                a smooth interpolant; closed when the last point is the first

exit status: 0 some start follows the whole path (with --optimize-placement: the placement was
optimised and re-certified); 1 no start does (each start's s_fail is printed: the verdict); 2 bad
input (a point out of reach, a zero-length path, a bad file or option).

examples:
  cuspidal track --d3 2 --d4 1.5 --r2 1 --line 2 0 0 1 0 0              # the seed's Fig. 2a design (d2 = 1)
  cuspidal track --d3 2 --d4 1.5 --r2 1 --line 2 0 0 1 0 0 --method graph  # the graph baseline
  cuspidal track --d3 2 --d4 1.5 --r2 1 --line 2 0 0 1 0 0 --optimize-placement --objective speed
  cuspidal track --d3 2 --d4 1.5 --r2 1 --path examples/track_circle.csv   # a closed path: a posture change
  cuspidal track --chain examples/chain.json --line 2.6 0 -0.25 2.4 0.3 -0.2 --json   # any 3R chain
  cuspidal track --d3 2 --d4 1.5 --r2 1 --line 2 0 0 1 0 0 --limits none none none none -1.25 3.2
                                # within joint limits: the starts inside them; a branch stops at a limit"""


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("track", help=HELP, description=HELP, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_manipulator_arguments(p, batch=False, limits=True, chain_help="a chain as a JSON document: convention mdh, "
                              "dh or poe (see cuspidal classify --chain)")
    g = p.add_argument_group("the task path (one of)").add_mutually_exclusive_group(required=True)
    g.add_argument("--line", type=finite_float, nargs=6, metavar=("X0", "Y0", "Z0", "X1", "Y1", "Z1"),
                   help="straight line from (X0, Y0, Z0) to (X1, Y1, Z1)")
    g.add_argument("--arc", type=finite_float, nargs=10, metavar=("CX", "CY", "CZ", "SX", "SY", "SZ", "AX", "AY",
                                                                  "AZ", "ANGLE"),
                   help="circular arc: centre C, start point S, axis direction A, angle (rad, right-hand about A)")
    g.add_argument("--path", metavar="FILE.csv", help="sampled points: CSV with header x,y,z ('-' for stdin)")
    p.add_argument("--samples", type=integer_at_least(2, "an integer in [2, 1000000]", 10**6), default=1000,
                   metavar="N", help="samples of the path (default 1000)")
    p.add_argument("--method", choices=("certified", "graph"), default="certified",
                   help="certified continuation (default), or the anchor's graph baseline (Elias & Wen 2025)")
    o = p.add_argument_group("placement (CasADi/IPOPT, re-certified by the tracker)")
    o.add_argument("--optimize-placement", action="store_true",
                   help="move the path (offset; --rotation: and a swing) to the best placement for --objective")
    o.add_argument("--objective", choices=("det", "speed"), default="det",
                   help="det: largest min |det J| along a branch (default); speed: smallest RMS joint speed")
    o.add_argument("--rotation", action="store_true", help="also optimise a rotation of the path")
    o.add_argument("--starts", type=positive_int, default=8, metavar="N",
                   help="seeded placements tried (default 8; the first is the path as given)")
    o.add_argument("--seed", type=seed, default=0, help="seed of the placements (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def read_path_csv(source: str) -> list[list[float]]:
    """The points of a --path CSV (header naming x, y, z in any order and case); InvalidInputError naming the
    line of the first bad row, a missing column, a file that is not UTF-8 text or is too long."""
    stream = sys.stdin.buffer if source == "-" else open(source, "rb")
    try:
        data = stream.read(MAX_PATH_BYTES + 1)
    finally:
        if source != "-":
            stream.close()
    if len(data) > MAX_PATH_BYTES:
        raise InvalidInputError(f"{source} is longer than {MAX_PATH_BYTES} bytes: not a path file")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InvalidInputError(f"{source} is not UTF-8 text (byte {exc.start})") from None
    rows = csv.reader(io.StringIO(text))
    header = next(rows, None)
    names = [h.strip().lower() for h in header or []]
    missing = [c for c in PATH_COLUMNS if names.count(c) != 1]
    if missing:
        raise InvalidInputError(f"{source}: the header must name each of x, y, z once (got {header!r})")
    at = [names.index(c) for c in PATH_COLUMNS]
    points = []
    for line, row in enumerate(rows, start=2):
        if not row or all(not f.strip() for f in row):
            continue
        if len(row) != len(names):
            raise InvalidInputError(f"{source} line {line}: {len(row)} fields, the header has {len(names)}")
        try:
            points.append([finite_float(row[i]) for i in at])
        except argparse.ArgumentTypeError as exc:
            raise InvalidInputError(f"{source} line {line}: {exc}") from None
    return points


def task_path(args: argparse.Namespace):
    """The TaskPath of --line, --arc or --path (PathError for a degenerate one)."""
    from planning.task_paths import arc_path, line_path, sampled_path

    if args.line is not None:
        return line_path(args.line[:3], args.line[3:])
    if args.arc is not None:
        a = args.arc
        return arc_path(a[0:3], a[3:6], a[6:9], a[9])
    return sampled_path(read_path_csv(args.path))


def _vector(v) -> str:
    return "-" if v is None else "[" + ", ".join(f"{x:.6g}" for x in v) + "]"


def _number(v, spec: str = ".4g") -> str:
    return "-" if v is None else format(v, spec)


def table(result: TrackResult) -> list[str]:
    """One line per start solution: its q0, whether it follows the path, where it ends or fails."""
    closed = bool(result.path.closed)
    widths = [(">", 2), ("<", 34), ("<", 7), ("<", 9), (">", 3)] + ([("<", 7)] if closed else []) + \
        [(">", 8), (">", 6), (">", 10), (">", 9)]
    head = ["#", "q0 (rad)", "follows", "certified", "end"] + (["posture"] if closed else []) + \
        ["s_fail", "merges", "min|det J|", "rms speed"]
    rows = [head]
    for i, b in enumerate(result.starts):
        changed = "-" if b.posture_changed is None else ("changed" if b.posture_changed else "same")
        rows.append([str(i), _vector(b.q0), "yes" if b.feasible else "no",
                     ("yes" if b.certified else "no") if b.feasible else "-", _number(b.end_index, "d")]
                    + ([changed] if closed else [])
                    + [_number(b.s_fail, ".6f"), _number(b.merges_with, "d"), _number(b.min_det, ".3g"),
                       _number(b.rms_speed, ".4g")])
    return ["  ".join(format(f, a + str(w)) for f, (a, w) in zip(row, widths)).rstrip() for row in rows]


def summary(result: TrackResult, head: str, placement=None) -> str:
    """The text of one run: the manipulator, the path, the table of starts, the best branch, the ends."""
    d = result.path.describe()
    lines = [head, f"path     {d['kind']}, length {result.path.length:.6g}, "
                   f"{'closed' if result.path.closed else 'open'}, method {result.method}"]
    if placement is not None:
        verdict = "re-certified" if placement.success else "NOT found"
        lines.append(f"placement  {placement.objective}: {verdict}, {_number(placement.before)} -> "
                     f"{_number(placement.after)}, offset {_vector(placement.offset)}, {placement.solves} solves")
    lines += table(result)
    if result.limits is not None:
        lines += _limit_lines(result)
    lines.append("best     " + ("none: no start follows the whole path" if result.best is None else
                                f"start {result.best}"))
    lines.append(f"ends     {len(result.ends)} IK solutions at p(1)")
    lines += [f"  {i}  {_vector(q)}" for i, q in enumerate(result.ends)]
    return "\n".join(lines)


def _limit_lines(result: TrackResult) -> list[str]:
    """With joint limits: the box, how many IK solutions it cut, and each start stopped at a limit."""
    from kinematics.manipulator import limits_pairs

    lines = [limits_text(limits_pairs(result.limits)) + "  (the starts, ends and branches within them)",
             f"cut      {result.cut[0]} IK solutions at p(0) and {result.cut[1]} at p(1) outside the limits"]
    for i, b in enumerate(result.starts):
        if b.stop == "joint_limit":
            j, bound, value = b.limit
            lines.append(f"  {i}  stops at the {bound} limit {value:.6g} rad of joint {j + 1}: s* = {b.s_fail:.9f}, "
                         f"p(s*) = {_vector(b.p_fail)}, q(s*) = {_vector(b.q_fail)}")
    return lines


def _placement_limits(limits: list | None) -> tuple | None:
    """The limits as PlacementOptions takes them (every joint limited), or None; one line for a free joint."""
    if limits is None:
        return None
    if any(p is None for p in limits):
        raise InvalidInputError("--optimize-placement takes limits on all three joints (its NLP bounds every joint)")
    return tuple(tuple(p) for p in limits)


def run(args: argparse.Namespace) -> int:
    from planning.placement import PlacementOptions, optimize_placement
    from planning.tracking import TrackOptions, track_path

    subject = read_manipulator(args)
    system, limits = subject.system, subject.limits
    path = task_path(args)
    placement = None
    if args.optimize_placement:
        if args.method != "certified":
            raise InvalidInputError("--optimize-placement re-certifies with the certified method; drop --method graph")
        placement = optimize_placement(system, path, PlacementOptions(
            objective=args.objective, rotation=args.rotation, starts=args.starts, seed=args.seed,
            track_samples=args.samples, limits=_placement_limits(limits)))
        result = placement.track
        if result is None:
            raise InvalidInputError("no placement tried reaches every point of the path (the path as given has a "
                                    "point out of reach and no seeded placement was followed)")
    else:
        if limits is not None and args.method == "graph":
            raise InvalidInputError("--limits is honoured by the certified method only; drop --method graph")
        result = track_path(system, path, TrackOptions(samples=args.samples, method=args.method, limits=limits))
    if args.json:
        out = result.to_json()
        out["placement"] = None if placement is None else placement.to_json()
        out["limits"] = limits
        write_json({**subject.echo, **out})
    else:
        print(summary(result, subject.title, placement))
    if placement is not None:
        return 0 if placement.success else 1
    return 0 if any(b.feasible for b in result.starts) else 1
