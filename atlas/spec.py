"""What an atlas sweeps: one grid of any family (:class:`SweepSpec`), its axes, chunks and cache key.

A :class:`SweepSpec` is a family (:class:`atlas.family.Family`: the seed's designs,
:data:`atlas.orthogonal.ORTHOGONAL`, or any 3R chain, :data:`atlas.mdh.CHAINS`), the
:class:`~atlas.axes.Axis` objects of its swept parameters (the family says which may be swept), the
value of every other parameter (``base``), the samples of the singular curves, the chunk size and
whether the sweep also computes the topology (part of the cache key, so a chunk swept without it is
never reused by a sweep with it). Its designs are the points of the grid ``axes[0] x axes[1] x ...`` in
C order (first axis slowest); chunk ``i`` holds the flat indices ``[i * chunk, (i + 1) * chunk)``.

Text forms (what a user writes): ``parse_axis("d3", "0.05:4:400")`` (400 evenly spaced values from
0.05 to 4; ``"1"``: one value, where the family allows it), ``parse_axis("alpha3", "60:120:201",
family=CHAINS, degrees=True)`` and ``parse_base("d3=2,r2=0.5", degrees=True)``; with ``degrees`` the
family's angles are read in degrees (the command line's unit) and stored in radians (the library's).
Errors name the parameter ("d3 range ..."), never a command-line flag.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass

import numpy as np

from kinematics import CuspidalError
from kinematics.validation import as_bool, as_integer

from .axes import Axis, is_number, split_range
from .family import Family
from .mdh import CHAINS
from .orthogonal import ORTHOGONAL

__all__ = ["Axis", "parse_axis", "parse_base", "SweepSpec", "orthogonal_grid", "FAMILIES", "DEFAULT_CHUNK"]

#: Designs per chunk (one task and one cache file each).
DEFAULT_CHUNK = 1024
#: The families, by name.
FAMILIES: dict[str, Family] = {f.name: f for f in (ORTHOGONAL, CHAINS)}


def _family(family: Family | str) -> Family:
    if isinstance(family, Family):
        return family
    if family not in FAMILIES:
        raise CuspidalError(f"family must be one of {', '.join(FAMILIES)}, got {family!r}")
    return FAMILIES[family]


def parse_axis(name: str, text: str, *, family: Family | str = ORTHOGONAL, allow_single: bool = True,
               degrees: bool = False) -> Axis:
    """The axis of parameter ``name`` written ``LO:HI:N`` (N >= 2 values, LO < HI) or, if allowed, one value.

    The family checks the values (the seed's lengths are > 0; a chain's parameters any sign, N >= 2);
    with ``degrees``, an angle's values are degrees (stored in rad). Raises CuspidalError naming the
    parameter ("d3 range: ...").
    """
    family = _family(family)
    name = family.require_parameter(name)
    lo, hi, n = split_range(name, text, allow_single=allow_single)
    if degrees and name in family.angles:
        lo, hi = math.radians(lo), math.radians(hi)
    return family.check_axis(Axis(name, lo, hi, n))


def parse_base(text: str, *, family: Family | str = CHAINS, degrees: bool = False) -> dict[str, float]:
    """``"d3=2,r2=0.5"`` (comma-separated NAME=VALUE) as {name: value}; angles in degrees if ``degrees``."""
    family = _family(family)
    out: dict[str, float] = {}
    for item in (t for t in str(text).split(",") if t.strip()):
        if "=" not in item:
            raise CuspidalError(f"base chain: expected NAME=VALUE, got {item.strip()!r}")
        name, value = (s.strip() for s in item.split("=", 1))
        name = family.require_parameter(name)
        if name in out:
            raise CuspidalError(f"base chain: {name} is given twice")
        if not is_number(value) or not math.isfinite(float(value)):
            raise CuspidalError(f"base chain: {name} must be a finite number, got {value!r}")
        out[name] = math.radians(float(value)) if degrees and name in family.angles else float(value)
    return out


def _base_values(family: Family, base) -> tuple[float, ...]:
    """Every parameter's value (``base``: None, {name: value} over some parameters, or all values in order)."""
    if base is None:
        base = {}
    if isinstance(base, dict):
        unknown = sorted(set(base) - set(family.parameters))
        if unknown:
            raise CuspidalError(f"base chain: unknown parameter(s) {', '.join(unknown)}")
        base = tuple(base.get(k, family.default_base[k]) for k in family.parameters)
    try:
        values = tuple(float(v) for v in base)
    except (TypeError, ValueError):
        values = ()
    if len(values) != len(family.parameters):
        raise CuspidalError(f"base chain: expected {len(family.parameters)} finite values "
                            f"({', '.join(family.parameters)}), got {base!r}")
    return family.check_base(values)


