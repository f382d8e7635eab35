"""The catalogue: each row's design is in its domain, its kind follows the domain, each script is its row."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from kinematics.chains import analyse_chain
from kinematics.classification import CUSPIDAL_DOMAINS, classify
from kinematics.surfaces import c3, c4
from scenarios import catalogue

#: Every row; the rows of the seed's designs (their domain and kind are checked against the classification).
ALL = catalogue.SCENARIOS
ROWS = tuple(r for r in ALL if r.is_design)


@pytest.mark.parametrize("row", ROWS, ids=lambda r: r.name)
def test_row_design_is_in_its_domain_and_kind(row):
    c = classify(row.manipulator)
    assert (c.analytic_domain, c.numeric_domain) == (row.domain, row.domain)
    assert row.kind == ("posture change" if row.domain in CUSPIDAL_DOMAINS else "no posture change")
    assert row.kind in catalogue.KINDS


def test_domain4_design_has_cusps_on_both_boundaries_and_is_far_from_c3():
    row = catalogue.scenario("domain4_posture_change")
    c = classify(row.manipulator)
    assert (c.inner, c.outer) == (2, 2)
    assert row.manipulator.d4 > 1.5 * float(c3(1.0, row.manipulator.d3, row.manipulator.r2))


def test_domain5_design_is_beyond_c4():
    d = catalogue.scenario("domain5_no_posture_change").manipulator
    assert d.d3 < d.d2 and d.d4 > float(c4(1.0, d.d3, d.r2))


def test_names_are_unique_and_unknown_name_is_refused():
    assert len({r.name for r in ALL}) == len(ALL) == len(catalogue.NAMES)
    with pytest.raises(ValueError):
        catalogue.scenario("domain6")


@pytest.mark.parametrize("row", ALL, ids=lambda r: r.name)
def test_each_script_is_only_its_row(row):
    """The script names its row and holds nothing else of it (no design, no title, no domain)."""
    source = (Path(catalogue.__file__).parent / f"{row.name}.py").read_text()
    assert f'scenario_main("{row.name}")' in source
    assert "Design(" not in source and row.title not in source and len(source.splitlines()) <= 10


def test_script_runs_as_a_module():
    row = ROWS[3]
    done = subprocess.run([sys.executable, "-m", f"scenarios.{row.name}", "--help"], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0
    for option in ("--connect", "--serve", "--save", "--headless", "--d4", "--seed"):
        assert option in done.stdout
    assert f"{row.manipulator.d4:g}" in done.stdout  # the default of --d4 is the row's


def test_no_scenario_module_is_a_chain_twin():
    """One stack: a chain is a row like a design, run by the same runner and recorder (issue 16)."""
    assert sorted(p.name for p in Path(catalogue.__file__).parent.glob("chain_*.py")) == []


@pytest.mark.parametrize("row", [r for r in ALL if not r.is_design], ids=lambda r: r.name)
def test_chain_row_kind_follows_its_numeric_verdict(row):
    assert row.domain is None and row.source
    assert row.kind == ("posture change" if analyse_chain(row.manipulator).cuspidal else "no posture change")
