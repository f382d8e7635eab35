"""The parameter-space atlas: a chunked, resumable sweep of designs over (d3, d4, r2).

A sweep is described by a :class:`SweepSpec` (d2, the three axes, the cusp
sampling and the chunk size). Its designs are the points of the grid
``d3 x d4 x r2`` in C order (d3 slowest, r2 fastest); chunk ``i`` holds the flat
indices ``[i * chunk, (i + 1) * chunk)``. Each chunk is classified by
:func:`compute_chunk` (numeric domain from the cusp counts, analytic domain from
the surfaces, and the relative distance to the nearest surface), on whatever
*backend* runs the tasks (:mod:`atlas.backends`: the calling thread,
or a ``dask.distributed`` client, local or remote).

Finished chunks are written by the calling process to a
:class:`atlas.cache.ChunkCache`,
a directory keyed by :meth:`SweepSpec.key` (the sweep parameters and a
fingerprint of the classification code), so an interrupted sweep resumes where
it stopped and a different sweep never reuses another one's chunks.

Distance to a surface (the "farther than 1 %" of the acceptance): for a design
and every surface C that exists at its (d3, r2),

    rel_C = |d4 - C(d2, d3, r2)| / C(d2, d3, r2),

and ``surface_distance`` is the smallest rel_C (``inf`` if no surface exists
there); ``nearest_surface`` is its index 1..4 (0: none). A design is *far from
every surface* when ``surface_distance > FAR_FROM_SURFACE`` (= 0.01). The
distance is measured along d4 (the paper's sections are graphs d4 = C(d3)).
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from kinematics import CuspidalError
from kinematics.classification import classify_batch
from kinematics.cusps import DEFAULT_SAMPLES
from kinematics.surfaces import condition7, surfaces

from cuspidal.cli._io import parse_finite  # moved out by the atlas refactor

__all__ = [
    "Axis",
    "parse_axis",
    "SweepSpec",
    "compute_chunk",
    "surface_distance",
    "SweepStats",
    "AtlasResult",
    "run_sweep",
    "FAR_FROM_SURFACE",
    "FIELDS",
    "DEFAULT_CHUNK",
]

#: Relative distance beyond which a design counts as "farther than 1 % from every surface".
FAR_FROM_SURFACE = 0.01
#: Designs per chunk (one dask task and one cache file each).
DEFAULT_CHUNK = 1024
#: Bumped whenever the content or layout of a chunk file changes.
CHUNK_FORMAT = 1

#: Per-design fields of a chunk and of the assembled grid, with their dtypes.
FIELDS: dict[str, str] = {
    "numeric_domain": "i1",
    "analytic_domain": "i1",
    "inner": "i1",
    "outer": "i1",
    "max_iks": "i1",
    "on_surface": "U2",
    "surface_distance": "f8",
    "nearest_surface": "i1",
}

_FINGERPRINT_MODULES = ("kinematics.cusps", "kinematics.classification", "kinematics.surfaces",
                        "kinematics.singularities")


@functools.lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """sha256 (hex, 16 digits) of the source of the modules that classify a design."""
    import importlib

    h = hashlib.sha256(f"chunk-format-{CHUNK_FORMAT}".encode())
    for name in _FINGERPRINT_MODULES:
        mod = importlib.import_module(name)
        h.update(name.encode())
        h.update(Path(mod.__file__).read_bytes())
    return h.hexdigest()[:16]


# --------------------------------------------------------------------------- axes and spec


@dataclass(frozen=True)
class Axis:
    """One parameter axis: ``n`` evenly spaced values from ``lo`` to ``hi`` (n = 1: the value lo)."""

    name: str
    lo: float
    hi: float
    n: int

    @property
    def values(self) -> np.ndarray:
        return np.linspace(self.lo, self.hi, self.n) if self.n > 1 else np.array([self.lo])

    @property
    def step(self) -> float:
        return (self.hi - self.lo) / (self.n - 1) if self.n > 1 else 0.0

    def text(self) -> str:
        return f"{self.lo:g}:{self.hi:g}:{self.n}" if self.n > 1 else f"{self.lo:g}"

    def as_dict(self) -> dict:
        return {"name": self.name, "lo": self.lo, "hi": self.hi, "n": self.n}


def _number(name: str, text: str, what: str) -> float:
    return parse_finite(text, f"--{name}: {what}")


def parse_axis(name: str, text: str, *, allow_single: bool = True, positive: bool = True) -> Axis:
    """Parse ``LO:HI:N`` (N >= 2 evenly spaced values, LO < HI) or, if allowed, a single value.

    Raises
    ------
    CuspidalError with a one-line message naming the option.
    """
    parts = str(text).strip().split(":")
    if len(parts) == 1:
        if not allow_single:
            raise CuspidalError(f"--{name}: expected a range LO:HI:N, got {text!r}")
        lo = _number(name, parts[0], "the value")
        hi, n = lo, 1
    elif len(parts) == 3:
        lo = _number(name, parts[0], "LO")
        hi = _number(name, parts[1], "HI")
        try:
            n = int(parts[2])
        except ValueError:
            raise CuspidalError(f"--{name}: N must be an integer, got {parts[2]!r} in {text!r}") from None
        if n < 2:
            raise CuspidalError(f"--{name}: N must be >= 2 in LO:HI:N, got {n} in {text!r}")
        if not lo < hi:
            raise CuspidalError(f"--{name}: LO must be < HI in LO:HI:N, got {text!r}")
    else:
        raise CuspidalError(f"--{name}: expected LO:HI:N or a single value, got {text!r}")
    if positive and lo <= 0:
        hint = " (r2 and -r2 give the same atlas)" if name == "r2" else ""
        raise CuspidalError(f"--{name}: lengths must be > 0, got {text!r}{hint}")
    return Axis(name, lo, hi, n)


#: Largest grid one command sweeps (the result arrays, ~BYTES_PER_DESIGN per design, stay in memory).
MAX_DESIGNS = 200_000_000
BYTES_PER_DESIGN = 40


@dataclass(frozen=True)
class SweepSpec:
    """A grid of designs d2 = const, d3 x d4 x r2 (each axis a range or a single value)."""

    d3: Axis
    d4: Axis
    r2: Axis
    d2: float = 1.0
    samples: int = DEFAULT_SAMPLES
    chunk: int = DEFAULT_CHUNK

    def __post_init__(self) -> None:
        if not (math.isfinite(self.d2) and self.d2 > 0):
            raise CuspidalError(f"--d2 must be a finite length > 0, got {self.d2!r}")
        for ax in (self.d3, self.d4, self.r2):
            if ax.lo <= 0:
                raise CuspidalError(f"--{ax.name}: lengths must be > 0, got {ax.text()}"
                                    + (" (r2 and -r2 give the same atlas)" if ax.name == "r2" else ""))
        if int(self.samples) < 16:
            raise CuspidalError(f"--samples must be >= 16, got {self.samples}")
        if int(self.chunk) < 1:
            raise CuspidalError(f"--chunk must be >= 1, got {self.chunk}")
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
    def n_chunks(self) -> int:
        return -(-self.size // self.chunk)

    @property
    def is_volume(self) -> bool:
        return self.r2.n > 1

    def chunk_slice(self, index: int) -> slice:
        if not 0 <= index < self.n_chunks:
            raise IndexError(f"chunk {index} out of range 0..{self.n_chunks - 1}")
        return slice(index * self.chunk, min((index + 1) * self.chunk, self.size))

    def designs(self, flat: np.ndarray | slice) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(d3, d4, r2) of the designs at the given flat grid indices."""
        if isinstance(flat, slice):
            flat = np.arange(flat.start, flat.stop)
        i3, i4, ir = np.unravel_index(np.asarray(flat), self.shape)
        return self.d3.values[i3], self.d4.values[i4], self.r2.values[ir]

    def grid(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(D3, D4, R2), each of shape :attr:`shape`."""
        return np.meshgrid(self.d3.values, self.d4.values, self.r2.values, indexing="ij")

    def as_dict(self) -> dict:
        return {"d2": self.d2, "d3": self.d3.as_dict(), "d4": self.d4.as_dict(), "r2": self.r2.as_dict(),
                "samples": int(self.samples), "chunk": int(self.chunk)}

    @classmethod
    def from_dict(cls, d: dict) -> "SweepSpec":
        axes = {k: Axis(d[k]["name"], float(d[k]["lo"]), float(d[k]["hi"]), int(d[k]["n"])) for k in ("d3", "d4", "r2")}
        return cls(d2=float(d["d2"]), samples=int(d["samples"]), chunk=int(d["chunk"]), **axes)

    def key(self, fingerprint: str | None = None) -> str:
        """Cache key: sha256 of the spec and of the classification code (hex, 24 digits)."""
        payload = {"spec": self.as_dict(), "code": fingerprint or code_fingerprint()}
        return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:24]

    def describe(self) -> str:
        return (f"d2={self.d2:g} d3={self.d3.text()} d4={self.d4.text()} r2={self.r2.text()} "
                f"({self.size} designs, {self.n_chunks} chunks of {self.chunk}, samples={self.samples})")


# --------------------------------------------------------------------------- per-chunk work


def surface_distance(d2, d3, d4, r2) -> tuple[np.ndarray, np.ndarray]:
    """Smallest relative distance |d4 - C| / C over the surfaces that exist, and which (1..4, 0 none)."""
    S = surfaces(d2, d3, r2)
    d4 = np.asarray(d4, dtype=float)
    rel = []
    for name in ("C1", "C2", "C3", "C4"):
        C = S[name]
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.abs(d4 - C) / C
        rel.append(np.where(np.isfinite(r), r, np.inf))
    rel = np.stack(rel)
    best = np.argmin(rel, axis=0)
    dist = np.take_along_axis(rel, best[None], axis=0)[0]
    nearest = np.where(np.isfinite(dist), best + 1, 0)
    return dist, nearest


def compute_chunk(spec: SweepSpec, index: int) -> dict:
    """Classify the designs of one chunk (the unit of work of a dask task).

    Returns a dict with the :data:`FIELDS` arrays, ``index`` and ``fingerprint``
    (of the code that ran, so a client can refuse results of other code).
    """
    d3, d4, r2 = spec.designs(spec.chunk_slice(index))
    b = classify_batch(spec.d2, d3, d4, r2, samples=spec.samples, workers=1, chunk=max(1, d3.size))
    dist, nearest = surface_distance(spec.d2, d3, d4, r2)
    out = {
        "numeric_domain": b.numeric_domain,
        "analytic_domain": b.analytic_domain,
        "inner": b.inner,
        "outer": b.outer,
        "max_iks": b.max_iks,
        "on_surface": b.on_surface,
        "surface_distance": dist,
        "nearest_surface": nearest,
    }
    out = {k: np.asarray(v).astype(FIELDS[k]) for k, v in out.items()}
    out["index"] = int(index)
    out["fingerprint"] = code_fingerprint()
    return out


# --------------------------------------------------------------------------- the sweep


@dataclass
class SweepStats:
    """Which chunks a sweep computed and which it read back from the cache."""

    total: int
    computed: list[int] = field(default_factory=list)
    reused: list[int] = field(default_factory=list)
    seconds: float = 0.0
    backend: str = ""

    def as_dict(self) -> dict:
        return {"chunks": self.total, "computed": len(self.computed), "reused": len(self.reused),
                "seconds": round(self.seconds, 3), "backend": self.backend}


@dataclass
class AtlasResult:
    """The classified grid: every :data:`FIELDS` array has shape ``spec.shape``."""

    spec: SweepSpec
    fields: dict[str, np.ndarray]
    stats: SweepStats | None = None
    oracle: dict[str, np.ndarray] | None = None
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.fields[name]

    @property
    def agree(self) -> np.ndarray:
        return self.fields["numeric_domain"] == self.fields["analytic_domain"]

    @property
    def far(self) -> np.ndarray:
        """Designs farther than 1 % (:data:`FAR_FROM_SURFACE`) from every surface."""
        return self.fields["surface_distance"] > FAR_FROM_SURFACE

    def condition7(self) -> np.ndarray:
        D3, D4, R2 = self.spec.grid()
        return condition7(self.spec.d2, D3, D4, R2)

    def save(self, path: str | os.PathLike) -> Path:
        """Write the grid, its axes and the parameters that made it to an ``.npz`` (no pickles)."""
        path = Path(path)
        arrays = {k: v for k, v in self.fields.items()}
        arrays.update(d2=np.array(self.spec.d2), d3=self.spec.d3.values, d4=self.spec.d4.values,
                      r2=self.spec.r2.values, spec_json=np.array(json.dumps(self.spec.as_dict())),
                      meta_json=np.array(json.dumps(self.meta, allow_nan=False)))
        if self.oracle is not None:
            arrays.update({"oracle_" + k: v for k, v in self.oracle.items()})
        tmp = path.with_name(path.name + ".tmp")
        with open(tmp, "wb") as f:
            np.savez_compressed(f, **arrays)
        os.replace(tmp, path)
        return path

    @classmethod
    def load(cls, path: str | os.PathLike) -> "AtlasResult":
        with np.load(path, allow_pickle=False) as z:
            spec = SweepSpec.from_dict(json.loads(str(z["spec_json"])))
            fields = {k: z[k] for k in FIELDS}
            oracle = {k[len("oracle_"):]: z[k] for k in z.files if k.startswith("oracle_")} or None
            meta = json.loads(str(z["meta_json"]))
        return cls(spec=spec, fields=fields, oracle=oracle, meta=meta)


def run_sweep(spec: SweepSpec, cache=None, backend=None,
              on_chunk: Callable[[int], None] | None = None,
              on_start: Callable[[int, int], None] | None = None) -> AtlasResult:
    """Classify every design of the grid, reusing the cached chunks.

    Parameters
    ----------
    spec : the sweep
    cache : a :class:`atlas.cache.ChunkCache` keeping the finished chunks (None: none kept)
    backend : :class:`atlas.backends.InProcessBackend` (default) or ``DistributedBackend``
    on_start : called once with (total chunks, chunks already cached)
    on_chunk : called with the chunk index after each computed chunk is stored;
        an exception it raises (e.g. KeyboardInterrupt) stops the sweep, and the
        chunks stored so far stay in the cache

    Returns
    -------
    AtlasResult with ``stats`` saying which chunks were computed and which reused.
    """
    t0 = time.perf_counter()
    if backend is None:
        from .backends import InProcessBackend

        backend = InProcessBackend()
    if cache is not None and cache.spec != spec:
        raise CuspidalError("the chunk cache belongs to another sweep")
    fingerprint = cache.fingerprint if cache is not None else code_fingerprint()
    flat = {k: np.empty(spec.size, dtype=dt) for k, dt in FIELDS.items()}
    stats = SweepStats(total=spec.n_chunks, backend=backend.name)

    def store(index: int, part: dict) -> None:
        sl = spec.chunk_slice(index)
        for k in FIELDS:
            flat[k][sl] = part[k]

    todo = []
    for i in range(spec.n_chunks):
        part = cache.load(i) if cache is not None else None
        if part is None:
            todo.append(i)
        else:
            store(i, part)
            stats.reused.append(i)
    if on_start is not None:
        on_start(spec.n_chunks, len(stats.reused))
    for (_, i), part in backend.map_unordered(compute_chunk, [(spec, i) for i in todo]):
        if part["fingerprint"] != fingerprint:
            raise CuspidalError(f"a worker runs other classification code (fingerprint {part['fingerprint']}, "
                                f"expected {fingerprint}): install the same cuspidal3r on every worker")
        if cache is not None:
            cache.save(i, part)
        store(i, part)
        stats.computed.append(i)
        if on_chunk is not None:
            on_chunk(i)
    stats.seconds = time.perf_counter() - t0
    fields = {k: v.reshape(spec.shape) for k, v in flat.items()}
    return AtlasResult(spec=spec, fields=fields, stats=stats)