@dataclass(frozen=True)
class SweepSpec:
    """A grid of one family: ``axes`` swept around ``base`` (module docstring)."""

    axes: tuple[Axis, ...]
    base: tuple[float, ...] | dict | None = None
    family: Family | str = ORTHOGONAL
    samples: int | None = None
    chunk: int = DEFAULT_CHUNK
    topology: bool = False

    def __post_init__(self) -> None:
        family = _family(self.family)
        object.__setattr__(self, "family", family)
        object.__setattr__(self, "topology", as_bool("topology", self.topology))
        object.__setattr__(self, "base", _base_values(family, self.base))
        samples = family.default_samples if self.samples is None else self.samples
        object.__setattr__(self, "samples", as_integer("samples", samples, minimum=family.min_samples))
        object.__setattr__(self, "chunk", as_integer("chunk size", self.chunk, minimum=1))
        axes = tuple(self.axes) if isinstance(self.axes, (list, tuple)) else ()
        object.__setattr__(self, "axes", family.check_axes(axes))
        if self.size > family.max_designs:
            raise CuspidalError(f"the grid has {self.size:,} {family.what}, more than {family.max_designs:,}: "
                                "its result arrays would not fit in memory; sweep it in parts")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.axes)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(a.n for a in self.axes)

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))

    @property
    def is_volume(self) -> bool:
        """A third swept axis with more than one value (slices are drawn over it)."""
        return len(self.axes) == 3 and self.axes[2].n > 1

    @property
    def fields(self) -> dict[str, str]:
        """The per-design fields (name -> dtype) a sweep of this grid computes."""
        return self.family.fields(self.topology)

    def axis(self, name: str) -> Axis:
        """The swept axis of parameter ``name`` (CuspidalError if it is not swept)."""
        for a in self.axes:
            if a.name == name:
                return a
        raise CuspidalError(f"{name} is not swept in this atlas (it sweeps {', '.join(self.names)})")

    def value(self, name: str) -> float:
        """The value of the parameter ``name`` that is not swept."""
        if name in self.names:
            raise CuspidalError(f"{name} is swept in this atlas: it has no single value")
        return self.base[self.family.parameters.index(self.family.require_parameter(name))]

    base_value = value

    @property
    def d2(self) -> float:
        return self.value("d2")

    @property
    def d3(self) -> Axis:
        return self.axis("d3")

    @property
    def d4(self) -> Axis:
        return self.axis("d4")

    @property
    def r2(self) -> Axis:
        return self.axis("r2")

    @property
    def n_chunks(self) -> int:
        return -(-self.size // self.chunk)

    def chunk_slice(self, index: int) -> slice:
        """Flat grid indices of chunk ``index``."""
        if not 0 <= index < self.n_chunks:
            raise IndexError(f"chunk {index} out of range 0..{self.n_chunks - 1}")
        return slice(index * self.chunk, min((index + 1) * self.chunk, self.size))

    def chunk_rows(self, index: int) -> int:
        sl = self.chunk_slice(index)
        return sl.stop - sl.start

    def columns(self, flat: np.ndarray | slice) -> dict[str, np.ndarray]:
        """Every parameter's values (each (k,)) at the flat grid indices ``flat``."""
        if isinstance(flat, slice):
            flat = np.arange(flat.start, flat.stop)
        flat = np.asarray(flat)
        idx = np.unravel_index(flat, self.shape)
        out = {k: np.full(flat.shape, v) for k, v in zip(self.family.parameters, self.base)}
        for a, i in zip(self.axes, idx):
            out[a.name] = a.values[i]
        return out

    def designs(self, flat: np.ndarray | slice) -> tuple[np.ndarray, ...]:
        """The swept parameters' values at the flat grid indices, each of shape (k,), in axis order
        ((d3, d4, r2) for the seed's designs)."""
        if isinstance(flat, slice):
            flat = np.arange(flat.start, flat.stop)
        idx = np.unravel_index(np.asarray(flat), self.shape)
        return tuple(a.values[i] for a, i in zip(self.axes, idx))

    def grid(self) -> tuple[np.ndarray, ...]:
        """The swept parameters over the grid ((D3, D4, R2) for the seed's designs), each of shape :attr:`shape`."""
        return tuple(np.meshgrid(*(a.values for a in self.axes), indexing="ij"))

    def as_dict(self) -> dict:
        return self.family.spec_dict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "SweepSpec":
        family = CHAINS if d.get("kind") == CHAINS.name else ORTHOGONAL
        return cls(family=family, **family.spec_arguments(d))

    def fingerprint(self) -> str:
        """Fingerprint of the code that computes this sweep's fields (the family's)."""
        return self.family.fingerprint()

    def key(self, fingerprint: str | None = None) -> str:
        """Cache key: sha256 of the spec and of the code that computes its chunks (``fingerprint``, default
        :meth:`fingerprint`; hex, 24 digits)."""
        payload = {"spec": self.as_dict(), "code": fingerprint or self.fingerprint()}
        return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:24]

    def describe(self) -> str:
        return self.family.describe(self)


def orthogonal_grid(d3: Axis, d4: Axis, r2: Axis, d2: float = 1.0, **options) -> SweepSpec:
    """The grid d3 x d4 x r2 of the seed's designs at ``d2`` (``options``: samples, chunk, topology)."""
    return SweepSpec(axes=(d3, d4, r2), base={"d2": d2}, family=ORTHOGONAL, **options)
