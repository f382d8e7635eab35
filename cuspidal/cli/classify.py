"""``cuspidal classify``: analytic and numeric classification of a design, or of a CSV batch."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Iterator
from functools import partial

import numpy as np

from kinematics.chains.records import chain_record
from kinematics.classification import Classification, classify
from kinematics.manipulator import ChainManipulator, OrthogonalManipulator

from .batch import Block, error_record, require_json, run_batch
from .csv_rows import Row, chunked
from .limits import limits_text, with_limits
from .output import write_json
from .subject import DESIGN_ROWS, Batch, RowKind, Subject, add_manipulator_arguments, read_manipulator

HELP = "classify a design into the paper's five domains (analytic and numeric)"

#: Rows classified (and written) together: large enough for the vectorised path, small
#: enough that a batch streams in constant memory and the first results come soon.
CHUNK = 4096


EPILOG = """\
examples:
  cuspidal classify --d3 2 --d4 1.5 --r2 1                    # a design (d2 = 1)
  cuspidal classify --csv examples/designs.csv                # a CSV of designs (header d2,d3,d4,r2)
  cuspidal classify --chain examples/chain.json               # any 3R chain: a chain document
  cuspidal classify --chains-csv examples/chains.csv --json   # a CSV of chains
  cuspidal classify --chain examples/chain.json --topology    # nodes, aspects, holes, tree code of any chain"""


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("classify", help=HELP, description=HELP, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_manipulator_arguments(p)
    p.add_argument("--json", action="store_true", help="one JSON object per design (JSON Lines with --csv / --chains-csv, which require it)")
    p.add_argument("--topology", action="store_true",
                   help="also the workspace topology WT1..WT9 (numeric and analytic), nodes, exact aspects, "
                        "tree code and the node transition surfaces; with --chain / --chains-csv the nodes, holes, "
                        "tree code of any generic chain and the WT label where it is in the seed's family")
    p.set_defaults(run=run)


def chain_summary(record: dict) -> str:
    """A few readable lines of a chain record: the counts, the reasons it is non-generic (if any) and the cusp
    points (rho, z) in the document's base frame (kinematics.chains.base_cross_section)."""
    n, o = record["numeric"], record["orthogonal"]
    lines = [f"chain     convention {record['chain']['convention']}",
             f"numeric   cuspidal={n['cuspidal']}  cusps={n['cusps']}  nodes={n['nodes']}  max IKS={n['max_iks']}  "
             f"aspects={n['aspects']}  generic={n['generic']}"]
    if n["non_generic"]:
        lines.append("  non-generic: " + "; ".join(n["non_generic"]))
    lines += [f"  cusp (base frame): rho={rho:.6g} z={z:.6g}" for rho, z in n["cusp_points"]]
    if o is None:
        lines.append("orthogonal  not in the seed's family")
    elif "error" in o:
        lines.append("orthogonal  " + o["error"])
    else:
        where = "on surface " + o["on_surface"] if o["on_surface"] else f"domain {o['domain']}"
        lines.append(f"orthogonal  {where}  cuspidal={o['cuspidal']}")
    return "\n".join(lines)


def _within_limits(system: object, limits: list | None) -> dict | None:
    """The record's "within_limits" block (planning.box_records): null without limits."""
    if limits is None:
        return None
    from planning.box_records import within_limits_record  # planning imports OMPL: only with limits

    return within_limits_record(system, limits)


def _with_box(process: Callable[[Iterator], Iterator[Block]], limits: list | None
              ) -> Callable[[Iterator], Iterator[Block]]:
    """``process`` with each good record's "within_limits" block (planning.box_records; null without limits)."""
    def run(rows: Iterator) -> Iterator[Block]:
        if limits is not None:
            from planning.box_records import within_limits_records  # planning imports OMPL: only with limits
        for block in process(rows):
            done = within_limits_records([r for _, r in block], limits) if limits is not None else \
                [r if "error" in r else {**r, "within_limits": None} for _, r in block]
            yield [(n, r) for (n, _), r in zip(block, done)]

    return run


def _with_line(text: str, line: str, within: dict | None = None) -> str:
    """``text`` and, when not empty, ``line`` with the note that the classification is without the limits, then the
    aspects inside the limit box (``within``, planning.box_records) when given."""
    text += f"\n{line}  (the classification above is of the robot without limits)" if line else ""
    if within is None:
        return text
    if within["aspects"] is None:
        return text + f"\nbox       aspects inside the limit box not labelled: {within['reason']}"
    signs = ", ".join("+" if x > 0 else "-" for x in within["signs"])
    return text + f"\nbox       {within['aspects']} aspects inside the limit box (det J signs {signs})"


def summary(c: Classification) -> str:
    d = c.design
    lines = [f"design  d2={d.d2:g} d3={d.d3:g} d4={d.d4:g} r2={d.r2:g}"]
    surf = "  ".join(f"{k}={'-' if v is None else format(v, '.6g')}" for k, v in c.surfaces.items())
    a = _where(c.on_surface) if c.on_surface else f"domain {c.analytic_domain}"
    lines.append(f"analytic  {a}  cuspidal={c.analytic_cuspidal}  ({surf})")
    if c.numeric_domain:
        n = f"domain {c.numeric_domain}"
    else:
        n = _where(c.numeric_on_surface) if c.numeric_on_surface else "unclassified"
    counts = "-" if c.inner is None else f"inner={c.inner} outer={c.outer}"
    iks = "-" if c.max_iks is None else c.max_iks
    lines.append(f"numeric   {n}  cuspidal={c.numeric_cuspidal}  cusps {counts}  max IKS={iks}")
    for cp in c.cusps:
        lines.append(f"  cusp on {cp.boundary}: rho={cp.rho:.6g} z={cp.z:.6g}  q={[round(float(x), 6) for x in cp.q]}")
    lines.append("agree     " + ("- (nothing to compare: r2 = 0)" if c.agree is None else "yes" if c.agree else "NO"))
    return "\n".join(lines)


def _where(surface: str) -> str:
    """The verdict of a design without a domain: on a surface, or non-generic (r2 = 0)."""
    return NON_GENERIC if surface == "r2" else "on surface " + surface


#: The verdict of both sides for a design with r2 = 0.
NON_GENERIC = "non-generic (r2 = 0)"


def _design(subject: Subject, topology: bool) -> tuple[dict, str, str | None]:
    """(record, summary, topology summary or None) of a design (kinematics.classification.classify)."""
    c = classify(subject.system)
    record, text = c.as_dict(), summary(c)
    if not topology:
        return record, text, None
    from .topology_fields import merge, summary as topology_summary, topology_record  # only for --topology

    record = merge(record, topology_record(subject.system, record))
    return record, text, topology_summary(record)


def _chain(subject: Subject, topology: bool) -> tuple[dict, str, str | None]:
    """(record, summary, topology summary or None) of a chain (kinematics.chains.records.chain_record)."""
    record = chain_record(subject.document, subject.chain, subject.unit)
    text = chain_summary(record)
    if not topology:
        return record, text, None
    from .topology_fields import chain_summary as topology_summary, merge_chain  # only for --topology

    record = merge_chain(record, subject.chain, subject.unit)
    return record, text, topology_summary(record)


#: The record of each kind of manipulator: the library's classification of a design, or of a chain.
RECORDS = {OrthogonalManipulator: _design, ChainManipulator: _chain}


def classify_chunk(chunk: list[Row], topology: bool = False, kind: RowKind = DESIGN_ROWS) -> Block:
    """The records of one chunk of rows, in order (rows that could not be read keep their error)."""
    good = [row for row in chunk if row.lengths is not None]
    values = np.array([row.lengths for row in good], dtype=float).reshape(-1, len(kind.columns))
    it = iter(kind.records(values, topology))
    return [(row.number, next(it) if row.lengths is not None else error_record(row)) for row in chunk]


def classified(rows: Iterator[Row], topology: bool = False, kind: RowKind = DESIGN_ROWS) -> Iterator[Block]:
    """Blocks of classified rows (designs, or ``kind``'s), in input order, one chunk of :data:`CHUNK` rows at a
    time."""
    for chunk in chunked(rows, CHUNK):
        yield classify_chunk(chunk, topology, kind)


def run(args: argparse.Namespace) -> int:
    source = read_manipulator(args)
    if isinstance(source, Batch):
        require_json(source.kind.flag, args.json)
        process = partial(classified, topology=args.topology, kind=source.kind)
        return run_batch(source.path, with_limits(_with_box(process, source.limits), source.limits),
                         source.kind.columns)
    record, text, topology = RECORDS[type(source.manipulator)](source, args.topology)
    within = _within_limits(source.system, source.limits)
    if args.json:
        write_json({**record, **source.echo, "limits": source.limits, "within_limits": within})
        return 0
    text = "\n".join(source.source_lines + (_with_line(text, limits_text(source.limits), within),))
    print(text if topology is None else text + "\n" + topology)
    return 0
