"""The numbers of docs/validation.md are reproduced from the code (golden data next to the script)."""

import importlib.util
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "docs" / "validation_evidence.py"


def test_validation_evidence_matches_golden_data(capsys):
    spec = importlib.util.spec_from_file_location("validation_evidence", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--check"]) == 0
    assert "matches golden data" in capsys.readouterr().out
