"""Design arguments of the commands: ``--d2 --d3 --d4 --r2`` (or ``--csv FILE``) and the Design they give."""

from __future__ import annotations

import argparse

from kinematics import Design
from kinematics.errors import InvalidDesignError

from ..arguments import finite_float
from .csv_rows import CSV_COLUMNS

__all__ = ["add_design_arguments", "design_from_args", "csv_source"]


def add_design_arguments(parser: argparse.ArgumentParser, *, csv_batch: bool = True) -> None:
    """--d2 --d3 --d4 --r2 (finite numbers) and, when the command runs batches, --csv FILE."""
    g = parser.add_argument_group("design (modified DH, any consistent length unit)")
    g.add_argument("--d2", type=finite_float, default=None, help="link length d2 (default 1, the paper's unit)")
    g.add_argument("--d3", type=finite_float, help="link length d3 (> 0)")
    g.add_argument("--d4", type=finite_float, help="link length d4 (> 0)")
    g.add_argument("--r2", type=finite_float, help="offset r2 of joint 2 (finite; 0 is non-generic)")
    if csv_batch:
        parser.add_argument("--csv", metavar="FILE",
                            help="batch: CSV with header d2,d3,d4,r2, one design per line ('-' for stdin)")


def design_from_args(args: argparse.Namespace) -> Design:
    """The Design of --d2 --d3 --d4 --r2 (d2 defaults to 1); InvalidDesignError naming missing flags."""
    missing = [k for k in ("d3", "d4", "r2") if getattr(args, k) is None]
    if missing:
        raise InvalidDesignError("missing design parameter(s): " + ", ".join("--" + k for k in missing))
    return Design(d3=args.d3, d4=args.d4, r2=args.r2, d2=1.0 if args.d2 is None else args.d2)


def csv_source(args: argparse.Namespace) -> str | None:
    """The --csv FILE of a batch, or None; the design flags do not go with it (they would be ignored)."""
    if getattr(args, "csv", None) is None:
        return None
    given = [k for k in CSV_COLUMNS if getattr(args, k) is not None]
    if given:
        raise InvalidDesignError("--csv takes the designs from the file; drop " + ", ".join("--" + k for k in given))
    return args.csv
