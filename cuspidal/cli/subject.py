"""The one "read the manipulator" step of every command: the options that name a manipulator, read once.

A command calls :func:`add_manipulator_arguments` on its parser and :func:`read_manipulator` on its arguments, and
gets either a :class:`Subject` (one manipulator) or a :class:`Batch` (a CSV of designs or chains). The inputs:

* a design of the seed's family: ``--d2 --d3 --d4 --r2`` (or ``--csv FILE``, a batch);
* any 3R chain: ``--chain FILE`` (a chain document, :mod:`kinematics.chains.documents`), ``--urdf FILE``
  (:mod:`cuspidal.cli.urdf`: the robot's POE chain document), or ``--chains-csv FILE`` (a batch);
* the joint limits: ``--limits`` or the chain document's ``"limits"`` (:mod:`cuspidal.cli.limits`), read here for
  every command that has ``--limits`` (a command without it leaves a document's limits in the document as given).

One manipulator at most: two inputs (or design flags with a chain or a CSV) are one line naming what does not go
together (InvalidDesignError, exit status 2). A :class:`Subject` holds the kinematics
:class:`~kinematics.manipulator.Manipulator` (with its limits; name and source of a URDF), the system the planning
layer takes (the Design, or the chain in the document's unit), and what a record echoes; a :class:`Batch` the
file and the :class:`RowKind` of its rows (their columns, the system of one row, what its record echoes, the
vectorised records of ``classify``).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from kinematics import Design
from kinematics.chains.documents import CHAIN_COLUMNS, column_chain, in_unit, read_chain_document
from kinematics.chains.records import column_records
from kinematics.classification import classify_records
from kinematics.errors import InvalidDesignError
from kinematics.manipulator import Manipulator, as_manipulator, limits_from_pairs

from .csv_rows import CSV_COLUMNS
from .designs import add_design_arguments, csv_source, design_from_args
from .limits import add_limits_argument, limits_from_args
from .urdf import add_urdf_arguments, urdf_document, urdf_fields, urdf_head, urdf_robot

__all__ = ["Subject", "Batch", "RowKind", "DESIGN_ROWS", "CHAIN_ROWS", "add_manipulator_arguments",
           "read_manipulator", "design_line"]

#: The inputs that name a chain (flag, argparse key), in the order a conflict is reported.
CHAIN_INPUTS = (("--chain", "chain"), ("--urdf", "urdf"), ("--chains-csv", "chains_csv"))
#: The design options and the design batch (argparse keys), which go with no chain input.
DESIGN_KEYS = ("d2", "d3", "d4", "r2", "csv")


@dataclass(frozen=True)
class Subject:
    """One manipulator of the command line.

    manipulator : the kinematics Manipulator (OrthogonalManipulator or ChainManipulator) with its JointLimits
    system : what planning takes (:func:`planning.model.as_model`): the Design, or the chain in the document's unit
    limits : the limits as the records write them, ``[[lo, hi] or None] x 3`` rad, or None
    echo : the fields a record adds to name the manipulator: ``{"design": ...}``, or ``{"chain": the document as
        given (without its limits), "urdf": ...}``
    lines : the text lines that name a chain (:attr:`source_lines`, then the chain's numbers); () for a design
    source_lines : the lines that say where the manipulator came from (the URDF's); () otherwise
    document, chain, unit : a chain's document as given (without its limits), its chain in the unit ``unit``
        (:func:`kinematics.chains.documents.parse_chain_document`); None, None, 1 for a design
    """

    manipulator: Manipulator
    system: object
    limits: list | None
    echo: dict
    lines: tuple[str, ...]
    source_lines: tuple[str, ...] = ()
    document: dict | None = None
    chain: object = None
    unit: float = 1.0

    @property
    def title(self) -> str:
        """The first line(s) of a text summary: the chain's :attr:`lines`, or the design's numbers."""
        return "\n".join(self.lines) if self.lines else design_line(self.system)


@dataclass(frozen=True)
class RowKind:
    """What a CSV batch's rows are: designs (``--csv``) or modified-DH chains (``--chains-csv``).

    flag, columns : the option and the numeric columns of a row (:func:`cuspidal.cli.csv_rows.read_rows`)
    system : the system (Design or MDHChain) of one row's values
    echo : the fields a row's record adds to name it (``{}`` for a design, whose record names it; a chain's
        columns as read)
    records : the ``classify`` records of many rows' values (n, len(columns)), vectorised, in order (with the
        topology fields when its second argument is true)
    """

    flag: str
    columns: tuple[str, ...]
    system: Callable[[tuple], object]
    echo: Callable[[tuple], dict]
    records: Callable[[np.ndarray, bool], list[dict]]


def _row_design(values: tuple) -> Design:
    return Design(**dict(zip(CSV_COLUMNS, values)))


def _no_echo(values: tuple) -> dict:
    return {}


def _chain_echo(values: tuple) -> dict:
    return {"chain": dict(zip(CHAIN_COLUMNS, values))}


def _design_records(values: np.ndarray, topology: bool = False) -> list[dict]:
    """classify's records of design rows (d2, d3, d4, r2), vectorised (kinematics.records.classify_records), with
    the topology fields (kinematics.topology.topology_records) where asked."""
    records = classify_records(*values.T) if len(values) else []
    if topology:
        from .topology_fields import with_topology  # scipy.sparse and the tree code: only for --topology

        records = with_topology(records, values)
    return records


def _chain_records(values: np.ndarray, topology: bool = False) -> list[dict]:
    """classify's records of chain rows (CHAIN_COLUMNS), vectorised (kinematics.chains.records.column_records),
    with the topology fields of each good row (kinematics.chains.topology) where asked."""
    records = column_records(values)
    if topology:
        from .topology_fields import chain_records  # the section sweep and the tree code: only for --topology

        records = chain_records(records)
    return records


#: The rows of ``--csv`` and of ``--chains-csv`` (module-level functions: a RowKind goes to worker processes).
DESIGN_ROWS = RowKind("--csv", CSV_COLUMNS, _row_design, _no_echo, _design_records)
CHAIN_ROWS = RowKind("--chains-csv", CHAIN_COLUMNS, column_chain, _chain_echo, _chain_records)


@dataclass(frozen=True)
class Batch:
    """A CSV batch: ``path`` ('-' for stdin), the :class:`RowKind` of its rows, the limits of every row."""

    path: str
    kind: RowKind
    limits: list | None


def add_manipulator_arguments(parser: argparse.ArgumentParser, *, batch: bool = True, limits: bool = True,
                              chain_help: str = "a chain as a JSON document (convention mdh, dh or poe)",
                              chains_csv_help: str = "") -> argparse._ArgumentGroup:
    """The design options (with ``--csv`` when ``batch``), ``--limits`` (when ``limits``), and the group "any 3R
    chain": ``--chain``, ``--chains-csv`` (when ``batch``), ``--urdf --joints --point-link``. Returns that group."""
    add_design_arguments(parser, csv_batch=batch)
    if limits:
        add_limits_argument(parser)
    g = parser.add_argument_group("any 3R chain (instead of a design)")
    g.add_argument("--chain", metavar="FILE", help=chain_help)
    if batch:
        g.add_argument("--chains-csv", metavar="FILE", help="batch: CSV with header " + ",".join(CHAIN_COLUMNS)
                       + " (modified DH, radians; '-' for stdin)" + chains_csv_help)
    add_urdf_arguments(g)
    return g


