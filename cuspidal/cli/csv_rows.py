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
- the four design fields are numbers as :func:`cuspidal.arguments.parse_number`
  reads them (finite, at most :data:`~cuspidal.arguments.MAX_NUMBER_CHARS`
  characters; ranges are checked by the classifier, as for one design);
- a line is at most :data:`MAX_LINE_BYTES` bytes: a longer one is an error row (read
  on without holding it), a longer header an error before any row;
- angles (the columns :data:`ANGLE_COLUMNS` of a chain CSV) are in radians; a column
  named with the suffix ``_deg`` (``alpha2_deg``) takes degrees instead. An angle of
  magnitude above 2 pi rad (360 degrees) is an error row naming the likely unit mix-up,
  never a silent 90 rad;
- in a CSV with angle columns (chains) every other column is a length, of magnitude
  below :data:`MAX_CHAIN_LENGTH` (2**1023: the analysis scales a chain by a power of
  two near its largest length, which must itself be a float).

Reading is lazy: a 10-million-row file or an endless pipe is read in constant memory,
in time linear in its size.
"""

from __future__ import annotations

import contextlib
import csv
import math
import sys
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import BinaryIO

from kinematics.chains.units import MAX_CHAIN_LENGTH, length_out_of_range
from kinematics.errors import InvalidInputError

from ..arguments import clip, number_line, parse_number

__all__ = ["CSV_COLUMNS", "ANGLE_COLUMNS", "DEGREES_SUFFIX", "MAX_LINE_BYTES", "MAX_CHAIN_LENGTH", "length_out_of_range", "Row",
           "open_source", "read_rows", "chunked"]

#: The design columns of a CSV batch, in the order of ``Row.lengths``.
CSV_COLUMNS = ("d2", "d3", "d4", "r2")
#: Columns that hold angles (radians; ``<name>_deg`` in the header: degrees).
ANGLE_COLUMNS = ("alpha2", "alpha3")
DEGREES_SUFFIX = "_deg"
#: The longest line read (bytes, line ending included): a row of numbers is a few hundred.
MAX_LINE_BYTES = 65536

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
        if sys.stdin is None:  # started with stdin closed (`<&-`)
            raise InvalidInputError("standard input is closed: nothing to read for '-'")
        yield getattr(sys.stdin, "buffer", sys.stdin)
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


def _header_index(line: bytes | None, columns: tuple[str, ...]) -> tuple[int, dict[str, tuple[int, bool]]]:
    """(number of fields, column -> (field index, in degrees)) of the header; InvalidInputError if unusable."""
    expected = ",".join(columns)
    if line is None:
        raise InvalidInputError(f"CSV is empty: expected a header {expected}")
    if line is _TOO_LONG:
        raise InvalidInputError(f"CSV header (line 1) is longer than {MAX_LINE_BYTES} bytes: expected {expected}")
    if line.startswith(_BOM):
        line = line[len(_BOM):]
    try:
        names = [h.strip().lower() for h in _fields(_text(line))]
    except ValueError as exc:
        raise InvalidInputError(f"CSV header (line 1) is unreadable: {exc}") from None
    shown = clip(",".join(names), 200)
    spelled = {c: [n for n in (c, c + DEGREES_SUFFIX if c in ANGLE_COLUMNS else None) if n and n in names]
               for c in columns}
    twice = sorted(c for c in columns if sum(names.count(n) for n in spelled[c]) > 1)
    if twice:
        raise InvalidInputError(f"CSV header names column {', '.join(twice)} more than once "
                                f"(an angle column is <name> in radians or <name>{DEGREES_SUFFIX}, not both): {shown}")
    missing = [c for c in columns if not spelled[c]]
    if missing:
        raise InvalidInputError(f"CSV header must contain {expected}; missing {','.join(missing)} in {shown}")
    return len(names), {c: (names.index(spelled[c][0]), spelled[c][0] != c) for c in columns}


def read_rows(stream: Iterable[bytes], columns: tuple[str, ...] = CSV_COLUMNS) -> Iterator[Row]:
    """One :class:`Row` per non-blank data line of a CSV byte stream, lazily, in order.

    ``columns`` are the numeric columns the header must name; ``Row.lengths`` holds them in
    this order (the designs' d2, d3, d4, r2 by default), angles in radians.

    The header is read at once: InvalidInputError (before any row) if it is missing or
    unusable. Every problem of a data line is that row's ``error``.
    """
    lines = _lines(stream)
    width, index = _header_index(next(lines, None), columns)
    return _rows(lines, width, [(c, *index[c]) for c in columns], any(c in ANGLE_COLUMNS for c in columns))


#: Marks a line longer than MAX_LINE_BYTES (its bytes are skipped).
_TOO_LONG = b"<too long>"


def _lines(stream: Iterable[bytes]) -> Iterator[bytes]:
    """The lines of ``stream``, each at most MAX_LINE_BYTES long, or :data:`_TOO_LONG` for a longer one.

    A binary file (with ``readline``) is read in bounded pieces: a line without end (``/dev/zero``) never
    fills memory. Any other iterable of lines is taken as it comes.
    """
    readline = getattr(stream, "readline", None)
    if readline is None:
        for line in stream:
            yield line if len(line) <= MAX_LINE_BYTES else _TOO_LONG
        return
    while True:
        line = readline(MAX_LINE_BYTES + 1)
        if not line:
            return
        if len(line) <= MAX_LINE_BYTES:
            yield line
            continue
        yield _TOO_LONG
        while line and not line.endswith(b"\n"):  # the rest of the long line, in bounded pieces
            line = readline(MAX_LINE_BYTES)


def _checked(values: tuple[float, ...], columns: list[tuple[str, int, bool]], chain: bool) -> tuple[float, ...]:
    """The row's values of ``columns`` (angles in radians); ValueError for an angle or a length out of range."""
    out = []
    for name, i, degrees in columns:
        v = values[i]
        if name in ANGLE_COLUMNS:
            if degrees:
                if abs(v) > 360.0:
                    raise ValueError(f"{name}{DEGREES_SUFFIX} = {v:g} is not an angle in [-360, 360] degrees")
                v = math.radians(v)
            elif abs(v) > 2.0 * math.pi:
                raise ValueError(f"{name} = {v:g} is not an angle in [-2 pi, 2 pi] rad: angles in a CSV are in "
                                 f"radians (degrees? name the column {name}{DEGREES_SUFFIX})")
        elif chain and abs(v) >= MAX_CHAIN_LENGTH:
            raise ValueError(length_out_of_range(name, v))
        out.append(v)
    return tuple(out)


def _rows(lines: Iterator[bytes], width: int, columns: list[tuple[str, int, bool]], chain: bool) -> Iterator[Row]:
    numbers = number_line(width)
    for number, line in enumerate(lines, start=1):
        try:
            if line is _TOO_LONG:
                raise ValueError(f"the line is longer than {MAX_LINE_BYTES} bytes (a row of numbers is a few "
                                 "hundred)")
            text = _text(line)
            values = numbers(text)
            if values is None:
                if not text.strip():
                    continue
                fields = _fields(text)
                if len(fields) != width:
                    raise ValueError(f"expected {width} fields, got {len(fields)}")
                values = [0.0] * width
                for name, i, degrees in columns:
                    try:
                        values[i] = parse_number(fields[i], "a number")
                    except ValueError as exc:
                        raise ValueError(f"{name}{DEGREES_SUFFIX if degrees else ''}: {exc}") from None
            yield Row(number, lengths=_checked(values, columns, chain))
        except ValueError as exc:
            yield Row(number, error=str(exc))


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
