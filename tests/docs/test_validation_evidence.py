"""The numbers of docs/validation.md are reproduced from the code (golden data next to the script)."""


from ._scripts import load_docs_script as _load


def test_validation_evidence_matches_golden_data(capsys):
    assert _load("validation_evidence").main(["--check"]) == 0
    assert "matches golden data" in capsys.readouterr().out


def test_oracle_near_surfaces_script_runs_every_band(capsys):
    module = _load("oracle_near_surfaces")
    assert module.main(["--per-band", "1", "--seed", "3"]) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line[:2] in ("C1", "C2", "C3", "C4")]
    assert len(rows) == len(module.BANDS)
    assert "wrong verdicts: 0" in out


def test_oracle_near_surfaces_designs_are_in_their_band():
    import numpy as np

    from kinematics.surfaces import surfaces

    module = _load("oracle_near_surfaces")
    rng = np.random.default_rng(0)
    for surface, side, lo, hi, d3_range in module.BANDS:
        for design, rel in module.band_designs(rng, surface, side, lo, hi, d3_range, 3):
            S = float(surfaces(design.d2, design.d3, design.r2)[surface])
            assert np.isclose((design.d4 - S) / S, side * rel, rtol=1e-6, atol=0.0)
            assert lo <= rel <= hi
