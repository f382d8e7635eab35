"""The hostile inputs of issue 15, one test each: the bad input, one line (or one error row) and its exit
status, and the good rows kept.

Run in-process through :func:`cuspidal.cli.main` (the commands' own entry point) with stdout and stderr
captured; the error lines are checked for what they must name (the field, the range), not their wording.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import time

import pytest

import cuspidal.cli.chains as cli_chains
import kinematics.chains.records as chain_records
from cuspidal.cli import main
from tests.cli._in_process import run_cli

HALF_PI = math.pi / 2
#: A chain row of the seed family (d2 = 1, d3 = 2, d4 = 1.5, r2 = 0.5; cuspidal, 4 cusps).
GOOD_CHAIN = f"{-HALF_PI!r},1,0.5,{HALF_PI!r},2,0,1.5,0"
CHAIN_HEADER = "alpha2,d2,r2,alpha3,d3,r3,d4,r4"
GOOD_DESIGN = "1,2,1.5,0.5"
#: The seed family chain as a modified-DH document.
DOCUMENT = {"convention": "mdh", "point": [1.5, 0, 0],
            "joints": [{"alpha": 0, "d": 0, "r": 0, "theta_offset": 0},
                       {"alpha": -HALF_PI, "d": 1, "r": 0.5, "theta_offset": 0},
                       {"alpha": HALF_PI, "d": 2, "r": 0, "theta_offset": 0}]}
#: The most an error line of a hostile value may take (bytes): the value is never echoed whole.
MAX_ERROR_LINE = 400
#: A CSV line of 200 kB took > 150 s before the number matching was made linear; it must now take < this (s).
LINEAR_TIME = 10.0


def run(argv: list[str], stdin: bytes = b"") -> tuple[int, list[dict], list[str]]:
    """(exit status, the JSON lines of stdout, the lines of stderr) of ``cuspidal argv``, in this process."""
    status, out, err = run_cli(argv, stdin)
    return status, [json.loads(line) for line in out.splitlines()], err.splitlines()


def one_error_line(status: int, err: list[str], expected_status: int = 2) -> str:
    assert status == expected_status
    assert len(err) == 1 and "Traceback" not in err[0] and len(err[0]) <= MAX_ERROR_LINE, err
    return err[0]


def write(tmp_path, name: str, text: str | bytes) -> str:
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return str(path)


def document_text(**replace: str) -> str:
    """The JSON text of DOCUMENT with the text of joint 3's d (``d3``) or alpha (``alpha3``) replaced."""
    text = json.dumps(DOCUMENT, separators=(",", ":"))
    for key, value in replace.items():
        old = {"d3": '"d":2,', "alpha3": f'"alpha":{HALF_PI!r},'}[key]
        assert old in text
        text = text.replace(old, {"d3": '"d":', "alpha3": '"alpha":'}[key] + value + ",")
    return text


# -- lost rows --------------------------------------------------------------------------------------

def test_a_chain_length_beyond_2_to_the_1023_is_its_own_error_row(tmp_path):
    rows = [GOOD_CHAIN, f"{-HALF_PI!r},1,0.5,{HALF_PI!r},1e308,0,1.5,0", GOOD_CHAIN]
    path = write(tmp_path, "big.csv", "\n".join([CHAIN_HEADER, *rows]) + "\n")
    for command in ("classify", "oracle"):
        status, records, _ = run([command, "--chains-csv", path, "--json", *(["--time-limit", "2"] if command == "oracle" else [])])
        assert status == 1 and len(records) == 3
        assert records[1]["row"] == 2 and "d3" in records[1]["error"] and "2**1023" in records[1]["error"]
        assert "error" not in records[0] and "error" not in records[2]


