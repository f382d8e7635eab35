"""The JSON records of ``cuspidal classify --chain`` and ``--chains-csv``, built here (the command prints them).

The record of a chain: ``{"chain": ..., "numeric": ..., "orthogonal": ...}``, where ``numeric`` holds the counts,
``"cusp_points"`` [rho, z] (by increasing z for one chain) in the base frame of the chain as given
(:func:`kinematics.chains.base_cross_section`; ``"frame": "base"``) and ``"non_generic"`` the reasons ``generic`` is
false (kinematics.chains.ChainAnalysis.non_generic, [] for a generic chain), and ``orthogonal`` is the analytic block
of the seed's classification when the chain is in the seed's family (kinematics.chains.family), else null.

:func:`chain_record` analyses one chain (kinematics.chains.analysis.analyse_chain); :func:`column_records` counts
the column chains of a batch together (kinematics.chains.batch.analyse_mdh_columns, which analyses each row in its
power-of-two unit, kinematics.chains.units): the same counts, the cusp points within rounding.
"""

from __future__ import annotations

import numpy as np

from ..classification import classify_records
from ..errors import InvalidInputError
from .analysis import analyse_chain
from .batch import analyse_mdh_columns
from .documents import CHAIN_COLUMNS
from .family import LENGTH_COLUMNS, family_lengths, family_of_columns
from .forward import base_cross_section
from .units import unit_scale

__all__ = ["chain_record", "column_records", "orthogonal_blocks"]


def orthogonal_blocks(lengths: list[tuple[float, float, float, float] | None]) -> list[dict | None]:
    """The analytic block of ``classify`` for each design (None stays None), vectorised. A design whose d2, d3 or
    d4 is 0 after the conversion to the canonical form (lost to rounding next to a much larger length) gets an
    error block naming that, not the classification's "must be > 0"."""
    out: list[dict | None] = [None] * len(lengths)
    for i, v in enumerate(lengths):
        if v is not None and min(v[:3]) <= 0:
            out[i] = {"error": f"the design (d2, d3, d4) = ({v[0]:.6g}, {v[1]:.6g}, {v[2]:.6g}) has a length lost to "
                               "rounding in the conversion to the canonical form (lengths too far apart in scale)"}
    rows = [i for i, v in enumerate(lengths) if v is not None and out[i] is None]
    if rows:
        records = classify_records(*np.array([lengths[i] for i in rows], dtype=float).T)
        for i, r in zip(rows, records):
            out[i] = {"error": r["error"]} if "error" in r else r["analytic"]
    return out


def chain_record(given: dict, chain: object, unit: float = 1.0) -> dict:
    """The record of one chain (lengths in ``unit``; ``given``: the document as written, kinematics.chains.documents).

    Raises DegenerateDesignError where analyse_chain does (axes 1 and 2 parallel, det(J) = 0
    identically: kinematics.chains.structure.require_analysable; the batch gives the same line as an error row).
    ``max_iks`` null on a tangency (kinematics.chains.analysis.parallel_axes_counts). The cusp points are
    :func:`kinematics.chains.base_cross_section` of the cusps' configurations (``"frame": "base"``), by increasing z.
    """
    a = analyse_chain(chain)
    points = base_cross_section(chain, np.array([c.q for c in a.cusps]).reshape(-1, 3)) * unit
    points = sorted(points.tolist(), key=lambda rz: rz[1])
    numeric = {"cuspidal": a.cuspidal, "cusps": len(a.cusps), "cusp_points": points, "frame": "base",
               "nodes": None if a.nodes is None else len(a.nodes), "max_iks": a.max_iks, "aspects": a.aspects,
               "generic": a.generic, "non_generic": list(a.non_generic)}
    return {"chain": given, "numeric": numeric, "orthogonal": orthogonal_blocks([family_lengths(chain, unit)])[0]}


def _unit_error(values: list[float]) -> str | None:
    """Why a row's lengths have no power-of-two unit (a length at or beyond 2**1023), or None."""
    try:
        unit_scale(values[i] for i in LENGTH_COLUMNS)
    except InvalidInputError as exc:
        return str(exc)
    return None


def column_records(values: object) -> list[dict]:
    """The record of each column chain (rows of ``values`` (n, 8), CHAIN_COLUMNS order, radians and one length
    unit), ``{"error": ...}`` for a row that cannot be counted; no row depends on another."""
    v = np.asarray(values, dtype=float).reshape(-1, len(CHAIN_COLUMNS))
    rows = v.tolist()
    records: list[dict] = [{"error": e} if (e := _unit_error(r)) is not None else {} for r in rows]
    good = [i for i, r in enumerate(records) if not r]
    counts = analyse_mdh_columns(*v[good].T)
    family_rows = [i for k, i in enumerate(good) if counts.error[k] is None]
    family = dict(zip(family_rows, family_of_columns(v[family_rows])))
    for k, i in enumerate(good):
        if counts.error[k] is not None:
            records[i] = {"error": counts.error[k]}
            continue
        numeric = {"cuspidal": bool(counts.cuspidal[k]), "cusps": int(counts.cusps[k]),
                   # joint 1 on the base z axis through the origin: the row's (rho, z) are base-frame coordinates
                   "cusp_points": counts.cusp_points[k].tolist(), "frame": "base",
                   "nodes": None if counts.nodes[k] < 0 else int(counts.nodes[k]),
                   "max_iks": None if counts.max_iks[k] < 0 else int(counts.max_iks[k]),
                   "aspects": None if counts.aspects[k] <= 0 else int(counts.aspects[k]),
                   "generic": bool(counts.generic[k]), "non_generic": list(counts.non_generic[k])}
        records[i] = {"chain": dict(zip(CHAIN_COLUMNS, rows[i])), "numeric": numeric}
    blocks = orthogonal_blocks([family[i] for i in family_rows])
    for i, b in zip(family_rows, blocks):
        records[i]["orthogonal"] = b
    return records
