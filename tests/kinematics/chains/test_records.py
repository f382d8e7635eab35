"""kinematics.chains.records: the batch records of column chains equal the one-chain records (counts exactly, cusp
points to TOL_POINT of the length scale), a row's record does not depend on the other rows, and a row that cannot
be counted is an error record while the others are kept."""

import math

import numpy as np

from kinematics.chains.documents import CHAIN_COLUMNS, column_chain
from kinematics.chains.records import chain_record, column_records
from kinematics.chains.units import MAX_CHAIN_LENGTH

HALF_PI = math.pi / 2
#: Cusp points of the batch and of the one-chain record agree to this times the length scale.
TOL_POINT = 1e-9
ROWS = np.array([
    (-HALF_PI, 1.0, 0.5, HALF_PI, 2.0, 0.0, 1.5, 0.0),  # the seed's family: an orthogonal block
    (0.9, 1.2, -0.4, -1.1, 0.8, 0.3, 1.4, -0.2),
    (2.2, 0.7, 0.9, 0.5, 1.9, -0.6, 0.6, 0.4),
    (-HALF_PI, 3e5, 1e5, HALF_PI, 6e5, 2e5, 4e5, -2e5),  # r3 + r4 = 0: in the family, in a large unit
])


def _same(a, b, scale):
    pa, pb = np.array(a["numeric"].pop("cusp_points")), np.array(b["numeric"].pop("cusp_points"))
    assert a == b
    assert pa.shape == pb.shape and (pa.size == 0 or np.abs(pa - pb).max() <= TOL_POINT * scale)


def test_batch_records_equal_one_chain_records():
    records = column_records(ROWS)
    for row, rec in zip(ROWS, records):
        chain = column_chain(row)
        one = chain_record(dict(zip(CHAIN_COLUMNS, row.tolist())), chain)
        _same(rec, one, chain.length_scale)
    assert records[0]["orthogonal"] is not None and records[3]["orthogonal"] is not None
    assert records[1]["orthogonal"] is None


def test_a_row_does_not_depend_on_the_others():
    together = column_records(ROWS)
    for k in range(len(ROWS)):
        assert column_records(ROWS[k:k + 1])[0] == together[k]
    assert column_records(ROWS[::-1]) == together[::-1]


def test_a_row_beyond_the_float_unit_is_an_error_row():
    bad = ROWS[1].copy()
    bad[1] = MAX_CHAIN_LENGTH
    records = column_records(np.array([ROWS[0], bad, ROWS[2]]))
    assert set(records[1]) == {"error"}
    assert records[0] == column_records(ROWS[:1])[0] and records[2] == column_records(ROWS[2:3])[0]
