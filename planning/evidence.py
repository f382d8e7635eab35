"""Evidence about posture changes from a seeded sample of workspace points.

:func:`sample_evidence` draws configurations uniformly (seeded) on the joint
torus, takes their points (so every point is reachable, each point drawn with
the density of the joint-space measure), computes every IK solution of each
point and the aspect of each solution (:meth:`planning.aspects.AspectMap.aspect_of`).
A point with two IK solutions in one aspect is the signature of a posture
change; pairs of solutions with the same sign of det(J) in different aspects
are what a planner may try to join, and must fail to
(:func:`gather_evidence`, used by :func:`planning.oracle.cuspidality_oracle`;
the scenarios draw the same sample).
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass

import numpy as np

from kinematics.validation import as_integer

from .aspects import AspectMap
from .budget import OracleBudget
from .model import as_model
from .separation import separated
from .witness import SearchStats, Witness, plan_pair

__all__ = ["AspectEvidence", "SampleSummary", "gather_evidence", "sample_evidence"]


@dataclass(frozen=True)
class AspectEvidence:
    """Seeded workspace points and how their IK solutions fall into the aspects (m points).

    points : ndarray (m, 3), design unit; section : ndarray (m, 2), their (rho, z) (a chain's: in the
        joint-1 coordinates, :meth:`planning.mdh_model.ChainModel.section`)
    solutions : ndarray (m,) int, IK counts; q : ndarray (m, 4, 3) rad, the solutions (NaN rows unused)
    labels : ndarray (m, 4) int, aspect of each solution (0: unresolved or unused)
    max_per_aspect : ndarray (m,) int, largest number of solutions of one point in one aspect
    unresolved : int, solutions whose aspect could not be certified (label 0)
    same_sign_pairs : list of (point i, solution a, solution b), a < b, with the same nonzero sign of
        det(J) (points with a continuum of solutions excluded)
    """

    points: np.ndarray
    section: np.ndarray
    solutions: np.ndarray
    q: np.ndarray
    labels: np.ndarray
    max_per_aspect: np.ndarray
    unresolved: int
    same_sign_pairs: list[tuple[int, int, int]]

    @property
    def shared(self) -> int:
        """Points with two IK solutions in one aspect."""
        return int(np.count_nonzero(self.max_per_aspect > 1))


def _per_point(labels: np.ndarray, signs: np.ndarray, counts: np.ndarray, continuum: np.ndarray) -> tuple:
    """(max_per_aspect (m,), same_sign_pairs) of the solutions' labels and signs (m, 4) (the first counts[i] of
    row i used), over all points at once: the largest number of a point's solutions with one nonzero label, and
    the pairs (i, a, b), a < b, of one nonzero sign at a point that is not a continuum, in the order of i, a, b."""
    used = np.arange(labels.shape[1])[None, :] < counts[:, None]
    lab = np.where(used & (labels > 0), labels, 0)
    same_label = (lab[:, :, None] == lab[:, None, :]) & (lab[:, :, None] > 0)
    max_per = np.max(np.sum(same_label, axis=2), axis=1, initial=0)
    k = labels.shape[1]
    upper = np.triu(np.ones((k, k), dtype=bool), 1)
    both = used[:, :, None] & used[:, None, :] & upper & ~continuum[:, None, None]
    same_sign = (signs[:, :, None] == signs[:, None, :]) & (signs[:, :, None] != 0)
    i, a, b = np.nonzero(both & same_sign)
    return max_per.astype(int), [(int(x), int(y), int(z)) for x, y, z in zip(i, a, b)]


def sample_evidence(design: object, aspects: AspectMap, n_points: int,
                    seed: int | np.random.Generator) -> AspectEvidence:
    """The seeded sample of ``n_points`` points and the aspects of their IK solutions (module docstring).

    ``design`` is a Design or a chain; ``seed`` an int >= 0, or a numpy Generator that the sample draws
    from (and advances).
    """
    model = as_model(design)
    n_points = as_integer("n_points", n_points, minimum=1)
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(as_integer("seed", seed, minimum=0))
    points = model.forward(rng.uniform(-np.pi, np.pi, size=(n_points, 3)))
    ik = model.inverse(points)
    counts = ik.count
    valid = ~np.isnan(ik.q[..., 0])
    labels = np.zeros(valid.shape, dtype=int)
    labels[valid] = aspects.aspect_of(ik.q[valid])
    signs = np.zeros(valid.shape)
    signs[valid] = np.sign(model.det(ik.q[valid]))  # one call: det is elementwise (a row's value is its own)
    max_per, pairs = _per_point(labels, signs, counts, ik.continuum)
    return AspectEvidence(points=points, section=model.section(points), solutions=counts, q=ik.q, labels=labels,
                          max_per_aspect=max_per, unresolved=int(np.count_nonzero(valid & (labels == 0))),
                          same_sign_pairs=pairs)


@dataclass
class SampleSummary:
    """What the oracle's evidence sample found (:func:`gather_evidence`); counts.

    points_examined, solutions_examined, unresolved_solutions (aspect not certified)
    points_with_two_solutions_in_one_aspect : the signature of a posture change
    same_sign_pairs : pairs a planner may try to join; planner_attempts, planner_successes : of those tried
    separated_pairs : same-sign pairs proved to lie in different aspects (:mod:`planning.separation`); no
        planner attempt is made between such a pair (None: not computed, and no key in :meth:`as_dict`)
    """

    points_examined: int
    solutions_examined: int
    unresolved_solutions: int
    points_with_two_solutions_in_one_aspect: int
    same_sign_pairs: int
    planner_attempts: int = 0
    planner_successes: int = 0
    separated_pairs: int | None = None

    def as_dict(self) -> dict:
        """The ``sample`` object of the oracle's JSON evidence (the fields in order; ``separated_pairs`` when set)."""
        out = asdict(self)
        if out["separated_pairs"] is None:
            del out["separated_pairs"]
        return out


