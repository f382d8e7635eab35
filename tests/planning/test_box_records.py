"""``classify`` with limits: the record's ``"within_limits"`` block (planning.box_records), null without limits, the
box aspects with them; a batch row's block equals the single command's (batch = single), a bad row keeps its error."""

from __future__ import annotations

import json

from kinematics import Design
from kinematics.chains import CATALOGUE
from kinematics.manipulator import limits_from_pairs
from planning.box_aspects import box_aspects
from planning.box_records import within_limits_record
from tests.cli._in_process import run_cli

FIG2A = ["--d2", "1", "--d3", "2", "--d4", "1.5", "--r2", "1"]
SPLIT = ["--limits", "none", "none", "none", "none", "-2.9", "1.0"]
PAIRS = [None, None, [-2.9, 1.0]]


def test_record_is_null_without_limits_and_the_box_aspects_with_them():
    design = Design(d2=1.0, d3=2.0, d4=1.5, r2=1.0)
    assert within_limits_record(design, None) is None
    assert within_limits_record(design, [None, None, None]) is None  # every joint free: no limits
    r = within_limits_record(design, PAIRS)
    assert r["box"] == PAIRS and r["aspects"] == 4 and len(r["signs"]) == len(r["sizes"]) == 4
    assert abs(sum(r["sizes"]) + r["unresolved_points"] / (r["grid"][0] * r["grid"][1]) - 1.0) < 1e-5


def test_a_system_not_labelled_gets_a_reason():
    chain = CATALOGUE["puma-like-offset"].chain
    r = within_limits_record(Design(d2=1.0, d3=2.0, d4=1.5, r2=1.0), [None, [0.0, 30.0], None])  # > 4 turns
    assert r["aspects"] is None and r["reason"]
    assert within_limits_record(chain, PAIRS)["aspects"] == box_aspects(chain, limits_from_pairs(PAIRS)).count


def test_batch_equals_single(tmp_path):
    rows = ["d2,d3,d4,r2", "1,2,1.5,1", "1,x,1,1", "1,3,4,3", "2,4,3,2"]
    path = tmp_path / "designs.csv"
    path.write_text("\n".join(rows) + "\n")
    status, out, _ = run_cli(["classify", "--csv", str(path), "--json", *SPLIT])
    assert status == 1  # a bad row: the batch says so and keeps its good rows
    batch = [json.loads(line) for line in out.splitlines()]
    assert "error" in batch[1] and "within_limits" not in batch[1]
    for row, rec in zip(rows[1:], batch):
        if "error" in rec:
            continue
        d2, d3, d4, r2 = row.split(",")
        _, single, _ = run_cli(["classify", "--d2", d2, "--d3", d3, "--d4", d4, "--r2", r2, "--json", *SPLIT])
        assert json.loads(single)["within_limits"] == rec["within_limits"] and rec["within_limits"]["aspects"] >= 1
    _, plain, _ = run_cli(["classify", "--csv", str(path), "--json"])
    assert all(json.loads(line).get("within_limits", "absent") in (None, "absent") for line in plain.splitlines())
