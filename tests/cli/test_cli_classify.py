"""`cuspidal classify`: output schema, CSV batches, exit codes, no tracebacks."""

import json
import subprocess
import sys

import pytest

from cuspidal.cli import main


def run_cli(args, capsys):
    status = main(args)
    out, err = capsys.readouterr()
    return status, out, err


def test_json_schema_paper_example(capsys):
    status, out, err = run_cli(["classify", "--d3", "2", "--d4", "1.5", "--r2", "1", "--json"], capsys)
    assert status == 0 and err == ""
    obj = json.loads(out)
    assert set(obj) == {"design", "analytic", "numeric", "agree"}
    assert obj["design"] == {"d2": 1.0, "d3": 2.0, "d4": 1.5, "r2": 1.0}
    assert obj["analytic"]["domain"] == 2 and obj["analytic"]["cuspidal"] is True
    assert set(obj["analytic"]["surfaces"]) == {"C1", "C2", "C3", "C4"}
    assert obj["analytic"]["surfaces"]["C4"] is None and isinstance(obj["analytic"]["surfaces"]["C3"], float)
    num = obj["numeric"]
    assert num["domain"] == 2 and num["cuspidal"] is True and num["max_iks"] == 4
    assert num["cusps"] == {"inner": 4, "outer": 0}
    assert len(num["cusp_points"]) == 4 and all(len(p) == 2 for p in num["cusp_points"])
    assert obj["agree"] is True


def test_readable_summary(capsys):
    status, out, _ = run_cli(["classify", "--d3", "3", "--d4", "4", "--r2", "3"], capsys)
    assert status == 0
    assert "analytic  domain 3" in out and "numeric   domain 3" in out and "agree     yes" in out


def test_d2_scales(capsys):
    _, out, _ = run_cli(["classify", "--d2", "2", "--d3", "4", "--d4", "3", "--r2", "2", "--json"], capsys)
    obj = json.loads(out)
    assert obj["numeric"]["domain"] == obj["analytic"]["domain"] == 2
    assert obj["analytic"]["surfaces"]["C3"] == pytest.approx(2 * 2.8284271247461903)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--d3", "2", "--d4", "-1", "--r2", "1"], "d4 must be > 0"),
        (["--d3", "2", "--d4", "nan", "--r2", "1"], "d4 must be finite"),
        (["--d3", "2", "--r2", "1"], "missing design parameter"),
        (["--d3", "0", "--d4", "1", "--r2", "1"], "d3 must be > 0"),
    ],
)
def test_bad_single_design(args, message, capsys):
    status, out, err = run_cli(["classify", *args], capsys)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and message in err and "Traceback" not in err


def test_csv_batch_keeps_going(tmp_path, capsys):
    f = tmp_path / "designs.csv"
    f.write_text("d2,d3,d4,r2\n1,2,1.5,1\n1,x,2,3\n1,3,4,3\n\n1,2,2\n1,2,nan,1\n2,4,3,0\n1,2,-1,1\n1,2,1,5,1\n")
    status, out, _ = run_cli(["classify", "--csv", str(f), "--json"], capsys)
    rows = [json.loads(line) for line in out.splitlines()]
    assert status == 1
    assert len(rows) == 9
    assert rows[0]["numeric"]["domain"] == 2 and rows[2]["numeric"]["domain"] == 3
    assert rows[1] == {"row": 2, "error": "d3 must be a number, got 'x'"}
    assert rows[3]["row"] == 4 and rows[4]["row"] == 5 and rows[5]["row"] == 6
    assert rows[6]["analytic"]["on_surface"] == "r2" and rows[6]["agree"] is False  # r2 = 0: explicit verdict
    assert rows[7] == {"row": 8, "error": "d4 must be > 0, got -1.0"}
    # a decimal comma splits a field: one field too many is an error, not a silently shifted design
    assert rows[8] == {"row": 9, "error": "expected 4 fields, got 5"}


def test_csv_all_good_exits_zero(tmp_path, capsys):
    f = tmp_path / "ok.csv"
    f.write_text("d3,d4,r2,d2\n2,1.5,1,1\n3,4,3,1\n")
    status, out, _ = run_cli(["classify", "--csv", str(f), "--json"], capsys)
    assert status == 0 and len(out.splitlines()) == 2


@pytest.mark.parametrize("content, message", [("", "CSV is empty"), ("a,b,c\n1,2,3\n", "header must contain")])
def test_csv_bad_header(tmp_path, capsys, content, message):
    f = tmp_path / "bad.csv"
    f.write_text(content)
    status, _, err = run_cli(["classify", "--csv", str(f), "--json"], capsys)
    assert status == 2 and message in err


def test_csv_with_design_flags_is_refused(tmp_path, capsys):
    f = tmp_path / "ok.csv"
    f.write_text("d2,d3,d4,r2\n1,2,1.5,1\n")
    status, out, err = run_cli(["classify", "--csv", str(f), "--d3", "2", "--json"], capsys)
    assert status == 2 and out == "" and "drop --d3" in err and err.count("\n") == 1


def test_missing_csv_file(capsys):
    status, _, err = run_cli(["classify", "--csv", "/nonexistent/x.csv", "--json"], capsys)
    assert status == 2 and "No such file" in err


def test_console_script_entry_point():
    r = subprocess.run([sys.executable, "-m", "cuspidal.cli", "classify", "--d3", "2", "--d4", "1.5", "--r2", "1",
                        "--json"], capture_output=True, text=True, check=False)
    assert r.returncode == 0 and json.loads(r.stdout)["agree"] is True
    r = subprocess.run([sys.executable, "-m", "cuspidal.cli", "classify", "--d3", "2", "--d4", "-1.5", "--r2", "1"],
                       capture_output=True, text=True, check=False)
    assert r.returncode == 2 and "Traceback" not in r.stderr and r.stderr.strip().startswith("cuspidal: error:")
