"""One swept parameter of an atlas (:class:`Axis`) and the text forms a user writes.

An axis is ``n`` evenly spaced values of one named parameter from ``lo`` to ``hi`` (n = 1: the value
``lo``), in the library's units (rad for an angle, one length unit for lengths). The text form is
``"LO:HI:N"`` (N >= 2 values, LO < HI) or, where the family allows it, a single value; which
parameters, signs and single values a family accepts is the family's rule
(:meth:`atlas.family.Family.check_axis`). Errors name the parameter ("d3 range: ..."), never a
command-line flag.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from kinematics import CuspidalError

__all__ = ["Axis", "split_range", "parse_number"]

_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_COUNT = re.compile(r"[+-]?[0-9]+")


@dataclass(frozen=True)
class Axis:
    """One parameter axis: ``n`` evenly spaced values from ``lo`` to ``hi`` (n = 1: the value lo)."""

    name: str
    lo: float
    hi: float
    n: int

    @property
    def values(self) -> np.ndarray:
        """The n values, shape (n,), in the library's unit of the parameter."""
        return np.linspace(self.lo, self.hi, self.n) if self.n > 1 else np.array([self.lo])

    @property
    def step(self) -> float:
        return (self.hi - self.lo) / (self.n - 1) if self.n > 1 else 0.0

    def text(self) -> str:
        return f"{self.lo:g}:{self.hi:g}:{self.n}" if self.n > 1 else f"{self.lo:g}"

    def as_dict(self) -> dict:
        return {"name": self.name, "lo": self.lo, "hi": self.hi, "n": self.n}

    @classmethod
    def from_dict(cls, d: dict) -> "Axis":
        return cls(d["name"], float(d["lo"]), float(d["hi"]), int(d["n"]))


def parse_number(name: str, text: str, what: str, whole: str) -> float:
    """``text`` as a finite float, else CuspidalError naming the parameter (``what`` of ``whole``)."""
    s = text.strip()
    if not _NUMBER.fullmatch(s):
        raise CuspidalError(f"{name} range: {what} must be a number, got {text!r} in {whole!r}")
    x = float(s)
    if not math.isfinite(x):
        raise CuspidalError(f"{name} range: {what} must be finite (|x| < 1.8e308), got {text!r} in {whole!r}")
    return x


def is_number(text: str) -> bool:
    """Whether ``text`` is written as a (decimal) number."""
    return bool(_NUMBER.fullmatch(text))


def split_range(name: str, text: object, *, allow_single: bool) -> tuple[float, float, int]:
    """(lo, hi, n) of ``"LO:HI:N"`` (N >= 2, LO < HI) or, if ``allow_single``, of one value (lo, lo, 1).

    CuspidalError (one line naming the parameter) for anything else.
    """
    if not isinstance(text, str):
        raise CuspidalError(f"{name} range must be text LO:HI:N, got {text!r}")
    parts = text.strip().split(":")
    if len(parts) == 1:
        if not allow_single:
            raise CuspidalError(f"{name} range: expected LO:HI:N, got {text!r}")
        lo = parse_number(name, parts[0], "the value", text)
        return lo, lo, 1
    if len(parts) != 3:
        what = "LO:HI:N or a single value" if allow_single else "LO:HI:N"
        raise CuspidalError(f"{name} range: expected {what}, got {text!r}")
    lo = parse_number(name, parts[0], "LO", text)
    hi = parse_number(name, parts[1], "HI", text)
    if not _COUNT.fullmatch(parts[2].strip()):
        raise CuspidalError(f"{name} range: N must be an integer, got {parts[2]!r} in {text!r}")
    n = int(parts[2])
    if n < 2:
        raise CuspidalError(f"{name} range: N must be >= 2 in LO:HI:N, got {n} in {text!r}")
    if not lo < hi:
        raise CuspidalError(f"{name} range: LO must be < HI in LO:HI:N, got {text!r}")
    return lo, hi, n
