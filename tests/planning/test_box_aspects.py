"""Aspects inside a joint-limit box (planning.box_aspects, issue 17), checked against an independent flood fill of
det(J)'s sign on a finer grid of another step (the manipulator's own det, scipy's 4-connected labelling, a seam
joined by hand on a free joint only), and the oracle within limits where the box splits a torus aspect."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from kinematics import Design
from kinematics.chains import CATALOGUE
from kinematics.errors import InvalidInputError
from kinematics.manipulator import TOL_LIMITS, as_manipulator, ik_within_limits, limits_from_pairs
from planning.aspects import label_aspects
from planning.box_aspects import MAX_TURNS, box_aspects, box_lifts
from planning.oracle import cuspidality_oracle

FIG2A = Design(d2=1.0, d3=2.0, d4=1.5, r2=1.0)
#: q3 in [-2.9, 1.0]: no cusp of Fig. 2a inside (cusps at q3 = 1.159, -3.001); the box cuts both torus aspects.
SPLIT = [None, None, [-2.9, 1.0]]
NARROW = [[-0.3, 0.3], [-0.3, 0.3], [-0.3, 0.3]]
#: Grid points per 2 pi of the independent flood fill (another step than the labeller's 256).
FLOOD_N = 401
#: Flood-fill components smaller than this fraction of the box are specks at crossings of singular curves.
MIN_FRACTION = 1e-3
#: |det| (design unit^3) above which a point's nearest flood-fill grid point is in its component (far from det = 0
#: compared with the gradient bound times the flood grid's half-diagonal).
SAFE_DET = 0.2


def _flood(system, pairs, n=FLOOD_N):
    """(labels (m2, m3) with 0 for specks and det = 0, count, grid axes) of det's sign in the (q2, q3) box."""
    m = as_manipulator(system)
    axes, periodic = [], []
    for p in pairs[1:]:
        if p is None:
            axes.append(-np.pi + 2 * np.pi * np.arange(n) / n)
            periodic.append(True)
        else:
            axes.append(np.linspace(p[0], p[1], int(np.ceil((p[1] - p[0]) * n / (2 * np.pi))) + 1))
            periodic.append(False)
    T2, T3 = np.meshgrid(*axes, indexing="ij")
    S = np.sign(m.det(np.stack([np.zeros_like(T2), T2, T3], axis=-1)))
    lp, n_pos = ndimage.label(S > 0)
    ln, _ = ndimage.label(S < 0)
    lab = np.where(lp > 0, lp, np.where(ln > 0, ln + n_pos, 0))
    parent = np.arange(lab.max() + 1)

    def find(x):
        while parent[x] != x:
            x = parent[x]
        return x

    for axis, per in enumerate(periodic):
        if per:
            a, b = np.take(lab, 0, axis=axis), np.take(lab, -1, axis=axis)
            join = (a > 0) & (b > 0) & (np.take(S, 0, axis=axis) == np.take(S, -1, axis=axis))
            for u, v in zip(a[join], b[join]):
                parent[find(u)] = find(v)
    roots = np.array([find(x) for x in range(lab.max() + 1)])
    lab = roots[lab]
    sizes = np.bincount(lab.ravel())
    big = np.flatnonzero(sizes >= MIN_FRACTION * lab.size)
    big = big[big > 0]
    remap = np.zeros(lab.max() + 1, dtype=int)
    remap[big] = np.arange(1, big.size + 1)
    return remap[lab], big.size, axes, periodic


def _flood_label(q, flood):
    lab, _, axes, periodic = flood
    idx = []
    for a in (0, 1):
        v, ax = q[:, 1 + a], axes[a]
        if periodic[a]:
            v = (v + np.pi) % (2 * np.pi) - np.pi
        i = np.abs(v[:, None] - ax[None, :])
        if periodic[a]:
            i = np.minimum(i, 2 * np.pi - i)
        idx.append(np.argmin(i, axis=1))
    return lab[idx[0], idx[1]]


def _agree(system, pairs, q):
    """The box labels of q (k, 3) inside the box, far from det = 0, are a bijection with the flood fill's."""
    b = box_aspects(system, limits_from_pairs(pairs))
    flood = _flood(system, pairs)
    q = q[np.abs(as_manipulator(system).det(q)) > SAFE_DET]
    ours, theirs = b.aspect_of(q), _flood_label(q, flood)
    assert np.all(ours > 0) and np.all(theirs > 0)
    pairs_seen = set(zip(ours.tolist(), theirs.tolist()))
    assert len({p[0] for p in pairs_seen}) == len(pairs_seen) == len({p[1] for p in pairs_seen})
    return b, flood


