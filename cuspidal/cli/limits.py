"""``--limits LO1 HI1 LO2 HI2 LO3 HI3``: joint limits (rad) of classify, oracle and posture-change, from the command
line or a chain document's ``"limits"`` (kinematics.chains.documents), and the ``"limits"`` key of their JSON."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Iterator

from kinematics.errors import InvalidInputError
from kinematics.manipulator import limits_from_pairs, limits_pairs

from ..arguments import finite_float
from .batch import Block

__all__ = ["add_limits_argument", "limit_value", "limits_from_args", "with_limits", "limits_text"]

#: The word of a free joint on the command line (both of its values).
FREE = "none"


def limit_value(text: str) -> float | None:
    """One value of ``--limits``: a finite number (rad), or ``none`` (the joint has no limit)."""
    return None if text.strip().lower() == FREE else finite_float(text)


def add_limits_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--limits", type=limit_value, nargs=6, metavar=("LO1", "HI1", "LO2", "HI2", "LO3", "HI3"),
                        help="joint limits in rad, lo < hi per joint ('none none' for a joint that turns freely); "
                             "a chain document may give them as \"limits\" instead")


def limits_from_args(args: argparse.Namespace, document: dict | None = None) -> list | None:
    """The limits ``[[lo, hi] or None] x 3`` (rad) of ``--limits`` or of the chain document (not both), or None
    where none are given or every joint is free. InvalidInputError (one line) for bad limits or both given."""
    given = getattr(args, "limits", None)
    in_document = None if document is None else document.get("limits")
    if given is not None and in_document is not None:
        raise InvalidInputError("--limits and the chain document's \"limits\" are both given: give the limits once")
    if given is not None:
        pairs = [given[2 * j:2 * j + 2] for j in range(3)]
        bad = [j for j, (lo, hi) in enumerate(pairs) if (lo is None) != (hi is None)]
        if bad:
            raise InvalidInputError(f"--limits: joint {bad[0] + 1} has one value 'none': write 'none none' for a "
                                    "joint that turns freely, or two numbers")
        bad = [j for j, (lo, hi) in enumerate(pairs) if lo is not None and not lo < hi]
        if bad:
            lo, hi = pairs[bad[0]]
            raise InvalidInputError(f"--limits: joint {bad[0] + 1} has lo = {lo:g} >= hi = {hi:g} (rad): lo < hi")
        in_document = [None if lo is None else [lo, hi] for lo, hi in pairs]
    return None if in_document is None else limits_pairs(limits_from_pairs(in_document))


def with_limits(process: Callable[[Iterator], Iterator[Block]], limits: list | None
                ) -> Callable[[Iterator], Iterator[Block]]:
    """``process`` (rows -> blocks of records) with ``"limits"`` added to every record that is not an error."""

    def run(rows: Iterator) -> Iterator[Block]:
        for block in process(rows):
            yield [(n, r if "error" in r else {**r, "limits": limits}) for n, r in block]

    return run


def limits_text(limits: list | None) -> str:
    """The text line of the limits: 'limits  [lo, hi] free ...' (rad), or '' without limits."""
    if limits is None:
        return ""
    return "limits   " + "  ".join("free" if p is None else f"[{p[0]:.6g}, {p[1]:.6g}]" for p in limits) + " rad"
