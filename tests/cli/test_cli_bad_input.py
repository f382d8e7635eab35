"""Every command turns bad input into one clear line on stderr and a non-zero status, never a traceback.

Run as a user runs them (a subprocess), so that a warning or a traceback printed by
any layer would show; JSON output never holds NaN or Infinity.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

FIG2A = ["--d3", "2", "--d4", "1.5", "--r2", "1"]


def cuspidal(*argv: str, stdin: bytes = b"") -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-W", "default", "-m", "cuspidal.cli", *argv], input=stdin,
                          capture_output=True, timeout=120, check=False)


@pytest.mark.parametrize("argv", [
    ["classify", "--d3", "nan", "--d4", "1", "--r2", "1"],
    ["classify", "--d3", "1e999", "--d4", "1", "--r2", "1"],
    ["classify", "--d3", "2", "--d4", "1.5"],
    ["classify", "--d3", "2", "--d4", "1.5", "--r2", "1", "--d2", "0"],
    ["classify", "--d3", "0x10", "--d4", "1.5", "--r2", "1"],
    ["classify", *FIG2A, "--csv", "-"],
    ["oracle", *FIG2A, "--time-limit", "-1"],
    ["oracle", *FIG2A, "--time-limit", "inf"],
    ["oracle", *FIG2A, "--seed", "99999999999999999999999"],
    ["oracle", *FIG2A, "--workers", "0"],
    ["oracle", "--d3", "2", "--d4", "-inf", "--r2", "1"],
    ["oracle", "--d3", "1e308", "--d4", "1.5", "--r2", "1"],
    ["posture-change", *FIG2A, "--point", "1e308", "1e308", "1e308"],
    ["posture-change", *FIG2A, "--point", "nan", "0", "0"],
    ["posture-change", *FIG2A, "--point", "1", "2"],
    ["posture-change", *FIG2A, "--time-limit", "-1"],
    ["posture-change", *FIG2A, "--seed", "-1"],
    ["posture-change", *FIG2A, "--objective", "fastest"],
    ["posture-change"],
    ["no-such-command"],
    [],
])
def test_bad_arguments_are_one_line_and_status_2(argv):
    r = cuspidal(*argv)
    err = r.stderr.decode()
    assert r.returncode == 2 and r.stdout == b"", err
    assert err.count("\n") == 1 and err.startswith("cuspidal") and ": error: " in err, err


SCALED_1E308 = ["classify", "--d2", "1e308", "--d3", "1e308", "--d4", "1e308", "--r2", "1e308", "--json"]


def test_json_never_holds_nan_or_infinity():
    """All four lengths at 1e308: a result or an error, never NaN/Infinity in the output."""
    r = cuspidal(*SCALED_1E308)
    assert r.returncode in (0, 2) and b"Traceback" not in r.stderr
    if r.returncode == 0:
        json.loads(r.stdout, parse_constant=lambda c: pytest.fail(f"JSON holds {c}"))
    else:
        assert r.stdout == b"" and r.stderr.decode().endswith("\n") and "cuspidal: error: " in r.stderr.decode()


def test_a_scaled_design_gives_no_warning():
    r = cuspidal(*SCALED_1E308)
    assert r.stderr.decode().count("\n") <= 1 and b"Warning" not in r.stderr


def test_oracle_batch_keeps_the_good_row_after_a_bad_one():
    """A 1e308 row gets its own error object; the good row after it its verdict (rows in parallel)."""
    data = b"d2,d3,d4,r2\n1,1e308,1.5,1\n1,2,1.5,1\n1,0,1,1\n1,0.5,2,0.5\n"
    r = cuspidal("oracle", "--csv", "-", "--json", "--time-limit", "5", "--workers", "2", stdin=data)
    assert r.returncode == 1 and b"Traceback" not in r.stderr, r.stderr.decode()
    records = [json.loads(line) for line in r.stdout.splitlines()]
    assert len(records) == 4
    assert set(records[0]) == {"row", "error"} and records[0]["row"] == 1
    assert records[1]["verdict"] == "cuspidal" and records[3]["verdict"] == "noncuspidal"
    assert set(records[2]) == {"row", "error"} and records[2]["row"] == 3
