"""cuspidal.arguments: every string gives a value or one ArgumentTypeError, never another exception."""

from __future__ import annotations

import argparse
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cuspidal.arguments import (
    MAX_SEED,
    finite_float,
    integer_at_least,
    number_line,
    optional_positive_float,
    parse_number,
    positive_float,
    positive_int,
    seed,
)

PARSERS = [finite_float, positive_float, optional_positive_float, positive_int, seed, integer_at_least(16)]


@given(st.text(), st.sampled_from(PARSERS))
def test_any_text_gives_a_value_or_one_argument_error(text, parse):
    try:
        v = parse(text)
    except argparse.ArgumentTypeError as exc:
        assert str(exc)
    else:
        assert v is None or math.isfinite(v)


@pytest.mark.parametrize("text, value", [("1", 1.0), (" -2.5e-3 ", -2.5e-3), (".5", 0.5), ("1e308", 1e308)])
def test_finite_numbers(text, value):
    assert finite_float(text) == value


@pytest.mark.parametrize("text", ["nan", "inf", "-inf", "1e309", "", "1,5", "0x10", "1_000", "one"])
def test_not_finite_numbers(text):
    with pytest.raises(argparse.ArgumentTypeError):
        finite_float(text)


@pytest.mark.parametrize("text", ["0", "-1", "1e-400"])
def test_positive_numbers_refuse_zero_and_below(text):
    with pytest.raises(argparse.ArgumentTypeError):
        positive_float(text)


def test_integers():
    assert positive_int("3") == 3 and seed("0") == 0 and seed(str(MAX_SEED)) == MAX_SEED
    for bad in ("0", "3.0", "1e3", "-1", ""):
        with pytest.raises(argparse.ArgumentTypeError):
            positive_int(bad)
    for bad in ("-1", str(MAX_SEED + 1), "99999999999999999999999"):
        with pytest.raises(argparse.ArgumentTypeError):
            seed(bad)
    assert integer_at_least(16)("16") == 16
    with pytest.raises(argparse.ArgumentTypeError):
        integer_at_least(16)("15")


def test_optional_positive_float_takes_none():
    assert optional_positive_float("none") is None and optional_positive_float("2") == 2.0


_CELL = st.one_of(st.text(max_size=8), st.floats().map(repr), st.integers().map(str),
                  st.sampled_from(["1e308", "1e309", "-0", ".5", " 2 ", "nan", "1_0", "0x1", ""]))


@given(st.lists(_CELL, min_size=1, max_size=5), st.integers(1, 5))
def test_number_line_agrees_with_parse_number_field_by_field(cells, count):
    text = ",".join(cells)
    values = number_line(count)(text)
    fields = text.split(",")
    try:
        expected = tuple(parse_number(f) for f in fields) if len(fields) == count else None
    except ValueError:
        expected = None
    assert values == expected


@pytest.mark.parametrize("text", ["-2.5e-05", "-1E3", "-.5e+2", "-3", "-0.25"])
def test_negative_numbers_in_any_notation_are_values_not_options(text):
    from cuspidal.arguments import OneLineParser

    p = OneLineParser(prog="t")
    p.add_argument("--point", nargs=3, type=finite_float)
    p.add_argument("--seed", type=int)
    assert p.parse_args(["--point", "1", text, text]).point == [1.0, float(text), float(text)]


@given(st.floats(allow_nan=False, allow_infinity=False, max_value=-1e-300))
def test_any_negative_float_as_written_by_repr_is_a_value(x):
    from cuspidal.arguments import OneLineParser

    p = OneLineParser(prog="t")
    p.add_argument("--point", nargs=3, type=finite_float)
    assert p.parse_args(["--point", repr(x), "0", "0"]).point[0] == x
