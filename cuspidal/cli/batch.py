"""A CSV batch of designs: rows in, one JSON line per row out, in input order, good rows never lost.

A command gives :func:`run_batch` a function from the stream of
:class:`~cuspidal.cli.csv_rows.Row` to blocks of ``(row number, record)``; each
block is written (and flushed) as soon as it is ready, so a batch streams in
constant memory. A record with an ``"error"`` key, like a row that could not be
read, is written as ``{"row": n, "error": "..."}``; the others exactly as the
command writes one design.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

from kinematics.errors import InvalidInputError

from .csv_rows import CSV_COLUMNS, Row, open_source, read_rows
from .output import encode, write_lines

__all__ = ["Block", "one_line", "error_record", "run_batch"]

#: Consecutive rows of a batch with their records: [(row number, record), ...].
Block = list[tuple[int, dict]]


def one_line(message: object) -> str:
    """``message`` (or an exception) as one line: newlines and runs of spaces become one space.

    An arithmetic error keeps its type (``OverflowError: (34, 'Numerical result out of
    range')``), which says more than its bare message.
    """
    text = f"{type(message).__name__}: {message}" if isinstance(message, ArithmeticError) else str(message)
    return " ".join(text.split())


def error_record(row: Row) -> dict:
    """The record of a row that could not be read."""
    return {"error": row.error}


def run_batch(path: str, process: Callable[[Iterator[Row]], Iterator[Block]],
              columns: tuple[str, ...] = CSV_COLUMNS) -> int:
    """Read the CSV at ``path`` ('-': standard input), write one JSON line per row; exit status.

    ``columns``: the numeric columns of a row (:func:`~cuspidal.cli.csv_rows.read_rows`).

    Returns 1 if any row failed, else 0. A header that cannot be used raises
    InvalidInputError before any output.
    """
    failed = False
    with open_source(path) as stream:
        for block in process(read_rows(stream, columns)):
            lines = []
            for number, record in block:
                if "error" not in record:
                    try:
                        lines.append(encode(record))
                        continue
                    except InvalidInputError as exc:
                        record = {"error": str(exc)}
                failed = True
                lines.append(encode({"row": number, "error": one_line(record["error"])}))
            write_lines(lines)
    return 1 if failed else 0