def test_a_failing_chunk_costs_only_its_failing_row(tmp_path, monkeypatch):
    """Any exception of a chunk's computation: its rows are answered one at a time (the same answers), the
    failing row gets an error row, the rows of every chunk are written (the issue: 4,096 lines of 5,000)."""
    marker = 0.123456789  # alpha2 of the row the patched analysis fails on
    rows = [GOOD_CHAIN.replace("0.5", str(0.5 + k / 100), 1) for k in range(20)]
    rows[16] = f"{marker},1,0.5,{HALF_PI!r},2,0,1.5,0"
    path = write(tmp_path, "rows.csv", "\n".join([CHAIN_HEADER, *rows]) + "\n")
    monkeypatch.setattr(cli_chains, "CHUNK", 8)
    _, reference, _ = run(["classify", "--chains-csv", path, "--json"])
    analyse = chain_records.analyse_mdh_columns

    def failing(alpha2, *args, **kwargs):
        if marker in list(alpha2):
            raise RuntimeError("a failure the command did not foresee")
        return analyse(alpha2, *args, **kwargs)

    monkeypatch.setattr(chain_records, "analyse_mdh_columns", failing)
    status, records, err = run(["classify", "--chains-csv", path, "--json"])
    assert status == 1 and len(records) == 20 and not err
    assert records[16]["row"] == 17 and "error" in records[16]
    for k, (got, expected) in enumerate(zip(records, reference)):
        if k != 16:
            assert same_record(got, expected)


#: Cusp points of one chain computed in different batches agree to this (absolute, lengths of order 1).
TOL_POINT = 1e-9


def same_record(a: dict, b: dict) -> bool:
    """Equal chain records, the cusp points to TOL_POINT (a batch's rounding may differ from a row's)."""
    pa, pb = a["numeric"]["cusp_points"], b["numeric"]["cusp_points"]
    rest = [{**r, "numeric": {k: v for k, v in r["numeric"].items() if k != "cusp_points"}} for r in (a, b)]
    return (rest[0] == rest[1] and len(pa) == len(pb)
            and all(abs(x - y) <= TOL_POINT for p, q in zip(pa, pb) for x, y in zip(p, q)))


@pytest.mark.parametrize("command, header, good", [("--csv", "d2,d3,d4,r2", GOOD_DESIGN),
                                                    ("--chains-csv", CHAIN_HEADER, GOOD_CHAIN)])
@pytest.mark.parametrize("size", [40_000, 200_000])
def test_a_line_of_digits_is_one_error_row_in_linear_time(tmp_path, command, header, good, size):
    path = write(tmp_path, "digits.csv", f"{header}\n{'7' * size}\n{good}\n")
    t0 = time.perf_counter()
    status, records, _ = run(["classify", command, path, "--json"])
    assert time.perf_counter() - t0 < LINEAR_TIME
    assert status == 1 and [r.get("row") for r in records] == [1, None]
    assert len(json.dumps(records[0])) <= MAX_ERROR_LINE


def test_a_long_field_is_refused_without_being_echoed(tmp_path):
    path = write(tmp_path, "field.csv", f"d2,d3,d4,r2\n1,{'7' * 5000},1.5,0.5\n{GOOD_DESIGN}\n")
    status, records, _ = run(["classify", "--csv", path, "--json"])
    assert status == 1 and records[0]["row"] == 1 and "d3" in records[0]["error"] and "error" not in records[1]
    assert len(records[0]["error"]) <= MAX_ERROR_LINE


@pytest.mark.parametrize("command", ["--csv", "--chains-csv"])
def test_dev_zero_is_refused_after_one_bounded_line(command):
    one_error_line(*run(["classify", command, "/dev/zero", "--json"])[::2])


def test_atlas_chain_samples_are_bounded_by_memory():
    t0 = time.perf_counter()
    for samples in ("100000000", "100000"):
        one_error_line(*run(["atlas", "--chains", "--samples", samples, "--out", "/nonexistent/never"])[::2])
    assert time.perf_counter() - t0 < LINEAR_TIME  # refused before any work


# -- documents -------------------------------------------------------------------------------------

@pytest.mark.parametrize("argv", [["classify"], ["oracle", "--time-limit", "1"], ["posture-change"]])
def test_a_document_nested_3000_deep_is_one_line(tmp_path, argv):
    path = write(tmp_path, "deep.json", "[" * 3000 + "]" * 3000)
    one_error_line(*run([*argv, "--chain", path])[::2])
    deep_point = document_text().replace('"point":[1.5,0,0]', '"point":' + "[" * 900 + "1" + "]" * 900)
    one_error_line(*run([*argv, "--chain", write(tmp_path, "deep_point.json", deep_point)])[::2])


@pytest.mark.parametrize("command", ["classify", "oracle"])
def test_dev_zero_as_a_document_is_refused(command):
    one_error_line(*run([command, "--chain", "/dev/zero"])[::2])


