"""docs/chain_oracle_evidence.py: the oracle-agreement table of docs/validation.md is reproduced from the code."""

import json

from ._scripts import DOCS, load_docs_script


def _load():
    return load_docs_script("chain_oracle_evidence")


def test_a_rerun_of_a_few_rows_matches_the_golden_data(capsys):
    """The draw replayed, every row's numeric verdict and the oracle on the first two rows of each stratum."""
    assert _load().main(["--check"]) == 0
    out = capsys.readouterr().out
    assert "matches golden data" in out and out.count("as in the golden data") == 6


def test_golden_rows_table_and_validation_md_agree():
    module = _load()
    data = json.loads((DOCS / "chain_oracle_evidence.json").read_text())
    rows = data["rows"]
    assert len(rows) == sum(data["strata"].values())
    assert [sum(r["stratum"] == k for r in rows) for k in data["strata"]] == list(data["strata"].values())
    assert [r["agreement"] for r in rows] == [module.agreement(r["numeric"], r["oracle"]) for r in rows]
    assert data["disagreements"] == [r["draw"] for r in rows if r["agreement"] == "DISAGREE"]
    assert all(r["numeric"]["generic"] for r in rows)
    # 'cuspidal' only with a certified witness
    assert all(r["oracle"]["certified_witness"] == (r["oracle"]["verdict"] == "cuspidal") for r in rows)
    table = module.table(rows)
    assert table == data["table"]
    text = (DOCS / "validation.md").read_text()
    assert "\n".join(table) in text  # the document shows the golden table
