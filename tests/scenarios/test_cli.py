"""The scenario scripts and ``python -m scenarios``: exit status, outputs, rerun's script options."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics.chains import MDHChain, chain_document, to_dh, to_poe
from scenarios.__main__ import main as main_all
from scenarios._cli import run_name, scenario_main
from scenarios.readback import read_recording, scalar_series

from .conftest import SMALL

DOMAIN1, DOMAIN2, DOMAIN3 = "domain1_no_posture_change", "domain2_posture_change", "domain3_posture_change"


def _one_error_line(err: str) -> bool:
    return err.count("\n") == 1 and "Traceback" not in err


def test_bad_design_gives_one_error_line_and_no_file(tmp_path, capsys):
    assert scenario_main(DOMAIN2, ["--out", str(tmp_path), "--d4", "-1.5"]) == 2
    assert _one_error_line(capsys.readouterr().err)
    assert not list(tmp_path.iterdir())


def test_design_on_a_surface_is_refused(tmp_path, capsys):
    c2 = 2 * np.sqrt(10.0) / 3  # C2 at d3 = 2, r2 = 1 (eq. (4))
    assert scenario_main(DOMAIN2, ["--out", str(tmp_path), "--d3", "2", "--d4", repr(float(c2)), "--r2", "1"]) == 2
    assert _one_error_line(capsys.readouterr().err)
    assert scenario_main(DOMAIN2, ["--out", str(tmp_path), "--r2", "0"]) == 2
    assert _one_error_line(capsys.readouterr().err)
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("option", [["--seed", "-3"], ["--grid", "2.5"], ["--time-limit", "nan"], ["--d3", "inf"],
                                    ["--points", "0"]])
def test_bad_numbers_are_usage_errors(tmp_path, capsys, option):
    with pytest.raises(SystemExit) as exc:
        scenario_main(DOMAIN2, ["--out", str(tmp_path), *option])
    assert exc.value.code == 2 and _one_error_line(capsys.readouterr().err)


def test_override_moves_the_scenario_to_the_design_domain(tmp_path, capsys):
    """A domain-2 script given a domain-5 design records the evidence of domain 5, and notes it."""
    code = scenario_main(DOMAIN2, ["--out", str(tmp_path), "--d3", "0.5", "--d4", "2", "--r2", "0.5", *SMALL])
    assert code == 0 and "note:" in capsys.readouterr().err
    entities = read_recording(tmp_path / f"{DOMAIN2}-d3_0.5-d4_2-r2_0.5.rrd").entities
    assert not (tmp_path / f"{DOMAIN2}.rrd").exists()  # the default recording is not replaced
    assert "/joint/plane/crossing_path" in entities and "/joint/plane/optimised_path" not in entities


def test_save_writes_the_recording_there_and_headless_writes_the_default(tmp_path):
    target = tmp_path / "elsewhere" / "mine.rrd"
    assert scenario_main(DOMAIN1, ["--out", str(tmp_path / "out"), "--save", str(target), *SMALL]) == 0
    assert read_recording(target).recording_id == f"{DOMAIN1}-seed0"
    assert not (tmp_path / "out" / f"{DOMAIN1}.rrd").exists()
    assert sorted(p.name for p in target.parent.iterdir()) == ["mine.rrd"]  # no temporary left
    assert scenario_main(DOMAIN1, ["--out", str(tmp_path / "out"), "--headless", *SMALL]) == 0
    assert read_recording(tmp_path / "out" / f"{DOMAIN1}.rrd").blueprints == 1


def test_main_runs_selected_scenarios_and_prints_the_table(tmp_path, capsys):
    code = main_all(["--out", str(tmp_path), "--only", DOMAIN1, "--jobs", "1", *SMALL[:-1], "--no-paper-figures",
                     "--no-topologies"])
    lines = capsys.readouterr().out.splitlines()
    assert code == 0
    assert len(lines) == 4 and lines[2].split()[0] == DOMAIN1  # header, rule, one row, summary
    assert read_recording(tmp_path / f"{DOMAIN1}.rrd").entities
    assert (tmp_path / "figures" / f"{DOMAIN1}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.rglob("*")) == sorted([f"{DOMAIN1}.rrd", "figures", f"{DOMAIN1}.png"])


def test_same_seed_same_recording_content(tmp_path):
    """Seeded: two runs of a scenario log the same joint path."""
    series = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        assert scenario_main(DOMAIN3, ["--out", str(out), "--seed", "7", *SMALL]) == 0
        series.append(scalar_series(out / f"{DOMAIN3}-seed_7.rrd", "/series/joints")[1])
    np.testing.assert_array_equal(series[0], series[1])


# -- hostile input of issue 15 -----------------------------------------------------------------------

#: A generic noncuspidal chain (analyse_chain: 0 cusps, 2 nodes, 4 aspects): the chain scripts record the
#: evidence that no posture change exists.
NONCUSPIDAL = {"convention": "mdh", "point": [3, 0, 0.1],
               "joints": [{"alpha": 0, "d": 0, "r": 0, "theta_offset": 0},
                          {"alpha": -1.2, "d": 1, "r": 0.3, "theta_offset": 0},
                          {"alpha": 1.3, "d": 0.4, "r": 0.2, "theta_offset": 0}]}
CHAIN_SCRIPT = "skew_chain_posture_change"


def test_a_document_nested_3000_deep_is_one_line(tmp_path, capsys):
    from scenarios._cli import scenario_main

    doc = tmp_path / "deep.json"
    doc.write_text("[" * 3000 + "]" * 3000)
    assert scenario_main(CHAIN_SCRIPT, ["--out", str(tmp_path / "out"), "--chain", str(doc), *SMALL]) == 2
    assert _one_error_line(capsys.readouterr().err)
    assert not (tmp_path / "out").exists() or not list((tmp_path / "out").iterdir())


def test_a_chosen_point_without_ik_solutions_is_one_line(tmp_path, capsys, monkeypatch):
    """The point the no-posture-change job picks has fewer than two IK solutions (a region grid wrong at that
    pixel; forced here with a point out of reach): one line and status 2, not an IndexError."""
    import json

    from scenarios import core
    from scenarios._cli import scenario_main

    doc = tmp_path / "noncuspidal.json"
    doc.write_text(json.dumps(NONCUSPIDAL))
    monkeypatch.setattr(core.NoPostureChangeJob, "pick", lambda self, seed: np.array([100.0, 0.0, 0.0]))
    out = tmp_path / "out"
    assert scenario_main(CHAIN_SCRIPT, ["--out", str(out), "--chain", str(doc), *SMALL]) == 2
    assert _one_error_line(capsys.readouterr().err)
    assert not [p for p in out.rglob("*") if p.is_file()]  # no recording, no temporary


@pytest.mark.parametrize("error, status", [(RuntimeError("File-writer thread shut down prematurely"), 2),
                                           (RecursionError(), 2), (TypeError("a bug"), 1)])
def test_guarded_turns_any_error_into_one_line(capsys, error, status):
    from scenarios._cli import guarded

    def run():
        raise error

    assert guarded("prog", run) == status
    assert _one_error_line(capsys.readouterr().err)


def test_guarded_ends_quietly_on_a_broken_pipe(capsys):
    from scenarios._cli import guarded

    def run():
        raise BrokenPipeError

    assert guarded("prog", run) == 141
    assert capsys.readouterr().err == ""


def test_an_override_run_is_named_after_its_overrides_and_keeps_the_default(tmp_path, capsys):
    """The default recording and figure stay as they are; the override run writes files named after it."""
    with_figure = [a for a in SMALL if a != "--no-figure"]
    assert scenario_main(DOMAIN1, ["--out", str(tmp_path), *with_figure]) == 0
    default = (tmp_path / f"{DOMAIN1}.rrd").read_bytes()
    default_figure = (tmp_path / "figures" / f"{DOMAIN1}.png").read_bytes()
    assert scenario_main(DOMAIN1, ["--out", str(tmp_path), "--d4", "0.25", *with_figure]) == 0
    assert (tmp_path / f"{DOMAIN1}.rrd").read_bytes() == default
    assert (tmp_path / "figures" / f"{DOMAIN1}.png").read_bytes() == default_figure
    assert read_recording(tmp_path / f"{DOMAIN1}-d4_0.25.rrd").entities
    assert (tmp_path / "figures" / f"{DOMAIN1}-d4_0.25.png").exists()
    assert f"{DOMAIN1}-d4_0.25.rrd" in capsys.readouterr().out


def test_the_default_values_given_keep_the_scenario_name(tmp_path):
    """--seed 0 and a design length equal to the scenario's are the scenario itself: its own name."""
    assert scenario_main(DOMAIN1, ["--out", str(tmp_path), "--seed", "0", "--d4", "0.2", *SMALL]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"{DOMAIN1}.rrd"]


