"""The separating surfaces C1..C4 and the cuspidality condition (paper, eqs. (2)-(7)).

All functions take the lengths in any unit (arrays broadcast) and are
homogeneous of degree 1, so they hold for every d2 > 0; with d2 = 1 they are
the paper's formulas. Writing s = d3^2 + r2^2 and

    A = sqrt((d3 + d2)^2 + r2^2),   B = sqrt((d3 - d2)^2 + r2^2)     (eq. (3))

* C1, eq. (2):  d4 = sqrt( (s - (s^2 - d2^2 (d3^2 - r2^2)) / (A B)) / 2 )
  (four equal IK solutions: the transition between domains 1 and 2).
  Eq. (2) as printed (d2 = 1) is correct; the general form printed in eq. (7),
  with ``-(d3^2 + r2^2) d2^2`` in place of ``-d2^2 (d3^2 - r2^2)``, is a typo
  (``docs/validation.md``). It is evaluated here in the equivalent form

      C1 = d2^2 |d3 r2| sqrt( 2 / (A B (s A B + s^2 - d2^2 (d3^2 - r2^2))) ),

  obtained by multiplying by the conjugate, which has no cancellation when
  C1 is small (r2 -> 0 with d3 > d2).
* C2, eq. (4):  d4 = d3 A / (d2 + d3)      (domains 2 | 3)
* C3, eq. (5):  d4 = d3 B / (d3 - d2), d3 > d2      (domains 3 | 4)
* C4, eq. (6):  d4 = d3 B / (d2 - d3), d3 < d2      (domains 3 | 5; the paper
  says 4 | 5, but domains 4 and 5 never touch: ``docs/validation.md``).

The domains, as established numerically (:mod:`kinematics.classification`):
1 below C1; 2 between C1 and C2; 3 above C2 and below C3 (d3 > d2) or C4
(d3 < d2); 4 above C3; 5 above C4. Condition (7): the manipulator is
cuspidal iff d4 > C1 and (d3 >= d2 or d4 < C4).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "surfaces",
    "c1",
    "c1_as_printed_in_eq7",
    "c2",
    "c3",
    "c4",
    "analytic_domain",
    "condition7",
    "TOL_ON_SURFACE",
]

#: |d4 - C| <= TOL_ON_SURFACE * C puts a design on surface C: no domain is assigned.
TOL_ON_SURFACE = 1e-9


def _f(*xs):
    return np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in xs))


def c1(d2, d3, r2):
    """C1, eq. (2) generalised to any d2, in the cancellation-free form above."""
    d2, d3, r2 = _f(d2, d3, r2)
    s = d3**2 + r2**2
    AB = np.hypot(d3 + d2, r2) * np.hypot(d3 - d2, r2)
    return d2**2 * np.abs(d3 * r2) * np.sqrt(2.0 / (AB * (s * AB + s**2 - d2**2 * (d3**2 - r2**2))))


def c1_as_printed_in_eq7(d2, d3, r2):
    """The C1 of eq. (7) exactly as printed (a typo, kept for the validation record)."""
    d2, d3, r2 = _f(d2, d3, r2)
    s = d3**2 + r2**2
    AB = np.hypot(d3 + d2, r2) * np.hypot(d3 - d2, r2)
    with np.errstate(invalid="ignore"):
        return np.sqrt(0.5 * (s - (s**2 - s * d2**2) / AB))


def c1_as_printed_in_eq2(d2, d3, r2):
    """The C1 of eq. (2) exactly as printed (d2 = 1), with d2 restored by homogeneity."""
    d2, d3, r2 = _f(d2, d3, r2)
    s = d3**2 + r2**2
    AB = np.hypot(d3 + d2, r2) * np.hypot(d3 - d2, r2)
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.maximum(0.5 * (s - (s**2 - d2**2 * d3**2 + d2**2 * r2**2) / AB), 0.0))


def c2(d2, d3, r2):
    """C2, eq. (4)."""
    d2, d3, r2 = _f(d2, d3, r2)
    return d3 * np.hypot(d3 + d2, r2) / (d2 + d3)


def c3(d2, d3, r2):
    """C3, eq. (5); NaN where d3 <= d2 (the surface does not exist there)."""
    d2, d3, r2 = _f(d2, d3, r2)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(d3 > d2, d3 * np.hypot(d3 - d2, r2) / (d3 - d2), np.nan)


def c4(d2, d3, r2):
    """C4, eq. (6); NaN where d3 >= d2."""
    d2, d3, r2 = _f(d2, d3, r2)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(d3 < d2, d3 * np.hypot(d3 - d2, r2) / (d2 - d3), np.nan)


def surfaces(d2, d3, r2) -> dict[str, np.ndarray]:
    """{'C1', 'C2', 'C3', 'C4'} -> arrays (NaN where a surface does not exist)."""
    return {"C1": c1(d2, d3, r2), "C2": c2(d2, d3, r2), "C3": c3(d2, d3, r2), "C4": c4(d2, d3, r2)}


def _on_surface(d4, S, tol):
    on = np.zeros(np.shape(d4), dtype="<U2")
    for name, val in S.items():
        hit = np.isfinite(val) & (np.abs(d4 - val) <= tol * val)
        on = np.where(hit & (on == ""), name, on)
    return on


def analytic_domain(d2, d3, d4, r2, tol: float = TOL_ON_SURFACE):
    """Domain 1..5 from the surfaces, and the surface a design lies on.

    Parameters
    ----------
    d2, d3, d4, r2 : array_like (broadcast), lengths in any unit; r2 != 0

    Returns
    -------
    domain : ndarray int, 1..5, or 0 where the design is on a surface or r2 = 0
    on_surface : ndarray str, 'C1'..'C4', 'r2' (r2 = 0: non-generic), or ''
    """
    d2, d3, d4, r2 = _f(d2, d3, d4, r2)
    S = surfaces(d2, d3, r2)
    dom = np.where(d4 < S["C1"], 1, np.where(d4 < S["C2"], 2, 3))
    dom = np.where((dom == 3) & (d3 > d2) & (d4 > S["C3"]), 4, dom)
    dom = np.where((dom == 3) & (d3 < d2) & (d4 > S["C4"]), 5, dom)
    on = _on_surface(d4, S, tol)
    on = np.where(r2 == 0, "r2", on)
    dom = np.where(on != "", 0, dom)
    return dom, on


def condition7(d2, d3, d4, r2):
    """Condition (7) with the corrected C1: True iff the design is cuspidal.

    d4 > C1 and (d3 >= d2 or d4 < d3 B / (d2 - d3)).
    """
    d2, d3, d4, r2 = _f(d2, d3, d4, r2)
    S = surfaces(d2, d3, r2)
    return (d4 > S["C1"]) & ((d3 >= d2) | (d4 < S["C4"]))
