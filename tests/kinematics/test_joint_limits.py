"""Joint limits (issue 17): the chain document's ``"limits"``, the mapping into a limit interval, and the IK
solutions within a limit box (kinematics.manipulator.limits), checked against forward kinematics and a brute
enumeration of the 2 pi shifts."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import Design
from kinematics.chains import chain_document, parse_chain_document
from kinematics.errors import InvalidInputError
from kinematics.manipulator import (TOL_LIMITS, JointLimits, as_manipulator, ik_within_limits, into_limits,
                                    limits_from_pairs, limits_pairs)

#: |FK(q) - p| of a kept IK solution, relative to the reach (kinematics.ik_roots.TOL_FK is 1e-9).
TOL_POINT = 1e-8
#: The seed's Fig. 2a design (cuspidal, four IK solutions in its inner region).
FIG2A = Design(d2=1.0, d3=2.0, d4=1.5, r2=1.0)
BOX = [[-1.0, 2.0], None, [0.5, 4.0]]


def _points(n: int, seed: int = 3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    m = as_manipulator(FIG2A)
    return m.forward(rng.uniform(-np.pi, np.pi, (n, 3)))


def _brute_inside(q: np.ndarray, pairs: list) -> bool:
    """Some q_j + 2 pi k (k in -3..3) within [lo - TOL, hi + TOL] for every limited joint."""
    for j, p in enumerate(pairs):
        if p is None:
            continue
        shifts = q[j] + 2 * np.pi * np.arange(-3, 4)
        if not np.any((shifts >= p[0] - TOL_LIMITS) & (shifts <= p[1] + TOL_LIMITS)):
            return False
    return True


def test_document_limits_round_trip():
    doc = {"convention": "poe", "H": [[0, 0, 1], [0, 1, 0], [1, 0, 0]],
           "P": [[0, 0, 0], [1, 0, 0], [0, 0, 2], [1, 0, 0]]}
    given, chain, _ = parse_chain_document({**doc, "limits": BOX})
    assert given["limits"] == BOX
    written = chain_document(chain, limits=given["limits"])
    again, chain2, unit2 = parse_chain_document(written)
    assert again["limits"] == BOX
    np.testing.assert_array_equal(np.asarray(chain2.P) * unit2, np.asarray(chain.P))  # the written numbers
    plain, _, _ = parse_chain_document(doc)
    assert "limits" not in plain


@pytest.mark.parametrize("bad", [[[0, 1], None], [[1.0, 1.0], None, None], [[2.0, 1.0], None, None],
                                 [[0, 1], None, [0, 90]], [[0, 1], None, "x"], [[0, 1, 2], None, None], "none"])
def test_document_bad_limits_refused(bad):
    doc = {"convention": "mdh", "joints": [{"alpha": 0, "d": 0, "r": 0, "theta_offset": 0}] * 3, "point": [1, 0, 0]}
    with pytest.raises(InvalidInputError):
        parse_chain_document({**doc, "limits": bad})


def test_pairs_round_trip_and_all_free_is_none():
    assert limits_pairs(limits_from_pairs(BOX)) == BOX
    assert limits_from_pairs([None, None, None]) is None
    assert limits_pairs(None) is None


def test_into_limits_same_configuration_inside_interval():
    limits = limits_from_pairs(BOX)
    q = np.random.default_rng(0).uniform(-3 * np.pi, 3 * np.pi, (2000, 3))
    mapped, inside = into_limits(q, limits)
    np.testing.assert_allclose(np.cos(mapped), np.cos(q), atol=1e-12)
    np.testing.assert_allclose(np.sin(mapped), np.sin(q), atol=1e-12)
    np.testing.assert_array_equal(mapped[:, 1], q[:, 1])  # a free joint is unchanged
    assert np.all(limits_from_pairs([[p[0] - TOL_LIMITS, p[1] + TOL_LIMITS] if p else None for p in BOX])
                  .contains(mapped[inside]))
    assert inside.tolist() == [_brute_inside(row, BOX) for row in q]
    already = limits.contains(q)
    np.testing.assert_array_equal(mapped[already], q[already])  # inside already: bit for bit


def test_ik_within_limits_against_fk_and_brute_force():
    m = as_manipulator(FIG2A)
    pts = _points(300)
    full = m.inverse(pts)
    limited = ik_within_limits(m, pts, limits_from_pairs(BOX))
    s = limited.solutions
    np.testing.assert_array_equal(s.count + limited.cut, full.count)
    for i in range(len(pts)):
        kept = s.q[i][s.multiplicity[i] > 0]
        assert len(kept) == s.count[i]
        expected = sum(_brute_inside(q, BOX) for q in full.q[i][full.multiplicity[i] > 0])
        assert len(kept) == expected
        if len(kept):
            assert np.max(np.linalg.norm(m.forward(kept) - pts[i], axis=-1)) <= TOL_POINT * 4.5
            lo = np.array([p[0] if p else -np.inf for p in BOX]) - TOL_LIMITS
            hi = np.array([p[1] if p else np.inf for p in BOX]) + TOL_LIMITS
            assert np.all((kept >= lo) & (kept <= hi))
    assert limited.cut.sum() > 0 and s.count.sum() > 0  # the box cuts some and keeps some


def test_ik_without_limits_is_inverse():
    m = as_manipulator(FIG2A)
    pts = _points(50)
    full, limited = m.inverse(pts), ik_within_limits(m, pts)
    np.testing.assert_array_equal(limited.solutions.q, full.q)
    np.testing.assert_array_equal(limited.solutions.count, full.count)
    assert not limited.cut.any()


def test_ik_uses_the_manipulators_own_limits():
    from kinematics.manipulator import OrthogonalManipulator

    limits = limits_from_pairs(BOX)
    m = OrthogonalManipulator(design=FIG2A, limits=limits)
    pts = _points(40)
    a, b = ik_within_limits(m, pts), ik_within_limits(as_manipulator(FIG2A), pts, limits)
    np.testing.assert_array_equal(a.solutions.q, b.solutions.q)
    np.testing.assert_array_equal(a.cut, b.cut)
    assert isinstance(m.limits, JointLimits)