def _inputs(args: argparse.Namespace) -> list[str]:
    """The chain inputs given; InvalidDesignError where more than one input names the manipulator."""
    inputs = [flag for flag, key in CHAIN_INPUTS if getattr(args, key, None) is not None]
    if inputs:
        given = [f"--{k}" for k in DESIGN_KEYS if getattr(args, k, None) is not None] + inputs[1:]
        if given:
            raise InvalidDesignError(inputs[0] + " does not go with " + ", ".join(given))
    else:
        urdf_document(args)  # --joints / --point-link without --urdf: one line
    return inputs


def read_manipulator(args: argparse.Namespace) -> Subject | Batch:
    """The manipulator (or batch) the options name (module docstring); InvalidDesignError / InvalidInputError
    (one line) for conflicting or bad options, a bad document or file."""
    inputs = _inputs(args)
    with_limits = hasattr(args, "limits")  # the command reads joint limits (--limits)
    if inputs == ["--chains-csv"]:
        return Batch(args.chains_csv, CHAIN_ROWS, limits_from_args(args))
    if inputs:
        return _chain_subject(args, with_limits)
    path = csv_source(args)
    if path is not None:
        return Batch(path, DESIGN_ROWS, limits_from_args(args))
    design = design_from_args(args)
    limits = limits_from_args(args) if with_limits else None
    return Subject(_labelled(design, limits), design, limits, {"design": design.as_dict()}, ())


def _chain_subject(args: argparse.Namespace, with_limits: bool) -> Subject:
    """The Subject of ``--chain FILE`` or ``--urdf FILE``."""
    document, chain, unit = read_chain_document(args.chain) if args.chain is not None else urdf_document(args)
    limits = None
    if with_limits:
        limits = limits_from_args(args, document)
        document = {k: v for k, v in document.items() if k != "limits"}  # the chain as given; its limits apart
    system = in_unit(chain, unit)
    robot = urdf_robot(args)
    labels = {} if robot is None else {"name": robot.robot, "source": robot.source}
    source = () if robot is None else (urdf_head(args),)
    return Subject(_labelled(system, limits, **labels), system, limits, {"chain": document, **urdf_fields(args)},
                   source + (chain_line(document),), source, document, chain, unit)


def _labelled(system: object, limits: list | None, **labels: str) -> Manipulator:
    """The Manipulator of ``system`` with its limits (JointLimits) and labels (name, source)."""
    return replace(as_manipulator(system), limits=None if limits is None else limits_from_pairs(limits), **labels)


def design_line(d: Design) -> str:
    """The first line of a design's text summary (oracle, track): its numbers."""
    return f"design   d2={d.d2:g} d3={d.d3:g} d4={d.d4:g} r2={d.r2:g}"


def chain_line(document: dict) -> str:
    """The first line of a chain's text summary: its convention and numbers as given."""
    if document["convention"] == "poe":
        numbers = f"H={document['H']} P={document['P']}"
    elif "joints" in document:
        numbers = ("joints=[" + "; ".join(" ".join(f"{k}={v:g}" for k, v in j.items()) for j in document["joints"])
                   + f"] point={document['point']}")
    else:  # an OPW document: its parameters, as given
        numbers = " ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in document.items()
                           if k != "convention")
    return f"chain    {document['convention']} {numbers}"