def _uniform(pairs, k, seed):
    lo = np.array([-np.pi if p is None else p[0] for p in pairs])
    hi = np.array([np.pi if p is None else p[1] for p in pairs])
    return np.random.default_rng(seed).uniform(lo, hi, (k, 3))


@pytest.mark.parametrize("system", [FIG2A, CATALOGUE["elias-wen-cuspidal-3r"].chain, CATALOGUE["abb-irb140"].chain])
def test_free_limits_give_the_torus_aspects(system):
    torus = label_aspects(system)
    for pairs in (None, [[-1.0, 1.0], None, None]):
        b = box_aspects(system, None if pairs is None else limits_from_pairs(pairs))
        assert b.count == torus.count and b.periodic == (True, True)
        # the same grid: the labels are the torus labels renamed
        both = (b.labels > 0) & (torus.labels > 0)
        seen = set(zip(b.labels[both].tolist(), torus.labels[both].tolist()))
        assert len(seen) == b.count


def test_a_box_inside_one_aspect_has_one():
    b = box_aspects(FIG2A, limits_from_pairs(NARROW))
    q = _uniform(NARROW, 4000, 1)
    s = np.sign(as_manipulator(FIG2A).det(q))
    assert np.all(s == s[0])  # independently: one sign over the box
    assert b.count == 1 and np.all(b.aspect_of(q) == 1)


def test_a_box_that_cuts_the_torus_aspects_against_a_flood_fill():
    torus = label_aspects(FIG2A)
    q = _uniform(SPLIT, 3000, 2)
    b, flood = _agree(FIG2A, SPLIT, q)
    assert b.count == flood[1] == 4 and torus.count == 2
    assert _flood(FIG2A, SPLIT, n=613)[1] == b.count  # a third resolution
    # the box splits a torus aspect: two box aspects within one torus aspect
    lab, tor = b.aspect_of(q), torus.aspect_of(q)
    split = {t for t in set(tor.tolist()) if len(set(lab[tor == t].tolist()) - {0}) > 1}
    assert split


def test_joint_one_limits_never_split_an_aspect():
    free1, lim1 = SPLIT, [[-0.5, 0.5]] + SPLIT[1:]
    a, b = box_aspects(FIG2A, limits_from_pairs(free1)), box_aspects(FIG2A, limits_from_pairs(lim1))
    assert a.count == b.count and np.array_equal(a.labels, b.labels)
    q = _uniform(lim1, 500, 3)
    moved = q.copy()
    moved[:, 0] = np.random.default_rng(4).uniform(-0.5, 0.5, 500)  # any q1 inside joint 1's interval
    assert np.array_equal(b.aspect_of(q), b.aspect_of(moved))
    moved[:, 0] = 2.0  # outside joint 1's interval (and its 2 pi shifts)
    assert np.all(b.aspect_of(moved) == -1)


def test_lifts_of_an_interval_wider_than_two_pi():
    pairs = [None, [-4.0, 4.0], [-2.9, 1.0]]
    limits = limits_from_pairs(pairs)
    q = _uniform([None, None, [-2.9, 1.0]], 600, 5)
    L = box_lifts(q, limits)
    # independently: every q2 + 2 pi k inside [-4, 4], k in -3..3
    k = np.arange(-3, 4)
    cand = q[:, 1, None] + 2 * np.pi * k[None, :]
    want = np.sum((cand >= -4.0 - TOL_LIMITS) & (cand <= 4.0 + TOL_LIMITS), axis=1)
    assert np.array_equal(np.sum(~np.isnan(L[..., 1]), axis=1), want) and np.any(want == 2)
    lifted = L.reshape(-1, 3)
    lifted = lifted[~np.isnan(lifted[:, 0])]
    assert np.all(limits.contains(np.clip(lifted, limits.lower, limits.upper)))
    assert np.allclose(np.cos(lifted[:, 1]), np.cos(np.repeat(q, L.shape[1], axis=0)[~np.isnan(L.reshape(-1, 3)[:, 0]), 1]))
    b, _ = _agree(FIG2A, pairs, lifted)  # each lift labelled as its own point of the box
    labs = b.aspect_of(L)
    two = ~np.isnan(L[:, 1, 0])
    assert np.all(labs[~two, 1] == -1)
    assert np.any(labs[two, 0] != labs[two, 1])  # lifts of one configuration in two box aspects


