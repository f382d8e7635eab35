"""What an atlas sweeps over: a *family* of manipulators and its parameters.

A family names its parameters (:attr:`Family.parameters`, in the library's units: rad for the
angles of :attr:`Family.angles`, one length unit for lengths), says which of them may be swept and
how (:meth:`Family.check_axes`, :meth:`Family.check_axis`), gives the per-design fields a sweep of it
computes (:meth:`Family.fields`) and computes them for one chunk of a grid (:meth:`Family.chunk`),
with a fingerprint of that code (:meth:`Family.fingerprint`, part of the chunk-cache key).
:class:`atlas.spec.SweepSpec` is one grid of any family; the sweep, the cache, the result and the
run are the same code for every family.

The families: :data:`atlas.orthogonal.ORTHOGONAL` (the seed's designs d2, d3, d4, r2: the five
domains, the paper's surfaces and Figure 7) and :data:`atlas.mdh.CHAINS` (any 3R chain in modified
DH, the ``--chains-csv`` columns: cusps, nodes, aspects of each chain).
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from kinematics import CuspidalError

from .axes import Axis

__all__ = ["Family"]


class Family(ABC):
    """A family of manipulators an atlas sweeps (module docstring); instances are module-level singletons."""

    #: The family's name (``SweepSpec.as_dict`` and the summaries say it).
    name: str
    #: Every parameter of a member, in order.
    parameters: tuple[str, ...]
    #: The parameters that are angles (rad in the library).
    angles: frozenset = frozenset()
    #: The value of every parameter where it is not swept.
    default_base: dict[str, float]
    #: Default and fewest samples of the singular curves per design.
    default_samples: int
    min_samples: int
    #: Largest grid of one sweep.
    max_designs: int
    #: What one grid point is called ("designs", "chains").
    what: str
    #: The module-level name of the instance: it pickles as that reference, so a spec sent to a worker and
    #: back keeps its family (the families compare by identity).
    singleton: str

    def __reduce__(self) -> str:
        return self.singleton

    def require_parameter(self, name: object) -> str:
        """``name`` if it is a parameter of the family, else CuspidalError listing them."""
        if name not in self.parameters:
            raise CuspidalError(f"{self.what[:-1]} parameter must be one of {', '.join(self.parameters)}, "
                                f"got {name!r}")
        return str(name)

    @abstractmethod
    def check_axis(self, axis: Axis) -> Axis:
        """``axis`` if its values are allowed for its parameter, else CuspidalError."""

    @abstractmethod
    def check_axes(self, axes: tuple) -> tuple[Axis, ...]:
        """The swept axes (Axis objects, in grid order) checked: which parameters, how many, their values."""

    @abstractmethod
    def check_base(self, base: tuple[float, ...]) -> tuple[float, ...]:
        """The values of every parameter (in :attr:`parameters` order) checked."""

    @abstractmethod
    def fields(self, topology: bool) -> dict[str, str]:
        """The per-design fields (name -> numpy dtype) of a sweep, with or without the topology."""

    @abstractmethod
    def fingerprint(self) -> str:
        """Hex digest of the code (and chunk format) that computes the fields."""

    @abstractmethod
    def chunk(self, spec, index: int) -> dict[str, np.ndarray]:
        """The fields of chunk ``index`` of ``spec``, each of shape ``(spec.chunk_rows(index),)``."""

    @abstractmethod
    def spec_dict(self, spec) -> dict:
        """``spec`` as JSON-ready data (what the npz and the cache key store)."""

    @abstractmethod
    def spec_arguments(self, d: dict) -> dict:
        """The keyword arguments of :class:`atlas.spec.SweepSpec` that :meth:`spec_dict` wrote as ``d``."""

    @abstractmethod
    def describe(self, spec) -> str:
        """One line saying what ``spec`` sweeps."""

    @abstractmethod
    def npz_axes(self, spec) -> dict[str, np.ndarray]:
        """The axis arrays stored beside the fields in the result's npz."""
