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
    assert set(obj) == {"design", "analytic", "numeric", "agree", "limits", "within_limits"}
    assert obj["limits"] is None and obj["within_limits"] is None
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
    "args, names",
    [
        (["--d3", "2", "--d4", "-1", "--r2", "1"], "d4"),
        (["--d3", "2", "--d4", "nan", "--r2", "1"], "--d4"),
        (["--d3", "1e999", "--d4", "1", "--r2", "1"], "--d3"),
        (["--d3", "2", "--r2", "1"], "--d4"),
        (["--d3", "0", "--d4", "1", "--r2", "1"], "d3"),
        (["--d3", "2", "--d4", "1", "--r2", "inf"], "--r2"),
        (["--d3", "2", "--d4", "1", "--r2", "1", "--d2", "-inf"], "--d2"),
    ],
)
def test_bad_single_design_is_one_line_naming_the_parameter(args, names, capsys):
    status, out, err = run_cli(["classify", *args], capsys)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("cuspidal") and names in err and "Traceback" not in err


def test_csv_batch_keeps_going(tmp_path, capsys):
    f = tmp_path / "designs.csv"
    f.write_text("d2,d3,d4,r2\n1,2,1.5,1\n1,x,2,3\n1,3,4,3\n\n1,2,2\n1,2,nan,1\n2,4,3,0\n1,2,-1,1\n1,2,1,5,1\n")
    status, out, _ = run_cli(["classify", "--csv", str(f), "--json"], capsys)
    rows = [json.loads(line) for line in out.splitlines()]
    assert status == 1
    assert len(rows) == 8  # the blank line (line 5) is skipped; row n is line n + 1
    assert rows[0]["numeric"]["domain"] == 2 and rows[2]["numeric"]["domain"] == 3
    assert set(rows[1]) == {"row", "error"} and rows[1]["row"] == 2 and "d3" in rows[1]["error"]
    assert [r.get("row") for r in rows[3:5]] == [5, 6]  # too few fields; nan
    assert rows[5]["analytic"]["on_surface"] == "r2" and rows[5]["agree"] is None  # r2 = 0: explicit verdict
    assert set(rows[6]) == {"row", "error"} and rows[6]["row"] == 8 and "d4" in rows[6]["error"]
    # a decimal comma splits a field: one field too many is an error, not a silently shifted design
    assert set(rows[7]) == {"row", "error"} and rows[7]["row"] == 9


def test_csv_all_good_exits_zero(tmp_path, capsys):
    f = tmp_path / "ok.csv"
    f.write_text("d3,d4,r2,d2\n2,1.5,1,1\n3,4,3,1\n")
    status, out, _ = run_cli(["classify", "--csv", str(f), "--json"], capsys)
    assert status == 0 and len(out.splitlines()) == 2


@pytest.mark.parametrize("content", ["", "a,b,c\n1,2,3\n", "d2,d3,d4\n1,2,3\n", "\n", '"d2,d3,d4,r2\n1,2,3,4\n'])
def test_csv_bad_header(tmp_path, capsys, content):
    f = tmp_path / "bad.csv"
    f.write_text(content)
    status, out, err = run_cli(["classify", "--csv", str(f), "--json"], capsys)
    assert status == 2 and out == "" and err.count("\n") == 1 and err.startswith("cuspidal: error: ")


def test_csv_with_design_flags_is_refused(tmp_path, capsys):
    f = tmp_path / "ok.csv"
    f.write_text("d2,d3,d4,r2\n1,2,1.5,1\n")
    status, out, err = run_cli(["classify", "--csv", str(f), "--d3", "2", "--json"], capsys)
    assert status == 2 and out == "" and "drop --d3" in err and err.count("\n") == 1


def test_missing_csv_file(capsys):
    status, _, err = run_cli(["classify", "--csv", "/nonexistent/x.csv", "--json"], capsys)
    assert status == 2 and err.count("\n") == 1 and "/nonexistent/x.csv" in err


def test_console_script_entry_point():
    r = subprocess.run([sys.executable, "-m", "cuspidal.cli", "classify", "--d3", "2", "--d4", "1.5", "--r2", "1",
                        "--json"], capture_output=True, text=True, check=False)
    assert r.returncode == 0 and json.loads(r.stdout)["agree"] is True
    r = subprocess.run([sys.executable, "-m", "cuspidal.cli", "classify", "--d3", "2", "--d4", "-1.5", "--r2", "1"],
                       capture_output=True, text=True, check=False)
    assert r.returncode == 2 and "Traceback" not in r.stderr and r.stderr.strip().startswith("cuspidal: error:")


def test_classify_batch_starts_without_planning_or_scipy_optimize(tmp_path):
    """The command a batch user runs imports neither planning (OMPL, CasADi) nor scipy.optimize (0.3 s),
    nor, without --topology, the topology code (scipy.sparse, 0.1 s)."""
    f = tmp_path / "designs.csv"
    f.write_text("d2,d3,d4,r2\n1,2,1.5,1\n1,0.5,2,0.5\n")
    code = (f"import sys; from cuspidal.cli import main; main(['classify', '--csv', {str(f)!r}, '--json']); "
            "sys.exit(int(any(m.split('.')[0] == 'planning' or m in ('scipy.optimize', 'kinematics.topology') "
            "for m in sys.modules)))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert r.returncode == 0 and r.stdout.count("\n") == 2, r.stderr


def test_readable_summary_on_a_surface(capsys):
    status, out, _ = run_cli(["classify", "--d3", "2", "--d4", "0.2008114158862273", "--r2", "1"], capsys)
    assert status == 0 and "analytic  on surface C1" in out and "numeric   on surface C1" in out
