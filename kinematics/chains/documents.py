"""Chain documents: a chain description as the JSON object ``cuspidal ... --chain FILE`` reads, read, checked and
written here (the command line only opens the file and prints).

The three forms (angles in radians, |angle| <= 2 pi; lengths in any one unit, below 2**1023)::

    {"convention": "mdh", "joints": [{"alpha", "d", "r", "theta_offset"} x3], "point": [x, y, z]}
    {"convention": "dh", "joints": [{"a", "alpha", "d", "theta_offset"} x3], "point": [x, y, z]}
    {"convention": "poe", "H": [3 unit axes], "P": [4 offsets]}

exactly these keys; the chain is built by :mod:`kinematics.chains` (which checks the values: finite numbers, unit
axes). :func:`read_chain_document` / :func:`parse_chain_document` read one (InvalidInputError, one line, for a bad
document), :func:`chain_document` writes one; the reader builds the written chain back. A document has no base
transform, so a DH form whose ``base`` is not the identity has no document of its own: it is refused (write
``chain_document(to_poe(chain))`` instead).

A ``--chains-csv`` row is the modified-DH chain of :data:`CHAIN_COLUMNS` (joint 1 on the base z axis, point
(d4, 0, r4) in frame 3): :func:`column_chain`.
"""

from __future__ import annotations

import json
import math
import numpy as np

from ..errors import InvalidDesignError, InvalidInputError
from ..validation import HugeInteger, shown
from .description import Chain, DHChain, MDHChain, POEChain
from .units import MAX_CHAIN_LENGTH, length_out_of_range, unit_scale

__all__ = ["chain_document", "DOCUMENT_KEYS", "CHAIN_COLUMNS", "column_chain", "parse_chain_document",
           "read_chain_document", "MAX_DOCUMENT_BYTES"]

#: The keys of one joint of a DH-form document, by convention (the reader takes exactly these).
DOCUMENT_KEYS = {"mdh": ("alpha", "d", "r", "theta_offset"), "dh": ("a", "alpha", "d", "theta_offset")}
#: The columns of ``--chains-csv``, in the order of the values of :func:`column_chain`.
CHAIN_COLUMNS = ("alpha2", "d2", "r2", "alpha3", "d3", "r3", "d4", "r4")
#: The joint parameters that are angles (radians); the others are lengths.
_ANGLE_KEYS = ("alpha", "theta_offset")
#: The largest chain document read (bytes): a document is a few hundred; ``/dev/zero`` is refused after this.
MAX_DOCUMENT_BYTES = 1 << 20
#: Integers of more digits than this are not converted (any such integer is beyond the float range).
_MAX_INTEGER_DIGITS = 400
#: How much of a bad value a message echoes (characters).
_ECHO = 60


class _DuplicateKey(Exception):
    pass


def _pairs(pairs: list[tuple[str, object]]) -> dict:
    """A JSON object, refusing a key given twice (the json module would keep the last one silently)."""
    obj = dict(pairs)
    if len(obj) != len(pairs):
        seen: set[str] = set()
        raise _DuplicateKey(next(k for k, _ in pairs if k in seen or seen.add(k)))
    return obj


def _integer(text: str) -> int | HugeInteger:
    digits = len(text.lstrip("-"))
    return HugeInteger(digits) if digits > _MAX_INTEGER_DIGITS else int(text)


def _shown(value: object) -> str:
    """``value`` as JSON for a message, cut after about :data:`_ECHO` characters (kinematics.validation.shown:
    a 12-million-number list gives one short line)."""
    return shown(value, _ECHO, notation="json")


