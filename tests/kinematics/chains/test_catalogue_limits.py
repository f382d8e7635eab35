"""The industrial arms' joint limits (kinematics.chains.arm_limits) and their verdicts within them.

Every arm has its source's limits or says why it has none. The limits of every form are the source's box: each
corner of the source's box and one corner of the form's box place the wrist centre at one point (FK of the two
forms, an independent check of the joint map and of its use), with the same widths. Within the limits every arm
is noncuspidal, as its statement says, in every convention it is written in: the numeric classification (which
is of the robot without limits, with the limits reported), the chain document (``classify`` / ``oracle --chain``
of ``catalogue NAME --with-limits``), the batch (``classify`` / ``oracle --chains-csv --limits``, the limits moved
into the row's joint values) and the library's oracle.
"""

from __future__ import annotations

import itertools
import json
import re

import numpy as np
import pytest

from cuspidal.cli.catalogue import entry_document, entry_record
from kinematics.chains import CATALOGUE, chain_forward, to_mdh
from kinematics.chains.arm_limits import ARM_LIMITS, NO_LIMITS_FOUND
from kinematics.errors import InvalidInputError
from planning import cuspidality_oracle
from tests.kinematics.chains.test_published_robots import BUDGET, CLI_TIME_LIMIT, TOL_FK, _csv_row, _length, _run

INDUSTRIAL = [n for n, e in CATALOGUE.items() if e.industrial]
LIMITED = [(n, label) for n in INDUSTRIAL if n in ARM_LIMITS for label in CATALOGUE[n].conventions()]


def _points(box: list, fractions: tuple) -> np.ndarray:
    """The points lo + t (hi - lo) (n, 3) of a box [[lo, hi] x 3], t in ``fractions`` per joint."""
    return np.array([[lo + t * (hi - lo) for t, (lo, hi) in zip(ts, box)]
                     for ts in itertools.product(fractions, repeat=3)])


def test_every_industrial_arm_has_its_sources_limits_or_says_why_not():
    assert len(INDUSTRIAL) >= 15
    assert set(ARM_LIMITS) | set(NO_LIMITS_FOUND) == set(INDUSTRIAL)
    assert not set(ARM_LIMITS) & set(NO_LIMITS_FOUND)
    for name in INDUSTRIAL:
        e, record = CATALOGUE[name], entry_record(name)
        assert e.limits_source and record["limits_source"] == e.limits_source
        if name in NO_LIMITS_FOUND:
            assert record["limits"] is None and all(e.limits_in(label) is None for label in e.conventions())
        else:
            assert set(record["limits"]) == set(e.conventions()) and ARM_LIMITS[name].form in e.conventions()


@pytest.mark.parametrize("name", sorted(ARM_LIMITS))
def test_the_values_are_the_ones_written(name):
    # the numbers of the text as the source writes it are the values, and the source's own form holds them in rad
    src = ARM_LIMITS[name]
    written = [float(v) for v in re.findall(r'-?\d+(?:\.\d+)?(?=\s*[*)"])', src.written)]
    assert written == [v for pair in src.values for v in pair]
    scale = 0.017453292519943295 if src.unit == "deg" else 1.0  # pi/180: the xacros' radians(), DEG2RAD, rtb's deg
    assert np.array_equal(CATALOGUE[name].limits_in(src.form), np.array(src.values, dtype=float) * scale)


