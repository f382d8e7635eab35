"""Any 3R chain on ``cuspidal classify``: ``--chain FILE`` (a JSON document) and ``--chains-csv FILE``.

The formats and records live in the library: chain documents (read, checked, written) in
:mod:`kinematics.chains.documents`, the seed-family test in :mod:`kinematics.chains.family`, the length unit in
:mod:`kinematics.chains.units`, the records in :mod:`kinematics.chains.records`. Here: the CSV rows of
``--chains-csv`` (:mod:`cuspidal.cli.csv_rows`) into blocks of records, :data:`CHUNK` rows at a time. The library
names the commands use are importable from here as well.
"""

from __future__ import annotations

from collections.abc import Iterator

from kinematics.chains.documents import CHAIN_COLUMNS, column_chain, parse_chain_document, read_chain_document
from kinematics.chains.family import TOL_FAMILY, family_lengths
from kinematics.chains.records import chain_record
from kinematics.chains.units import unit_scale

from .batch import Block
from .classify import classify_chunk
from .csv_rows import Row, chunked
from .subject import CHAIN_ROWS

__all__ = ["CHAIN_COLUMNS", "TOL_FAMILY", "read_chain_document", "parse_chain_document", "chain_record",
           "classified_chains", "column_chain", "family_lengths", "unit_scale"]

#: Rows counted together by the vectorised path (streams in constant memory).
CHUNK = 4096


def classified_chains(rows: Iterator[Row], topology: bool = False) -> Iterator[Block]:
    """Blocks of chain records, in input order, one chunk of :data:`CHUNK` rows at a time (the rows of
    ``classify --chains-csv``: :func:`cuspidal.cli.classify.classify_chunk` of :data:`~cuspidal.cli.subject.CHAIN_ROWS`)."""
    for chunk in chunked(rows, CHUNK):
        yield classify_chunk(chunk, topology, CHAIN_ROWS)
