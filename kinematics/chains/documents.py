"""Chain documents: a chain description as the JSON object ``cuspidal ... --chain FILE`` reads, read, checked and
written here (the command line only opens the file and prints).

The three forms (angles in radians, |angle| <= 2 pi; lengths in any one unit, below 2**1023)::

    {"convention": "mdh", "joints": [{"alpha", "d", "r", "theta_offset"} x3], "point": [x, y, z]}
    {"convention": "dh", "joints": [{"a", "alpha", "d", "theta_offset"} x3], "point": [x, y, z]}
    {"convention": "poe", "H": [3 unit axes], "P": [4 offsets]}
    {"convention": "craig", "joints": [{"a", "alpha", "d", "theta_offset"} x3], "point": [x, y, z]}
    {"convention": "opw", "a1", "a2", "b", "c1", "c2", "c3", "c4", "offsets": [6], "sign_corrections": [6]}

exactly these keys, and optionally ``"limits": [[lo, hi] or null] x 3`` (rad, finite, lo < hi, |value| <= 2 pi; null
for a joint that turns freely) in any of them: read into the parameters as given (``given["limits"]``, the pairs as
written; :func:`kinematics.manipulator.limits_from_pairs` makes the JointLimits), written by
``chain_document(..., limits=...)``.

``craig`` is Craig's modified DH table, row i = (a_{i-1}, alpha_{i-1}, d_i, theta_i), frame i
reached by Rot(x, alpha_{i-1}) Trans(x, a_{i-1}) Rot(z, theta_i) Trans(z, d_i): exactly the MDH class with
alpha = alpha_{i-1}, d = a_{i-1}, r = d_i, theta_offset = theta_i (:func:`craig_chain`). ``opw`` holds the OPW
parameters exactly as opw_kinematics defines them (include/opw_kinematics/opw_parameters.h; the positioning chain is
joints 1-3 with the wrist centre as the point, c4 plays no part): opw_kinematics maps a controller's joint value
qs to its geometric angle q = qs * sign_correction - offset; the chain is built so that **its joint values are the
controller's** (qs, joints 1-3; :func:`opw_chain`), so every joint value reported for it (IK solutions, witness
paths) is a controller value; offsets and sign corrections of joints 4-6 are checked (a sign correction is 1 or -1)
and kept in the document, not used.

The chain is built by :mod:`kinematics.chains` (which checks the values: finite numbers, unit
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

__all__ = ["chain_document", "DOCUMENT_KEYS", "OPW_KEYS", "craig_chain", "opw_chain", "opw_document",
           "CHAIN_COLUMNS", "column_chain", "parse_chain_document",
           "read_chain_document", "MAX_DOCUMENT_BYTES", "in_unit"]

#: The keys of one joint of a DH-form document, by convention (the reader takes exactly these).
DOCUMENT_KEYS = {"mdh": ("alpha", "d", "r", "theta_offset"), "dh": ("a", "alpha", "d", "theta_offset"),
                 "craig": ("a", "alpha", "d", "theta_offset")}
#: The keys of an OPW document (opw_kinematics' Parameters: lengths, then the two joint maps of 6 numbers).
OPW_KEYS = ("convention", "a1", "a2", "b", "c1", "c2", "c3", "c4", "offsets", "sign_corrections")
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
    if not isinstance(doc, dict) or doc.get("convention") not in ("mdh", "dh", "poe", "craig", "opw"):
        got = doc.get("convention") if isinstance(doc, dict) else doc
        raise InvalidInputError("chain convention must be \"mdh\", \"dh\", \"poe\", \"craig\" or \"opw\", got "
                                f"{_shown(got)}")
    if "limits" in doc:
        limits = _limits(doc["limits"])
        given, chain, unit = parse_chain_document({k: v for k, v in doc.items() if k != "limits"})
        return {**given, "limits": limits}, chain, unit
    convention = doc["convention"]
    if convention == "opw":
        return _parse_opw(doc)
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
    given = {"convention": convention, "joints": joints, "point": point}
    if convention == "craig":
        return given, craig_chain(**columns, point=[v / unit for v in point]), unit
    cls = MDHChain if convention == "mdh" else DHChain
    return given, cls(**columns, point=[v / unit for v in point]), unit


def _limits(value: object) -> list:
    """The ``limits`` of a document: ``[[lo, hi] or None] x 3`` (rad, lo < hi), checked (module docstring)."""
    if not isinstance(value, list) or len(value) != 3:
        raise InvalidInputError(f"limits must be a list of 3 items, [lo, hi] (rad) or null per joint, got "
                                f"{_shown(value)}")
    out: list = []
    for j, pair in enumerate(value):
        if pair is None:
            out.append(None)
            continue
        lo, hi = _vector(pair, 2, f"limits[{j}]", "angle")
        if not lo < hi:
            raise InvalidInputError(f"limits[{j}] = [{lo:g}, {hi:g}] must have lo < hi (rad)")
        out.append([lo, hi])
    return out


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


def chain_document(chain: Chain, convention: str | None = None, limits: object = None) -> dict:
    """The chain document of ``chain`` (a JSON-ready dict of floats: ``json.dumps`` writes it exactly).

    MDHChain -> convention "mdh" (or "craig" where ``convention`` says so: the same numbers, a = d, d = r),
    DHChain -> "dh", POEChain -> "poe", parameters copied as they are (no conversion, so no rounding).
    InvalidInputError for a DH form with a base other than the identity (a document cannot hold it) or for an
    object that is not a chain. An OPW document is written from its parameters (:func:`opw_document`).
    ``limits`` (``[[lo, hi] or None] x 3`` rad, checked as the reader checks them) adds the ``"limits"`` key.
    """
    if limits is not None:
        pairs = [p if p is None else list(p) for p in limits] if isinstance(limits, (list, tuple)) else limits
        return {**chain_document(chain, convention), "limits": _limits(pairs)}
    if convention == "craig":
        if not isinstance(chain, MDHChain) or not np.array_equal(chain.base, np.eye(4)):
            raise InvalidInputError("a craig document is written of an MDHChain without a base transform")
        joints = [{"a": float(chain.d[j]), "alpha": float(chain.alpha[j]), "d": float(chain.r[j]),
                   "theta_offset": float(chain.theta_offset[j])} for j in range(3)]
        return {"convention": "craig", "joints": joints, "point": np.asarray(chain.point, dtype=float).tolist()}
    if convention is not None and convention not in ("mdh", "dh", "poe"):
        raise InvalidInputError("chain_document writes the conventions mdh, dh, poe and craig, got "
                                f"{_shown(convention)}")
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


def craig_chain(a, alpha, d, theta_offset, point) -> MDHChain:
    """The MDH chain of Craig's table (module docstring): alpha_{i-1} -> alpha, a_{i-1} -> d, d_i -> r, theta_i ->
    theta_offset (shape (3,) each; exactly, no arithmetic)."""
    return MDHChain(alpha=alpha, d=a, r=d, theta_offset=theta_offset, point=point)


def _rot(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' rotation about the unit ``axis`` by ``angle`` rad."""
    K = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * K @ K


