"""The atlas as a rerun recording (``.rrd`` with its blueprint), for rerun-sdk 0.41.

Section (d3, d4) at each r2 of the grid: the numeric domains as a
``SegmentationImage`` (class ids 0..5 named and coloured by an
``AnnotationContext``), the curves C1..C4, the disagreements and the oracle
verdicts, all in data coordinates (d3, d4) under ``section/plane``, so hovering
reads real lengths. A 2-D view draws y downwards: ``section/plane`` carries the
transform ``scale = (1, -1, 1)`` so that d4 grows upwards as in the paper, and
the raster (image row j is d4 = d4[j], column i is d3 = d3[i]) is placed by
its own transform (translation to the corner cell's edge, scale = the grid
steps), so each pixel covers its design's cell. A volume (several
r2) also gets point clouds at (d3, d4, r2): ``volume/interfaces/domain_k``
(the designs of domain k with a grid neighbour in another domain: they trace
the separating surfaces; shown) and ``volume/domains/domain_k`` (all of them;
hidden by the blueprint, tick them in the viewer), and the sections on the
timeline ``r2_index``.

A sweep with topology adds, in the same data coordinates, the layer
``section/plane/topology`` (the numeric topologies WT1..WT9 as a
``SegmentationImage`` with its own ``AnnotationContext``, drawn over the
domains), the node transition curves under ``section/plane/topology_curves``
(named WT2-WT3, WT3-WT4, WT5-WT6, WT8-WT9), the designs where the numeric and
analytic topologies disagree (``section/plane/topology_disagreements``) and, for
a volume, those designs at (d3, d4, r2) in ``volume/topology_disagreements``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from kinematics.surfaces import surfaces
from kinematics.topology import TOPOLOGY_NAMES, topology_surfaces

from .figures import DOMAIN_COLORS, DOMAIN_NAMES, SURFACE_STYLES
from .outputs import atomic_output
from .result import AtlasResult
from .topology_figures import NODE_SURFACE_STYLES, TOPOLOGY_COLORS
from .verdicts import CUSPIDAL, INCONCLUSIVE, NONCUSPIDAL, contradicts

__all__ = ["write_recording", "APP_ID"]

APP_ID = "cuspidal_atlas"

_SURFACE_RGB = {k: tuple(int(c[i:i + 2], 16) for i in (1, 3, 5)) for k, (c, _) in SURFACE_STYLES.items()}
_NODE_SURFACE_RGB = {k: tuple(int(c[i:i + 2], 16) for i in (1, 3, 5)) for k, (c, _) in NODE_SURFACE_STYLES.items()}
_VERDICT_RGB = {CUSPIDAL: (255, 255, 255), NONCUSPIDAL: (20, 20, 20), INCONCLUSIVE: (241, 196, 15)}
#: The 2-D view's y axis points down; this parent transform makes d4 point up.
Y_UP = rr.Transform3D(scale=[1.0, -1.0, 1.0])


def _xy(d3, d4) -> np.ndarray:
    """Points (k, 2) of the section plane in data coordinates (d3, d4)."""
    return np.stack([np.asarray(d3, dtype=float), np.asarray(d4, dtype=float)], axis=-1).reshape(-1, 2)


def raster_transform(result: AtlasResult) -> rr.Transform3D:
    """Places image pixel (column i, row j) on the cell of design (d3[i], d4[j]) in the section plane."""
    s = result.spec
    return rr.Transform3D(translation=[s.d3.lo - s.d3.step / 2, s.d4.lo - s.d4.step / 2, 0.0],
                          scale=[s.d3.step, s.d4.step, 1.0])


def _strips(result: AtlasResult, r2: float, node_surfaces: bool = False) -> dict[str, list[np.ndarray]]:
    """Each curve C1..C4 (or, with ``node_surfaces``, each node transition surface) as polylines in
    (d3, d4), cut where it leaves the grid or does not exist."""
    s = result.spec
    d3 = np.linspace(s.d3.lo, s.d3.hi, 1200)
    d3 = np.union1d(d3, s.d2 + np.array([-1, 1])[:, None] * np.geomspace(1e-4, 0.05, 40)[None, :]).ravel()
    d3 = d3[(d3 >= s.d3.lo) & (d3 <= s.d3.hi)]
    lo, hi = s.d4.lo - s.d4.step / 2, s.d4.hi + s.d4.step / 2
    out = {}
    curves = (topology_surfaces(np.full(d3.shape, s.d2), d3, np.full(d3.shape, r2)) if node_surfaces
              else surfaces(s.d2, d3, r2))
    for k, C in curves.items():
        ok = np.isfinite(C) & (C >= lo) & (C <= hi)
        pieces = []
        idx = np.flatnonzero(ok)
        if idx.size:
            for run in np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1):
                if run.size >= 2:
                    pieces.append(_xy(d3[run], C[run]).astype(np.float32))
        out[k] = pieces
    return out


def _interface(dom: np.ndarray) -> np.ndarray:
    """Voxels with a face neighbour of another numeric domain (they trace the separating surfaces)."""
    edge = np.zeros(dom.shape, dtype=bool)
    for axis in range(dom.ndim):
        if dom.shape[axis] < 2:
            continue
        diff = np.diff(dom, axis=axis) != 0
        lo = [slice(None)] * dom.ndim
        hi = [slice(None)] * dom.ndim
        lo[axis], hi[axis] = slice(0, -1), slice(1, None)
        edge[tuple(lo)] |= diff
        edge[tuple(hi)] |= diff
    return edge


def _blueprint(volume: bool) -> rrb.Blueprint:
    section = rrb.Spatial2DView(origin="/section", name="section (d3 right, d4 up)")  # hover: d3, d4
    notes = rrb.TextDocumentView(origin="/notes", name="summary")
    if volume:
        body = rrb.Horizontal(
            rrb.Spatial3DView(origin="/volume", name="volume (d3, d4, r2 up)",
                              overrides={"volume/domains": rrb.EntityBehavior(visible=False)}),
            rrb.Vertical(section, notes, row_shares=[3, 1]),
            column_shares=[3, 2],
        )
    else:
        body = rrb.Horizontal(section, notes, column_shares=[3, 1])
    return rrb.Blueprint(body, collapse_panels=True)


def _log_section(rec: rr.RecordingStream, result: AtlasResult, ir: int) -> None:
    f = result.fields
    spec = result.spec
    r2 = float(spec.r2.values[ir])
    dom = f["numeric_domain"][:, :, ir]
    rec.log("section/plane/domains", rr.SegmentationImage(np.ascontiguousarray(dom.T).astype(np.uint8),
                                                          draw_order=-10.0))
    width = max(spec.d3.hi - spec.d3.lo, spec.d4.hi - spec.d4.lo) / 650.0  # line width in data units
    for k, pieces in _strips(result, r2).items():
        rec.log(f"section/plane/curves/{k}", rr.LineStrips2D(pieces, colors=_SURFACE_RGB[k], radii=width,
                                                                labels=k if pieces else None))
    D3, D4 = np.meshgrid(spec.d3.values, spec.d4.values, indexing="ij")
    ana = f["analytic_domain"][:, :, ir]
    dis = dom != ana
    labels = [f"d3 = {a:.4g}, d4 = {b:.4g}: numeric {n} / analytic {m}"
              for a, b, n, m in zip(D3[dis].tolist(), D4[dis].tolist(), dom[dis].tolist(), ana[dis].tolist())]
    rec.log("section/plane/disagreements", rr.Points2D(_xy(D3[dis], D4[dis]), radii=2.5 * width,
                                                       colors=(227, 26, 28), labels=labels or None))
    if "numeric_topology" in f:
        _log_topology_section(rec, result, ir, width)
    o = result.oracle
    if o is not None:
        here = np.isclose(o["r2"], r2)
        verdict = o["verdict"][here].astype(str)
        cond = o["condition7"][here].astype(bool)
        bad = contradicts(verdict, cond)
        colors = np.array([(227, 26, 28) if b else _VERDICT_RGB[v] for v, b in zip(verdict, bad)], dtype=np.uint8)
        rec.log("section/plane/oracle", rr.Points2D(_xy(o["d3"][here], o["d4"][here]), radii=5 * width,
                                                    colors=colors.reshape(-1, 3),
                                                    labels=[f"{v}; condition (7): {CUSPIDAL if c else NONCUSPIDAL}"
                                                            for v, c in zip(verdict, cond)] or None))


def _log_topology_section(rec: rr.RecordingStream, result: AtlasResult, ir: int, width: float) -> None:
    f = result.fields
    spec = result.spec
    num = f["numeric_topology"][:, :, ir].astype(int)
    ana = f["analytic_topology"][:, :, ir].astype(int)
    rec.log("section/plane/topology", rr.SegmentationImage(np.ascontiguousarray(num.T).astype(np.uint8),
                                                           draw_order=-9.0))
    for k, pieces in _strips(result, float(spec.r2.values[ir]), node_surfaces=True).items():
        rec.log(f"section/plane/topology_curves/{k.replace('|', '-')}",
                rr.LineStrips2D(pieces, colors=_NODE_SURFACE_RGB[k], radii=width, labels=k if pieces else None))
    D3, D4 = np.meshgrid(spec.d3.values, spec.d4.values, indexing="ij")
    dis = (ana > 0) & (num != ana)
    labels = [f"d3 = {a:.6g}, d4 = {b:.6g}: numeric {TOPOLOGY_NAMES.get(n, 'unknown')} / analytic {TOPOLOGY_NAMES[m]}"
              for a, b, n, m in zip(D3[dis].tolist(), D4[dis].tolist(), num[dis].tolist(), ana[dis].tolist())]
    rec.log("section/plane/topology_disagreements", rr.Points2D(_xy(D3[dis], D4[dis]), radii=2.5 * width,
                                                                colors=(0, 0, 0), labels=labels or None))


def write_recording(result: AtlasResult, path: str | os.PathLike, summary: dict,
                    recording_id: str | None = None) -> Path:
    """Write the atlas to ``path`` (.rrd) with a default blueprint stored in the file, atomically."""
    path = Path(path)
    with atomic_output(path) as tmp:
        _record(result, tmp, summary, recording_id)
    return path


def _record(result: AtlasResult, path: Path, summary: dict, recording_id: str | None) -> None:
    spec = result.spec
    volume = spec.is_volume
    rec = rr.RecordingStream(APP_ID, recording_id=recording_id or f"atlas-{spec.key()}")
    rec.save(str(path), default_blueprint=_blueprint(volume))
    rec.set_log_time_enabled(False)
    rec.log("section/plane", Y_UP, static=True)
    rec.log("section/plane/domains", raster_transform(result), static=True)
    classes = [rr.AnnotationInfo(id=k, label=DOMAIN_NAMES[k], color=tuple(int(c) for c in DOMAIN_COLORS[k]))
               for k in range(6)]
    rec.log("/", rr.AnnotationContext(classes), static=True)
    if spec.topology:
        rec.log("section/plane/topology", raster_transform(result), static=True)
        rec.log("section/plane/topology", rr.AnnotationContext(
            [rr.AnnotationInfo(id=k, label=TOPOLOGY_NAMES.get(k, "unknown / on a surface"),
                               color=tuple(int(c) for c in TOPOLOGY_COLORS[k])) for k in range(10)]), static=True)
    a = summary["agreement"]
    text = (f"# Atlas\n\n`{spec.describe()}`\n\n"
            f"* numeric domains: {summary['numeric_domains']}\n"
            f"* agree: {a['agree']} / {summary['designs']}; disagree: {a['disagree']}\n"
            f"* farther than {a['far_threshold']:.0%} from every surface: {a['far_agree']} / "
            f"{a['far_from_surfaces']} agree\n"
            + (f"* topology (numeric vs analytic, designs on a surface left out): {summary['topology']['agree']} / "
               f"{summary['topology']['compared']} agree; disagree: {summary['topology']['disagree']}\n"
               if "topology" in summary else "")
            + f"\nThe section view is in data coordinates: hover reads (d3, d4).\n\n```json\n{json.dumps(summary, indent=1)}\n```\n")
    rec.log("notes", rr.TextDocument(text, media_type="text/markdown"), static=True)
    if not volume:
        _log_section(rec, result, 0)
    else:
        f = result.fields
        D3, D4, R2 = spec.grid()
        dom = f["numeric_domain"]
        radius = 0.35 * min(spec.d3.step, spec.d4.step, spec.r2.step)
        rec.log("volume", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        edge = _interface(dom)
        for k in range(6):
            m = dom == k
            if not np.any(m):
                continue
            for sub, mask in (("domains", m), ("interfaces", m & edge)):
                pts = np.stack([D3[mask], D4[mask], R2[mask]], axis=1).astype(np.float32)
                rec.log(f"volume/{sub}/domain_{k}",
                        rr.Points3D(pts, radii=radius, class_ids=np.full(len(pts), k, dtype=np.uint16)), static=True)
        dis = dom != f["analytic_domain"]
        rec.log("volume/disagreements", rr.Points3D(np.stack([D3[dis], D4[dis], R2[dis]], axis=1).astype(np.float32),
                                                    radii=2 * radius, colors=(227, 26, 28)), static=True)
        if spec.topology:
            tn, ta = f["numeric_topology"].astype(int), f["analytic_topology"].astype(int)
            tdis = (ta > 0) & (tn != ta)
            rec.log("volume/topology_disagreements",
                    rr.Points3D(np.stack([D3[tdis], D4[tdis], R2[tdis]], axis=1).astype(np.float32), radii=2 * radius,
                                colors=(0, 0, 0)), static=True)
        if result.oracle is not None:
            o = result.oracle
            rec.log("volume/oracle", rr.Points3D(np.stack([o["d3"], o["d4"], o["r2"]], axis=1).astype(np.float32),
                                                 radii=3 * radius,
                                                 colors=[_VERDICT_RGB[str(v)] for v in o["verdict"]] or None,
                                                 labels=[str(v) for v in o["verdict"]] or None), static=True)
        x0, x1, y0, y1 = spec.d3.lo, spec.d3.hi, spec.d4.lo, spec.d4.hi
        for ir, r2 in enumerate(spec.r2.values):
            rec.set_time("r2_index", sequence=ir)
            rec.log("volume/slice", rr.LineStrips3D([[(x0, y0, r2), (x1, y0, r2), (x1, y1, r2), (x0, y1, r2),
                                                      (x0, y0, r2)]], colors=(40, 40, 40), radii=radius,
                                                    labels=f"r2 = {r2:.4g}"))
            _log_section(rec, result, ir)
    rec.flush()
    rec.disconnect()
