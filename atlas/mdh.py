"""Any 3R chain as an atlas family: two or three modified-DH parameters swept around a base chain.

The chains are those of ``cuspidal classify --chains-csv`` (the batch chain format): modified DH,
joint 1 on the base z axis (alpha1 = d1 = r1 = 0), the operation point (d4, 0, r4) in frame 3,
described by the eight :data:`CHAIN_PARAMETERS` alpha2, d2, r2, alpha3, d3, r3, d4, r4 (angles in
rad, lengths in any one unit). A grid sweeps two or three distinct parameters (N >= 2 values each,
any sign); every other parameter keeps its base value. The default base (:data:`DEFAULT_BASE`) is the
seed's orthogonal family (alpha2 = -90 deg, alpha3 = 90 deg, r3 = r4 = 0) at d2 = 1, d3 = 2, r2 = 1.

Per chain (:data:`CHAIN_FIELDS`), one call of :func:`kinematics.chains.analyse_mdh_columns` per chunk
(vectorised across its chains): cusps, nodes, max IKS, exact aspects, the numeric verdict
``cuspidal`` (cusps > 0) and ``generic``. A chain the analysis refuses gets zero counts and its reason
as a code in ``error`` (:func:`error_code` of the batch's typed :class:`kinematics.chains.batch.RowError`).
With ``topology`` also :data:`CHAIN_TOPOLOGY_FIELDS` (:mod:`atlas.seed_family`).
"""

from __future__ import annotations

import functools
import hashlib
import math
from pathlib import Path

import numpy as np

import kinematics
from kinematics import CuspidalError
from kinematics.chains import analyse_mdh_columns
from kinematics.chains.batch import DEFAULT_BATCH_SAMPLES, RowError

from .axes import Axis
from .family import Family
from .seed_family import CHAIN_PARAMETERS, CHAIN_TOPOLOGY_FIELDS, chain_topology_fields

__all__ = ["CHAINS", "MDHFamily", "CHAIN_PARAMETERS", "ANGLES", "DEFAULT_BASE", "CHAIN_FIELDS", "MIN_CHAIN_SAMPLES",
           "MAX_CHAIN_DESIGNS", "CHAIN_CHUNK_FORMAT", "chain_code_fingerprint", "shown_value", "axis_text",
           "ERROR_CODES", "OTHER_REASON", "error_code", "error_reason"]

#: The parameters that are angles (rad in the library; degrees on the command line).
ANGLES = frozenset({"alpha2", "alpha3"})
#: The orthogonal seed-family base chain (rad and units of d2).
DEFAULT_BASE = {"alpha2": -math.pi / 2, "d2": 1.0, "r2": 1.0, "alpha3": math.pi / 2, "d3": 2.0, "r3": 0.0,
                "d4": 3.0, "r4": 0.0}
#: Fewest theta3 samples the batch analysis accepts.
MIN_CHAIN_SAMPLES = 32
#: Largest grid of one chain sweep (at ~1,000 chains/s per core this is hours already).
MAX_CHAIN_DESIGNS = 20_000_000
#: Bumped whenever the content or layout of a chain chunk file changes.
CHAIN_CHUNK_FORMAT = 1

#: Per-chain fields (kinematics.chains.ChainCounts) and their dtypes; ``error`` is :func:`error_code`.
CHAIN_FIELDS: dict[str, str] = {
    "cusps": "i2",
    "nodes": "i2",
    "max_iks": "i1",
    "aspects": "i2",
    "cuspidal": "?",
    "generic": "?",
    "error": "i1",
}

#: The ``error`` code of each refusal (0: the chain is counted).
ERROR_CODES = {RowError.NON_FINITE: 1, RowError.AXES_12_PARALLEL: 2, RowError.AXES_12_MEET: 3,
               RowError.AXES_23_COINCIDE: 4, RowError.POINT_ON_AXIS_3: 5}
#: The ``error`` code of the other refusals (the singular set not resolved by sampling, not a valid chain).
OTHER_REASON = -1
_REASONS = {code: reason.value for reason, code in ERROR_CODES.items()}


def error_code(reason: RowError | None) -> int:
    """The ``error`` field of a row of the batch with refusal ``reason`` (None: counted, 0)."""
    return 0 if reason is None else ERROR_CODES.get(reason, OTHER_REASON)


def error_reason(code: int) -> str:
    """The reason behind an ``error`` code, in words (0: none)."""
    if code == 0:
        return "none"
    return _REASONS.get(code, f"another reason ({RowError.UNRESOLVED.value}, or {RowError.INVALID.value})")


@functools.lru_cache(maxsize=1)
def chain_code_fingerprint() -> str:
    """sha256 (hex, 16 digits) of the chain chunk format and of the source of kinematics/chains and of the
    kinematics modules it imports: the code that counts a chain."""
    root = Path(kinematics.__file__).parent
    h = hashlib.sha256(f"chain-chunk-format-{CHAIN_CHUNK_FORMAT}".encode())
    shared = [root / f"{name}.py" for name in ("_arrays", "angles", "design", "errors", "ik_roots", "validation")]
    for p in sorted((root / "chains").glob("*.py")) + shared:
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