def _number(value: object, where: str, kind: str = "number") -> float:
    """A finite float of a document; ``kind`` 'angle' (radians, |x| <= 2 pi) or 'length' (|x| < 2**1023)."""
    range_error = f"{where} must be a number within the float range (|x| < 1.8e308), got an integer of"
    if isinstance(value, HugeInteger):
        raise InvalidInputError(f"{range_error} {value.digits} digits")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidInputError(f"{where} must be a number, got {_shown(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise InvalidInputError(f"{range_error} {len(str(abs(value)))} digits") from None
    if not math.isfinite(x):
        raise InvalidInputError(f"{where} must be finite, got {value}")
    if kind == "angle" and abs(x) > 2.0 * math.pi:
        raise InvalidInputError(f"{where} = {x:g} is not an angle in [-2 pi, 2 pi] rad: angles in a chain "
                                "document are in radians (was it given in degrees?)")
    if kind == "length" and abs(x) >= MAX_CHAIN_LENGTH:
        raise InvalidInputError(length_out_of_range(where, x))
    return x


def _vector(value: object, length: int, where: str, kind: str = "number") -> list[float]:
    if not isinstance(value, list) or len(value) != length:
        got = f"a list of {len(value)} items" if isinstance(value, list) and len(value) > length else _shown(value)
        raise InvalidInputError(f"{where} must be a list of {length} numbers, got {got}")
    return [_number(v, f"{where}[{i}]", kind) for i, v in enumerate(value)]


def _keys(obj: object, expected: tuple[str, ...], where: str) -> dict:
    if not isinstance(obj, dict):
        raise InvalidInputError(f"{where} must be a JSON object, got {_shown(obj)}")
    missing = [k for k in expected if k not in obj]
    extra = sorted(k for k in obj if k not in expected)
    if missing or extra:
        unknown = ", ".join(k[:_ECHO] for k in extra[:5]) + (f" and {len(extra) - 5} more" if len(extra) > 5 else "")
        parts = ([f"missing {', '.join(missing)}"] if missing else []) + ([f"unknown {unknown}"] if extra else [])
        raise InvalidInputError(f"{where}: {'; '.join(parts)} (expected keys {', '.join(expected)})")
    return obj


def parse_chain_document(doc: object) -> tuple[dict, MDHChain | DHChain | POEChain, float]:
    """(the parameters as given, the chain in the unit :func:`unit_scale`, that unit) of a parsed chain document.

    Angles (alpha, theta_offset) are in radians, |angle| <= 2 pi; lengths below 2**1023 in magnitude.
    InvalidInputError if the document is malformed.
    """
    if not isinstance(doc, dict) or doc.get("convention") not in ("mdh", "dh", "poe"):
        got = doc.get("convention") if isinstance(doc, dict) else doc
        raise InvalidInputError(f"chain convention must be \"mdh\", \"dh\" or \"poe\", got {_shown(got)}")
    convention = doc["convention"]
    if convention == "poe":
        _keys(doc, ("convention", "H", "P"), "chain")
        if not isinstance(doc["H"], list) or len(doc["H"]) != 3:
            raise InvalidInputError("chain H must be a list of 3 axes")
        if not isinstance(doc["P"], list) or len(doc["P"]) != 4:
            raise InvalidInputError("chain P must be a list of 4 offsets")
        H = [_vector(h, 3, f"H[{i}]") for i, h in enumerate(doc["H"])]
        P = [_vector(p, 3, f"P[{i}]", "length") for i, p in enumerate(doc["P"])]
        unit = unit_scale(v for p in P for v in p)
        try:
            return {"convention": "poe", "H": H, "P": P}, POEChain(H=H, P=[[v / unit for v in p] for p in P]), unit
        except InvalidDesignError as exc:
            raise InvalidInputError(f"chain: {exc}") from None
    _keys(doc, ("convention", "joints", "point"), "chain")
    names = DOCUMENT_KEYS[convention]
    if not isinstance(doc["joints"], list) or len(doc["joints"]) != 3:
        raise InvalidInputError("chain joints must be a list of 3 joints")
    joints = [{k: _number(_keys(j, names, f"joints[{i}]")[k], f"joints[{i}].{k}",
                          "angle" if k in _ANGLE_KEYS else "length") for k in names}
              for i, j in enumerate(doc["joints"])]
    point = _vector(doc["point"], 3, "point", "length")
    lengths = [k for k in names if k in ("a", "d", "r")]
    unit = unit_scale([j[k] for j in joints for k in lengths] + point)
    columns = {k: [j[k] / unit if k in lengths else j[k] for j in joints] for k in names}
    cls = MDHChain if convention == "mdh" else DHChain
    return ({"convention": convention, "joints": joints, "point": point},
            cls(**columns, point=[v / unit for v in point]), unit)


def read_chain_document(path: str) -> tuple[dict, MDHChain | DHChain | POEChain, float]:
    """:func:`parse_chain_document` of the JSON file at ``path``; InvalidInputError if it is not a JSON document
    of at most :data:`MAX_DOCUMENT_BYTES` bytes, nested too deeply, or gives a key twice in one object."""
    with open(path, "rb") as stream:
        data = stream.read(MAX_DOCUMENT_BYTES + 1)
    if len(data) > MAX_DOCUMENT_BYTES:
        raise InvalidInputError(f"{path} is longer than {MAX_DOCUMENT_BYTES} bytes: not a chain document "
                                "(a few hundred bytes)")
    try:
        doc = json.loads(data, parse_constant=lambda c: float(c), parse_int=_integer, object_pairs_hook=_pairs)
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InvalidInputError(f"{path} is not a JSON document: {exc}") from None
    except RecursionError:
        raise InvalidInputError(f"{path} is nested too deeply to be a chain document (which is 3 levels deep)") \
            from None
    except _DuplicateKey as exc:
        raise InvalidInputError(f"{path}: the key {_shown(exc.args[0])} is given twice in one object "
                                "(give each key once)") from None
    try:
        return parse_chain_document(doc)
    except RecursionError:  # a value nested deeper than the messages can show
        raise InvalidInputError(f"{path} is nested too deeply to be a chain document (which is 3 levels deep)") \
            from None


def chain_document(chain: Chain) -> dict:
    """The chain document of ``chain`` (a JSON-ready dict of floats: ``json.dumps`` writes it exactly).

    MDHChain -> convention "mdh", DHChain -> "dh", POEChain -> "poe", parameters copied as they are
    (no conversion, so no rounding). InvalidInputError for a DH form with a base other than the identity
    (a document cannot hold it) or for an object that is not a chain.
    """
    if isinstance(chain, POEChain):
        return {"convention": "poe", "H": np.asarray(chain.H, dtype=float).tolist(),
                "P": np.asarray(chain.P, dtype=float).tolist()}
    if isinstance(chain, (MDHChain, DHChain)):
        convention = "mdh" if isinstance(chain, MDHChain) else "dh"
        if not np.array_equal(chain.base, np.eye(4)):
            raise InvalidInputError(f"this {convention.upper()} chain has a base transform, which a chain document "
                                    "cannot hold: write the document of its POE form (to_poe) instead")
        keys = DOCUMENT_KEYS[convention]
        joints = [{k: float(getattr(chain, k)[j]) for k in keys} for j in range(3)]
        return {"convention": convention, "joints": joints, "point": np.asarray(chain.point, dtype=float).tolist()}
    raise InvalidInputError("a chain document is written of an MDHChain, DHChain or POEChain, got "
                            + type(chain).__name__)


def column_chain(v: tuple[float, ...]) -> MDHChain:
    """The modified-DH chain of one ``--chains-csv`` row (values in the order of :data:`CHAIN_COLUMNS`)."""
    alpha2, d2, r2, alpha3, d3, r3, d4, r4 = v
    return MDHChain(alpha=[0.0, alpha2, alpha3], d=[0.0, d2, d3], r=[0.0, r2, r3], point=[d4, 0.0, r4])
