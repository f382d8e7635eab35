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

On a surface both verdicts are null. Whether a design lies on a surface is one
decision from the parameters, |d4 - C| <= TOL_ON_SURFACE C
(:func:`kinematics.surfaces.analytic_domain`), taken once and used by both sides and
by every path (single design, batch): there the cusps are degenerate (two of them
merge), so the numeric domain, the cusp counts and points are null and the numeric
side names the same surface. Off the surfaces the numeric domain comes from the cusp
counts alone and is compared with the analytic one. ``agree`` is true for the same
domain, or for both null on the same surface; null for r2 = 0.

**r2 = 0** (non-generic: S1 and S2 meet) has no domain and no cusp count (null on both
sides), but a well-defined largest number of IK solutions over the points with finitely
many solutions (:func:`r2_zero_max_iks`): 4 where d4 > C1, 2 where d4 < C1, with C1 the
limit r2 -> 0 of eq. (2) (d3 if d3 < d2, 0 if d3 > d2); null within TOL_ON_SURFACE of
C1 and for |d3 - d2| <= TOL_ON_SURFACE d2, where the IK polynomial drops its degree
(checked by inverse kinematics at sampled points: tests/kinematics/test_r2_zero.py).

:func:`classify` (one design: sampled brackets, Brent's method) and
:func:`classify_records` (many designs: :mod:`kinematics.records`) give the
same records by different routes. Both refuse designs whose ratios are outside
:data:`kinematics.design.SUPPORTED_RATIOS` or whose results do not fit in
float64 in the design's unit.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._arrays import design_columns
from .cusps import DEFAULT_SAMPLES, Cusp, count_cusps, find_cusps
from .design import Design, supported_ratios
from .domains import (CUSPIDAL_DOMAINS, TRANSITIONS, agree, domain_from_counts, r2_zero_max_iks, scaled_surfaces,
                      supported_lengths, surface_max_iks, transition_name)
from .errors import InvalidInputError
from .records import classify_records
from .surfaces import analytic_domain
from .threads import run_chunks

__all__ = [
    "CUSPIDAL_DOMAINS",
    "Classification",
    "BatchClassification",
    "classify",
    "classify_batch",
    "classify_records",
    "transition_name",
    "TRANSITIONS",
    "domain_from_counts",
    "locate_transition",
    "r2_zero_max_iks",
    "surface_max_iks",
]

@dataclass(frozen=True)
class BatchClassification:
    """Classification of n designs; every field is an ndarray of shape (n,).

    analytic_domain / numeric_domain : int, 1..5 (0: on a surface / unclassified)
    on_surface : str, the surface a design lies on ('' if none; 'r2' for r2 = 0;
        'invalid' for a row with a non-finite or non-positive length; 'range' for a row
        whose ratios are outside :data:`kinematics.design.SUPPORTED_RATIOS`)
    inner, outer : int, cusps on WS1 and WS2; max_iks : int, 2 or 4 (0: null, see r2_zero_max_iks)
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
    both classifications, on_surface 'r2' and max_iks :func:`r2_zero_max_iks`; rows with a length that is not
    finite, or d2, d3, d4 <= 0, get domain 0 and on_surface 'invalid' (the
    other rows are classified as usual).
    """
    d2, d3, d4, r2, valid = design_columns(d2, d3, d4, r2)
    n = d2.size
    with np.errstate(all="ignore"):
        dom_a, on = analytic_domain(d2, d3, d4, r2)
        supported = supported_ratios(d2, d3, d4, r2)
    on = np.where(valid, np.where(supported, on, "range"), "invalid").astype("<U7")
    valid &= supported
    dom_a = np.where(valid, dom_a, 0)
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

    run_chunks(run, generic.size, chunk, workers)
    dom_n = domain_from_counts(inner, outer, iks)
    dom_n[~valid | (r2 == 0)] = 0
    zero = np.flatnonzero(valid & (r2 == 0))
    iks[zero] = r2_zero_max_iks(d2[zero], d3[zero], d4[zero])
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
    """Full classification of one design (the ``cuspidal classify`` record).

    numeric_on_surface : '' or the surface the design lies on ('C1'..'C4', the same decision
    as ``on_surface``, see :func:`classify`), or 'r2' (r2 = 0); there the numeric domain is 0
    (null), the cusps are degenerate or not counted (inner and outer None, cusps empty,
    ``cusp_points`` null in :meth:`as_dict`) and max_iks may be None (undecided).
    """

    design: Design
    analytic_domain: int
    on_surface: str
    surfaces: dict[str, float | None]
    numeric_domain: int
    inner: int | None
    outer: int | None
    max_iks: int | None
    cusps: list[Cusp] = field(default_factory=list)
    numeric_on_surface: str = ""

    @property
    def analytic_cuspidal(self) -> bool | None:
        return None if self.analytic_domain == 0 else self.analytic_domain in CUSPIDAL_DOMAINS

    @property
    def numeric_cuspidal(self) -> bool | None:
        return None if self.numeric_domain == 0 else self.numeric_domain in CUSPIDAL_DOMAINS

    @property
    def agree(self) -> bool | None:
        """Same domain, or both on the same surface C1..C4; None for r2 = 0 (no domain on either side)."""
        return agree(self.analytic_domain, self.on_surface, self.numeric_domain, self.numeric_on_surface)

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
                "on_surface": self.numeric_on_surface or None,
                "cusps": {"inner": self.inner, "outer": self.outer},
                "cusp_points": None if self.inner is None else [[c.rho, c.z] for c in self.cusps],
                "max_iks": self.max_iks,
            },
            "agree": self.agree,
        }


