"""Exception tree of the toolkit.

Every error raised at a public boundary derives from :class:`CuspidalError`;
the ones caused by bad input also derive from :class:`ValueError`, so callers
that only know the standard library can still catch them.
"""

from __future__ import annotations


class CuspidalError(Exception):
    """Base class of every error raised by this toolkit."""


class InvalidDesignError(CuspidalError, ValueError):
    """A design parameter is missing, not a number, not finite or out of range."""


class InvalidInputError(CuspidalError, ValueError):
    """An array argument has the wrong shape, or holds NaN or infinite values."""


class UnreachablePointError(CuspidalError, ValueError):
    """The requested operation point lies outside the workspace."""


class DegenerateDesignError(CuspidalError, ValueError):
    """The design is non-generic (e.g. r2 = 0) and the requested result is undefined."""
