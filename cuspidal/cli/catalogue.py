"""``cuspidal catalogue``: the example chains of :data:`kinematics.chains.CATALOGUE`, listed or written as
chain documents for ``--chain`` (:func:`kinematics.chains.chain_document`)."""

from __future__ import annotations

import argparse
import json

from kinematics.chains import CATALOGUE, chain_document
from kinematics.errors import InvalidInputError

from .output import write_json

HELP = "list the catalogue of example chains, or write one as a chain document for --chain"

EPILOG = """\
examples:
  cuspidal catalogue                                   # name, conventions and source of every entry
  cuspidal catalogue seed-fig2a > seed.json            # its chain document ...
  cuspidal classify --chain seed.json                  # ... is read by --chain
  cuspidal catalogue abb-irb140 --convention dh        # an entry given in several conventions
  cuspidal catalogue puma-560 --with-limits > p.json   # with its source's joint limits: classify / oracle
                                                       # --chain p.json answer within them"""


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("catalogue", help=HELP, description=HELP, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("name", nargs="?", metavar="NAME",
                   help="an entry: print its chain document (JSON, the input of --chain FILE)")
    p.add_argument("--convention", metavar="FORM",
                   help="with NAME: which of the entry's forms (default its first; `cuspidal catalogue` lists them)")
    p.add_argument("--with-limits", action="store_true",
                   help="with NAME: add the arm's joint limits (its source's, in that form's joint values) as the "
                        "document's \"limits\"")
    p.add_argument("--json", action="store_true",
                   help="without NAME: the list as JSON Lines (name, source, statement, cuspidal, conventions)")
    p.set_defaults(run=run)


def entry_record(name: str) -> dict:
    """What the list says of one entry: name, source, statement, the claim as a bool (or null), conventions, the
    joint limits per convention (null where the entry has none) and their source (or why there is none)."""
    e = CATALOGUE[name]
    limits = {label: e.limits_in(label) for label in e.conventions()} if e.limits else None
    return {"name": e.name, "source": e.source, "statement": e.statement, "cuspidal": e.cuspidal,
            "conventions": list(e.conventions()), "limits": limits, "limits_source": e.limits_source}


def entry_document(name: str, convention: str | None = None, with_limits: bool = False) -> dict:
    """The chain document of entry ``name`` in form ``convention`` (default the first), ``with_limits`` with the
    entry's ``"limits"`` in that form; InvalidInputError naming the entries or the forms for an unknown one, or
    why an entry has no limits."""
    if name not in CATALOGUE:
        raise InvalidInputError(f"no catalogue entry {json.dumps(name[:60])}; the entries are: " + ", ".join(CATALOGUE))
    forms = CATALOGUE[name].conventions()
    if convention is None:
        convention = next(iter(forms))
    if convention not in forms:
        raise InvalidInputError(f"the entry {name} has no form {json.dumps(convention[:60])}; its forms are: "
                                + ", ".join(forms))
    if not with_limits:
        return chain_document(forms[convention])
    limits = CATALOGUE[name].limits_in(convention)
    if limits is None:
        raise InvalidInputError(f"the entry {name} has no joint limits: "
                                + (CATALOGUE[name].limits_source or "it is not an industrial arm"))
    return chain_document(forms[convention], limits=limits)


def run(args: argparse.Namespace) -> int:
    if args.name is None:
        if args.convention is not None or args.with_limits:
            raise InvalidInputError(("--convention" if args.convention is not None else "--with-limits")
                                    + " goes with NAME (an entry of the catalogue)")
        for name in CATALOGUE:
            record = entry_record(name)
            if args.json:
                write_json(record)
            else:
                claim = {True: "stated cuspidal", False: "stated noncuspidal", None: "no statement"}[record["cuspidal"]]
                print(f"{name}  [{', '.join(record['conventions'])}]  {claim}\n  source: {record['source']}"
                      + (f"\n  statement: {record['statement']}" if record["statement"] else "")
                      + (f"\n  limits: {record['limits_source']}" if record["limits_source"] else ""))
        return 0
    if args.json:
        raise InvalidInputError("--json lists the catalogue; with NAME the output is already a JSON chain document")
    print(json.dumps(entry_document(args.name, args.convention, args.with_limits)))
    return 0
