"""Transitional: the two names that ``atlas/sweep.py`` and ``scenarios/_cli.py`` still import on main.

Both owners have moved off them on their branches (to ``cuspidal.cli.arguments``);
this module is deleted once those branches are merged. The command line itself uses
``arguments``, ``designs``, ``csv_rows``, ``batch`` and ``output``.
"""

from __future__ import annotations

import math

from kinematics import CuspidalError

from .arguments import OneLineParser

__all__ = ["OneLineParser", "parse_finite"]


def parse_finite(text: str, label: str) -> float:
    """float(text), or CuspidalError "<label> must be a number / finite, got '<text>'"."""
    try:
        x = float(text)
    except ValueError:
        raise CuspidalError(f"{label} must be a number, got {text!r}") from None
    if not math.isfinite(x):
        raise CuspidalError(f"{label} must be finite, got {text!r}")
    return x
