"""The ``"within_limits"`` block of a ``cuspidal classify`` record: the aspects inside the joint-limit box.

``null`` without limits (the unlimited counts beside it are today's). With limits it is
:meth:`planning.box_aspects.BoxAspects.as_dict` of the system's box aspects (:func:`planning.box_aspects.box_aspects`
at the default resolution): ``{"box", "aspects", "signs", "sizes", "grid", "unresolved_points"}``. A system whose
aspects are not labelled (a chain whose axes 1 and 2 are parallel or meet, det(J) = 0 at every configuration:
:meth:`planning.base.PlanningModel.require_generic`; lengths the planning models refuse,
:data:`planning.scale.MAX_LENGTH_RATIO`; a limited interval wider than :data:`planning.box_aspects.MAX_TURNS` turns) gets ``{"box", "aspects": null, "reason"}``. A design with r2 = 0 is
labelled on its chain (:func:`planning.oracle.system_model`, the same FK).

:func:`within_limits_records` does the same for each record of a batch (a design record's ``"design"`` lengths, a
chain record's ``"chain"`` document): a row's block depends on that row only (batch = single).
"""

from __future__ import annotations

from kinematics import Design
from kinematics.chains.documents import CHAIN_COLUMNS, column_chain, parse_chain_document
from kinematics.errors import DegenerateDesignError, InvalidDesignError, InvalidInputError
from kinematics.manipulator import limits_pairs

from .box_aspects import box_aspects
from .limits import as_limits
from .oracle import system_model

__all__ = ["within_limits_record", "within_limits_records"]


def within_limits_record(system: object, limits: object) -> dict | None:
    """The ``"within_limits"`` block of a Design or chain (module docstring); ``limits`` a JointLimits or
    ``[[lo, hi] or None] x 3`` (rad) or None."""
    limits = as_limits(limits)
    if limits is None:
        return None
    try:
        return box_aspects(system_model(system), limits).as_dict()
    except (DegenerateDesignError, InvalidDesignError, InvalidInputError) as e:
        return {"box": limits_pairs(limits), "aspects": None, "reason": str(e)}


def within_limits_records(records: list[dict], limits: object) -> list[dict]:
    """Each classify record (design or chain; an error record kept as it is) with its ``"within_limits"`` block."""
    return [r if "error" in r else {**r, "within_limits": _of_record(r, limits)} for r in records]


def _of_record(record: dict, limits: object) -> dict | None:
    """The block of one batch record: its system from the record's ``"design"`` or ``"chain"`` (a ``--chains-csv``
    row's columns, :func:`kinematics.chains.documents.column_chain`, or a chain document)."""
    if "design" in record:
        system = Design(**record["design"])
    elif "convention" in record["chain"]:
        system = parse_chain_document(record["chain"])[1]
    else:
        system = column_chain(tuple(float(record["chain"][k]) for k in CHAIN_COLUMNS))
    return within_limits_record(system, limits)