@pytest.mark.parametrize("name,label", LIMITED)
def test_every_forms_limits_are_the_sources_box(name, label):
    e = CATALOGUE[name]
    src = ARM_LIMITS[name]
    box, source_box = e.limits_in(label), e.limits_in(src.form)
    chain, source = e.conventions()[label], e.conventions()[src.form]
    assert np.allclose([hi - lo for lo, hi in box], [hi - lo for lo, hi in source_box], rtol=0, atol=1e-12)
    assert all(-2 * np.pi <= lo < hi <= 2 * np.pi for lo, hi in box)  # a chain document's angles
    # points inside: each point t of the source's box is the point t or 1 - t of this form's per joint (the map's
    # sign), one of them only; and every corner of this form's box is a corner of the source's (a full turn's two
    # ends are one configuration, so corners alone do not pair one to one)
    there = chain_forward(source, _points(source_box, (0.1, 0.7)))
    here = chain_forward(chain, _points(box, (0.1, 0.3, 0.7, 0.9)))
    matched = np.linalg.norm(here[None, :, :] - there[:, None, :], axis=-1) <= TOL_FK * _length(chain)
    assert np.array_equal(matched.sum(1), np.ones(8))
    ends = chain_forward(chain, _points(box, (0.0, 1.0)))
    assert np.all(np.min(np.linalg.norm(ends[:, None] - chain_forward(source, _points(source_box, (0.0, 1.0)))[None],
                                        axis=-1), axis=1) <= TOL_FK * _length(chain))


@pytest.mark.parametrize("name,label", LIMITED)
def test_classify_and_oracle_of_the_document_with_limits_give_the_statement(name, label, tmp_path):
    limits = CATALOGUE[name].limits_in(label)
    path = tmp_path / "chain.json"
    with_limits = entry_document(name, label, with_limits=True)
    assert with_limits["limits"] == limits
    path.write_text(json.dumps(with_limits))
    status, classified = _run(["classify", "--chain", str(path), "--json"])
    assert status == 0 and classified[0]["numeric"]["cuspidal"] is False and classified[0]["limits"] == limits
    status, oracle = _run(["oracle", "--chain", str(path), "--json", "--seed", "0", "--time-limit", CLI_TIME_LIMIT])
    assert status == 0 and oracle[0]["verdict"] == "noncuspidal" and oracle[0]["limits"] == limits
    assert oracle[0]["evidence"]["limits"]["box"] == limits
    result = cuspidality_oracle(CATALOGUE[name].conventions()[label], seed=0, budget=BUDGET, limits=limits)
    assert result.verdict == "noncuspidal", result.evidence


def _row_limits(chain, limits: list) -> list:
    """The limits in the joint values of the chain's --chains-csv row: q_row = q + (0, offset2, offset3 + the
    turn of the point about axis 3) (the shift test_published_robots checks by the cross-section)."""
    m = to_mdh(chain)
    shift = (0.0, m.theta_offset[1], m.theta_offset[2] + np.arctan2(m.point[1], m.point[0]))
    return [[lo + s, hi + s] for (lo, hi), s in zip(limits, shift)]


@pytest.mark.parametrize("name,label", LIMITED)
def test_chains_csv_with_limits_gives_the_statement_and_the_single_form(name, label, tmp_path):
    chain = CATALOGUE[name].conventions()[label]
    limits = _row_limits(chain, CATALOGUE[name].limits_in(label))
    flags = ["--limits", *[repr(float(v)) for pair in limits for v in pair]]
    path = tmp_path / "row.csv"
    path.write_text("alpha2,d2,r2,alpha3,d3,r3,d4,r4\n" + _csv_row(chain) + "\n")
    _, classified = _run(["classify", "--chains-csv", str(path), "--json", *flags])
    _, oracle = _run(["oracle", "--chains-csv", str(path), "--json", "--seed", "0", "--time-limit", CLI_TIME_LIMIT,
                      *flags])
    _, plain = _run(["classify", "--chains-csv", str(path), "--json"])
    assert len(classified) == len(oracle) == 1
    assert classified[0]["numeric"]["cuspidal"] is False and classified[0]["limits"] == limits
    boxed = ("limits", "within_limits")  # the box's own fields; the counts of the robot are those without limits
    assert {k: v for k, v in classified[0].items() if k not in boxed} == {k: v for k, v in plain[0].items()
                                                                          if k not in boxed}
    assert plain[0]["within_limits"] is None and classified[0]["within_limits"]["box"] == limits
    assert oracle[0]["verdict"] == "noncuspidal" and oracle[0]["evidence"]["limits"]["box"] == limits


@pytest.mark.parametrize("name", sorted(NO_LIMITS_FOUND))
def test_an_arm_without_limits_has_no_document_with_limits(name):
    with pytest.raises(InvalidInputError):
        entry_document(name, with_limits=True)