def test_batch_equals_single_and_outside_is_minus_one():
    b = box_aspects(FIG2A, limits_from_pairs(SPLIT))
    q = _uniform(SPLIT, 40, 6)
    q[3] = np.nan
    q[5, 2] = 2.0  # outside [-2.9, 1.0] and its shifts
    batch = b.aspect_of(q)
    assert batch[3] == -1 and batch[5] == -1
    assert np.array_equal(batch, [int(b.aspect_of(x)) for x in q])
    assert np.array_equal(b.aspect_of(q.reshape(4, 10, 3)), batch.reshape(4, 10))


def test_bad_limits_are_one_clear_error():
    with pytest.raises(InvalidInputError):
        box_aspects(FIG2A, limits_from_pairs([None, [0.0, 2 * np.pi * MAX_TURNS + 0.1], None]))
    with pytest.raises(InvalidInputError):
        box_aspects(FIG2A, [[0, 1]] * 3)
    assert box_aspects(FIG2A, limits_from_pairs([None, [0.0, 2 * np.pi * MAX_TURNS], None])).count > 0


#: q2 in [-4, 4] (wider than 2 pi: some configurations have two representatives) and SPLIT's q3.
LIFTED = [None, [-4.0, 4.0], [-2.9, 1.0]]


@pytest.mark.parametrize("pairs, count", [(SPLIT, 4), (LIFTED, 5)])
def test_oracle_proves_noncuspidal_where_the_box_splits_a_torus_aspect(pairs, count):
    r = cuspidality_oracle(FIG2A, limits=pairs)
    assert cuspidality_oracle(FIG2A).verdict == "cuspidal"
    assert r.verdict == "noncuspidal" and r.witness is None
    ev = r.evidence
    assert ev["limits"]["cusps_inside"] == 0 and ev["limits"]["aspects_in_box"] == count
    assert ev["sample"]["same_sign_pairs"] > 0 and ev["sample"]["points_with_two_solutions_in_one_aspect"] == 0


@pytest.mark.parametrize("pairs", [SPLIT, LIFTED])
def test_no_two_same_sign_solutions_in_one_flood_component(pairs):
    """The verdict's premise, independently: dense configurations in the box; for every two IK solutions inside it
    with one sign of det(J), every representative of one and every representative of the other lie in two components
    of the flood fill; and some such pairs lie in one torus aspect (the torus evidence could not tell them apart)."""
    m, limits = as_manipulator(FIG2A), limits_from_pairs(pairs)
    flood, torus = _flood(FIG2A, pairs), label_aspects(FIG2A)
    ik = ik_within_limits(m, m.forward(_uniform(pairs, 3000, 7)), limits).solutions
    same_torus = 0
    for i in np.flatnonzero(ik.count >= 2):
        q = ik.q[i, :ik.count[i]]
        s, t, lifts = np.sign(m.det(q)), torus.aspect_of(q), box_lifts(q, limits)
        for a in range(len(q)):
            for c in range(a + 1, len(q)):
                if s[a] == s[c] and min(abs(m.det(q[[a, c]]))) > SAFE_DET:
                    fa, fc = (_flood_label(x[~np.isnan(x[:, 0])], flood) for x in (lifts[a], lifts[c]))
                    assert not set(fa.tolist()) & set(fc.tolist())
                    same_torus += t[a] == t[c]
    assert same_torus > 0


def test_an_interval_too_wide_to_label_falls_back_on_the_torus_aspects():
    """Joint 2 over 30 rad (more than MAX_TURNS turns): the oracle still answers, on the torus aspects (a box aspect
    lies in one torus aspect, so that can only make it 'inconclusive'), and says so."""
    r = cuspidality_oracle(FIG2A, limits=[None, [0.0, 30.0], [-2.9, 1.0]])
    assert r.evidence["limits"]["aspects_in_box"] is None
    assert r.verdict == "inconclusive"  # seed 0: same-sign pairs in one torus aspect, which the box may split
