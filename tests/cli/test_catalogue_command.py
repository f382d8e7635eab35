"""``cuspidal catalogue`` and ``cuspidal --version``; :func:`kinematics.chains.chain_document` read back.

The writer's documents are read by the reader the command line uses (``kinematics.chains.documents.parse_chain_document``): every form
of every catalogue entry comes back as the same chain, parameter for parameter (the reader scales
lengths by a power of two, exact both ways).
"""

from __future__ import annotations

import importlib.metadata
import json

import numpy as np
import pytest

from cuspidal.cli import main
from tests.cli._in_process import run_cli
from kinematics.chains.documents import parse_chain_document
from kinematics.chains.records import chain_record
from cuspidal.cli.oracle import in_unit
from kinematics.chains import CATALOGUE, DHChain, MDHChain, chain_document, to_poe
from kinematics.errors import InvalidInputError

FORMS = [(name, label) for name, entry in CATALOGUE.items() for label in entry.conventions()]


def run(argv: list[str]) -> tuple[int, str, str]:
    return run_cli(argv)


def _fields(chain) -> dict[str, list]:
    return {f: np.asarray(getattr(chain, f)).tolist() for f in chain._fields}


@pytest.mark.parametrize("name, label", FORMS, ids=[f"{n}:{c}" for n, c in FORMS])
def test_every_catalogue_form_reads_back_as_the_same_chain(name, label):
    chain = CATALOGUE[name].conventions()[label]
    document = json.loads(json.dumps(chain_document(chain)))  # through JSON text, as a file holds it
    _, parsed, unit = parse_chain_document(document)
    back = in_unit(parsed, unit)
    assert type(back) is type(chain)
    assert _fields(back) == _fields(chain)


def test_a_dh_form_with_a_base_has_no_document_but_its_poe_form_has():
    turn = np.eye(4)
    turn[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    chain = MDHChain(alpha=[0.0, -np.pi / 2, 1.2], d=[0.0, 1.0, 2.0], r=[0.0, 1.0, 0.4], point=[1.5, 0, 0.3],
                     base=turn)
    with pytest.raises(InvalidInputError):
        chain_document(chain)
    _, parsed, unit = parse_chain_document(chain_document(to_poe(chain)))
    np.testing.assert_array_equal(in_unit(parsed, unit).P, to_poe(chain).P)
    with pytest.raises(InvalidInputError):
        chain_document("not a chain")


@pytest.mark.parametrize("name", ["seed-fig2a", "orthogonal-twist-80", "kuka-kr5-arc"])
def test_the_written_document_is_read_by_chain(tmp_path, name):
    """``cuspidal catalogue NAME > FILE`` then ``classify --chain FILE``: the record of the entry's chain."""
    status, text, err = run(["catalogue", name])
    assert status == 0 and not err
    path = tmp_path / f"{name}.json"
    path.write_text(text)
    status, out, _ = run(["classify", "--chain", str(path), "--json"])
    entry = CATALOGUE[name].conventions()
    first = next(iter(entry.values()))
    expected = {**chain_record(json.loads(text), first), "limits": None, "within_limits": None}  # without limits
    assert status == 0 and json.loads(out) == json.loads(json.dumps(expected))


def test_convention_picks_one_of_several_forms():
    forms = CATALOGUE["abb-irb140"].conventions()
    assert len(forms) > 1
    for label, chain in forms.items():
        status, text, _ = run(["catalogue", "abb-irb140", "--convention", label])
        assert status == 0 and json.loads(text) == json.loads(json.dumps(chain_document(chain)))
    assert isinstance(forms["dh"], DHChain)


def test_the_list_names_every_entry_with_its_source_statement_and_forms():
    status, out, _ = run(["catalogue", "--json"])
    records = [json.loads(line) for line in out.splitlines()]
    assert status == 0 and [r["name"] for r in records] == list(CATALOGUE)
    for r in records:
        e = CATALOGUE[r["name"]]
        assert (r["source"], r["statement"], r["cuspidal"]) == (e.source, e.statement, e.cuspidal)
        assert r["conventions"] == list(e.conventions())
    status, text, _ = run(["catalogue"])
    assert status == 0 and all(any(line.startswith(name + "  ") for line in text.splitlines()) for name in CATALOGUE)


@pytest.mark.parametrize("argv", [["catalogue", "no-such-robot"], ["catalogue", "abb-irb140", "--convention", "xyz"],
                                  ["catalogue", "--convention", "dh"], ["catalogue", "seed-fig2a", "--json"]])
def test_bad_catalogue_requests_are_one_line(argv):
    status, out, err = run(argv)
    assert status == 2 and not out and err.count("\n") == 1 and err.startswith("cuspidal: error: ")


def test_version_is_the_package_metadata(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.split() == ["cuspidal", importlib.metadata.version("cuspidal3r")]


@pytest.mark.parametrize("command", ["classify", "oracle", "posture-change"])
def test_every_command_help_names_both_input_kinds_with_an_example(command, capsys):
    assert main([command, "--help"]) == 0
    text = capsys.readouterr().out
    examples = [line.strip() for line in text.split("examples:", 1)[1].splitlines()
                if line.strip().startswith("cuspidal")]
    assert any("--d3" in line for line in examples)  # a design
    assert any("--chain " in line for line in examples)  # a chain document


def test_atlas_help_has_a_design_and_a_chain_example(capsys):
    assert main(["atlas", "--help"]) == 0
    examples = capsys.readouterr().out.split("examples:", 1)[1].splitlines()
    assert any("--chains" in line for line in examples) and any(" --d3 " in line for line in examples)


def test_top_level_help_mentions_chains_and_the_catalogue(capsys):
    assert main(["--help"]) == 0
    text = capsys.readouterr().out
    assert "--chain FILE" in text and "--chains-csv" in text and "catalogue" in text and "--csv" in text


def test_with_limits_writes_the_arms_limits_and_is_one_line_elsewhere():
    status, out, err = run(["catalogue", "puma-560", "--convention", "dh", "--with-limits"])
    doc = json.loads(out)
    assert status == 0 and err == "" and doc["limits"] == CATALOGUE["puma-560"].limits_in("dh")
    given, _, _ = parse_chain_document(doc)
    assert given["limits"] == doc["limits"]  # a chain document the reader takes, limits and all
    _, plain, _ = run(["catalogue", "puma-560", "--convention", "dh"])
    assert json.loads(plain) == {k: v for k, v in doc.items() if k != "limits"}
    for argv in (["catalogue", "staubli-tx40", "--with-limits"],  # no source of limits found
                 ["catalogue", "seed-fig2a", "--with-limits"],  # not an industrial arm
                 ["catalogue", "--with-limits"]):  # without NAME
        status, out, err = run(argv)
        assert status == 2 and out == "" and len(err.strip().splitlines()) == 1


def test_the_list_gives_every_entrys_limits_and_their_source():
    status, out, _ = run(["catalogue", "--json"])
    records = [json.loads(line) for line in out.splitlines()]
    assert status == 0 and [r["name"] for r in records] == list(CATALOGUE)
    for r in records:
        e = CATALOGUE[r["name"]]
        assert r["limits_source"] == e.limits_source and (r["limits_source"] is None) == (not e.industrial)
        assert r["limits"] == ({label: e.limits_in(label) for label in e.conventions()} if e.limits else None)
