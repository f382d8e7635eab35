"""The ``cuspidal classify`` record of many designs at once (vectorised, no per-design solver call).

:func:`classify_records` gives, for row i, the same JSON object as
``classify(Design(d2=d2[i], d3=d3[i], d4=d4[i], r2=r2[i])).as_dict()`` by a
different route: the cusps are the zeros of the trigonometric cubic of
:mod:`kinematics.cusp_polynomial` (companion eigenvalues, sign checks and
Newton steps over all designs at once) instead of sampled brackets and Brent's
method per design. The two agree to 1e-9 (tests/kinematics/test_records.py).
"""

from __future__ import annotations

from contextlib import contextmanager
import gc

import numpy as np

from .domains import (CUSPIDAL_DOMAINS, domain_from_counts, r2_zero_max_iks, scaled_surfaces, supported_lengths,
                             surface_max_iks)
from .cusp_polynomial import cusp_roots
from .cusps import CUSP_OVERFLOW, DEFAULT_SAMPLES, four_solutions_somewhere
from .design import Design, supported_ratios
from .errors import CuspidalError, InvalidInputError
from .surfaces import analytic_domain, surfaces
from .threads import thread_map
from .validation import as_integer

__all__ = ["classify_records"]

#: Designs per task of the thread pool (numpy releases the GIL inside each task).
_CHUNK = 4096
_SLOTS = 6  # zeros of the trigonometric cubic: at most 6 cusp pairs


