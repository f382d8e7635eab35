"""``cuspidal oracle --csv`` workers: one process by default (no pool to start), and the same output, in
input order, with a pool of workers."""

from __future__ import annotations

import pytest

import planning.parallel
from cuspidal.cli import main

ROWS = "d2,d3,d4,r2\n1,2,1.5,1\n1,abc,1,1\n1,0.5,2,0.5\n2,4,3,2\n1,0.7,0.3,0.2\n"


@pytest.fixture
def pools(monkeypatch) -> list[int]:
    """The worker counts the command asks planning.parallel.parallel_map for (which still runs)."""
    calls: list[int] = []
    real = planning.parallel.parallel_map

    def spy(fn, items, *, workers=None, window=None):
        calls.append(workers)
        return real(fn, items, workers=workers, window=window)

    monkeypatch.setattr(planning.parallel, "parallel_map", spy)
    return calls


def _batch(capsys, tmp_path, *flags) -> tuple[int, str]:
    f = tmp_path / "designs.csv"
    f.write_text(ROWS)
    code = main(["oracle", "--csv", str(f), "--json", *flags])
    return code, capsys.readouterr().out


def test_default_is_one_process_and_a_pool_gives_the_same_output(capsys, tmp_path, pools):
    code, default = _batch(capsys, tmp_path)
    code2, pooled = _batch(capsys, tmp_path, "--workers", "2")
    assert pools == [1, 2]
    assert code == code2 == 1 and pooled == default and len(default.splitlines()) == 5
