"""The one kinematic abstraction the planning stack works on: a Design or any generic 3R chain.

Every planning module (search, optimize, certify, endpoints, exact, aspects, evidence,
witness, oracle, posture) takes a ``system`` -- a :class:`kinematics.Design` or an
``MDHChain | DHChain | POEChain`` -- and turns it into a :class:`PlanningModel` with
:func:`as_model`. The model gives, in one vocabulary:

* FK, the Jacobian (also to extended precision), every IK solution, the half section;
* det(J) (which never depends on q1) as terms ``A_j cos(k_j . (q2, q3) - phi_j)``
  (:class:`kinematics.det_form.DetTerms`; the bounds of :mod:`kinematics.det_form` apply to
  them), scalar callbacks for OMPL, and a CasADi expression with the coefficients as parameters;
* 60-digit FK for the end-point proof (:mod:`planning.mp_kinematics`) and a Lipschitz
  constant of J;
* the cusps, a point just inside one (:mod:`planning.witness`) and, for the seed's family
  only, the lens construction beside a singular line (:mod:`planning.lens`);
* the normalisation (lengths in a unit where they are O(1)).

The interface is :class:`planning.base.PlanningModel` (an ABC);
:class:`planning.design_model.DesignModel` delegates to the seed family's closed forms (:mod:`kinematics`),
so every result for a Design is the one computed before this abstraction existed;
:class:`planning.mdh_model.ChainModel` is the generic chain. Models are frozen and hashable
(caches key on them) and :func:`as_model` caches one per system.
"""

from __future__ import annotations

from kinematics import Design
from kinematics.chains import DHChain, MDHChain, POEChain
from kinematics.errors import InvalidInputError

from .base import AnalysisFacts, PlanningModel
from .design_model import DesignModel, design_model_of
from .mdh_model import ChainModel, chain_model_of

__all__ = ["AnalysisFacts", "ChainModel", "DesignModel", "PlanningModel", "as_model"]


def as_model(system: object) -> PlanningModel:
    """The planning model of a Design or an MDHChain | DHChain | POEChain (cached), or the model itself.

    Raises InvalidInputError for anything else (the message names what is accepted).
    """
    if isinstance(system, PlanningModel):
        return system
    if isinstance(system, Design):
        return design_model_of(system)
    if isinstance(system, (MDHChain, DHChain, POEChain)):
        return chain_model_of(system)
    raise InvalidInputError(f"design must be a kinematics.Design or a chain (MDHChain, DHChain, POEChain), "
                            f"got {type(system).__name__}")