def classify(design: Design, samples: int = DEFAULT_SAMPLES) -> Classification:
    """Numeric and analytic classification of one design, with the cusp locations.

    The numeric domain comes from the cusps (:func:`kinematics.cusps.find_cusps`,
    count_cusps) alone. A design on a surface (|d4 - C| <= TOL_ON_SURFACE C, decided once
    from the parameters by :func:`kinematics.surfaces.analytic_domain`, as in
    :func:`kinematics.records.classify_records`) gets the explicit null verdict on both
    sides: numeric domain 0, ``numeric_on_surface`` the same surface, no cusp counts (two
    cusps merge there), max_iks :func:`surface_max_iks`. r2 = 0: see the module docstring.

    Parameters
    ----------
    design : Design, ratios d3/d2, d4/d2, |r2|/d2 in :data:`kinematics.design.SUPPORTED_RATIOS`
    samples : samples per singular curve over theta2 in [0, pi] (and as many over theta3)

    Raises
    ------
    InvalidDesignError
        A ratio outside the supported range, or a result (surface, cusp location) beyond
        the float range in the design's unit.
    """
    d2, d3, d4, r2 = supported_lengths(design)
    dom_a, on = analytic_domain(d2, d3, d4, r2)
    S = scaled_surfaces(d2, d3, r2)
    if r2 == 0:
        iks = int(r2_zero_max_iks(d2, d3, d4))
        return Classification(design, 0, "r2", S, 0, None, None, iks or None, [], "r2")
    on = str(on[()])
    if on:
        return Classification(design, 0, on, S, 0, None, None, surface_max_iks(on), [], on)
    cusps = find_cusps(design, samples=samples)
    # counts from the located cusps, so that the record is self-consistent;
    # a cusp implies four IK solutions nearby, otherwise the margin decides
    inner = sum(cp.boundary == "WS1" for cp in cusps)
    outer = sum(cp.boundary == "WS2" for cp in cusps)
    nd = design.normalized()
    iks = 4 if cusps else int(count_cusps([nd.d3], [nd.d4], [nd.r2], samples=samples).max_iks[0])
    dom_n = int(domain_from_counts(inner, outer, iks))
    return Classification(
        design=design,
        analytic_domain=int(dom_a[()]),
        on_surface="",
        surfaces=S,
        numeric_domain=dom_n,
        inner=inner,
        outer=outer,
        max_iks=iks,
        cusps=cusps,
        numeric_on_surface="",
    )

