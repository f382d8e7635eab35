"""Numeric and analytic classification of designs into the paper's five domains.

The five cases (paper, Sec. III):

====== ================================ ========== ==========
domain cusps on WS1 / WS2               max IKS    cuspidal
====== ================================ ========== ==========
1      0 / 0                            2          no
2      4 / 0                            4          yes
3      2 / 0                            4          yes
4      2 / 2                            4          yes
5      0 / 0                            4          no
====== ================================ ========== ==========

The numeric domain comes from :func:`kinematics.cusps.count_cusps` alone;
the analytic one from :func:`kinematics.surfaces.analytic_domain`. A design
whose counts match no row is reported with numeric domain 0 ("unclassified"),
never forced into a domain.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
import os

import numpy as np

from .cusps import DEFAULT_SAMPLES, Cusp, count_cusps, find_cusps
from .design import Design, require_design
from .errors import InvalidInputError
from .surfaces import analytic_domain, surfaces

__all__ = [
    "CUSPIDAL_DOMAINS",
    "Classification",
    "BatchClassification",
    "classify",
    "classify_batch",
    "domain_from_counts",
    "locate_transition",
]

CUSPIDAL_DOMAINS = frozenset({2, 3, 4})
_TABLE = {(0, 0, 2): 1, (4, 0, 4): 2, (2, 0, 4): 3, (2, 2, 4): 4, (0, 0, 4): 5}


def domain_from_counts(inner, outer, max_iks) -> np.ndarray:
    """Numeric domain (1..5, or 0 if the counts match no case) from cusps and max IKS."""
    inner, outer, max_iks = np.broadcast_arrays(*(np.asarray(a, dtype=int) for a in (inner, outer, max_iks)))
    dom = np.zeros(inner.shape, dtype=int)
    for (i, o, m), d in _TABLE.items():
        dom = np.where((inner == i) & (outer == o) & (max_iks == m), d, dom)
    return dom


@dataclass(frozen=True)
class BatchClassification:
    """Classification of n designs; every field is an ndarray of shape (n,).

    analytic_domain / numeric_domain : int, 1..5 (0: on a surface / unclassified)
    on_surface : str, the surface a design lies on ('' if none; 'r2' for r2 = 0;
        'invalid' for a row with a non-finite or non-positive length)
    inner, outer : int, cusps on WS1 and WS2; max_iks : int, 2 or 4
    """

    analytic_domain: np.ndarray
    numeric_domain: np.ndarray
    on_surface: np.ndarray
    inner: np.ndarray
    outer: np.ndarray
    max_iks: np.ndarray

    @property
    def agree(self) -> np.ndarray:
        return self.analytic_domain == self.numeric_domain


def _as_lengths(d2, d3, d4, r2):
    try:
        arrs = np.broadcast_arrays(*(np.atleast_1d(np.asarray(a, dtype=float)) for a in (d2, d3, d4, r2)))
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"d2, d3, d4, r2 must be numeric arrays of one shape: {exc}") from None
    d2, d3, d4, r2 = (np.ascontiguousarray(a).ravel() for a in arrs)
    with np.errstate(invalid="ignore"):
        valid = (np.isfinite(d2) & np.isfinite(d3) & np.isfinite(d4) & np.isfinite(r2)
                 & (d2 > 0) & (d3 > 0) & (d4 > 0))
    return d2, d3, d4, r2, valid


def classify_batch(d2, d3, d4, r2, samples: int = DEFAULT_SAMPLES, workers: int | None = None,
                   chunk: int = 2048) -> BatchClassification:
    """Numeric and analytic classification of many designs.

    Parameters
    ----------
    d2, d3, d4, r2 : array_like, shape (n,) (broadcast), any consistent unit
    samples : samples of theta2 over [0, pi] per singular curve
    workers : threads (numpy releases the GIL); default: number of CPUs
    chunk : designs per task

    Returns
    -------
    BatchClassification. Designs with r2 = 0 (non-generic) get domain 0 in
    both classifications and on_surface 'r2'; rows with a length that is not
    finite, or d2, d3, d4 <= 0, get domain 0 and on_surface 'invalid' (the
    other rows are classified as usual).
    """
    d2, d3, d4, r2, valid = _as_lengths(d2, d3, d4, r2)
    n = d2.size
    with np.errstate(invalid="ignore", divide="ignore"):
        dom_a, on = analytic_domain(d2, d3, d4, r2)
    dom_a = np.where(valid, dom_a, 0)
    on = np.where(valid, on, "invalid").astype("<U7")
    inner = np.zeros(n, dtype=int)
    outer = np.zeros(n, dtype=int)
    iks = np.zeros(n, dtype=int)
    generic = np.flatnonzero(valid & (r2 != 0))
    e3, e4, er2 = d3[generic] / d2[generic], d4[generic] / d2[generic], r2[generic] / d2[generic]

    def run(lo: int) -> None:
        sl = slice(lo, lo + chunk)
        c = count_cusps(e3[sl], e4[sl], er2[sl], samples=samples)
        idx = generic[sl]
        inner[idx], outer[idx], iks[idx] = c.inner, c.outer, c.max_iks

    starts = range(0, generic.size, chunk)
    nworkers = workers or os.cpu_count() or 1
    if nworkers > 1 and generic.size > chunk:
        with ThreadPoolExecutor(nworkers) as pool:
            list(pool.map(run, starts))
    else:
        for lo in starts:
            run(lo)
    dom_n = domain_from_counts(inner, outer, iks)
    dom_n[~valid | (r2 == 0)] = 0
    return BatchClassification(analytic_domain=dom_a, numeric_domain=dom_n, on_surface=on,
                               inner=inner, outer=outer, max_iks=iks)


def locate_transition(d3: float, r2: float, lo: float, hi: float, *, steps: int = 60,
                      samples: int = DEFAULT_SAMPLES) -> float:
    """The d4 in (lo, hi) where the numeric domain changes, by bisection (normalised, d2 = 1).

    Uses the numeric classification only. The domains at ``lo`` and ``hi`` must
    differ; with several transitions in between, one of them is returned.

    Raises
    ------
    InvalidInputError
        If lo >= hi, or the numeric domain is the same at both ends.
    """
    if not (0 < lo < hi):
        raise InvalidInputError(f"expected 0 < lo < hi, got lo={lo}, hi={hi}")

    def domain(d4: float) -> int:
        c = count_cusps([d3], [d4], [r2], samples=samples)
        return int(domain_from_counts(c.inner, c.outer, c.max_iks)[0])

    at_lo = domain(lo)
    if domain(hi) == at_lo:
        raise InvalidInputError(f"the numeric domain is {at_lo} at both d4={lo} and d4={hi}")
    for _ in range(int(steps)):
        mid = 0.5 * (lo + hi)
        if domain(mid) == at_lo:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class Classification:
    """Full classification of one design (the ``cuspidal classify`` record)."""

    design: Design
    analytic_domain: int
    on_surface: str
    surfaces: dict[str, float | None]
    numeric_domain: int
    inner: int
    outer: int
    max_iks: int
    cusps: list[Cusp] = field(default_factory=list)

    @property
    def analytic_cuspidal(self) -> bool | None:
        return None if self.analytic_domain == 0 else self.analytic_domain in CUSPIDAL_DOMAINS

    @property
    def numeric_cuspidal(self) -> bool | None:
        return None if self.numeric_domain == 0 else self.numeric_domain in CUSPIDAL_DOMAINS

    @property
    def agree(self) -> bool:
        return self.analytic_domain == self.numeric_domain and self.analytic_domain != 0

    def as_dict(self) -> dict:
        """The JSON object of ``cuspidal classify --json``."""
        return {
            "design": self.design.as_dict(),
            "analytic": {
                "domain": self.analytic_domain or None,
                "cuspidal": self.analytic_cuspidal,
                "surfaces": self.surfaces,
                "on_surface": self.on_surface or None,
            },
            "numeric": {
                "domain": self.numeric_domain or None,
                "cuspidal": self.numeric_cuspidal,
                "cusps": {"inner": self.inner, "outer": self.outer},
                "cusp_points": [[c.rho, c.z] for c in self.cusps],
                "max_iks": self.max_iks,
            },
            "agree": self.agree,
        }


def classify(design: Design, samples: int = 1024) -> Classification:
    """Numeric and analytic classification of one design, with the cusp locations."""
    d2, d3, d4, r2 = require_design(design).lengths
    dom_a, on = analytic_domain(d2, d3, d4, r2)
    S = {k: (None if not np.isfinite(v) else float(v)) for k, v in surfaces(d2, d3, r2).items()}
    if r2 == 0:
        return Classification(design, 0, "r2", S, 0, 0, 0, 0, [])
    cusps = find_cusps(design, samples=samples)
    # counts from the located cusps, so that the record is self-consistent;
    # a cusp implies four IK solutions nearby, otherwise the margin decides
    inner = sum(cp.boundary == "WS1" for cp in cusps)
    outer = sum(cp.boundary == "WS2" for cp in cusps)
    if cusps:
        iks = 4
    else:
        nd = design.normalized()
        iks = int(count_cusps([nd.d3], [nd.d4], [nd.r2], samples=samples).max_iks[0])
    return Classification(
        design=design,
        analytic_domain=int(dom_a[0] if np.ndim(dom_a) else dom_a),
        on_surface=str(on[0] if np.ndim(on) else on),
        surfaces=S,
        numeric_domain=int(domain_from_counts(inner, outer, iks)),
        inner=inner,
        outer=outer,
        max_iks=iks,
        cusps=cusps,
    )
