"""The classified grid of an atlas sweep (:class:`AtlasResult`) and its ``.npz`` form."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from kinematics.surfaces import condition7

from .outputs import atomic_output
from .spec import SweepSpec

__all__ = ["GridResult", "AtlasResult", "SweepStats", "FIELDS", "TOPOLOGY_FIELDS", "fields_of", "FAR_FROM_SURFACE",
           "save_result_npz", "load_result_npz"]

#: Relative distance beyond which a design counts as "farther than 1 % from every surface".
FAR_FROM_SURFACE = 0.01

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

#: Per-design fields added by a sweep with topology (:attr:`SweepSpec.topology`), with their dtypes:
#: the topologies 1..9 (0 unknown / on a surface), the surface a design lies on ('C1'..'C4',
#: 'WT2|WT3', ..., or ''), the relative distance |d4 - S| / S to the nearest of C1..C4 and the
#: four node transition surfaces (inf if none exists) and which one (an index into
#: ``atlas.topology.TOPOLOGY_SURFACES`` plus 1; 0 none), and the nodes and exact aspects.
TOPOLOGY_FIELDS: dict[str, str] = {
    "numeric_topology": "i1",
    "analytic_topology": "i1",
    "topology_on_surface": "U8",
    "topology_surface_distance": "f8",
    "nearest_topology_surface": "i1",
    "nodes": "i1",
    "aspects": "i1",
}


def fields_of(spec) -> dict[str, str]:
    """The per-design fields (name -> dtype) a sweep of ``spec`` computes.

    A spec that names its own fields (``spec.FIELDS``, e.g. :class:`atlas.chain_spec.ChainSweepSpec`)
    gets those; a :class:`SweepSpec` the five-domain fields (and the topology fields if it asks for them).
    """
    own = getattr(spec, "FIELDS", None)
    if own is not None:
        return dict(own)
    return {**FIELDS, **TOPOLOGY_FIELDS} if spec.topology else dict(FIELDS)


@dataclass
class SweepStats:
    """Which chunks a sweep computed, which it read back from the cache, and which cached ones it refused."""

    total: int
    computed: list[int] = field(default_factory=list)
    reused: list[int] = field(default_factory=list)
    rejected: dict[int, str] = field(default_factory=dict)
    seconds: float = 0.0
    backend: str = ""

    def as_dict(self) -> dict:
        return {"chunks": self.total, "computed": len(self.computed), "reused": len(self.reused),
                "rejected": len(self.rejected), "seconds": round(self.seconds, 3), "backend": self.backend}


@dataclass
class GridResult:
    """A swept grid (the atlas's or the chain atlas's): its spec, every array of :func:`fields_of` (spec) of
    shape ``spec.shape``, the sweep's stats, the oracle sample's arrays (or None) and the run's metadata."""

    spec: object
    fields: dict[str, np.ndarray]
    stats: SweepStats | None = None
    oracle: dict[str, np.ndarray] | None = None
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.fields[name]


@dataclass
class AtlasResult(GridResult):
    """The classified grid: every array of :func:`fields_of` (spec) has shape ``spec.shape``."""

    spec: SweepSpec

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
        """Write the grid, its axes and the parameters that made it to an ``.npz`` (no pickles), atomically."""
        axes = dict(d2=np.array(self.spec.d2), d3=self.spec.d3.values, d4=self.spec.d4.values, r2=self.spec.r2.values)
        return save_result_npz(path, self, axes)

    @classmethod
    def load(cls, path: str | os.PathLike) -> "AtlasResult":
        return cls(**load_result_npz(path, SweepSpec.from_dict))


def save_result_npz(path: str | os.PathLike, result, axes: dict[str, np.ndarray]) -> Path:
    """Write ``result``'s fields, then ``axes``, its spec (``spec_json``), meta (``meta_json``) and oracle
    arrays (``oracle_<name>``) to an ``.npz`` at ``path`` (no pickles), atomically; the path."""
    path = Path(path)
    arrays = dict(result.fields)
    arrays.update(axes)
    arrays.update(spec_json=np.array(json.dumps(result.spec.as_dict())),
                  meta_json=np.array(json.dumps(result.meta, allow_nan=False)))
    if result.oracle is not None:
        arrays.update({"oracle_" + k: v for k, v in result.oracle.items()})
    with atomic_output(path) as tmp, open(tmp, "wb") as f:
        np.savez_compressed(f, **arrays)
    return path


def load_result_npz(path: str | os.PathLike, spec_from_dict) -> dict:
    """The ``spec`` (``spec_from_dict`` of its JSON), ``fields`` (:func:`fields_of` the spec), ``oracle`` and
    ``meta`` of an ``.npz`` written by :func:`save_result_npz`: keyword arguments of the result class."""
    with np.load(path, allow_pickle=False) as z:
        spec = spec_from_dict(json.loads(str(z["spec_json"])))
        fields = {k: z[k] for k in fields_of(spec)}
        oracle = {k[len("oracle_"):]: z[k] for k in z.files if k.startswith("oracle_")} or None
        meta = json.loads(str(z["meta_json"]))
    return dict(spec=spec, fields=fields, oracle=oracle, meta=meta)
