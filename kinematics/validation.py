"""Argument checks of the public functions: one place, the same rule and message everywhere.

Every check converts and validates one scalar argument and raises
:class:`~kinematics.errors.InvalidInputError` (a ``ValueError``) naming the
argument, what was expected and what was received. Booleans are refused where
a number is expected (``True`` is not a count). Array checks live in
:mod:`kinematics._arrays`.
"""

from __future__ import annotations

import json
import math
import numbers
from collections.abc import Sequence

import numpy as np

from .errors import InvalidInputError

__all__ = ["as_integer", "as_real", "as_optional_real", "as_choice", "as_sign", "as_bool", "shown", "HugeInteger"]


#: The longest text :func:`shown` gives for one value (characters, before its size note).
SHOWN_LIMIT = 80


class HugeInteger:
    """A JSON integer of too many digits to convert (a chain document's reader keeps it as its length,
    kinematics.chains.documents): :func:`shown` writes it as ``<an integer of N digits>``."""

    def __init__(self, digits: int):
        self.digits = digits


def shown(value: object, limit: int = SHOWN_LIMIT, *, notation: str = "python") -> str:
    """``value`` for a message, cut after about ``limit`` characters: a message about a 12-million-element array
    is one short line, built in time proportional to ``limit``, not to the value.

    notation "python": ``repr`` with numpy scalars and arrays written as plain Python numbers and lists (``1.5``,
    not ``np.float64(1.5)``), a cut value followed by its size (``[1.0, 2.0, ... (12000000 items)``);
    "json": JSON text (a value read from a JSON document: ``true``, ``"a"``, objects), cut with `` ...`` alone.
    """
    json_text = notation == "json"
    out, size = [], 0
    for piece in _pieces(value, limit, json_text):
        out.append(piece)
        size += len(piece)
        if size > limit:
            text = "".join(out)[:limit] + " ..."
            if json_text:
                return text
            if isinstance(value, np.ndarray):
                return f"{text} (an array of shape {value.shape})"
            return f"{text} ({len(value)} items)" if isinstance(value, (list, tuple, dict)) else text
    return "".join(out)


def _pieces(value: object, limit: int, json_text: bool = False):
    """The text of :func:`shown` in pieces, lazily (a caller stops after ``limit`` characters)."""
    if isinstance(value, HugeInteger):
        yield f"<an integer of {value.digits} digits>"
    elif isinstance(value, np.generic) or (isinstance(value, np.ndarray) and value.ndim == 0):
        yield from _pieces(value.item(), limit, json_text)
    elif isinstance(value, (list, tuple, np.ndarray)):
        parens = isinstance(value, tuple) and not json_text
        yield "(" if parens else "["
        for i, v in enumerate(value):
            yield ", " if i else ""
            yield from _pieces(v, limit, json_text)
        yield ("," if len(value) == 1 else "") + ")" if parens else "]"
    elif isinstance(value, dict) and json_text:
        yield "{"
        for i, (k, v) in enumerate(value.items()):
            yield (", " if i else "") + json.dumps(str(k)[:limit]) + ": "
            yield from _pieces(v, limit, json_text)
        yield "}"
    elif isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 4 * limit and not json_text:
        yield f"<an integer of {len(str(value)) if value.bit_length() < 14000 else 'over 4000'} digits>"
    elif isinstance(value, str) and len(value) > limit:
        if json_text:
            yield json.dumps(value[:limit])[:-1] + f'..." ({len(value)} characters)'
        else:
            yield repr(value[:limit]) + f"... ({len(value)} characters)"
    else:
        yield json.dumps(value) if json_text else repr(value)


def as_integer(name: str, value: object, *, minimum: int | None = None, maximum: int | None = None) -> int:
    """``value`` as an int in [minimum, maximum] (either bound optional); a bool or a float is refused."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InvalidInputError(f"{name} must be an integer{_bounds(minimum, maximum)}, got {shown(value)}")
    v = int(value)
    if (minimum is not None and v < minimum) or (maximum is not None and v > maximum):
        raise InvalidInputError(f"{name} must be an integer{_bounds(minimum, maximum)}, got {v}")
    return v


def as_real(name: str, value: object, *, positive: bool = False, non_negative: bool = False) -> float:
    """``value`` as a finite float (``> 0`` with ``positive``, ``>= 0`` with ``non_negative``)."""
    what = "a finite number" + (" > 0" if positive else " >= 0" if non_negative else "")
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidInputError(f"{name} must be {what}, got {shown(value)}")
    x = float(value)
    if not math.isfinite(x) or (positive and x <= 0.0) or (non_negative and x < 0.0):
        raise InvalidInputError(f"{name} must be {what}, got {shown(value)}")
    return x


def as_optional_real(name: str, value: object, *, positive: bool = False) -> float | None:
    """None, or :func:`as_real` of ``value`` (the error says that None is allowed too)."""
    if value is None:
        return None
    try:
        return as_real(name, value, positive=positive)
    except InvalidInputError:
        raise InvalidInputError(f"{name} must be a finite number{' > 0' if positive else ''} or None, "
                                f"got {shown(value)}") from None


def as_choice(name: str, value: object, choices: Sequence[str]) -> str:
    """``value`` if it is one of ``choices`` (strings), else an error listing them."""
    if not isinstance(value, str) or value not in choices:
        raise InvalidInputError(f"{name} must be one of {', '.join(choices)}, got {shown(value)}")
    return value


def as_sign(name: str, value: object, *, allow_none: bool = False) -> int | None:
    """+1 or -1 (or None with ``allow_none``)."""
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or value not in (1, -1):
        raise InvalidInputError(f"{name} must be +1 or -1{' or None' if allow_none else ''}, got {shown(value)}")
    return int(value)


def as_bool(name: str, value: object) -> bool:
    """``value`` if it is a bool (or numpy bool); 0/1 and strings are refused."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise InvalidInputError(f"{name} must be True or False, got {shown(value)}")


def _bounds(minimum: int | None, maximum: int | None) -> str:
    if minimum is not None and maximum is not None:
        return f" in [{minimum}, {maximum}]"
    if minimum is not None:
        return f" >= {minimum}"
    if maximum is not None:
        return f" <= {maximum}"
    return ""
