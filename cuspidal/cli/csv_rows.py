"""Design rows of a CSV batch (``--csv FILE`` or ``--csv -``), read robustly: one line is one row.

The file is read as bytes and decoded line by line, so one bad line (a byte that
is not UTF-8, an unterminated quote, a NUL, a missing or extra field) becomes an
error for that row alone and every other row is read as usual. The rules:

- line 1 is the header; it names the columns d2, d3, d4, r2 in any order and
  case (surrounding spaces ignored, other columns ignored, a UTF-8 byte-order
  mark accepted); a design column named twice is refused;
- every following line is one row, numbered ``row = line - 1`` (so row n is
  line n + 1 of the file, whatever lines were skipped or failed);
- blank lines (only spaces) are skipped, as CSV readers do;
- a row has exactly as many fields as the header (a decimal comma, ``1,5``,
  would otherwise shift the values silently); fields may be quoted, but a
  quoted field does not span lines;
- the four design fields are numbers as :func:`cuspidal.cli.arguments.parse_number`
  reads them (finite; ranges are checked by the classifier, as for one design).

Reading is lazy: a 10-million-row file or an endless pipe is read in constant memory.
"""

from __future__ import annotations

import contextlib
import csv
import sys
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import BinaryIO

from kinematics.errors import InvalidInputError

from .arguments import number_line, parse_number

__all__ = ["CSV_COLUMNS", "Row", "open_source", "read_rows", "chunked"]

#: The design columns of a CSV batch, in the order of ``Row.lengths``.
CSV_COLUMNS = ("d2", "d3", "d4", "r2")

_BOM = b"\xef\xbb\xbf"


@dataclass(frozen=True)
class Row:
    """One data row: its number (line - 1) and either its values (d2, d3, d4, r2 or the columns read) or an error."""

    number: int
    lengths: tuple[float, ...] | None = None
    error: str | None = None


@contextlib.contextmanager
def open_source(path: str) -> Iterator[BinaryIO]:
    """The bytes of ``path``, or of standard input for ``-``; a file is closed on exit."""
    if path == "-":
        yield sys.stdin.buffer
        return
    with open(path, "rb") as stream:
        yield stream


def _text(line: bytes) -> str:
    """One line without its line ending, decoded; ValueError naming the first bad byte."""
    try:
        return line.rstrip(b"\r\n").decode("utf-8")
    except UnicodeDecodeError as exc:
        bad = line[exc.start:exc.start + 1].hex()
        raise ValueError(f"not UTF-8 text: byte 0x{bad} at position {exc.start + 1}") from None


def _fields(text: str) -> list[str]:
    """The comma-separated fields of one line; ValueError for a malformed quoted field."""
    if '"' not in text:
        return text.split(",")
    try:
        return next(csv.reader([text], strict=True))
    except csv.Error as exc:
        raise ValueError(f"malformed CSV line: {exc}") from None


def _header_index(line: bytes | None, columns: tuple[str, ...]) -> tuple[int, dict[str, int]]:
    """(number of fields, column -> field index) of the header; InvalidInputError if unusable."""
    expected = ",".join(columns)
    if line is None:
        raise InvalidInputError(f"CSV is empty: expected a header {expected}")
    if line.startswith(_BOM):
        line = line[len(_BOM):]
    try:
        names = [h.strip().lower() for h in _fields(_text(line))]
    except ValueError as exc:
        raise InvalidInputError(f"CSV header (line 1) is unreadable: {exc}") from None
    twice = sorted({c for c in columns if names.count(c) > 1})
    if twice:
        raise InvalidInputError(f"CSV header names column {', '.join(twice)} more than once: {','.join(names)}")
    missing = [c for c in columns if c not in names]
    if missing:
        raise InvalidInputError(f"CSV header must contain {expected}; missing {','.join(missing)} "
                                f"in {','.join(names)!r}")
    return len(names), {c: names.index(c) for c in columns}


def read_rows(stream: Iterable[bytes], columns: tuple[str, ...] = CSV_COLUMNS) -> Iterator[Row]:
    """One :class:`Row` per non-blank data line of a CSV byte stream, lazily, in order.

    ``columns`` are the numeric columns the header must name; ``Row.lengths`` holds them in
    this order (the designs' d2, d3, d4, r2 by default).

    The header is read at once: InvalidInputError (before any row) if it is missing or
    unusable. Every problem of a data line is that row's ``error``.
    """
    lines = iter(stream)
    width, index = _header_index(next(lines, None), columns)
    return _rows(lines, width, [(c, index[c]) for c in columns])


def _rows(lines: Iterator[bytes], width: int, columns: list[tuple[str, int]]) -> Iterator[Row]:
    numbers = number_line(width)
    for number, line in enumerate(lines, start=1):
        try:
            text = _text(line)
            values = numbers(text)
            if values is not None:  # the common case: a line of numbers, read at once
                yield Row(number, lengths=tuple(values[i] for _, i in columns))
                continue
            if not text.strip():
                continue
            fields = _fields(text)
            if len(fields) != width:
                raise ValueError(f"expected {width} fields, got {len(fields)}")
            lengths = []
            for name, i in columns:
                try:
                    lengths.append(parse_number(fields[i], "a number"))
                except ValueError as exc:
                    raise ValueError(f"{name}: {exc}") from None
        except ValueError as exc:
            yield Row(number, error=str(exc))
        else:
            yield Row(number, lengths=tuple(lengths))


def chunked(rows: Iterable[Row], size: int) -> Iterator[list[Row]]:
    """Consecutive lists of at most ``size`` rows (the last may be shorter), lazily."""
    chunk: list[Row] = []
    for row in rows:
        chunk.append(row)
        if len(chunk) == size:
            yield chunk
            chunk = []
    if chunk:
        yield chunk
