"""The atlas recording: the section in data coordinates (d3, d4), the raster placed by a transform."""

from __future__ import annotations

import numpy as np
import pytest
from rerun.chunk import RrdReader

from atlas.outputs import TEMPORARY_SUFFIX
from atlas.analysis import summarize
from atlas.backends import InProcessBackend
from atlas.recording import write_recording
from atlas.spec import orthogonal_grid, parse_axis
from atlas.sweep import run_sweep
from kinematics.surfaces import c2

from ._grids import small_spec

#: float32 storage of the recording's coordinates.
F32 = 1e-6


def _columns(path, entity):
    out = {}
    for c in RrdReader(str(path)).stream():
        if c.entity_path == entity:
            b = c.to_record_batch()
            for name in b.schema.names:
                out.setdefault(name, []).extend(b.column(name).to_pylist())
    return out


@pytest.fixture(scope="module")
def section_rrd(tmp_path_factory):
    spec = orthogonal_grid(d3=parse_axis("d3", "0.05:4:30"), d4=parse_axis("d4", "0.05:5:20"), r2=parse_axis("r2", "1"),
                     chunk=600)
    res = run_sweep(spec, None, InProcessBackend())
    res.fields["numeric_domain"][3, 4, 0] = 0  # one disagreement to show
    path = tmp_path_factory.mktemp("rec") / "a.rrd"
    write_recording(res, path, summarize(res))
    return res, path


def test_raster_transform_puts_each_pixel_on_its_design(section_rrd):
    res, path = section_rrd
    s = res.spec
    t = _columns(path, "/section/plane/domains")
    (sx, sy, _), = t["Transform3D:scale"][0]
    (tx, ty, _), = t["Transform3D:translation"][0]
    # pixel (column i, row j) centre (i + 1/2, j + 1/2) -> (d3[i], d4[j])
    i, j = 7, 13
    assert tx + (i + 0.5) * sx == pytest.approx(s.d3.values[i], abs=F32)
    assert ty + (j + 0.5) * sy == pytest.approx(s.d4.values[j], abs=F32)
    assert _columns(path, "/section/plane")["Transform3D:scale"][0] == [[1.0, -1.0, 1.0]]  # d4 up


def test_curves_and_points_are_in_data_coordinates(section_rrd):
    res, path = section_rrd
    strips = _columns(path, "/section/plane/curves/C2")["LineStrips2D:strips"][0]
    pts = np.array([p for strip in strips for p in strip], dtype=float)
    assert pts[:, 0].min() >= res.spec.d3.lo - F32 and pts[:, 0].max() <= res.spec.d3.hi + F32
    np.testing.assert_allclose(pts[:, 1], c2(1.0, pts[:, 0], 1.0), rtol=1e-5)
    dis = np.array(_columns(path, "/section/plane/disagreements")["Points2D:positions"][0])
    np.testing.assert_allclose(dis, [[res.spec.d3.values[3], res.spec.d4.values[4]]], rtol=1e-6)


def test_volume_recording_has_points_and_sections_over_r2(tmp_path):
    res = run_sweep(small_spec(), None, InProcessBackend())
    path = write_recording(res, tmp_path / "v.rrd", summarize(res))
    chunks = list(RrdReader(str(path)).stream())
    entities = {c.entity_path for c in chunks}
    assert {"/volume/domains/domain_2", "/volume/interfaces/domain_2", "/volume/slice",
            "/section/plane/domains"} <= entities
    assert any("r2_index" in c.timeline_names for c in chunks if c.entity_path == "/section/plane/domains")
    assert not list(tmp_path.glob(f"*{TEMPORARY_SUFFIX}"))
