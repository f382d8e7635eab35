"""Reading a scenario recording back (rerun's own reader, :class:`rerun.chunk.RrdReader`).

Used by the tests, and handy to inspect a recording without a viewer::

    from scenarios.readback import read_recording, scalar_series
    rec = read_recording("recordings/domain2_posture_change.rrd")
    rec.views          # [('3D', '/world', '3-D: ...'), ('2D', '/section', ...), ...]
    steps, det = scalar_series("recordings/domain2_posture_change.rrd", "/series/det")

Every function refuses a recording that is not whole (:class:`IncompleteRecordingError`):
a file without rerun's footer (cut short) or without the completeness marker
``/complete`` that the recorder writes last, or missing an entity the marker lists.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rerun.chunk import RrdReader
from rerun.error_utils import RerunWarning

from .recording import COMPLETE

__all__ = ["IncompleteRecordingError", "RecordingContents", "open_whole", "read_recording", "scalar_series",
           "static_component"]


class IncompleteRecordingError(RuntimeError):
    """The file is an RRD but not a whole scenario recording (cut short, or its writer was stopped)."""


def open_whole(path: str | Path) -> RrdReader:
    """A reader of ``path`` once it is known to be whole (module docstring).

    ValueError if the file is missing, RuntimeError if it is not an RRD, IncompleteRecordingError
    if it is not whole.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RerunWarning)  # "no footer": refused just below
        reader = RrdReader(str(path))
    try:
        reader.store()
    except RuntimeError:
        raise IncompleteRecordingError(f"{path}: the recording has no footer (it was cut short)") from None
    present, listed = set(), None
    for chunk in reader.stream():
        present.add(chunk.entity_path)
        if chunk.entity_path == COMPLETE and chunk.is_static:
            listed = chunk.to_record_batch().column("entities").to_pylist()[-1]
    if listed is None:
        raise IncompleteRecordingError(f"{path}: no completeness marker {COMPLETE} (the writer did not finish)")
    missing = sorted(set(listed) - present)
    if missing:
        raise IncompleteRecordingError(f"{path}: {len(missing)} entities listed by {COMPLETE} are missing, "
                                       f"e.g. {missing[0]}")
    return reader


@dataclass(frozen=True)
class RecordingContents:
    """What a .rrd file holds.

    application_id, recording_id : of its (single) recording store
    recordings : number of recording stores; blueprints : number of blueprint stores
    entities : entity paths of the recording ('/world/robot/links', ...)
    views : (class identifier, space origin, display name) of every view of the blueprint
    """

    application_id: str
    recording_id: str
    recordings: int
    blueprints: int
    entities: frozenset[str]
    views: tuple[tuple[str, str, str], ...]


def _first(batch, column: str):
    values = batch.column(column).to_pylist()
    v = values[0]
    return v[0] if isinstance(v, list) and v else v


def read_recording(path: str | Path) -> RecordingContents:
    """Stores, entities and blueprint views of ``path`` (errors of :func:`open_whole`)."""
    reader = open_whole(path)
    recs = reader.recordings()
    bps = reader.blueprints()
    entities = frozenset(chunk.entity_path for chunk in reader.stream())
    views = []
    for bp in bps:
        for chunk in reader.stream(store=bp):
            batch = chunk.to_record_batch()
            if "ViewBlueprint:class_identifier" in batch.schema.names:
                views.append((str(_first(batch, "ViewBlueprint:class_identifier")),
                              str(_first(batch, "ViewBlueprint:space_origin")),
                              str(_first(batch, "ViewBlueprint:display_name"))))
    first = recs[0] if recs else None
    return RecordingContents(
        application_id=first.application_id if first else "",
        recording_id=first.recording_id if first else "",
        recordings=len(recs), blueprints=len(bps), entities=entities, views=tuple(sorted(views)))


def scalar_series(path: str | Path, entity: str, timeline: str = "step") -> tuple[np.ndarray, np.ndarray]:
    """(time values (k,), scalars (k, m)) of a Scalars entity, sorted by time."""
    times, values = [], []
    for chunk in open_whole(path).stream():
        if chunk.entity_path != entity or chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        if "Scalars:scalars" not in batch.schema.names:
            continue
        times.extend(batch.column(timeline).to_pylist())
        values.extend(batch.column("Scalars:scalars").to_pylist())
    if not times:
        raise KeyError(f"no scalar series at {entity!r} in {path}")
    order = np.argsort(times, kind="stable")
    return np.asarray(times)[order], np.asarray(values, dtype=float)[order]


def static_component(path: str | Path, entity: str, column: str) -> list:
    """Rows of one component column of a static entity, each a list of instances
    (e.g. ``static_component(path, "/info", "TextDocument:text")[0][0]`` is the markdown)."""
    for chunk in open_whole(path).stream():
        if chunk.entity_path == entity and chunk.is_static:
            batch = chunk.to_record_batch()
            if column in batch.schema.names:
                return batch.column(column).to_pylist()
    raise KeyError(f"no static {column!r} at {entity!r} in {path}")
