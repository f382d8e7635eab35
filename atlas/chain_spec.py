"""What a chain atlas sweeps: two or three modified-DH chain parameters around a base chain.

The chains are those of ``cuspidal classify --chains-csv`` (the batch chain format): modified DH,
joint 1 on the base z axis (alpha1 = d1 = r1 = 0), the operation point (d4, 0, r4) in frame 3,
described by the eight columns :data:`CHAIN_PARAMETERS` = alpha2, d2, r2, alpha3, d3, r3, d4, r4
(angles in rad, lengths in any one unit). A :class:`ChainSweepSpec` is a base chain (all eight
values) and two or three :class:`atlas.spec.Axis` objects over distinct parameters; every other
parameter keeps its base value. The designs are the points of the grid ``axes[0] x axes[1]
(x axes[2])`` in C order (first axis slowest); chunk ``i`` holds the flat indices
``[i * chunk, (i + 1) * chunk)``, as in :class:`atlas.spec.SweepSpec`.

The default base (:data:`DEFAULT_BASE`) is the seed's orthogonal family (alpha2 = -90 deg,
alpha3 = 90 deg, r3 = r4 = 0) at d2 = 1, d3 = 2, r2 = 1: with alpha3 = 90 deg a chain is the
seed's design (d2, d3, d4, r2), whose domains along d4 Figure 7 shows.

Text forms (what a user writes): ``parse_chain_axis("alpha3", "60:120:201", degrees=True)``
and ``parse_base("d3=2,r2=0.5", degrees=True)``; with ``degrees`` the angles alpha2 and alpha3
are read in degrees (the command line's unit) and stored in radians (the library's).
"""

from __future__ import annotations

import functools
import hashlib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from kinematics import CuspidalError
from kinematics.chains.batch import DEFAULT_BATCH_SAMPLES
from kinematics.validation import as_integer

from .spec import _NUMBER, DEFAULT_CHUNK, Axis, ChunkedGrid, _number

__all__ = ["CHAIN_PARAMETERS", "ANGLES", "DEFAULT_BASE", "CHAIN_FIELDS", "ChainSweepSpec", "parse_chain_axis",
           "parse_base", "axis_text", "shown_value", "chain_code_fingerprint", "MIN_CHAIN_SAMPLES", "MAX_CHAIN_DESIGNS", "CHAIN_CHUNK_FORMAT"]

#: The ``--chains-csv`` columns, in their order.
CHAIN_PARAMETERS = ("alpha2", "d2", "r2", "alpha3", "d3", "r3", "d4", "r4")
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

#: Per-design fields of a chain sweep (kinematics.chains.ChainCounts) and their dtypes; ``error`` is 0 for an
#: analysed chain, else 1 + an index into :data:`atlas.chain_sweep.ERROR_REASONS` (-1: another reason).
CHAIN_FIELDS: dict[str, str] = {
    "cusps": "i2",
    "nodes": "i2",
    "max_iks": "i1",
    "aspects": "i2",
    "cuspidal": "?",
    "generic": "?",
    "error": "i1",
}


@functools.lru_cache(maxsize=1)
def chain_code_fingerprint() -> str:
    """sha256 (hex, 16 digits) of the chain chunk format and of the source of kinematics/chains and of the
    kinematics modules it imports: the code that counts a chain."""
    import kinematics

    root = Path(kinematics.__file__).parent
    h = hashlib.sha256(f"chain-chunk-format-{CHAIN_CHUNK_FORMAT}".encode())
    shared = [root / f"{name}.py" for name in ("_arrays", "angles", "design", "errors", "ik_roots", "validation")]
    for p in sorted((root / "chains").glob("*.py")) + shared:
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


def _to_library(name: str, x: float, degrees: bool) -> float:
    return math.radians(x) if degrees and name in ANGLES else x


def _require_parameter(name: object) -> str:
    if name not in CHAIN_PARAMETERS:
        raise CuspidalError(f"chain parameter must be one of {', '.join(CHAIN_PARAMETERS)}, got {name!r}")
    return str(name)


def parse_chain_axis(name: str, text: str, *, degrees: bool = False) -> Axis:
    """The axis of chain parameter ``name`` written ``LO:HI:N`` (N >= 2 values, LO < HI, any sign).

    With ``degrees``, an angle's LO and HI are degrees (stored in rad). Raises CuspidalError naming
    the parameter ("alpha3 range: ...").
    """
    name = _require_parameter(name)
    if not isinstance(text, str):
        raise CuspidalError(f"{name} range must be text LO:HI:N, got {text!r}")
    parts = text.strip().split(":")
    if len(parts) != 3:
        raise CuspidalError(f"{name} range: expected LO:HI:N, got {text!r}")
    lo = _number(name, parts[0], "LO", text)
    hi = _number(name, parts[1], "HI", text)
    n = parts[2].strip()
    if not n.lstrip("+-").isdigit():
        raise CuspidalError(f"{name} range: N must be an integer, got {parts[2]!r} in {text!r}")
    if int(n) < 2:
        raise CuspidalError(f"{name} range: N must be >= 2 in LO:HI:N, got {int(n)} in {text!r}")
    if not lo < hi:
        raise CuspidalError(f"{name} range: LO must be < HI in LO:HI:N, got {text!r}")
    return Axis(name, _to_library(name, lo, degrees), _to_library(name, hi, degrees), int(n))