def opw_chain(a1: float, a2: float, b: float, c1: float, c2: float, c3: float, offsets=(0.0, 0.0, 0.0),
              sign_corrections=(1, 1, 1)) -> POEChain:
    """The OPW positioning chain whose joint values are the controller's qs (module docstring).

    The OPW geometry (kinematics.chains.published.opw_poe: axes h = ez, ey, ey, offsets P) at the geometric angle
    q = s qs - o: rot(h_j, s_j qs_j - o_j) = rot(h_j, -o_j) rot(s_j h_j, qs_j), and the rotations about one axis
    commute, so with C_j = rot(h_1, -o_1) ... rot(h_j, -o_j) the chain is the POE form H = (s_1 h_1, C_1 s_2 h_2,
    C_2 s_3 h_3), P = (P_0, C_1 P_1, C_2 P_2, C_3 P_3): FK(qs) = OPW's wrist centre at q = s qs - o.
    """
    ex, ey, ez = np.eye(3)
    H = [ez, ey, ey]
    P = [np.zeros(3), a1 * ex + c1 * ez, c2 * ez, a2 * ex + b * ey + c3 * ez]
    C = [np.eye(3)]
    for j in range(3):
        C.append(C[-1] @ _rot(H[j], -float(offsets[j])))
    return POEChain(H=[float(sign_corrections[j]) * (C[j] @ H[j]) for j in range(3)],
                    P=[P[0]] + [C[j + 1] @ P[j + 1] for j in range(3)])


def opw_document(a1: float, a2: float, b: float, c1: float, c2: float, c3: float, c4: float,
                 offsets=(0.0,) * 6, sign_corrections=(1,) * 6) -> dict:
    """The OPW chain document of opw_kinematics' parameters (JSON-ready; read back by :func:`parse_chain_document`)."""
    lengths = dict(a1=a1, a2=a2, b=b, c1=c1, c2=c2, c3=c3, c4=c4)
    return {"convention": "opw", **{k: float(v) for k, v in lengths.items()},
            "offsets": [float(v) for v in offsets], "sign_corrections": [int(v) for v in sign_corrections]}


def _parse_opw(doc: dict) -> tuple[dict, POEChain, float]:
    """:func:`parse_chain_document` of an OPW document (module docstring)."""
    _keys(doc, OPW_KEYS, "chain")
    lengths = {k: _number(doc[k], k, "length") for k in OPW_KEYS[1:8]}
    offsets = _vector(doc["offsets"], 6, "offsets", "angle")
    signs = _vector(doc["sign_corrections"], 6, "sign_corrections")
    bad = [i for i, v in enumerate(signs) if v not in (1.0, -1.0)]
    if bad:
        raise InvalidInputError(f"sign_corrections[{bad[0]}] must be 1 or -1 (opw_kinematics' sign correction), got "
                                f"{signs[bad[0]]:g}")
    unit = unit_scale(lengths.values())
    given = {"convention": "opw", **lengths, "offsets": offsets, "sign_corrections": [int(v) for v in signs]}
    scaled = {k: lengths[k] / unit for k in ("a1", "a2", "b", "c1", "c2", "c3")}
    return given, opw_chain(**scaled, offsets=offsets[:3], sign_corrections=signs[:3]), unit


def in_unit(chain: MDHChain | DHChain | POEChain, unit: float) -> MDHChain | DHChain | POEChain:
    """``chain`` (lengths in ``unit``, as :func:`parse_chain_document` gives it) with its lengths in the document's
    unit: times ``unit``, a power of two (:func:`kinematics.chains.units.unit_scale`), so exactly the document's
    numbers; the chain itself for ``unit`` 1."""
    if unit == 1.0:
        return chain
    if isinstance(chain, POEChain):
        return POEChain(H=chain.H, P=chain.P * unit)
    if isinstance(chain, MDHChain):
        return MDHChain(alpha=chain.alpha, d=chain.d * unit, r=chain.r * unit, theta_offset=chain.theta_offset,
                        point=chain.point * unit)
    return DHChain(a=chain.a * unit, alpha=chain.alpha, d=chain.d * unit, theta_offset=chain.theta_offset,
                   point=chain.point * unit)