def test_run_name_lists_the_overrides_in_order():
    assert run_name(DOMAIN2, []) == DOMAIN2
    assert run_name(DOMAIN2, [("d4", 1.8)]) == f"{DOMAIN2}-d4_1.8"
    assert run_name(DOMAIN2, [("d3", 2.0), ("seed", 3)]) == f"{DOMAIN2}-d3_2-seed_3"
    assert run_name("skew_chain_posture_change", [("chain", "examples/my chain.json")]) == \
        "skew_chain_posture_change-chain_my_chain"


def test_the_suite_with_another_seed_names_its_files_after_it(tmp_path, capsys):
    """`python -m scenarios --seed 5` is a run of its own: it writes <name>-seed_5.*, never the default names."""
    code = main_all(["--out", str(tmp_path), "--only", DOMAIN1, "--jobs", "1", *SMALL[:-1], "--no-paper-figures",
                     "--no-topologies", "--seed", "5"])
    assert code == 0
    stem = f"{DOMAIN1}-seed_5"
    assert sorted(p.name for p in tmp_path.rglob("*")) == sorted([f"{stem}.rrd", "figures", f"{stem}.png"])
    assert read_recording(tmp_path / f"{stem}.rrd").entities
    assert stem in capsys.readouterr().out


#: The skew chain's lengths times 1000: the reader analyses it in the unit 1024, a --chain run keeps the document's.
_BIG = MDHChain(alpha=[0.0, -1.4, 1.1], d=[0.0, 1000.0, 2000.0], r=[0.0, 1000.0, 400.0], point=[1500.0, 0.0, 300.0])


@pytest.mark.parametrize("chain", [_BIG, to_dh(_BIG), to_poe(_BIG)], ids=["mdh", "dh", "poe"])
def test_read_chain_gives_the_documents_chain_in_its_own_unit(tmp_path, chain):
    """The chain a --chain run gets is the document's, parameter for parameter (the writer's document read back)."""
    import json

    from scenarios._cli import read_chain

    path = tmp_path / "chain.json"
    path.write_text(json.dumps(chain_document(chain)))
    back = read_chain(str(path))
    assert type(back) is type(chain) and chain_document(back) == chain_document(chain)