def parse_base(text: str, *, degrees: bool = False) -> dict[str, float]:
    """``"d3=2,r2=0.5"`` (comma-separated NAME=VALUE) as {name: value}; angles in degrees if ``degrees``."""
    out: dict[str, float] = {}
    for item in (t for t in str(text).split(",") if t.strip()):
        if "=" not in item:
            raise CuspidalError(f"base chain: expected NAME=VALUE, got {item.strip()!r}")
        name, value = (s.strip() for s in item.split("=", 1))
        name = _require_parameter(name)
        if name in out:
            raise CuspidalError(f"base chain: {name} is given twice")
        if not _NUMBER.fullmatch(value) or not math.isfinite(float(value)):
            raise CuspidalError(f"base chain: {name} must be a finite number, got {value!r}")
        out[name] = _to_library(name, float(value), degrees)
    return out


@dataclass(frozen=True)
class ChainSweepSpec(ChunkedGrid):
    """A grid of chains: the base chain ``base`` (the eight :data:`CHAIN_PARAMETERS`, rad and one length
    unit) with two or three parameters swept along ``axes``."""

    axes: tuple[Axis, ...]
    base: tuple[float, ...] = tuple(DEFAULT_BASE[k] for k in CHAIN_PARAMETERS)
    samples: int = DEFAULT_BATCH_SAMPLES
    chunk: int = DEFAULT_CHUNK

    FIELDS: ClassVar[dict[str, str]] = CHAIN_FIELDS

    def __post_init__(self) -> None:
        axes = tuple(self.axes) if isinstance(self.axes, (list, tuple)) else ()
        if not all(isinstance(a, Axis) for a in axes) or not axes:
            raise CuspidalError(f"a chain atlas sweeps two or three chain parameters (Axis objects), got {self.axes!r}")
        if not 2 <= len(axes) <= 3:
            raise CuspidalError(f"a chain atlas sweeps two or three chain parameters, got {len(axes)}: "
                                f"{', '.join(a.name for a in axes)}")
        names = [_require_parameter(a.name) for a in axes]
        if len(set(names)) != len(names):
            raise CuspidalError(f"a chain atlas sweeps distinct parameters, got {', '.join(names)}")
        for a in axes:
            if not (math.isfinite(a.lo) and math.isfinite(a.hi)) or not a.lo < a.hi or a.n < 2:
                raise CuspidalError(f"{a.name} range: expected finite LO < HI and N >= 2, got {a.text()}")
        base = self.base
        if isinstance(base, dict):
            unknown = sorted(set(base) - set(CHAIN_PARAMETERS))
            if unknown:
                raise CuspidalError(f"base chain: unknown parameter(s) {', '.join(unknown)}")
            base = tuple(float(base.get(k, DEFAULT_BASE[k])) for k in CHAIN_PARAMETERS)
        base = tuple(float(v) for v in base)
        if len(base) != len(CHAIN_PARAMETERS) or not all(math.isfinite(v) for v in base):
            raise CuspidalError(f"base chain: expected {len(CHAIN_PARAMETERS)} finite values "
                                f"({', '.join(CHAIN_PARAMETERS)}), got {self.base!r}")
        object.__setattr__(self, "axes", axes)
        object.__setattr__(self, "base", base)
        object.__setattr__(self, "samples", as_integer("samples", self.samples, minimum=MIN_CHAIN_SAMPLES))
        object.__setattr__(self, "chunk", as_integer("chunk size", self.chunk, minimum=1))
        if self.size > MAX_CHAIN_DESIGNS:
            raise CuspidalError(f"the grid has {self.size:,} chains, more than {MAX_CHAIN_DESIGNS:,}: sweep it in parts")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.axes)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(a.n for a in self.axes)

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))

    def base_value(self, name: str) -> float:
        return self.base[CHAIN_PARAMETERS.index(_require_parameter(name))]

    def columns(self, flat: np.ndarray | slice) -> dict[str, np.ndarray]:
        """The eight chain columns (each (k,), rad and length unit) of the chains at the flat grid indices."""
        if isinstance(flat, slice):
            flat = np.arange(flat.start, flat.stop)
        flat = np.asarray(flat)
        idx = np.unravel_index(flat, self.shape)
        out = {k: np.full(flat.shape, v) for k, v in zip(CHAIN_PARAMETERS, self.base)}
        for a, i in zip(self.axes, idx):
            out[a.name] = a.values[i]
        return out

    def fingerprint(self) -> str:
        return chain_code_fingerprint()

    def as_dict(self) -> dict:
        return {"kind": "chains", "base": dict(zip(CHAIN_PARAMETERS, self.base)),
                "axes": [a.as_dict() for a in self.axes], "samples": int(self.samples), "chunk": int(self.chunk)}

    @classmethod
    def from_dict(cls, d: dict) -> "ChainSweepSpec":
        axes = tuple(Axis(a["name"], float(a["lo"]), float(a["hi"]), int(a["n"])) for a in d["axes"])
        return cls(axes=axes, base=tuple(float(d["base"][k]) for k in CHAIN_PARAMETERS), samples=int(d["samples"]),
                   chunk=int(d["chunk"]))

    def describe(self) -> str:
        swept = set(self.names)
        fixed = " ".join(f"{k}={shown_value(k, v)}" for k, v in zip(CHAIN_PARAMETERS, self.base) if k not in swept)
        axes = " ".join(f"{a.name}={axis_text(a)}" for a in self.axes)
        return (f"chains {axes} around {fixed} ({self.size} chains, {self.n_chunks} chunks of {self.chunk}, "
                f"samples={self.samples}; angles in degrees)")


def shown_value(name: str, v: float) -> str:
    return f"{math.degrees(v):g}" if name in ANGLES else f"{v:g}"


def axis_text(a: Axis) -> str:
    """``LO:HI:N`` of an axis, angles in degrees."""
    return f"{shown_value(a.name, a.lo)}:{shown_value(a.name, a.hi)}:{a.n}"
