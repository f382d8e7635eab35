"""The ``classify --topology`` fields: the WT1..WT9 topology merged into a classification record.

:func:`kinematics.topology.topology` gives ``{"numeric": {...}, "analytic": {...}}``
(nodes, node points, exact aspects, tree code, the numeric and analytic labels and the
node transition surfaces in the design's unit) for one design, and
:func:`kinematics.topology.topology_records` the same records for a batch, vectorised
(so the single design and the batch come from different code paths); :func:`merge` adds those fields to the
``numeric`` and ``analytic`` objects of the classification record,
:func:`summary` is the text line of the readable output.

Any chain (``classify --chain F --topology``, ``--chains-csv F --topology``): :func:`merge_chain` adds the fields
of :meth:`kinematics.chains.topology.ChainTopology.numeric_fields` to the chain record's ``numeric`` object
(``topology``, ``topology_reason``, ``node_points`` in the base frame, ``tree_code``, ``holes``, ``axis_voids``,
``section_reason``; ``nodes`` and ``aspects`` are the record's own) and, for a chain in the seed's family, the
analytic topology fields of its design to the ``orthogonal`` object; :func:`chain_records` does it for the records of
a batch, row by row (a row's fields never depend on the other rows); :func:`chain_summary` is the text line.
"""

from __future__ import annotations

import numpy as np

from kinematics import CuspidalError, Design
from kinematics.chains.documents import CHAIN_COLUMNS, column_chain
from kinematics.chains.family import family_lengths
from kinematics.chains.topology import chain_topology
from kinematics.chains.units import unit_scale
from kinematics.topology import topology, topology_records

from .batch import one_line

__all__ = ["merge", "topology_record", "topology_rows", "with_topology", "summary", "merge_chain", "chain_records",
           "chain_summary"]

#: Indices of the length columns of a ``--chains-csv`` row (the others are angles).
_CHAIN_LENGTHS = [i for i, name in enumerate(CHAIN_COLUMNS) if not name.startswith("alpha")]
#: The topology fields of a chain record's ``numeric`` object, in order (all null where not computed).
CHAIN_FIELDS = ("topology", "topology_reason", "node_points", "tree_code", "holes", "axis_voids", "section_reason")


def merge(record: dict, topo: dict) -> dict:
    """``record`` (a classification record) with the topology fields of ``topo`` added, in place."""
    record["numeric"].update(topo["numeric"])
    record["analytic"].update(topo["analytic"])
    return record


def _domain(record: dict) -> int:
    """The numeric domain of a classification record (0 for null)."""
    return record["numeric"]["domain"] or 0


def topology_record(design: Design, record: dict) -> dict:
    """The topology record of one design whose classification record is ``record``:
    ``topology(design, numeric_domain=...).as_dict()``."""
    return topology(design, numeric_domain=_domain(record)).as_dict()


def topology_rows(lengths: np.ndarray, records: list[dict]) -> list[dict]:
    """The topology record of each row (d2, d3, d4, r2) of ``lengths`` (shape (n, 4)), in order, vectorised
    (:func:`kinematics.topology.topology_records`), or ``{"error": ...}`` for that row alone; ``records``
    are the rows' classification records (their numeric domains label the topologies)."""
    if not len(lengths):
        return []
    domains = np.array([_domain(r) for r in records], dtype=int)
    return topology_records(*np.asarray(lengths, dtype=float).reshape(-1, 4).T, numeric_domain=domains)


def with_topology(records: list[dict], lengths: np.ndarray) -> list[dict]:
    """Each classified record of the rows ``lengths`` (n, 4) with its topology fields (:func:`topology_rows`,
    :func:`merge`), in place; rows that were not classified keep their error."""
    rows = [i for i, r in enumerate(records) if "error" not in r]
    for i, topo in zip(rows, topology_rows(lengths[rows], [records[i] for i in rows])):
        records[i] = topo if "error" in topo else merge(records[i], topo)
    return records


def _value(v: object) -> str:
    return "-" if v is None else format(v, ".6g")


