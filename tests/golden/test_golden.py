"""The golden comparison of issue 16, quick subset: the commands' outputs equal those of commit 81704a2.

Each item of ``benchmarks/golden/compare.py --quick`` runs in this process against the golden data of
``benchmarks/golden/data`` (written before the refactor): the first 150 of the 1,500 seeded designs
(``classify --csv --json`` with and without ``--topology``), the first 100 of the 1,000 chains, 5
oracle designs and 3 oracle chains, a few chain documents, single designs, and atlas sub-grids
(Figure 7, the volume, a topology section, the chain atlas) whose axis values are bit-identical to the
golden grids'. The rule is benchmarks/golden/diff.py's: every golden key present and equal, floats
within 1e-12, additions only from compare.ALLOWED_ADDITIONS.

The comparison rule itself is tested on constructed values (each tolerance at both sides) and on a
golden record with one number moved, which must fail the check.
"""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest

from benchmarks.golden import compare, diff

QUICK = compare.item_names(quick=True)


@pytest.mark.parametrize("name", QUICK)
def test_quick_item_matches_golden(name):
    outcomes = compare.check(quick=True, names=[name], log=lambda line: None)
    assert len(outcomes) == 1
    assert outcomes[0].ok, compare.report_line(outcomes[0], 0.0)


def test_quick_subset_covers_every_kind_of_output():
    assert len(QUICK) >= 20
    for prefix in ("classify --csv", "classify --chains-csv", "oracle --csv", "oracle --chains-csv", "classify --chain",
                   "atlas figure7", "atlas volume", "atlas chains"):
        assert any(n.startswith(prefix) for n in QUICK), prefix


def _outcome(golden, new) -> diff.Outcome:
    out = diff.Outcome("t")
    diff.compare_json(golden, new, out, allowed_additions=compare.ALLOWED_ADDITIONS)
    return out


def test_float_within_tolerance_is_accepted_but_not_identical():
    x = 2.465550009077169
    assert _outcome({"a": [x]}, {"a": [x]}).identical
    inside = _outcome({"a": [x]}, {"a": [x * (1 + 0.5 * diff.REL_TOL)]})
    assert inside.ok and not inside.identical
    assert not _outcome({"a": [x]}, {"a": [x * (1 + 4 * diff.REL_TOL)]}).ok
    assert _outcome({"a": 0.0}, {"a": 0.5 * diff.ABS_TOL}).ok
    assert not _outcome({"a": 0.0}, {"a": 4 * diff.ABS_TOL}).ok


def test_exact_types_missing_keys_and_additions():
    assert not _outcome({"n": 1}, {"n": 1.0}).ok  # an int printed as a float is a different output
    assert not _outcome({"n": None}, {"n": False}).ok
    assert not _outcome({"a": 1, "b": "x"}, {"a": 1}).ok
    assert not _outcome({"a": [1, 2]}, {"a": [1, 2, 3]}).ok
    allowed = _outcome({"a": 1}, {"a": 1, "limits": None})
    assert allowed.ok and allowed.additions == [".limits"]
    assert not _outcome({"a": 1}, {"a": 1, "extra": None}).ok


def test_arrays_integers_exact_floats_within_tolerance():
    g = np.arange(12, dtype="i1").reshape(3, 4)
    n = g.copy()
    n[2, 1] += 1
    out = diff.Outcome("t")
    diff.compare_arrays(g, n, out, "x")
    assert not out.ok
    f = np.array([1.5, np.nan, np.inf, 0.0])
    out = diff.Outcome("t")
    diff.compare_arrays(f, f * np.array([1 + 0.5 * diff.REL_TOL, 1, 1, 1]), out, "x")
    assert out.ok and not out.identical
    out = diff.Outcome("t")
    diff.compare_arrays(f, np.array([1.5, 0.0, np.inf, 0.0]), out, "x")  # NaN where the golden has NaN
    assert not out.ok


def test_a_moved_golden_number_fails_the_check():
    files = compare._load(compare.INPUTS)["files"]
    entry = copy.deepcopy(compare._load(compare.COMMANDS)["items"]["classify one design"])
    first = compare.check_command("classify one design", entry, files, quick=True)
    # issue 17's "limits" and "within_limits" keys, the allowed additions
    assert first.ok and sorted(first.additions) == ["line 1.limits", "line 1.within_limits"]
    record = json.loads(entry["stdout"])
    point = record["numeric"]["cusp_points"][0]
    point[0] *= 1 + 1e-9
    entry["stdout"] = json.dumps(record, separators=(",", ":")) + "\n"
    out = compare.check_command("classify one design", entry, files, quick=True)
    assert not out.ok and any("cusp_points[0][0]" in d for d in out.differences)