def _as_rows(name, a):
    try:
        arr = np.asarray(a, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a 1-D array of numbers") from None
    if arr.ndim != 1:
        raise InvalidInputError(f"{name} must be a 1-D array, got shape {arr.shape}")
    return arr


def classify_records(d2, d3, d4, r2, *, samples: int = DEFAULT_SAMPLES, workers: int | None = None) -> list[dict]:
    """The classification record of each design (row) of four 1-D arrays.

    Parameters
    ----------
    d2, d3, d4, r2 : array_like, shape (n,), lengths in any unit (one unit per row)
    samples : samples per curve of the four-solution margin (designs without cusps), as in
        :func:`kinematics.classification.classify`
    workers : threads (numpy releases the GIL); default: number of CPUs

    Returns
    -------
    list of n dicts: row i is ``classify(Design(d2=d2[i], ...)).as_dict()`` (same keys, the
    numbers to 1e-9 relative), or ``{"error": "<one line>"}`` for a row that cannot be
    classified (a length not finite or not > 0, a ratio outside
    :data:`kinematics.design.SUPPORTED_RATIOS`, a result beyond the float range); the other
    rows are unaffected.

    Raises
    ------
    InvalidInputError
        If the arrays are not 1-D numeric arrays of one length, or samples / workers are invalid.
    """
    d2, d3, d4, r2 = (_as_rows(k, v) for k, v in (("d2", d2), ("d3", d3), ("d4", d4), ("r2", r2)))
    if not d2.shape == d3.shape == d4.shape == r2.shape:
        raise InvalidInputError(f"d2, d3, d4, r2 must have one length, got {d2.size}, {d3.size}, {d4.size}, {r2.size}")
    samples = as_integer("samples", samples, minimum=16)
    nworkers = None if workers is None else as_integer("workers", workers, minimum=1)
    errors = _row_errors(d2, d3, d4, r2)
    good = np.flatnonzero([e is None for e in errors])
    parts = [good[i:i + _CHUNK] for i in range(0, good.size, _CHUNK)]

    def run(rows):
        return _classify_rows(d2[rows], d3[rows], d4[rows], r2[rows], samples)

    results = thread_map(run, parts, nworkers)
    out: list[dict] = [{"error": e} if e is not None else {} for e in errors]
    for rows, (records, errs) in zip(parts, results):
        for i, rec, err in zip(rows.tolist(), records, errs):
            out[i] = rec if err is None else {"error": err}
    return out


def _row_errors(d2, d3, d4, r2) -> list[str | None]:
    """One line per row that cannot be classified (the message of Design / classify), else None."""
    with np.errstate(all="ignore"):
        finite = np.isfinite(d2) & np.isfinite(d3) & np.isfinite(d4) & np.isfinite(r2)
        ok = finite & (d2 > 0) & (d3 > 0) & (d4 > 0) & supported_ratios(d2, d3, d4, r2)
    errors: list[str | None] = [None] * d2.size
    for i in np.flatnonzero(~ok).tolist():
        try:  # the same checks and messages as the single-design path
            supported_lengths(Design(d2=float(d2[i]), d3=float(d3[i]), d4=float(d4[i]), r2=float(r2[i])))
        except CuspidalError as exc:
            errors[i] = str(exc)
    return errors


def _domains(d3, d4, r2, samples):
    """(numeric domain, inner, outer, max_iks, CuspRoots) of normalised generic designs."""
    roots = cusp_roots(d3, d4, r2)
    iks = np.full(d3.shape, 4)
    none = np.flatnonzero(roots.inner + roots.outer == 0)
    if none.size:
        iks[none] = np.where(four_solutions_somewhere(d3[none], d4[none], r2[none], samples), 4, 2)
    return domain_from_counts(roots.inner, roots.outer, iks), iks, roots


def _classify_rows(d2, d3, d4, r2, samples):
    """Records of valid rows (finite, positive, supported ratios): (records, errors)."""
    n = d2.size
    with np.errstate(all="ignore"):
        dom_a, on_a = analytic_domain(d2, d3, d4, r2)
        S = surfaces(d2, d3, r2)
        x3, x4, y = d3 / d2, d4 / d2, r2 / d2
    # on a surface (from the parameters, as classify) or r2 = 0: no domain, no cusp count
    on_n = np.where(r2 == 0, "r2", on_a).astype("<U5")
    generic = np.flatnonzero(on_n == "")
    dom_n = np.zeros(n, dtype=int)
    iks = np.zeros(n, dtype=int)  # 0: null
    zero = np.flatnonzero(r2 == 0)
    iks[zero] = r2_zero_max_iks(d2[zero], d3[zero], d4[zero])
    for name in ("C1", "C2", "C3", "C4"):
        iks[on_n == name] = surface_max_iks(name) or 0
    inner = np.zeros(n, dtype=int)
    outer = np.zeros(n, dtype=int)
    theta2 = np.full((n, _SLOTS), np.nan)
    sigma = np.full((n, _SLOTS), np.nan)
    if generic.size:
        g3, g4, gy = x3[generic], x4[generic], y[generic]
        dom, k, roots = _domains(g3, g4, gy, samples)
        dom_n[generic], iks[generic] = dom, k
        inner[generic], outer[generic] = roots.inner, roots.outer
        theta2[generic], sigma[generic] = roots.theta2, roots.sigma
    rz, count = _cusp_points(x3, x4, y, theta2, sigma, d2)
    bad = np.zeros(n, dtype=bool)
    bad[np.repeat(np.arange(n), count)[~np.all(np.isfinite(rz), axis=1)]] = True
    bad |= np.any(np.isinf(np.stack(list(S.values()), axis=1)), axis=1)
    errors: list[str | None] = [None] * n
    for i in np.flatnonzero(bad).tolist():
        errors[i] = _error_of(d2[i], d3[i], d4[i], r2[i])
    return _build(d2, d3, d4, r2, dom_a, on_a, S, dom_n, on_n, inner, outer, iks, rz, count), errors


def _error_of(d2, d3, d4, r2) -> str:
    """The one-line reason of the single-design path for a row whose results overflow."""
    try:
        scaled_surfaces(d2, d3, r2)
    except CuspidalError as exc:
        return str(exc)
    return CUSP_OVERFLOW


def _cusp_points(x3, x4, y, theta2, sigma, d2):
    """(rho, z) of every cusp in the design's unit, in the order of find_cusps.

    Returns rz (m, 2) for the m cusps of all rows, row after row, and the count per row (n,).
    Order within a row: WS1 then WS2, each by theta2 over [-pi, pi) (the mirror of a cusp at
    theta2 is at -theta2). (rho, z) as :func:`kinematics.forward.half_section` of the
    normalised design with q = (0, theta2, theta3), times d2.
    """
    n = x3.size
    signed, branch = [], []
    for s in (-1.0, 1.0):
        t = np.where(sigma == s, theta2, np.nan)
        mirror = np.where((t > 0.0) & (t < np.pi), -t, np.nan)
        signed.append(np.sort(np.concatenate([mirror, t], axis=1), axis=1))  # NaN last
        branch.append(np.full((n, 2 * _SLOTS), s))
    t2, sg = np.concatenate(signed, axis=1), np.concatenate(branch, axis=1)
    used = np.isfinite(t2)
    rows = np.nonzero(used)[0]  # row-major: rows ascending, slots in order within a row
    t2, sg = t2[used], sg[used]
    X3, X4, Y = x3[rows], x4[rows], y[rows]
    with np.errstate(over="ignore"):
        c2 = np.cos(t2)
        a, b = 1.0 + c2 * X3, c2 * Y
        N = np.sqrt(a * a + b * b)
        theta3 = np.arctan2(sg * b / N, sg * a / N)
        A = X3 + np.cos(theta3) * X4
        u = 1.0 + c2 * A
        v = Y + np.sin(theta3) * X4
        rz = np.stack([np.hypot(u, v), -np.sin(t2) * A], axis=-1) * d2[rows, None]
    return rz, np.count_nonzero(used, axis=1)


def _nullable(values: np.ndarray, null: np.ndarray) -> list:
    """values.tolist() with None where null is True."""
    obj = values.astype(object)
    obj[null] = None
    return obj.tolist()


@contextmanager
def _collector_paused():
    """Pause the cyclic garbage collector while millions of small acyclic containers are made
    (it would scan them again and again: ~40 % of the time of building the records)."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def _build(d2, d3, d4, r2, dom_a, on_a, S, dom_n, on_n, inner, outer, iks, rz, count):
    """The dicts of Classification.as_dict, from columns (every field prepared vectorised: the loop
    only assembles)."""
    cuspidal = np.isin(np.arange(6), list(CUSPIDAL_DOMAINS))
    degenerate = on_n != ""  # on a surface (merging cusps) or r2 = 0 (not counted): counts null
    same = np.where(dom_a != 0, dom_a == dom_n, (dom_n == 0) & (on_a == on_n) & np.char.startswith(on_a, "C"))
    ends = np.cumsum(count).tolist()
    with _collector_paused():
        flat = rz.tolist()  # the cusps of all rows in order, as [rho, z] lists
        points = [None if deg else flat[p0:p1] for deg, p0, p1 in zip(degenerate.tolist(), [0] + ends[:-1], ends)]
        columns = (
            d2.tolist(), d3.tolist(), d4.tolist(), r2.tolist(),
            _nullable(dom_a, dom_a == 0), _nullable(cuspidal[dom_a], dom_a == 0),
            *(_nullable(v, np.isnan(v)) for v in S.values()), _nullable(on_a, on_a == ""),
            _nullable(dom_n, dom_n == 0), _nullable(cuspidal[dom_n], dom_n == 0), _nullable(on_n, on_n == ""),
            _nullable(inner, degenerate), _nullable(outer, degenerate), points, _nullable(iks, iks == 0),
            _nullable(same, on_a == "r2"),
        )
        return [{
            "design": {"d2": e2, "d3": e3, "d4": e4, "r2": er2},
            "analytic": {"domain": da, "cuspidal": ca, "surfaces": {"C1": c1, "C2": c2, "C3": c3, "C4": c4},
                         "on_surface": oa},
            "numeric": {"domain": dn, "cuspidal": cn, "on_surface": onn, "cusps": {"inner": ni, "outer": no},
                        "cusp_points": pts, "max_iks": k},
            "agree": ag,
        } for e2, e3, e4, er2, da, ca, c1, c2, c3, c4, oa, dn, cn, onn, ni, no, pts, k, ag in zip(*columns)]
