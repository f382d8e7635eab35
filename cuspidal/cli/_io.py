"""Shared helpers of the command-line front end: design arguments, CSV batches, JSON output."""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from collections.abc import Callable, Iterator
from typing import TextIO

from kinematics import CuspidalError, Design

__all__ = ["OneLineParser", "csv_source", "parse_finite", "add_design_arguments", "design_from_args", "iter_csv_designs", "run_csv_batch", "fail", "dump_json"]

CSV_COLUMNS = ("d2", "d3", "d4", "r2")


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line on stderr (exit status 2)."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def parse_finite(text: str, label: str) -> float:
    """float(text), or CuspidalError "<label> must be a number / finite, got '<text>'"."""
    try:
        x = float(text)
    except ValueError:
        raise CuspidalError(f"{label} must be a number, got {text!r}") from None
    if not math.isfinite(x):
        raise CuspidalError(f"{label} must be finite, got {text!r}")
    return x


def add_design_arguments(parser: argparse.ArgumentParser, *, csv_batch: bool = True) -> None:
    """--d2 --d3 --d4 --r2 (and --csv FILE when the command runs batches)."""
    g = parser.add_argument_group("design (modified DH, any consistent length unit)")
    g.add_argument("--d2", type=float, default=None, help="link length d2 (default 1, the paper's unit)")
    g.add_argument("--d3", type=float, help="link length d3 (> 0)")
    g.add_argument("--d4", type=float, help="link length d4 (> 0)")
    g.add_argument("--r2", type=float, help="offset r2 of joint 2 (finite; 0 is non-generic)")
    if csv_batch:
        parser.add_argument("--csv", metavar="FILE", help="batch: CSV with header d2,d3,d4,r2 ('-' for stdin)")


def design_from_args(args: argparse.Namespace) -> Design:
    missing = [k for k in ("d3", "d4", "r2") if getattr(args, k) is None]
    if missing:
        raise CuspidalError("missing design parameter(s): " + ", ".join("--" + k for k in missing))
    return Design(d3=args.d3, d4=args.d4, r2=args.r2, d2=1.0 if args.d2 is None else args.d2)


def csv_source(args: argparse.Namespace) -> str | None:
    """The --csv FILE of a batch, or None; the design flags do not go with it (they would be ignored)."""
    if getattr(args, "csv", None) is None:
        return None
    given = [k for k in CSV_COLUMNS if getattr(args, k) is not None]
    if given:
        raise CuspidalError("--csv takes the designs from the file; drop " + ", ".join("--" + k for k in given))
    return args.csv


def iter_csv_designs(stream: TextIO) -> Iterator[tuple[int, Design | None, str | None]]:
    """(row number, design or None, error or None) for each data row (rows counted from 1).

    The header must name the columns d2, d3, d4, r2 (any order, extra columns ignored); a row
    must have as many fields as the header (a decimal comma, ``1,5``, would otherwise shift
    the values silently).
    """
    reader = csv.reader(stream)
    header = next(reader, None)
    if header is None:
        raise CuspidalError("CSV is empty: expected a header d2,d3,d4,r2")
    names = [h.strip().lower() for h in header]
    missing = [c for c in CSV_COLUMNS if c not in names]
    if missing:
        raise CuspidalError(f"CSV header must contain d2,d3,d4,r2; missing {','.join(missing)} in {header}")
    index = {c: names.index(c) for c in CSV_COLUMNS}
    for n, row in enumerate(reader, start=1):
        if not row or all(not cell.strip() for cell in row):
            yield n, None, "empty row"
            continue
        if len(row) != len(names):
            yield n, None, f"expected {len(names)} fields, got {len(row)}"
            continue
        try:
            values = {c: parse_finite(row[i].strip(), c) for c, i in index.items()}
            yield n, Design(**values), None
        except (CuspidalError, ValueError) as exc:
            yield n, None, str(exc)


def dump_json(obj: object, out: TextIO | None = None) -> None:
    """One JSON object on one line (JSON Lines); NaN and infinity are not allowed."""
    (out or sys.stdout).write(json.dumps(obj, allow_nan=False) + "\n")


def run_csv_batch(path: str, per_design: Callable[[Design], dict]) -> int:
    """Write one JSON object per CSV row; a failing row yields {"row": n, "error": ...}.

    Returns 1 if any row failed, else 0.
    """
    failed = False
    stream = sys.stdin if path == "-" else open(path, newline="", encoding="utf-8")
    try:
        for n, design, error in iter_csv_designs(stream):
            if design is not None:
                try:
                    dump_json(per_design(design))
                    continue
                except (CuspidalError, ValueError) as exc:
                    error = str(exc)
            failed = True
            dump_json({"row": n, "error": error})
    finally:
        if stream is not sys.stdin:
            stream.close()
    return 1 if failed else 0


def fail(message: str, status: int = 2) -> int:
    """One clear line on stderr; the exit status to return."""
    sys.stderr.write(f"cuspidal: error: {message}\n")
    return status
