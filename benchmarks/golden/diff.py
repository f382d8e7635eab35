"""The comparison rule of the golden check: JSON values and arrays, golden against new.

JSON: every key of the golden must be in the new output with an equal value: ints, strings, bools and
null exactly (an int is not a float: ``1`` and ``1.0`` print differently), floats within
``rel`` / ``abs`` (|a - b| <= max(abs, rel * max(|a|, |b|)); NaN equals NaN, an infinity itself), lists
of the same length element by element. A key only in the new output is an *addition*: allowed if its
name is in ``allowed_additions`` (listed in the report either way), a difference otherwise.

Arrays: the same shape; integer, bool and string arrays equal; float arrays within the same
tolerance (NaN where the golden has NaN).

A :class:`Outcome` says whether the output is bit-identical, equal within the tolerance, or different
(with the first few differences, each with its path).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

#: Default tolerance of a float (relative and absolute): the issue's "within 1e-12 where floating-point order changes".
REL_TOL = 1e-12
ABS_TOL = 1e-12
#: Differences kept per output (the report shows the first few).
MAX_LISTED = 8


@dataclass
class Outcome:
    """The comparison of one output: ``identical`` (bit for bit), ``differences`` (path: what), the additions
    (allowed ones included), and the largest float deviation seen (absolute and relative)."""

    name: str
    identical: bool = True
    differences: list[str] = field(default_factory=list)
    n_differences: int = 0
    additions: list[str] = field(default_factory=list)
    max_abs: float = 0.0
    max_rel: float = 0.0
    compared: int = 0
    rel_tol: float = REL_TOL

    def differ(self, path: str, what: str) -> None:
        self.identical = False
        self.n_differences += 1
        if len(self.differences) < MAX_LISTED:
            self.differences.append(f"{path}: {what}")

    def not_bitwise(self, abs_err: float, rel_err: float) -> None:
        self.identical = False
        self.max_abs, self.max_rel = max(self.max_abs, abs_err), max(self.max_rel, rel_err)

    @property
    def ok(self) -> bool:
        return self.n_differences == 0

    def status(self) -> str:
        """'identical' (bit for bit), 'within <tol>' (floats moved, all within the tolerance), 'equal values'
        (the text differs, e.g. by an allowed addition, the values do not), or 'DIFFERS (n differences)'."""
        if not self.ok:
            return f"DIFFERS ({self.n_differences} differences)"
        if self.identical:
            return "identical"
        if self.max_abs > 0 or self.max_rel > 0:
            return f"within {self.rel_tol:g} (max abs {self.max_abs:.1e}, max rel {self.max_rel:.1e})"
        return "equal values (the text differs)"


def _float_close(a: float, b: float, rel: float, abs_: float) -> tuple[bool, float, float]:
    """(a and b agree within the tolerance, |a - b|, relative difference; 0 where both are below ``abs_``)."""
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b), 0.0, 0.0
    if math.isinf(a) or math.isinf(b):
        return a == b, 0.0, 0.0
    d = abs(a - b)
    scale = max(abs(a), abs(b))
    return d <= max(abs_, rel * scale), d, (d / scale if scale > abs_ else 0.0)


def _kind(x) -> str:
    if isinstance(x, bool) or x is None:
        return "bool/null"
    if isinstance(x, int):
        return "int"
    if isinstance(x, float):
        return "float"
    if isinstance(x, str):
        return "str"
    return type(x).__name__


def compare_json(golden, new, out: Outcome, path: str = "", *, allowed_additions: frozenset[str] = frozenset(),
                 rel: float = REL_TOL, abs_: float = ABS_TOL) -> None:
    """Compare two parsed JSON values (module docstring), recording into ``out``."""
    out.compared += 1
    if isinstance(golden, dict) and isinstance(new, dict):
        for k, v in golden.items():
            if k not in new:
                out.differ(f"{path}.{k}", "missing in the new output")
            else:
                compare_json(v, new[k], out, f"{path}.{k}", allowed_additions=allowed_additions, rel=rel, abs_=abs_)
        for k in new.keys() - golden.keys():
            out.additions.append(f"{path}.{k}")
            out.identical = False
            if k not in allowed_additions:
                out.differ(f"{path}.{k}", f"added (not in the allow-list): {_short(new[k])}")
        return
    if isinstance(golden, list) and isinstance(new, list):
        if len(golden) != len(new):
            out.differ(path, f"length {len(golden)} -> {len(new)}")
        for i, (g, n) in enumerate(zip(golden, new)):
            compare_json(g, n, out, f"{path}[{i}]", allowed_additions=allowed_additions, rel=rel, abs_=abs_)
        return
    if isinstance(golden, float) and isinstance(new, float):
        if golden == new and math.copysign(1.0, golden) == math.copysign(1.0, new):
            return
        close, d, r = _float_close(golden, new, rel, abs_)
        if close:
            out.not_bitwise(d, r)
        else:
            out.differ(path, f"{golden!r} -> {new!r} (abs {d:.3g}, rel {r:.3g})")
        return
    if _kind(golden) != _kind(new) or golden != new:
        out.differ(path, f"{_short(golden)} -> {_short(new)}")


def _short(x, n: int = 120) -> str:
    s = repr(x)
    return s if len(s) <= n else s[: n - 3] + "..."


def compare_lines(golden: str, new: str, out: Outcome, *, allowed_additions: frozenset[str], rel: float = REL_TOL,
                  abs_: float = ABS_TOL) -> None:
    """Compare two JSON Lines texts line by line (``out.identical`` stays True only if the texts are equal)."""
    g_lines, n_lines = golden.splitlines(), new.splitlines()
    if len(g_lines) != len(n_lines):
        out.differ("lines", f"{len(g_lines)} -> {len(n_lines)}")
    for i, (g, n) in enumerate(zip(g_lines, n_lines)):
        if g == n:
            continue
        out.identical = False
        try:
            gv, nv = json.loads(g), json.loads(n)
        except ValueError:
            out.differ(f"line {i + 1}", f"{_short(g)} -> {_short(n)}")
            continue
        compare_json(gv, nv, out, f"line {i + 1}", allowed_additions=allowed_additions, rel=rel, abs_=abs_)


def compare_arrays(golden: np.ndarray, new: np.ndarray, out: Outcome, path: str, *, rel: float = REL_TOL,
                   abs_: float = ABS_TOL) -> None:
    """Compare two arrays (module docstring), recording into ``out``."""
    out.compared += 1
    if golden.shape != new.shape:
        out.differ(path, f"shape {golden.shape} -> {new.shape}")
        return
    if golden.dtype.kind == "f" and new.dtype.kind == "f":
        if golden.dtype != new.dtype:
            out.differ(path, f"dtype {golden.dtype} -> {new.dtype}")
        if np.ascontiguousarray(golden).tobytes() == np.ascontiguousarray(new, dtype=golden.dtype).tobytes():
            return
        _float_arrays(golden, new.astype(golden.dtype), out, path, rel, abs_)
        return
    if golden.dtype.kind != new.dtype.kind or (golden.dtype.kind != "U" and golden.dtype != new.dtype):
        out.differ(path, f"dtype {golden.dtype} -> {new.dtype}")
    bad = golden != new
    if np.any(bad):
        idx = np.argwhere(bad)
        listed = ", ".join(f"{tuple(int(j) for j in i)}: {golden[tuple(i)]!r} -> {new[tuple(i)]!r}" for i in idx[:4])
        out.differ(path, f"{len(idx)} of {golden.size} elements differ ({listed})")


def _float_arrays(g: np.ndarray, n: np.ndarray, out: Outcome, path: str, rel: float, abs_: float) -> None:
    nan_g, nan_n = np.isnan(g), np.isnan(n)
    with np.errstate(invalid="ignore", over="ignore"):
        d = np.where(nan_g | nan_n, 0.0, np.abs(g - n))
        inf = np.isinf(g) | np.isinf(n)
        d = np.where(inf, np.where(g == n, 0.0, np.inf), d)
        scale = np.maximum(np.abs(np.where(inf | nan_g, 0.0, g)), np.abs(np.where(inf | nan_n, 0.0, n)))
        bad = (nan_g != nan_n) | (d > np.maximum(abs_, rel * scale))
        r = np.where(scale > abs_, d / np.where(scale > abs_, scale, 1.0), 0.0)
    if np.any(bad):
        idx = np.argwhere(bad)
        listed = ", ".join(f"{tuple(int(j) for j in i)}: {g[tuple(i)]!r} -> {n[tuple(i)]!r}" for i in idx[:4])
        out.differ(path, f"{len(idx)} of {g.size} values beyond tolerance ({listed})")
    else:
        out.not_bitwise(float(np.max(d)), float(np.max(r)))
