"""Number parsing of every command and scenario script: argparse ``type=`` callables and one-line errors.

Each parser turns the text of one option into a value or raises
``argparse.ArgumentTypeError`` saying what was expected and what was received;
:class:`OneLineParser` prints that as one line (``prog: error: ...``) with exit
status 2. The same rules hold everywhere: a number is finite (no ``nan``,
``inf``), an integer is written as one (``3``, not ``3.0``), Python's
underscores and the like are refused as users do not write them.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from collections.abc import Callable

__all__ = ["OneLineParser", "fail", "finite_float", "positive_float", "optional_positive_float",
           "integer_at_least", "positive_int", "seed", "parse_number", "parse_integer", "number_line", "clip",
           "MAX_COUNT", "MAX_NUMBER_CHARS"]

#: Seeds go to numpy's Generator and to OMPL's RNG (an unsigned 32-bit seed).
MAX_SEED = 2**32 - 1
#: The largest value of a count option (--workers, --grid, --points, --chunk, ...): far above any useful
#: value, and far below a C int (a pool of 2**31 workers would fail inside the standard library).
MAX_COUNT = 10**9
#: The longest number a field or an option may hold (characters): a float64 is written exactly in at most
#: 767 significant digits; a longer field is refused at once (it cannot be a length a user means).
MAX_NUMBER_CHARS = 1000
#: Integers longer than this (digits) are refused before conversion (Python refuses 4300 itself, with a
#: message about sys.set_int_max_str_digits that is no help to a user).
_MAX_INTEGER_DIGITS = 100
#: How much of a bad value an error message echoes (characters).
_ECHO = 60

_INT = re.compile(r"[+-]?[0-9]+")
# unambiguous (one way to match a run of digits), so a match or a failure takes linear time
_FLOAT = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
#: What argparse takes for a negative number rather than an option: -FLOAT (see OneLineParser).
_NEGATIVE_NUMBER = re.compile(r"^-(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?$")


def clip(text: object, limit: int = _ECHO) -> str:
    """``repr(text)`` for a message, cut to about ``limit`` characters (with the full length) when longer.

    An error line never echoes a whole bad value: a 40 kB field gives one short line.
    """
    if isinstance(text, str) and len(text) > limit:
        return f"{text[:limit]!r}... ({len(text)} characters)"
    return repr(text)


class OneLineParser(argparse.ArgumentParser):
    r"""An ArgumentParser whose usage errors are one line on stderr (exit status 2).

    Negative numbers in scientific notation (``--point 2.5 0 -2.5e-05``) are values, as plain negative
    numbers are for argparse: its matcher (``^-\d+$|^-\d*\.\d+$`` in Python 3.11) does not know an exponent.
    No option of these commands looks like a number, so the wider matcher takes nothing from them.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str):  # type: ignore[override]
        if message.startswith("argument --") and message.endswith("expected one argument"):
            opt = message.split()[1].rstrip(":").split("/")[-1]
            message += f" (a value starting with '-' is written {opt}=VALUE)"
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def fail(prog: str, message: str, status: int = 2) -> int:
    """Write ``prog: error: message`` (one line) on stderr and return ``status`` (stderr closed: status only)."""
    if sys.stderr is not None:
        try:
            sys.stderr.write(f"{prog}: error: {' '.join(str(message).split())}\n")
            sys.stderr.flush()
        except (OSError, ValueError):  # stderr closed or gone: the status still says it
            pass
    return status


def parse_number(text: str, what: str = "a number") -> float:
    """A finite float written in decimal or scientific notation; ValueError naming ``what`` otherwise."""
    s = text.strip() if isinstance(text, str) else text
    if isinstance(s, str) and len(s) > MAX_NUMBER_CHARS:
        raise ValueError(f"expected {what} of at most {MAX_NUMBER_CHARS} characters, got {clip(text)}")
    if not isinstance(s, str) or not _FLOAT.fullmatch(s):
        raise ValueError(f"expected {what}, got {clip(text)}")
    x = float(s)
    if not math.isfinite(x):
        raise ValueError(f"expected {what} within the float range (|x| < 1.8e308), got {clip(text)}")
    return x


def parse_integer(text: str, what: str = "an integer") -> int:
    """An integer written in decimal digits; ValueError naming ``what`` otherwise."""
    s = text.strip() if isinstance(text, str) else text
    if not isinstance(s, str) or not _INT.fullmatch(s):
        raise ValueError(f"expected {what}, got {clip(text)}")
    if len(s.lstrip("+-")) > _MAX_INTEGER_DIGITS:
        raise ValueError(f"expected {what}, got an integer of {len(s.lstrip('+-'))} digits")
    return int(s)


def number_line(count: int) -> Callable[[str], tuple[float, ...] | None]:
    """A reader of one CSV line of exactly ``count`` numbers (the syntax of :func:`parse_number`).

    The reader returns the finite values, or None when the line is anything else (then
    parse its fields one by one for the error). It is the fast path of the CSV batches:
    one regular-expression match per line instead of one per field.
    """
    field = rf"\s*({_FLOAT.pattern})\s*"
    match = re.compile(",".join([field] * count)).fullmatch

    def read(text: str) -> tuple[float, ...] | None:
        m = match(text)
        if m is None:
            return None
        groups = m.groups()
        if len(text) > MAX_NUMBER_CHARS and any(len(g) > MAX_NUMBER_CHARS for g in groups):
            return None  # parse_number refuses it, with the reason
        values = tuple(map(float, groups))
        return values if all(map(math.isfinite, values)) else None

    return read


def _argparse_type(fn: Callable[[str], object], name: str) -> Callable[[str], object]:
    def parse(text: str):
        try:
            return fn(text)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = name  # argparse names the type in some messages
    return parse


def finite_float(text: str) -> float:
    """argparse type: any finite number."""
    return _argparse_type(lambda t: parse_number(t, "a finite number"), "number")(text)


def _positive(text: str) -> float:
    x = parse_number(text, "a positive finite number")
    if x <= 0:
        raise ValueError(f"expected a positive finite number, got {text!r}")
    return x


def positive_float(text: str) -> float:
    """argparse type: a finite number > 0."""
    return _argparse_type(_positive, "positive number")(text)


def optional_positive_float(text: str) -> float | None:
    """argparse type: a finite number > 0, or ``none``/``off`` for no limit."""
    if text.strip().lower() in ("none", "off"):
        return None
    return positive_float(text)


def integer_at_least(minimum: int, what: str | None = None, maximum: int | None = None) -> Callable[[str], int]:
    """argparse type: an integer in [minimum, maximum]."""
    label = what or (f"an integer >= {minimum}" if maximum is None else f"an integer in [{minimum}, {maximum}]")

    def check(text: str) -> int:
        n = parse_integer(text, label)
        if n < minimum or (maximum is not None and n > maximum):
            raise ValueError(f"expected {label}, got {n}")
        return n

    return _argparse_type(check, "integer")


positive_int = integer_at_least(1, f"a positive integer (at most {MAX_COUNT})", MAX_COUNT)
seed = integer_at_least(0, f"a seed, an integer in [0, {MAX_SEED}]", MAX_SEED)