def summary(record: dict) -> str:
    """The topology lines of the readable output of a merged record (any field may be null)."""
    num, ana = record["numeric"], record["analytic"]
    on = ana["topology_on_surface"]
    a = ("non-generic (r2 = 0)" if on == "r2" else "on surface " + on) if on else (ana["topology"] or "unknown")
    code = num["tree_code"]
    tree = "-" if code is None else "(" + ", ".join(str(c) for c in code) + ")"
    surf = "  ".join(f"{k}={_value(v)}" for k, v in ana["topology_surfaces"].items())
    lines = [f"topology  numeric {num['topology'] or 'unknown'}  analytic {a}  nodes {_value(num['nodes'])}  "
             f"aspects {_value(num['aspects'])}  tree code {tree}  ({surf})"]
    lines += [f"  node: rho={_value(rho)} z={_value(z)}" for rho, z in num["node_points"] or []]
    return "\n".join(lines)


def _family_design(record: dict, chain, unit: float) -> tuple[Design | None, str | None]:
    """(the seed's design of a chain record whose ``orthogonal`` block is set, or None; the reason the WT label is
    null when the chain is in the family but its design is not one: the orthogonal block's error)."""
    block = record.get("orthogonal")
    if block is None:
        return None, None
    if "error" in block:
        return None, block["error"]
    lengths = family_lengths(chain, unit)
    if lengths is None:  # the record's own decision says the family: never here
        return None, None
    d2, d3, d4, r2 = lengths
    return Design(d2=d2, d3=d3, d4=d4, r2=r2), None


def merge_chain(record: dict, chain, unit: float = 1.0) -> dict:
    """``record`` (a chain record of :func:`cuspidal.cli.chains.chain_record`, ``chain`` in the unit ``unit``) with
    the topology fields added, in place. A chain the analysis cannot take here gets every field null and the one
    line of its error as ``section_reason``."""
    design, why = _family_design(record, chain, unit)
    try:
        t = chain_topology(chain, design)
    except CuspidalError as exc:
        fields = dict.fromkeys(CHAIN_FIELDS)
        fields["section_reason"] = fields["topology_reason"] = one_line(str(exc).splitlines()[0])
        record["numeric"].update(fields)
        return record
    fields = t.numeric_fields(unit)
    if why is not None:
        fields["topology_reason"] = why
    record["numeric"].update(fields)
    if t.analytic is not None and record.get("orthogonal") is not None:
        record["orthogonal"].update(t.analytic)
    return record


def chain_records(records: list[dict]) -> list[dict]:
    """``--chains-csv`` records with the topology fields of each good row (:func:`merge_chain` of the row's
    modified-DH chain in its own unit, kinematics.chains.topology), in place; error rows unchanged."""
    for record in records:
        if "error" in record:
            continue
        values = [float(record["chain"][k]) for k in CHAIN_COLUMNS]
        unit = unit_scale(values[i] for i in _CHAIN_LENGTHS)
        scaled = [v / unit if i in _CHAIN_LENGTHS else v for i, v in enumerate(values)]
        merge_chain(record, column_chain(tuple(scaled)), unit)
    return records


def chain_summary(record: dict) -> str:
    """The topology lines of the readable output of a chain record with the topology fields."""
    n = record["numeric"]
    code = n["tree_code"]
    tree = "-" if code is None else "(" + ", ".join(str(c) for c in code) + ")"
    label = n["topology"] or "-"
    lines = [f"topology  {label}  nodes {_value(n['nodes'])}  aspects {_value(n['aspects'])}  tree code {tree}  "
             f"holes {_value(n['holes'])}  axis voids {_value(n['axis_voids'])}"]
    if n["topology_reason"]:
        lines.append("  no WT label: " + n["topology_reason"])
    if n["section_reason"]:
        lines.append("  no tree code: " + n["section_reason"])
    lines += [f"  node (base frame): rho={_value(rho)} z={_value(z)}" for rho, z in n["node_points"] or []]
    return "\n".join(lines)
