"""One rule for "is this chain in the seed's orthogonal family?" (kinematics.chains.family), at both sides of its
tolerance TOL_FAMILY, for one chain (family_lengths, any convention) and for column chains (family_of_columns,
in_seed_family), and the power-of-two unit (kinematics.chains.units)."""

import math

import numpy as np
import pytest

from kinematics import Design
from kinematics.chains import chain_from_design, to_dh, to_poe
from kinematics.chains.documents import column_chain
from kinematics.chains.family import TOL_FAMILY, family_lengths, family_of_columns, in_seed_family
from kinematics.chains.units import MAX_CHAIN_LENGTH, power_of_two_units, unit_scale
from kinematics.errors import InvalidInputError

HALF_PI = math.pi / 2
#: The seed family row (d2, r2, d3, d4) = (1, 0.5, 2, 1.5) as CHAIN_COLUMNS.
ROW = (-HALF_PI, 1.0, 0.5, HALF_PI, 2.0, 0.0, 1.5, 0.0)


def _row(**changes):
    keys = ("alpha2", "d2", "r2", "alpha3", "d3", "r3", "d4", "r4")
    v = dict(zip(keys, ROW))
    v.update(changes)
    return tuple(v[k] for k in keys)


@pytest.mark.parametrize("form", [lambda c: c, to_dh, to_poe])
def test_a_design_is_in_the_family_in_every_convention(form):
    d = Design(d3=2.0, d4=1.5, r2=0.5)
    got = family_lengths(form(chain_from_design(d)))
    assert got is not None
    assert np.allclose(got, (d.d2, d.d3, d.d4, d.r2), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("key, base", [("alpha2", -HALF_PI), ("alpha3", HALF_PI)])
def test_angles_at_both_sides_of_the_tolerance(key, base):
    inside, outside = _row(**{key: base + TOL_FAMILY / 4}), _row(**{key: base + 8 * TOL_FAMILY})
    assert family_lengths(column_chain(inside)) is not None
    assert family_lengths(column_chain(outside)) is None
    assert in_seed_family(*np.array([inside, outside]).T).tolist() == [True, False]


def test_height_of_the_point_at_both_sides_of_the_tolerance():
    L = 1.0 + 0.5 + 2.0 + 1.5
    inside, outside = _row(r4=TOL_FAMILY * L / 4), _row(r4=8 * TOL_FAMILY * L)
    assert family_lengths(column_chain(inside)) is not None
    assert family_lengths(column_chain(outside)) is None
    # r3 + r4 = 0: the point at height 0 above the common normal of axes 2 and 3 -- the same design
    moved = _row(r3=0.7, r4=-0.7)
    assert np.allclose(family_lengths(column_chain(moved)), (1.0, 2.0, 1.5, 0.5), rtol=1e-12)
    assert in_seed_family(*np.array([inside, outside, moved]).T).tolist() == [True, False, True]


def test_the_mirror_image_is_not_in_the_family():
    mirror = _row(alpha2=HALF_PI, alpha3=-HALF_PI)
    assert family_lengths(column_chain(mirror)) is None
    assert family_of_columns([mirror]) == [None]


def test_columns_are_decided_in_their_unit_and_answered_in_the_rows_unit():
    rows = [ROW, tuple(x * 2.0**40 if i not in (0, 3) else x for i, x in enumerate(ROW)), _row(alpha2=0.3)]
    got = family_of_columns(rows)
    assert got[0] == (1.0, 2.0, 1.5, 0.5)
    assert got[1] == tuple(x * 2.0**40 for x in (1.0, 2.0, 1.5, 0.5))
    assert got[2] is None


def test_unit_scale():
    assert unit_scale([0.0, 0.0]) == 1.0
    assert unit_scale([3.0, -0.5]) == 4.0 and unit_scale([0.75]) == 1.0 and unit_scale([1.0]) == 2.0
    assert power_of_two_units([3.0, 0.0, np.inf, np.nan, 1e300]).tolist() == [4.0, 1.0, 1.0, 1.0,
                                                                               2.0 ** math.frexp(1e300)[1]]
    with pytest.raises(InvalidInputError):
        unit_scale([MAX_CHAIN_LENGTH])
    assert unit_scale([np.nextafter(MAX_CHAIN_LENGTH, 0)]) == 2.0**1023
