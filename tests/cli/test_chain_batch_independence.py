"""``classify --chains-csv`` rows are the ``--chain`` records, whatever the other rows and their order.

At record level through cuspidal.cli.chains: :func:`chain_record` of the row's modified-DH document (what
``--chain`` prints) against :func:`classified_chains` of a shuffled batch (what ``--chains-csv`` prints). The
rows: seeded random generic chains, orthogonal (seed family) designs with singular lines (d3 < d4), chains with
parallel axes 2 and 3, the continuum chain catalogue["accuracy-maker-noncuspidal-3r"], a degenerate chain (the
point on axis 3: the same one line), and a family chain with d2 = 1e20, d3 = 2 (an honest orthogonal block).
"""

from __future__ import annotations

import functools

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from cuspidal.cli.chains import classified_chains
from kinematics.chains.documents import CHAIN_COLUMNS, parse_chain_document
from kinematics.chains.records import chain_record
from cuspidal.cli.csv_rows import Row
from kinematics.chains import CATALOGUE
from kinematics.chains.forward import as_mdh
from kinematics.errors import DegenerateDesignError

#: Cusp points of the two paths agree to this times the chain's largest length.
TOL_POINT = 1e-9


def _random(seed: int) -> tuple[float, ...]:
    rng = np.random.default_rng(seed)
    return (rng.uniform(0.3, 2.8) * rng.choice([-1, 1]), rng.uniform(0.2, 2.0), rng.uniform(-1, 1),
            rng.uniform(0.3, 2.8), rng.uniform(0.2, 2.0), rng.uniform(-1, 1), rng.uniform(0.2, 2.0), rng.uniform(-1, 1))


_C = as_mdh(CATALOGUE["accuracy-maker-noncuspidal-3r"].chain)
ROWS = [_random(s) for s in (1, 2, 3)] + [
    (-np.pi / 2, 1.0, 0.5, np.pi / 2, 0.5, 0.0, 2.0, 0.0),  # README domain 5 design: singular lines
    (-np.pi / 2, 1.0, 3.0, np.pi / 2, 3.0, 0.0, 4.0, 0.0),
    (-np.pi / 2, 1.0, 1.0, np.pi / 2, 0.5, 0.0, 3.0, 0.0),
    (-1.1, 0.5, 0.4, 0.0, 0.8, 0.0, 0.6, -0.3),  # axes 2 and 3 parallel, d3 + d4 > d2
    (-1.1, 1.9, 0.4, np.pi, 0.8, 0.0, 0.6, -0.3),  # ... d3 + d4 < d2
    (_C.alpha[1], _C.d[1], _C.r[1], _C.alpha[2], _C.d[2], _C.r[2], _C.point[0], _C.point[2]),
    (-np.pi / 2, 1.0, 0.3, np.pi / 2, 1.0, 0.0, 0.0, 0.5),  # the point on axis 3
    (-np.pi / 2, 1e20, 0.0, np.pi / 2, 2.0, 0.0, 3.0, 0.0),  # a family chain, lengths 20 decades apart
    # d3 / d2 = 2e-20: axes 2 and 3 meet to rounding (not a special position of kinematics.chains.structure; the
    # node counts of the two paths differ there), so only its orthogonal block is compared
    (-np.pi / 2, 1.0, 0.0, np.pi / 2, 2e-20, 0.0, 3.0, 0.0),
]
#: The rows drawn into the batches (all but the last).
DRAWN = len(ROWS) - 1


@functools.lru_cache(maxsize=None)
def _single(k: int) -> dict:
    """The --chain record of row k (its MDH document), or {"error": the one line}."""
    a2, d2, r2, a3, d3, r3, d4, r4 = ROWS[k]
    doc = {"convention": "mdh", "point": [d4, 0.0, r4],
           "joints": [{"alpha": 0.0, "d": 0.0, "r": 0.0, "theta_offset": 0.0},
                      {"alpha": a2, "d": d2, "r": r2, "theta_offset": 0.0},
                      {"alpha": a3, "d": d3, "r": r3, "theta_offset": 0.0}]}
    try:
        return chain_record(*parse_chain_document(doc))
    except DegenerateDesignError as exc:
        return {"error": str(exc)}


def _same(batch: dict, single: dict, k: int) -> None:
    if "error" in single:
        assert batch == single, k
        return
    assert batch["chain"] == dict(zip(CHAIN_COLUMNS, ROWS[k]))
    assert batch["orthogonal"] == single["orthogonal"], k
    nb, ns = dict(batch["numeric"]), dict(single["numeric"])
    pb, ps = np.array(nb.pop("cusp_points")).reshape(-1, 2), np.array(ns.pop("cusp_points")).reshape(-1, 2)
    assert nb == ns, k
    scale = max(abs(v) for v in ROWS[k][1:]) or 1.0
    np.testing.assert_allclose(pb, ps, rtol=0, atol=TOL_POINT * scale)


def _batch(ks: list[int]) -> list[dict]:
    rows = [Row(number=i + 1, lengths=tuple(float(v) for v in ROWS[k])) for i, k in enumerate(ks)]
    return [record for block in classified_chains(iter(rows)) for _, record in block]


def test_the_non_generic_rows_have_their_verdicts():
    assert not _single(6)["numeric"]["cuspidal"] and _single(6)["numeric"]["cusps"] == 0  # parallel axes 2 and 3
    assert not _single(6)["numeric"]["generic"] and _single(6)["numeric"]["nodes"] is None
    assert all(not _single(k)["numeric"]["generic"] for k in (3, 4, 5))  # singular lines
    for k in range(DRAWN):  # a chain is non-generic exactly when it has a reason, and its points are base-frame ones
        n = _single(k).get("numeric")
        assert n is None or (n["generic"] == (n["non_generic"] == []) and n["frame"] == "base"), k
    assert "error" in _single(9)
    # d2 = 1e20, d3 = 2, d4 = 3: the point is on axis 3 to TOL_STRUCTURE (3e-20 of the length scale), one error
    # line (once "d3 must be > 0, got 0.0" in the orthogonal block); d3 / d2 = 2e-20 with d4 = 3: the block says
    # the ratio is outside the classification's range
    assert set(_single(10)) == {"error"} and _batch([10]) == [_single(10)]
    block = _single(11)["orthogonal"]
    assert block is not None and set(block) == {"error"} and "got 0.0" not in block["error"]
    assert _batch([11])[0]["orthogonal"] == block


def test_each_row_alone_and_in_a_batch_is_the_single_chain_record():
    ks = list(range(DRAWN))
    for k, record in zip(ks, _batch(ks)):
        _same(record, _single(k), k)


@settings(max_examples=20, deadline=None)
@given(st.lists(st.integers(0, DRAWN - 1), min_size=1, max_size=6))
def test_shuffled_batches_give_every_row_its_single_chain_record(ks):
    for k, record in zip(ks, _batch(ks)):
        _same(record, _single(k), k)


def test_a_length_beyond_the_float_range_of_units_is_one_error_row_and_the_others_stay():
    # d3 = 1.7e308: its unit 2^1024 is not a float; once an OverflowError aborted the whole batch
    bad = list(ROWS[0])
    bad[4] = 1.7e308
    rows = [Row(number=1, lengths=tuple(ROWS[1])), Row(number=2, lengths=tuple(bad)),
            Row(number=3, lengths=tuple(ROWS[2]))]
    out = [record for block in classified_chains(iter(rows)) for _, record in block]
    assert set(out[1]) == {"error"}
    _same(out[0], _single(1), 1)
    _same(out[2], _single(2), 2)
