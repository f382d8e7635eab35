"""``cuspidal oracle`` and ``posture-change`` with extreme magnitudes: one clear line or a result, never a
traceback, never Infinity/NaN in JSON, no RuntimeWarning, a batch keeps its good rows."""

import json
import warnings

import numpy as np
import pytest

from cuspidal.cli import main
from cuspidal.cli.output import NOT_REPRESENTABLE, det_text

HUGE_D3 = ["--d3", "1e308", "--d4", "1.5", "--r2", "1"]
ALL_1E308 = ["--d2", "1e308", "--d3", "1e308", "--d4", "1e308", "--r2", "1e308"]


def _strict(text):
    """Every line parses as JSON without NaN/Infinity."""
    def refuse(token):
        raise ValueError(f"non-finite JSON number {token}")

    return [json.loads(line, parse_constant=refuse) for line in text.splitlines() if line.strip()]


@pytest.fixture(autouse=True)
def _warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        yield


@pytest.mark.parametrize("command", ["oracle", "posture-change"])
def test_a_ratio_beyond_float64_is_refused_in_one_line(capsys, command):
    code = main([command, *HUGE_D3, "--json"])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_oracle_of_a_design_scaled_to_1e308(capsys):
    code = main(["oracle", *ALL_1E308, "--json"])
    out, _ = capsys.readouterr()
    assert code == 0
    (obj,) = _strict(out)
    main(["oracle", "--d3", "1", "--d4", "1", "--r2", "1", "--json"])
    (ref,) = _strict(capsys.readouterr()[0])
    assert obj["verdict"] == ref["verdict"]
    if obj["witness"] is not None:
        assert np.allclose(obj["witness"]["path"], ref["witness"]["path"], atol=1e-9)
        assert obj["witness"]["point"] == pytest.approx([1e308 * x for x in ref["witness"]["point"]], rel=1e-9)


def test_posture_change_of_a_design_scaled_to_1e308(capsys):
    code = main(["posture-change", *ALL_1E308, "--json"])
    out, _ = capsys.readouterr()
    assert code in (0, 1)
    (obj,) = _strict(out)
    assert obj["design"]["d2"] == 1e308


@pytest.mark.parametrize("point", [["1e308", "1e308", "1e308"], ["1e200", "0", "0"], ["1e155", "1e155", "1e155"]])
def test_a_far_point_is_not_reachable(capsys, point):
    code = main(["posture-change", "--d3", "2", "--d4", "1.5", "--r2", "1", "--point", *point])
    out, err = capsys.readouterr()
    assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_oracle_csv_keeps_the_good_row_after_a_huge_one(capsys, tmp_path):
    f = tmp_path / "rows.csv"
    f.write_text("d2,d3,d4,r2\n1,1e308,1.5,1\n1,2,1.5,1\n")
    code = main(["oracle", "--csv", str(f), "--json"])
    out, _ = capsys.readouterr()
    rows = _strict(out)
    assert code == 1 and len(rows) == 2
    assert "error" in rows[0] and rows[1]["verdict"] == "cuspidal"


@pytest.mark.parametrize("command", ["oracle", "posture-change"])
@pytest.mark.parametrize("scale", ["1e200", "1e-120"])
def test_text_summary_of_a_det_float64_cannot_hold(capsys, command, scale):
    """det(J) scales as d2^3: at d2 = 1e200 (overflow) or 1e-120 (underflow) the JSON value is null and
    the text summary says so instead of failing."""
    s = float(scale)
    design = ["--d2", scale, "--d3", repr(2 * s), "--d4", repr(1.5 * s), "--r2", scale]
    assert main([command, *design, "--json"]) == 0
    (obj,) = _strict(capsys.readouterr()[0])
    det = obj["witness"]["min_abs_det"] if command == "oracle" else obj["min_abs_det"]
    assert det is None
    code = main([command, *design])
    out, err = capsys.readouterr()
    assert code == 0 and err == "" and NOT_REPRESENTABLE in out
    assert ("verdict  cuspidal" in out) if command == "oracle" else out.startswith("posture change  found")


def test_det_text():
    assert det_text(None) == NOT_REPRESENTABLE and float(det_text(0.0123456)) == pytest.approx(0.0123, rel=1e-9)
