"""What the atlas says about the paper's claims, on a small grid; and that the checks catch wrong labels."""

from __future__ import annotations

import numpy as np

from atlas.analysis import format_summary, summarize
from atlas.domains import oracle_summary, transitions
from atlas.backends import InProcessBackend
from atlas.sweep import run_sweep
from atlas.verdicts import CUSPIDAL, INCONCLUSIVE, NONCUSPIDAL

from ._grids import small_spec


def test_summary_confirms_the_paper_on_a_small_grid():
    res = run_sweep(small_spec(), None, InProcessBackend())
    s = summarize(res)
    for k, c in s["surfaces"].items():
        assert c["crossings_alone"] > 0, k
        assert c["crossings_with_expected_pair"] == c["crossings_alone"], (k, c)
        assert c["expected_changes_not_across_it_alone"] == 0
    assert s["surfaces"]["C4"]["crossings_with_paper_pair"] == 0  # C4 separates 3|5, not 4|5
    assert s["transitions_4_5"] == 0 and s["changes_without_surface"] == 0
    assert s["agreement"]["far_disagree"] == 0
    c7 = s["condition7"]
    assert c7["condition_only"] == 0 and c7["numeric_only"] == 0
    assert sum(s["numeric_domains"].values()) == res.spec.size
    assert len(format_summary(s).splitlines()) >= 8


def test_transitions_catch_a_domain_change_across_no_surface():
    res = run_sweep(small_spec(), None, InProcessBackend())
    dom = res.fields["numeric_domain"]
    i3, i4, ir = np.argwhere(dom == 2)[len(np.argwhere(dom == 2)) // 2]
    dom[i3, i4, ir] = 4  # a wrong label inside domain 2
    s = summarize(res)
    assert s["changes_without_surface"] > 0
    assert s["agreement"]["far_disagree"] >= 1
    assert any(t["domains"] == "2|4" and t["surfaces"] == "" for t in transitions(res))


def test_oracle_summary_counts_contradictions_of_condition7():
    verdict = np.array([CUSPIDAL, CUSPIDAL, NONCUSPIDAL, NONCUSPIDAL, INCONCLUSIVE])
    cond = np.array([True, False, False, True, True])
    o = {"verdict": verdict, "condition7": cond, "sample_seed": np.full(5, 9), "d3": np.arange(5.0),
         "d4": np.ones(5), "r2": np.ones(5)}
    s = oracle_summary(o)
    assert s["decided"] == 4 and s["contradictions"] == 2 and s["seed"] == 9
    assert [d[0] for d in s["contradicting_designs"]] == [1.0, 3.0]
    assert s["table"][INCONCLUSIVE] == {"condition7_true": 1, "condition7_false": 0}
