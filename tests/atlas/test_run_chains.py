"""run_atlas over chains and ``cuspidal atlas --chains``: outputs, resume, the locked directory, bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ._grids import run_with
from atlas.result import AtlasResult
from atlas.sweep import run_sweep
from atlas.outputs import OutputLock, OutputLockedError
from cuspidal import cli
from kinematics import CuspidalError

from ._grids import alpha3_d4_spec


def _main(argv):
    try:
        return cli.main(["atlas", *argv])
    except SystemExit as exc:  # argparse's own errors
        return exc.code


def test_run_writes_every_output_and_resumes(tmp_path):
    spec = alpha3_d4_spec()
    seen = []
    run = run_with(spec, tmp_path / "o", scheduler="in-process", oracle=3, progress=lambda *a: seen.append(a))
    names = sorted(p.name for p in (tmp_path / "o").iterdir())
    assert names == [".atlas.lock", "cache", "chain_atlas.npz", "chain_atlas.png", "oracle.json", "summary.json"]
    assert seen[0] == ("sweep", 0, 4) and ("oracle", 3, 3) in seen
    saved = AtlasResult.load(tmp_path / "o" / "chain_atlas.npz")
    direct = run_sweep(spec)
    for k in ("cusps", "max_iks", "aspects", "nodes", "cuspidal", "generic", "error"):
        np.testing.assert_array_equal(saved[k], direct[k], err_msg=k)
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["counts"]["chains"] == spec.size == s["counts"]["cuspidal"] + s["counts"]["noncuspidal"]
    assert s["orthogonal"]["designs"] == 12 and s["oracle"]["chains"] == 3
    assert len(json.loads((tmp_path / "o" / "oracle.json").read_text())) == 3
    again = run_with(spec, tmp_path / "o", scheduler="in-process")
    assert again.summary["sweep"]["reused"] == 4 and again.summary["sweep"]["chains_per_second"] is None


@pytest.mark.parametrize("kw", [{"oracle": 10_000}, {"seed": -1}, {"workers": 0}, {"worker_timeout": 0},
                                {"slices": 0}, {"oracle_time": -1.0}, {"workers": 2, "scheduler": "tcp://x:1"}])
def test_bad_arguments_fail_before_any_work(tmp_path, kw):
    with pytest.raises(CuspidalError):
        run_with(alpha3_d4_spec(), tmp_path / "o", **kw)
    assert not (tmp_path / "o").exists()


def test_a_locked_output_directory_fails_at_once(tmp_path):
    with OutputLock(tmp_path / "o"), pytest.raises(OutputLockedError):
        run_with(alpha3_d4_spec(), tmp_path / "o", scheduler="in-process")


def test_the_command_sweeps_chains_in_degrees(tmp_path, capfd):
    out = tmp_path / "c"
    rc = _main(["--chains", "--axis", "alpha3=70:110:9", "--axis", "d4=0.05:5:12", "--base", "d3=2", "--chunk", "30",
                "--scheduler", "in-process", "--out", str(out), "--json"])
    captured = capfd.readouterr()
    assert rc == 0, captured.err
    s = json.loads(captured.out)
    res = AtlasResult.load(out / "chain_atlas.npz")
    assert res.spec == alpha3_d4_spec()  # degrees on the command line, radians in the library
    assert s["counts"]["chains"] == 108 and s["orthogonal"]["designs"] == 12
    assert "cuspidal atlas --chains --axis alpha3=70:110:9" in res.meta["command"]


@pytest.mark.parametrize("argv", [["--chains", "--d3", "0.1:2:3"], ["--axis", "d4=1:2:3"],
                                  ["--chains", "--axis", "d4=1:2:3"], ["--chains", "--axis", "q=1:2:3"],
                                  ["--chains", "--axis", "d4"], ["--chains", "--base", "d3=x"],
                                  ["--chains", "--base", "d3=1", "--base", "d3=2"],
                                  ["--chains", "--axis", "d4=1:2:3", "--axis", "d4=1:3:3"],
                                  ["--chains", "--samples", "16"], ["--chains", "--oracle", "999999"]])
def test_bad_chain_input_is_one_line_exit_2(argv, tmp_path, capsys):
    rc = _main([*argv, "--scheduler", "in-process", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists()


def test_topology_of_chains_labels_the_seed_family_only_and_matches_the_seeds_code():
    from atlas.seed_family import NOT_IN_SEED_FAMILY, seed_family_mask
    from kinematics.topology import topology_batch

    spec = alpha3_d4_spec(topology=True)
    res = run_sweep(spec)
    cols = res.columns()
    family = seed_family_mask(cols)
    label = res["seed_topology"]
    assert family.any() and (~family).any()
    assert np.all(label[~family] == NOT_IN_SEED_FAMILY)
    # the seed family's labels are the seed's own numeric topology of (d2, d3, d4, r2), computed independently
    expected = topology_batch(*(cols[k][family] for k in ("d2", "d3", "d4", "r2"))).numeric
    np.testing.assert_array_equal(label[family], expected)
    # the counts without topology are the same sweep's
    plain = run_sweep(alpha3_d4_spec())
    for k in ("cusps", "nodes", "aspects", "error"):
        np.testing.assert_array_equal(res[k], plain[k], err_msg=k)