def _separated_pairs(design: object, aspects: AspectMap, ev: AspectEvidence) -> set[tuple[int, int, int]]:
    """The same-sign pairs of the sample proved to lie in different aspects (:mod:`planning.separation`)."""
    if not ev.same_sign_pairs:
        return set()
    idx = np.array(ev.same_sign_pairs)
    qa, qb = ev.q[idx[:, 0], idx[:, 1]], ev.q[idx[:, 0], idx[:, 2]]
    sign = np.sign(as_model(design).det(qa)).astype(int)
    return {p for p, ok in zip(ev.same_sign_pairs, separated(aspects, qa, qb, sign)) if ok}


def gather_evidence(design: object, aspects: AspectMap, *, seed: int, budget: OracleBudget, deadline: float,
                    stats: SearchStats) -> tuple[SampleSummary, Witness | None]:
    """The oracle's evidence: :func:`sample_evidence` and planner attempts, summarised.

    Up to ``budget.planner_attempts`` same-sign pairs that share an aspect (a posture change should
    exist there) are tried first, then as many seeded ones in different aspects (no path should be
    found). A pair proved to lie in two different aspects (:func:`planning.separation.separated`: no
    path of constant det sign joins it) is not tried: the attempt could only fail; ``separated_pairs``
    counts such pairs among all the sample's same-sign pairs. Returns the summary and the first certified
    Witness found by an attempt (or None).
    """
    rng = np.random.default_rng(seed)
    ev = sample_evidence(design, aspects, budget.sample_points, rng)
    out = SampleSummary(points_examined=int(ev.points.shape[0]),
                        solutions_examined=int(np.count_nonzero(~np.isnan(ev.q[..., 0]))),
                        unresolved_solutions=ev.unresolved, points_with_two_solutions_in_one_aspect=ev.shared,
                        same_sign_pairs=len(ev.same_sign_pairs))
    proved = _separated_pairs(design, aspects, ev)
    out.separated_pairs = len(proved)
    lab = ev.labels
    same = [p for p in ev.same_sign_pairs if lab[p[0], p[1]] and lab[p[0], p[1]] == lab[p[0], p[2]]]
    same_set = set(same)
    other = [p for p in ev.same_sign_pairs if p not in same_set]
    k = budget.planner_attempts
    order = same[:k] + [other[m] for m in rng.permutation(len(other))[:k]]
    witness = None
    for j, (i, a, b) in enumerate(order):
        if time.perf_counter() > deadline:
            stats.time_limit_reached = True
            break
        if (i, a, b) in proved:
            continue
        out.planner_attempts += 1
        w = plan_pair(design, ev.points[i], ev.q[i, a], ev.q[i, b], seed=seed + 1000 + j, budget=budget,
                      deadline=deadline, range_=None, source=f"sampled point {i}", stats=stats)
        if w is not None:
            out.planner_successes += 1
            witness = witness or w
    return out, witness
