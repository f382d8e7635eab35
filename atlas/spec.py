"""What an atlas sweeps: the axes d3, d4, r2 (``LO:HI:N`` ranges or single values) and the grid they span.

A :class:`SweepSpec` is d2 and three :class:`Axis` objects plus the cusp
sampling, the chunk size and whether the sweep also computes the workspace
topology WT1..WT9 of every design (``topology``; part of the cache key, so a
chunk swept without it is never reused by a sweep with it). Its designs are the points of the grid
``d3 x d4 x r2`` in C order (d3 slowest, r2 fastest); chunk ``i`` holds the
flat indices ``[i * chunk, (i + 1) * chunk)``. Lengths are in the unit of d2
(any consistent length unit; the paper uses d2 = 1).

The text form of an axis is what a user writes: ``"0.05:4:400"`` (400 evenly
spaced values from 0.05 to 4) or ``"1"`` (one value). Errors name the axis
("d3 range ..."), never a command-line flag.
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kinematics import CuspidalError
from kinematics.cusps import DEFAULT_SAMPLES
from kinematics.validation import as_bool, as_integer, as_real

__all__ = ["Axis", "parse_axis", "SweepSpec", "ChunkedGrid", "code_fingerprint", "DEFAULT_CHUNK", "MIN_SAMPLES", "MAX_DESIGNS",
           "CHUNK_FORMAT"]

#: Designs per chunk (one task and one cache file each).
DEFAULT_CHUNK = 1024
#: Fewest samples of theta2 per singular curve that the cusp count accepts.
MIN_SAMPLES = 16
#: Largest grid one sweep holds (the result arrays, ~BYTES_PER_DESIGN per design, stay in memory).
MAX_DESIGNS = 200_000_000
BYTES_PER_DESIGN = 40
#: Bumped whenever the content or layout of a chunk file changes (2: each chunk names its index).
CHUNK_FORMAT = 2

_FINGERPRINT_MODULES = ("kinematics.cusps", "kinematics.classification", "kinematics.surfaces",
                        "kinematics.singularities", "kinematics.topology", "kinematics.nodes",
                        "kinematics.arrangement", "kinematics.curve_roots")
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_COUNT = re.compile(r"[+-]?[0-9]+")


@functools.lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """sha256 (hex, 16 digits) of the chunk format and of the source of the modules that classify a design."""
    h = hashlib.sha256(f"chunk-format-{CHUNK_FORMAT}".encode())
    for name in _FINGERPRINT_MODULES:
        mod = importlib.import_module(name)
        h.update(name.encode())
        h.update(Path(mod.__file__).read_bytes())
    return h.hexdigest()[:16]


@dataclass(frozen=True)
class Axis:
    """One parameter axis: ``n`` evenly spaced values from ``lo`` to ``hi`` (n = 1: the value lo)."""

    name: str
    lo: float
    hi: float
    n: int

    @property
    def values(self) -> np.ndarray:
        """The n values, shape (n,), in the unit of d2."""
        return np.linspace(self.lo, self.hi, self.n) if self.n > 1 else np.array([self.lo])

    @property
    def step(self) -> float:
        return (self.hi - self.lo) / (self.n - 1) if self.n > 1 else 0.0

    def text(self) -> str:
        return f"{self.lo:g}:{self.hi:g}:{self.n}" if self.n > 1 else f"{self.lo:g}"

    def as_dict(self) -> dict:
        return {"name": self.name, "lo": self.lo, "hi": self.hi, "n": self.n}


def _number(name: str, text: str, what: str, whole: str) -> float:
    s = text.strip()
    if not _NUMBER.fullmatch(s):
        raise CuspidalError(f"{name} range: {what} must be a number, got {text!r} in {whole!r}")
    x = float(s)
    if not math.isfinite(x):
        raise CuspidalError(f"{name} range: {what} must be finite (|x| < 1.8e308), got {text!r} in {whole!r}")
    return x


def parse_axis(name: str, text: str, *, allow_single: bool = True) -> Axis:
    """The axis written ``LO:HI:N`` (N >= 2 evenly spaced values, 0 < LO < HI) or, if allowed, a single value > 0.

    Raises
    ------
    CuspidalError with a one-line message naming the axis ("d3 range: ...").
    """
    if not isinstance(text, str):
        raise CuspidalError(f"{name} range must be text LO:HI:N, got {text!r}")
    parts = text.strip().split(":")
    if len(parts) == 1:
        if not allow_single:
            raise CuspidalError(f"{name} range: expected LO:HI:N, got {text!r}")
        lo = _number(name, parts[0], "the value", text)
        hi, n = lo, 1
    elif len(parts) == 3:
        lo = _number(name, parts[0], "LO", text)
        hi = _number(name, parts[1], "HI", text)
        if not _COUNT.fullmatch(parts[2].strip()):
            raise CuspidalError(f"{name} range: N must be an integer, got {parts[2]!r} in {text!r}")
        n = int(parts[2])
        if n < 2:
            raise CuspidalError(f"{name} range: N must be >= 2 in LO:HI:N, got {n} in {text!r}")
        if not lo < hi:
            raise CuspidalError(f"{name} range: LO must be < HI in LO:HI:N, got {text!r}")
    else:
        raise CuspidalError(f"{name} range: expected LO:HI:N or a single value, got {text!r}")
    return _checked(Axis(name, lo, hi, n))


def _checked(ax: Axis) -> Axis:
    if not (math.isfinite(ax.lo) and math.isfinite(ax.hi)) or ax.lo <= 0:
        hint = " (r2 and -r2 give the same atlas)" if ax.name == "r2" else ""
        raise CuspidalError(f"{ax.name} range: lengths must be finite and > 0, got {ax.text()}{hint}")
    return ax


class ChunkedGrid:
    """The chunks and the cache key of a sweep's grid (mixed into :class:`SweepSpec` and
    :class:`atlas.chain_spec.ChainSweepSpec`): the grid's ``size`` designs, flat-indexed, are cut into
    chunks of ``chunk``; the spec gives ``size``, ``chunk``, ``as_dict()`` and ``fingerprint()``."""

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

    def key(self, fingerprint: str | None = None) -> str:
        """Cache key: sha256 of the spec and of the code that computes its chunks (``fingerprint``, default
        :meth:`fingerprint`; hex, 24 digits)."""
        payload = {"spec": self.as_dict(), "code": fingerprint or self.fingerprint()}
        return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:24]


@dataclass(frozen=True)
class SweepSpec(ChunkedGrid):
    """A grid of designs d2 = const, d3 x d4 x r2 (each axis a range or a single value)."""

    d3: Axis
    d4: Axis
    r2: Axis
    d2: float = 1.0
    samples: int = DEFAULT_SAMPLES
    chunk: int = DEFAULT_CHUNK
    topology: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "topology", as_bool("topology", self.topology))
        object.__setattr__(self, "d2", as_real("d2", self.d2, positive=True))
        object.__setattr__(self, "samples", as_integer("samples", self.samples, minimum=MIN_SAMPLES))
        object.__setattr__(self, "chunk", as_integer("chunk size", self.chunk, minimum=1))
        for ax in (self.d3, self.d4, self.r2):
            _checked(ax)
        if self.size > MAX_DESIGNS:
            raise CuspidalError(f"the grid has {self.size:,} designs, more than {MAX_DESIGNS:,}: its result arrays "
                                f"(~{BYTES_PER_DESIGN} bytes per design) would not fit in memory; sweep it in parts")

    @property
    def shape(self) -> tuple[int, int, int]:
        return (self.d3.n, self.d4.n, self.r2.n)

    @property
    def size(self) -> int:
        return self.d3.n * self.d4.n * self.r2.n

    @property
    def is_volume(self) -> bool:
        return self.r2.n > 1

    def designs(self, flat: np.ndarray | slice) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(d3, d4, r2) of the designs at the given flat grid indices, each of shape (k,)."""
        if isinstance(flat, slice):
            flat = np.arange(flat.start, flat.stop)
        i3, i4, ir = np.unravel_index(np.asarray(flat), self.shape)
        return self.d3.values[i3], self.d4.values[i4], self.r2.values[ir]

    def grid(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(D3, D4, R2), each of shape :attr:`shape`."""
        return np.meshgrid(self.d3.values, self.d4.values, self.r2.values, indexing="ij")

    def as_dict(self) -> dict:
        return {"d2": self.d2, "d3": self.d3.as_dict(), "d4": self.d4.as_dict(), "r2": self.r2.as_dict(),
                "samples": int(self.samples), "chunk": int(self.chunk), "topology": self.topology}

    @classmethod
    def from_dict(cls, d: dict) -> "SweepSpec":
        axes = {k: Axis(d[k]["name"], float(d[k]["lo"]), float(d[k]["hi"]), int(d[k]["n"])) for k in ("d3", "d4", "r2")}
        return cls(d2=float(d["d2"]), samples=int(d["samples"]), chunk=int(d["chunk"]),
                   topology=bool(d.get("topology", False)), **axes)

    def fingerprint(self) -> str:
        """Fingerprint of the code that classifies this sweep's designs (:func:`code_fingerprint`)."""
        return code_fingerprint()

    def describe(self) -> str:
        return (f"d2={self.d2:g} d3={self.d3.text()} d4={self.d4.text()} r2={self.r2.text()} "
                f"({self.size} designs, {self.n_chunks} chunks of {self.chunk}, samples={self.samples}"
                + (", with topology)" if self.topology else ")"))