def shown_value(name: str, v: float) -> str:
    """A parameter's value as the command line writes it (angles in degrees)."""
    return f"{math.degrees(v):g}" if name in ANGLES else f"{v:g}"


def axis_text(a: Axis) -> str:
    """``LO:HI:N`` of an axis, angles in degrees."""
    return f"{shown_value(a.name, a.lo)}:{shown_value(a.name, a.hi)}:{a.n}"


class MDHFamily(Family):
    """Any 3R chain in the ``--chains-csv`` columns (module docstring)."""

    name = "chains"
    parameters = CHAIN_PARAMETERS
    angles = ANGLES
    default_base = DEFAULT_BASE
    default_samples = DEFAULT_BATCH_SAMPLES
    min_samples = MIN_CHAIN_SAMPLES
    max_designs = MAX_CHAIN_DESIGNS
    what = "chains"
    singleton = "CHAINS"

    def check_axis(self, axis: Axis) -> Axis:
        if not (math.isfinite(axis.lo) and math.isfinite(axis.hi)) or not axis.lo < axis.hi or axis.n < 2:
            raise CuspidalError(f"{axis.name} range: expected finite LO < HI and N >= 2, got {axis.text()}")
        return axis

    def check_axes(self, axes: tuple) -> tuple[Axis, ...]:
        if not all(isinstance(a, Axis) for a in axes) or not axes:
            raise CuspidalError(f"a chain atlas sweeps two or three chain parameters (Axis objects), got {axes!r}")
        if not 2 <= len(axes) <= 3:
            raise CuspidalError(f"a chain atlas sweeps two or three chain parameters, got {len(axes)}: "
                                f"{', '.join(a.name for a in axes)}")
        names = [self.require_parameter(a.name) for a in axes]
        if len(set(names)) != len(names):
            raise CuspidalError(f"a chain atlas sweeps distinct parameters, got {', '.join(names)}")
        return tuple(self.check_axis(a) for a in axes)

    def check_base(self, base: tuple[float, ...]) -> tuple[float, ...]:
        if not all(math.isfinite(v) for v in base):
            raise CuspidalError(f"base chain: expected {len(CHAIN_PARAMETERS)} finite values "
                                f"({', '.join(CHAIN_PARAMETERS)}), got {base!r}")
        return base

    def fields(self, topology: bool) -> dict[str, str]:
        return {**CHAIN_FIELDS, **CHAIN_TOPOLOGY_FIELDS} if topology else dict(CHAIN_FIELDS)

    def fingerprint(self) -> str:
        return chain_code_fingerprint()

    def chunk(self, spec, index: int) -> dict[str, np.ndarray]:
        cols = spec.columns(spec.chunk_slice(index))
        c = analyse_mdh_columns(*(cols[k] for k in CHAIN_PARAMETERS), samples=spec.samples)
        codes = np.array([error_code(r) for r in c.error_code], dtype=np.int8)
        out = {"cusps": c.cusps, "nodes": c.nodes, "max_iks": c.max_iks, "aspects": c.aspects,
               "cuspidal": c.cuspidal, "generic": c.generic, "error": codes}
        if spec.topology:
            out.update(chain_topology_fields(cols))
        return out

    def spec_dict(self, spec) -> dict:
        out = {"kind": "chains", "base": dict(zip(CHAIN_PARAMETERS, spec.base)),
               "axes": [a.as_dict() for a in spec.axes], "samples": int(spec.samples), "chunk": int(spec.chunk)}
        if spec.topology:  # a sweep without topology keeps the layout (and cache key) it always had
            out["topology"] = True
        return out

    def spec_arguments(self, d: dict) -> dict:
        return {"axes": tuple(Axis.from_dict(a) for a in d["axes"]),
                "base": tuple(float(d["base"][k]) for k in CHAIN_PARAMETERS), "samples": int(d["samples"]),
                "chunk": int(d["chunk"]), "topology": bool(d.get("topology", False))}

    def describe(self, spec) -> str:
        swept = set(spec.names)
        fixed = " ".join(f"{k}={shown_value(k, v)}" for k, v in zip(CHAIN_PARAMETERS, spec.base) if k not in swept)
        axes = " ".join(f"{a.name}={axis_text(a)}" for a in spec.axes)
        return (f"chains {axes} around {fixed} ({spec.size} chains, {spec.n_chunks} chunks of {spec.chunk}, "
                f"samples={spec.samples}" + ("; with topology" if spec.topology else "") + "; angles in degrees)")

    def npz_axes(self, spec) -> dict[str, np.ndarray]:
        return {f"axis_{a.name}": a.values for a in spec.axes}


#: Any 3R chain.
CHAINS = MDHFamily()