@pytest.mark.parametrize("value, digits", [("1e308", None), ("9" * 400, 400), ("9" * 5000, 5000)])
def test_a_length_out_of_range_names_its_field(tmp_path, value, digits):
    line = one_error_line(*run(["classify", "--chain", write(tmp_path, "d.json", document_text(d3=value))])[::2])
    assert "joints[2].d" in line and "set_int_max_str_digits" not in line
    assert digits is None or str(digits) in line


def test_a_key_given_twice_is_refused_naming_it(tmp_path):
    text = document_text().replace('"d":2,', '"d":2,"d":3,')
    line = one_error_line(*run(["classify", "--chain", write(tmp_path, "dup.json", text)])[::2])
    assert '"d"' in line


def test_a_huge_point_is_not_echoed(tmp_path):
    text = document_text().replace("[1.5,0,0]", json.dumps([1.5] * 100_000))
    one_error_line(*run(["classify", "--chain", write(tmp_path, "point.json", text)])[::2])


@pytest.mark.parametrize("argv", [["classify", "--json", "--d3", "2", "--d4", "1.5", "--r2", "1"],
                                  ["classify", "--d3", "2", "--d4", "1.5", "--r2", "1"]])
def test_closed_stdout_is_one_line(argv):
    err = io.StringIO()
    with contextlib.redirect_stdout(None), contextlib.redirect_stderr(err):
        status = main(argv)
    one_error_line(status, err.getvalue().splitlines())


@pytest.mark.parametrize("workers", ["99999999999999999999", "9" * 5000])
def test_a_huge_worker_count_is_a_usage_error(workers):
    line = one_error_line(*run(["oracle", "--d3", "2", "--d4", "1.5", "--r2", "1", "--workers", workers])[::2])
    assert "C int" not in line and "set_int_max_str_digits" not in line


# -- angle units ----------------------------------------------------------------------------------

def test_an_angle_in_degrees_in_a_radian_column_is_an_error_row(tmp_path):
    path = write(tmp_path, "deg.csv", f"{CHAIN_HEADER}\n-90,1,0.5,90,2,0,1.5,0\n{GOOD_CHAIN}\n")
    status, records, _ = run(["classify", "--chains-csv", path, "--json"])
    assert status == 1 and records[0]["row"] == 1 and "alpha2" in records[0]["error"]
    assert "_deg" in records[0]["error"] and "error" not in records[1]


def test_deg_columns_take_degrees(tmp_path):
    """alpha2_deg = -90, alpha3_deg = 90 is the chain of alpha2 = -pi/2, alpha3 = pi/2 (math.radians is exact
    there), so its record is the radian row's."""
    radians = write(tmp_path, "rad.csv", f"{CHAIN_HEADER}\n{GOOD_CHAIN}\n")
    degrees = write(tmp_path, "deg.csv", "alpha2_deg,d2,r2,alpha3_deg,d3,r3,d4,r4\n-90,1,0.5,90,2,0,1.5,0\n"
                                         "-400,1,0.5,90,2,0,1.5,0\n")
    _, expected, _ = run(["classify", "--chains-csv", radians, "--json"])
    status, records, _ = run(["classify", "--chains-csv", degrees, "--json"])
    assert status == 1 and same_record(records[0], expected[0])
    assert records[1]["row"] == 2 and "alpha2_deg" in records[1]["error"]
    header_twice = write(tmp_path, "both.csv", f"alpha2_deg,{CHAIN_HEADER}\n-90,{GOOD_CHAIN}\n")
    one_error_line(*run(["classify", "--chains-csv", header_twice, "--json"])[::2])


def test_an_angle_in_degrees_in_a_document_is_refused(tmp_path):
    line = one_error_line(*run(["classify", "--chain", write(tmp_path, "a.json", document_text(alpha3="90"))])[::2])
    assert "joints[2].alpha" in line


def test_help_states_the_angle_unit_of_each_input():
    for argv, units in ((["classify", "--help"], ("radian", "_deg")), (["oracle", "--help"], ("radian", "_deg")),
                        (["posture-change", "--help"], ("radian",)), (["atlas", "--help"], ("degree",))):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            assert main(argv) == 0
        assert all(unit in out.getvalue().lower() for unit in units)


def test_closed_stdin_is_one_line(monkeypatch):
    monkeypatch.setattr("sys.stdin", None)
    one_error_line(*run(["classify", "--csv", "-", "--json"])[::2])
