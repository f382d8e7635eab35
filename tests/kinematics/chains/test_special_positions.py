"""Special positions of the axes decided from the parameters, identically in analyse_chain and the batch.

* axes 2 and 3 parallel: 0 cusps, noncuspidal, non-generic, exact max IKS / aspects / nodes
  (kinematics.chains.analysis.parallel_axes_counts), checked against chain_inverse (independent IK counts) and
  a grid labelling of sign(det J); both sides of the tangency d3 + d4 = d2;
* det(J) identically 0 (axes 2 and 3 one line, the point on axis 3): one DegenerateDesignError with the structure's
  reason, the same line as the batch's error row, no numpy RuntimeWarning; both sides of TOL_STRUCTURE;
* axes 1 and 2 meeting: the answer is unit-free (the same for the chain in any length unit);
* orthogonal designs with singular lines: non-generic in both paths, with the same reasons.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from kinematics.chains import MDHChain, analyse_chain, analyse_chains, analyse_mdh_columns, chain_inverse, \
    chain_forward, to_poe
from kinematics.chains.analysis import NON_GENERIC, parallel_axes_counts
from kinematics.chains.structure import TOL_STRUCTURE, chain_structure
from kinematics.errors import DegenerateDesignError

from .test_non_generic import _band_aspects

#: Configurations sampled per chain for the IK counts (a 4-solution region of a chain with d3 + d4 > d2 holds a
#: few percent of them at least, for the chains below).
N_CONFIGS = 3000


def _parallel(d2: float, d3: float, d4: float, a2: float = -1.2, a3: float = 0.0, r2: float = 0.3,
              r4: float = 0.2) -> MDHChain:
    return MDHChain(alpha=[0.0, a2, a3], d=[0.0, d2, d3], r=[0.0, r2, 0.0], point=[d4, 0.0, r4])


def _columns(chains: list[MDHChain]):
    cols = [[c.alpha[1], c.d[1], c.r[1], c.alpha[2], c.d[2], c.r[2], c.point[0], c.point[2]] for c in chains]
    return analyse_mdh_columns(*np.array(cols, dtype=float).T)


def _max_ik_count(chain, rng) -> int:
    q = rng.uniform(-np.pi, np.pi, (N_CONFIGS, 3))
    sol = chain_inverse(chain, chain_forward(chain, q))
    return int(np.max(np.where(sol.continuum, 0, sol.count)))


@pytest.mark.parametrize("d2, d3, d4, expect", [(0.5, 0.8, 0.6, (4, 4, None)), (1.9, 0.8, 0.6, (2, 2, 0)),
                                                (0.3, 1.5, 0.4, (4, 4, None)), (3.0, 1.5, 0.4, (2, 2, 0))])
def test_parallel_axes_counts_are_the_ik_counts_and_the_aspects(d2, d3, d4, expect):
    chain = _parallel(d2, d3, d4)
    s = chain_structure(chain)
    assert s.axes_23_parallel and not s.degenerate
    assert parallel_axes_counts(s) == expect
    assert _max_ik_count(chain, np.random.default_rng(3)) == expect[0]  # chain_inverse, independent of the formula
    assert _band_aspects(chain, 512) == expect[1]  # lines q3 = 0, pi cut the torus; grid labelling of each band
    a = analyse_chain(chain)
    b, cb = analyse_chains([chain]), _columns([chain])
    assert (a.max_iks, a.aspects, None if a.nodes is None else len(a.nodes)) == expect
    for counts in (b, cb):
        assert counts.error == (None,)
        assert (int(counts.max_iks[0]), int(counts.aspects[0]), int(counts.nodes[0])) == (
            expect[0], expect[1], -1 if expect[2] is None else expect[2])
        assert int(counts.cusps[0]) == 0 and not counts.cuspidal[0] and not counts.generic[0]
        assert counts.non_generic[0] == a.non_generic == s.reasons
    assert a.cusps == [] and not a.cuspidal and not a.generic


@pytest.mark.parametrize("rel, expect", [(1e3 * TOL_STRUCTURE, 4), (10 * TOL_STRUCTURE, 4), (0.1 * TOL_STRUCTURE, None),
                                         (-0.1 * TOL_STRUCTURE, None), (-10 * TOL_STRUCTURE, 2)])
def test_parallel_axes_tangency_is_decided_at_both_sides_of_the_tolerance(rel, expect):
    # d2 = d3 + d4 - rel L: the shoulder curve shrinks to a point at rel = 0 (max IKS 4 on one side, 2 on the other)
    d3, d4 = 0.8, 0.6
    base = chain_structure(_parallel(d3 + d4, d3, d4))
    L = d3 / base.gap_23  # the structure's length scale
    chain = _parallel(d3 + d4 - rel * L, d3, d4)
    a, b = analyse_chain(chain), _columns([chain])
    assert a.max_iks == expect and a.aspects == expect
    assert int(b.max_iks[0]) == (-1 if expect is None else expect) and int(b.aspects[0]) == (expect or 0)
    assert a.cusps == [] and int(b.cusps[0]) == 0


def test_parallel_axes_chains_in_every_form_have_no_cusp_and_the_same_counts():
    # random chains with alpha3 = 0 or pi, given as MDH, POE and the batch's columns: identical exact answers
    rng = np.random.default_rng(11)
    for _ in range(6):
        chain = _parallel(rng.uniform(0.1, 2.0), rng.uniform(0.2, 2.0), rng.uniform(0.2, 2.0),
                          a2=rng.choice([-1, 1]) * rng.uniform(0.2, 2.9), a3=rng.choice([0.0, np.pi]),
                          r2=rng.uniform(-1, 1), r4=rng.uniform(-1, 1))
        forms = [chain, to_poe(chain)]
        answers = {(len(a.cusps), a.max_iks, a.aspects, a.nodes is None, a.generic, a.non_generic)
                   for a in map(analyse_chain, forms)}
        b = analyse_chains(forms)
        cb = _columns([chain])
        assert len(answers) == 1
        (cusps, max_iks, aspects, no_nodes, generic, reasons), = answers
        assert cusps == 0 and not generic and reasons == chain_structure(chain).reasons
        for counts, i in ((b, 0), (b, 1), (cb, 0)):
            assert (int(counts.cusps[i]), int(counts.max_iks[i]), int(counts.aspects[i])) == (0, max_iks, aspects)
            assert (int(counts.nodes[i]) == -1) == no_nodes and counts.non_generic[i] == reasons


def _point_on_axis_3(eps: float) -> MDHChain:
    return MDHChain(alpha=[0.0, -np.pi / 2, np.pi / 2], d=[0.0, 1.0, 1.0], r=[0.0, 0.3, 0.0], point=[eps, 0.0, 0.5])


def _coincident_axes(eps: float) -> MDHChain:
    return MDHChain(alpha=[0.0, -np.pi / 2, 0.0], d=[0.0, 1.0, eps], r=[0.0, 0.3, 0.0], point=[1.0, 0.0, 0.5])


@pytest.mark.parametrize("make", [_point_on_axis_3, _coincident_axes])
def test_degenerate_chains_are_one_error_in_both_paths_without_warnings(make):
    chain = make(0.0)
    assert chain_structure(chain).degenerate
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        with pytest.raises(DegenerateDesignError) as exc:
            analyse_chain(chain)
        b, cb = analyse_chains([chain, _parallel(0.5, 0.8, 0.6)]), _columns([chain])
    assert b.error[0] == cb.error[0] == str(exc.value)
    assert b.error[1] is None and int(b.max_iks[1]) == 4  # the good row is kept
    # inside the tolerance the same verdict; outside it the chain is analysed (not degenerate)
    inside = make(0.1 * TOL_STRUCTURE)
    assert chain_structure(inside).degenerate
    with pytest.raises(DegenerateDesignError):
        analyse_chain(inside)
    outside = make(1e-5)
    assert not chain_structure(outside).degenerate
    assert _columns([outside]).error[0] != str(exc.value)


def test_meeting_axes_answer_is_unit_free():
    # d2 = 1e-9 beside lengths ~1 meets to TOL_STRUCTURE: answered by the theorem (kinematics.chains.meeting), with
    # the relative measure in its reason, the same in any unit and in the batch
    msgs = set()
    for unit in (1.0, 2.0**-30, 2.0**40):
        chain = MDHChain(alpha=[0.0, 1.0, 1.2], d=[0.0, 1e-9 * unit, unit], r=[0.0, 0.3 * unit, 0.0],
                         point=[unit, 0.0, 0.5 * unit])
        a = analyse_chain(chain)
        assert not a.cuspidal and _columns([chain]).error[0] is None
        assert _columns([chain]).non_generic[0] == a.non_generic
        msgs.add(a.non_generic)
    assert len(msgs) == 1
    # the measured relative distance (2.5e-10), not "d2 = 0"
    assert f"{chain_structure(chain).gap_12:.3g}" in msgs.pop()[0]
    # d2 = 1 beside lengths ~1 is never meeting; d2 = 1 beside 1e12 is (relative 1e-13)
    ok = MDHChain(alpha=[0.0, 1.0, 1.2], d=[0.0, 1.0, 1.0], r=[0.0, 0.3, 0.0], point=[1.0, 0.0, 0.5])
    assert _columns([ok]).error == (None,) and chain_structure(ok).meeting is None
    far = MDHChain(alpha=[0.0, 1.0, 1.2], d=[0.0, 1.0, 1e12], r=[0.0, 0.3, 0.0], point=[1e12, 0.0, 0.5])
    assert chain_structure(far).axes_12_meet and _columns([far]).error[0] is None and _columns([far]).cusps[0] == 0


@pytest.mark.parametrize("d3, d4, r2", [(0.5, 2.0, 0.5), (3.0, 4.0, 3.0), (0.5, 3.0, 1.0)])
def test_orthogonal_designs_with_singular_lines_are_non_generic_in_both_paths(d3, d4, r2):
    chain = MDHChain(alpha=[0.0, -np.pi / 2, np.pi / 2], d=[0.0, 1.0, d3], r=[0.0, r2, 0.0], point=[d4, 0.0, 0.0])
    a, b, cb = analyse_chain(chain), analyse_chains([chain]), _columns([chain])
    assert any(comp.kind == "line" for comp in a.components)  # d3 < d4: the point meets axis 2 (d3 + c3 d4 = 0)
    assert not a.generic and NON_GENERIC["line"] in a.non_generic
    for counts in (b, cb):
        assert not counts.generic[0] and counts.non_generic[0] == a.non_generic
        assert int(counts.cusps[0]) == len(a.cusps)


def test_orthogonal_design_without_lines_is_generic_in_both_paths():
    chain = MDHChain(alpha=[0.0, -np.pi / 2, np.pi / 2], d=[0.0, 1.0, 2.0], r=[0.0, 0.5, 0.0], point=[1.5, 0.0, 0.0])
    a, cb = analyse_chain(chain), _columns([chain])
    assert not any(comp.kind == "line" for comp in a.components)
    assert a.generic and a.non_generic == () and bool(cb.generic[0]) and cb.non_generic[0] == ()
