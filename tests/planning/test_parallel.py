"""planning.parallel.parallel_map: input order, the same results as a serial map, errors surface."""

from __future__ import annotations

import os

import pytest

from kinematics.errors import InvalidInputError
from planning.parallel import parallel_map


def _square_after_a_while(x: int) -> int:
    # later items finish first for x % 3 == 0, so an unordered map would be caught
    import time

    time.sleep(0.002 * (3 - x % 3))
    return x * x


def _fail_on_seven(x: int) -> int:
    if x == 7:
        raise RuntimeError("seven")
    return x


def _pid(_: int) -> int:
    return os.getpid()


def test_results_in_input_order_and_equal_to_serial_map():
    items = list(range(40))
    assert list(parallel_map(_square_after_a_while, items, workers=2, window=5)) == [x * x for x in items]
    assert list(parallel_map(_square_after_a_while, items, workers=1)) == [x * x for x in items]


def test_work_runs_in_other_processes_unless_one_worker():
    assert set(parallel_map(_pid, range(8), workers=2)) - {os.getpid()}
    assert set(parallel_map(_pid, range(3), workers=1)) == {os.getpid()}


def test_an_error_surfaces_at_its_item_after_the_earlier_results():
    got = []
    with pytest.raises(RuntimeError, match="seven"):
        for r in parallel_map(_fail_on_seven, range(20), workers=2):
            got.append(r)
    assert got == list(range(7))


def test_lazy_source_and_early_stop():
    g = parallel_map(_square_after_a_while, iter(range(10**12)), workers=2, window=3)
    assert [next(g) for _ in range(4)] == [0, 1, 4, 9]
    g.close()  # terminates the pool; must not hang or consume the endless source


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "2"])
def test_bad_worker_counts_are_refused(bad):
    with pytest.raises(InvalidInputError):
        list(parallel_map(_pid, range(2), workers=bad))


def _die_on_three(x: int) -> int:
    if x == 3:
        os._exit(1)  # a worker killed mid-task (out of memory, kill -9)
    return x


def test_a_dead_worker_breaks_the_map_instead_of_hanging():
    from concurrent.futures.process import BrokenProcessPool

    with pytest.raises(BrokenProcessPool):
        list(parallel_map(_die_on_three, range(10), workers=2))
