"""The swept grid of an atlas (:class:`AtlasResult`, any family) and its ``.npz`` form."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from kinematics.surfaces import condition7

from .outputs import atomic_output
from .spec import SweepSpec
from .surfaces import FAR_FROM_SURFACE

__all__ = ["AtlasResult", "SweepStats", "FAR_FROM_SURFACE"]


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
class AtlasResult:
    """A swept grid: its spec, every array of ``spec.fields`` of shape ``spec.shape``, the sweep's stats, the
    oracle sample's arrays (or None) and the run's metadata.

    The seed's designs also have :attr:`agree`, :attr:`far` and :meth:`condition7` (of their fields).
    """

    spec: SweepSpec
    fields: dict[str, np.ndarray]
    stats: SweepStats | None = None
    oracle: dict[str, np.ndarray] | None = None
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.fields[name]

    def columns(self) -> dict[str, np.ndarray]:
        """Every parameter's value at every grid point, each of shape ``spec.shape``."""
        return {k: v.reshape(self.spec.shape) for k, v in self.spec.columns(np.arange(self.spec.size)).items()}

    @property
    def agree(self) -> np.ndarray:
        """Numeric domain = analytic domain (the seed's designs)."""
        return self.fields["numeric_domain"] == self.fields["analytic_domain"]

    @property
    def far(self) -> np.ndarray:
        """Designs farther than 1 % (:data:`FAR_FROM_SURFACE`) from every surface (the seed's designs)."""
        return self.fields["surface_distance"] > FAR_FROM_SURFACE

    def condition7(self) -> np.ndarray:
        """The paper's condition (7) at every design (the seed's designs), shape ``spec.shape``."""
        D3, D4, R2 = self.spec.grid()
        return condition7(self.spec.d2, D3, D4, R2)

    def save(self, path: str | os.PathLike) -> Path:
        """Write the fields, the family's axis arrays (:meth:`atlas.family.Family.npz_axes`), the spec
        (``spec_json``), meta (``meta_json``) and oracle arrays (``oracle_<name>``) to an ``.npz`` (no pickles),
        atomically; the path."""
        path = Path(path)
        arrays = dict(self.fields)
        arrays.update(self.spec.family.npz_axes(self.spec))
        arrays.update(spec_json=np.array(json.dumps(self.spec.as_dict())),
                      meta_json=np.array(json.dumps(self.meta, allow_nan=False)))
        if self.oracle is not None:
            arrays.update({"oracle_" + k: v for k, v in self.oracle.items()})
        with atomic_output(path) as tmp, open(tmp, "wb") as f:
            np.savez_compressed(f, **arrays)
        return path

    @classmethod
    def load(cls, path: str | os.PathLike) -> "AtlasResult":
        """The result :meth:`save` wrote (any family)."""
        with np.load(path, allow_pickle=False) as z:
            spec = SweepSpec.from_dict(json.loads(str(z["spec_json"])))
            fields = {k: z[k] for k in spec.fields}
            oracle = {k[len("oracle_"):]: z[k] for k in z.files if k.startswith("oracle_")} or None
            meta = json.loads(str(z["meta_json"]))
        return cls(spec=spec, fields=fields, oracle=oracle, meta=meta)
