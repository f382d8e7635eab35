"""The seed's orthogonal family as an atlas family: designs (d2, d3, d4, r2), their five domains and topologies.

A grid of this family sweeps d3 and d4 (ranges or single values) and r2 (a value: a section, the
paper's Figure 7; or a range: a volume) at one d2; lengths are in the unit of d2 (> 0; r2 and -r2
give the same atlas). Its designs are the points of ``d3 x d4 x r2`` in C order (d3 slowest).

Per design (:data:`FIELDS`): the numeric domain from the cusp counts and the analytic domain from the
surfaces (:func:`kinematics.classification.classify_batch`), the cusps on WS1 and WS2, max IKS, the
surface the design lies on, and the relative distance along d4 to the nearest surface C1..C4
(:func:`atlas.surfaces.surface_distance`). With ``topology`` also :data:`TOPOLOGY_FIELDS`
(:func:`atlas.topology.topology_chunk`).
"""

from __future__ import annotations

import functools
import hashlib
import importlib
from pathlib import Path

import numpy as np

from kinematics import CuspidalError
from kinematics.classification import classify_batch
from kinematics.cusps import DEFAULT_SAMPLES
from kinematics.validation import as_real

from .axes import Axis
from .family import Family
from .surfaces import surface_distance

__all__ = ["ORTHOGONAL", "OrthogonalFamily", "FIELDS", "TOPOLOGY_FIELDS", "code_fingerprint", "MIN_SAMPLES",
           "MAX_DESIGNS", "BYTES_PER_DESIGN", "CHUNK_FORMAT", "DESIGN_AXES"]

#: Fewest samples of theta2 per singular curve that the cusp count accepts.
MIN_SAMPLES = 16
#: Largest grid one sweep holds (the result arrays, ~BYTES_PER_DESIGN per design, stay in memory).
MAX_DESIGNS = 200_000_000
BYTES_PER_DESIGN = 40
#: Bumped whenever the content or layout of a chunk file changes (2: each chunk names its index).
CHUNK_FORMAT = 2
#: The swept axes of a grid of this family, in grid order.
DESIGN_AXES = ("d3", "d4", "r2")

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

#: Per-design fields added by a sweep with topology (:func:`atlas.topology.topology_chunk`), with their dtypes:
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

_FINGERPRINT_MODULES = ("kinematics.cusps", "kinematics.classification", "kinematics.surfaces",
                        "kinematics.singularities", "kinematics.topology", "kinematics.nodes",
                        "kinematics.arrangement", "kinematics.curve_roots")


@functools.lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """sha256 (hex, 16 digits) of the chunk format and of the source of the modules that classify a design."""
    h = hashlib.sha256(f"chunk-format-{CHUNK_FORMAT}".encode())
    for name in _FINGERPRINT_MODULES:
        mod = importlib.import_module(name)
        h.update(name.encode())
        h.update(Path(mod.__file__).read_bytes())
    return h.hexdigest()[:16]


class OrthogonalFamily(Family):
    """The seed's designs (module docstring)."""

    name = "orthogonal"
    parameters = ("d2", "d3", "d4", "r2")
    default_base = {"d2": 1.0, "d3": 2.0, "d4": 3.0, "r2": 1.0}
    default_samples = DEFAULT_SAMPLES
    min_samples = MIN_SAMPLES
    max_designs = MAX_DESIGNS
    what = "designs"
    singleton = "ORTHOGONAL"

    def check_axis(self, axis: Axis) -> Axis:
        if not (np.isfinite(axis.lo) and np.isfinite(axis.hi)) or axis.lo <= 0:
            hint = " (r2 and -r2 give the same atlas)" if axis.name == "r2" else ""
            raise CuspidalError(f"{axis.name} range: lengths must be finite and > 0, got {axis.text()}{hint}")
        return axis

    def check_axes(self, axes: tuple) -> tuple[Axis, ...]:
        names = tuple(getattr(a, "name", None) for a in axes)
        if names != DESIGN_AXES or not all(isinstance(a, Axis) for a in axes):
            raise CuspidalError(f"a design atlas sweeps the axes d3, d4, r2 (Axis objects, in this order), "
                                f"got {names!r}")
        return tuple(self.check_axis(a) for a in axes)

    def check_base(self, base: tuple[float, ...]) -> tuple[float, ...]:
        return (as_real("d2", base[0], positive=True),) + tuple(float(v) for v in base[1:])

    def fields(self, topology: bool) -> dict[str, str]:
        return {**FIELDS, **TOPOLOGY_FIELDS} if topology else dict(FIELDS)

    def fingerprint(self) -> str:
        return code_fingerprint()

    def chunk(self, spec, index: int) -> dict[str, np.ndarray]:
        d3, d4, r2 = spec.designs(spec.chunk_slice(index))
        b = classify_batch(spec.d2, d3, d4, r2, samples=spec.samples, workers=1, chunk=max(1, d3.size))
        dist, nearest = surface_distance(spec.d2, d3, d4, r2)
        out = {"numeric_domain": b.numeric_domain, "analytic_domain": b.analytic_domain, "inner": b.inner,
               "outer": b.outer, "max_iks": b.max_iks, "on_surface": b.on_surface, "surface_distance": dist,
               "nearest_surface": nearest}
        if spec.topology:
            # kinematics.topology loads scipy.sparse: the command line imports this module to parse its arguments
            from .topology import topology_chunk

            out.update(topology_chunk(spec.d2, d3, d4, r2, spec.samples))
        return out

    def spec_dict(self, spec) -> dict:
        return {"d2": spec.d2, "d3": spec.d3.as_dict(), "d4": spec.d4.as_dict(), "r2": spec.r2.as_dict(),
                "samples": int(spec.samples), "chunk": int(spec.chunk), "topology": spec.topology}

    def spec_arguments(self, d: dict) -> dict:
        return {"axes": tuple(Axis.from_dict(d[k]) for k in DESIGN_AXES), "base": {"d2": float(d["d2"])},
                "samples": int(d["samples"]), "chunk": int(d["chunk"]), "topology": bool(d.get("topology", False))}

    def describe(self, spec) -> str:
        return (f"d2={spec.d2:g} d3={spec.d3.text()} d4={spec.d4.text()} r2={spec.r2.text()} "
                f"({spec.size} designs, {spec.n_chunks} chunks of {spec.chunk}, samples={spec.samples}"
                + (", with topology)" if spec.topology else ")"))

    def npz_axes(self, spec) -> dict[str, np.ndarray]:
        return dict(d2=np.array(spec.d2), d3=spec.d3.values, d4=spec.d4.values, r2=spec.r2.values)


#: The seed's family.
ORTHOGONAL = OrthogonalFamily()
