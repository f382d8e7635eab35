"""Cusp points of ``classify --chain`` / ``--chains-csv`` are in the document's base frame (``"frame": "base"``).

rho is the distance of the cusp point from joint axis 1, z its coordinate along axis 1 from the foot of the
base origin on it (kinematics.chains.base_cross_section). Checked against independent truth:

* the seed's Fig. 2a design (d2 = 1, d3 = 2, d4 = 1.5, r2 = 1) has the cusps the README publishes;
* moving the whole chain by a rigid motion (R, b) of its base (a DH d1 or base, an MDH r1, a POE chain with
  axis 1 not along z) keeps rho and shifts z by exactly b . (R e_z);
* the 3-D cusp point from the document's own forward kinematics, written out here (IK-Geo's POE formula,
  the DH product), is the canonical MDH form's point at the same joint angles, and det(J) vanishes there.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from tests.cli._in_process import run_cli
from kinematics.chains.documents import parse_chain_document
from kinematics.chains.records import chain_record
from kinematics.chains import base_cross_section
from kinematics import Design
from kinematics.chains import DHChain, POEChain, analyse_chain, chain_from_design, chain_jacobian, to_dh, to_mdh, to_poe
from kinematics.chains.forward import chain_forward
from kinematics.transforms import axis_rotation, dh_transform

#: The README's cusps of the Fig. 2a design (classify --d3 2 --d4 1.5 --r2 1), (rho, z) by increasing z.
PUBLISHED = [(2.46555, -1.99872), (1.35549, -0.50467), (1.35549, 0.50467), (2.46555, 1.99872)]
#: The published values are rounded to 5 decimals: half a unit of the last one, plus the cusps' refinement.
TOL_PUBLISHED = 6e-6
#: Cusp points of one chain in two placements (converted and refined separately) agree to this (units of d2 = 1).
TOL_SHIFT = 1e-9
#: Two forward kinematics of one chain at one q agree to this (units of d2 = 1).
TOL_FK = 1e-12
#: |det J| at a refined cusp below this (units of d2^3).
TOL_DET = 1e-9
FIG2A = Design(d2=1.0, d3=2.0, d4=1.5, r2=1.0)
HALF_PI = math.pi / 2


def _run(argv: list[str]) -> tuple[int, str]:
    status, out, _ = run_cli(argv)
    return status, out


def _record(tmp_path, doc: dict) -> dict:
    path = tmp_path / "chain.json"
    path.write_text(json.dumps(doc))
    status, out = _run(["classify", "--chain", str(path), "--json"])
    assert status == 0
    return json.loads(out)


def _mdh_doc(alpha1=0.0, d1=0.0, r1=0.0, theta1=0.0) -> dict:
    m = chain_from_design(FIG2A)
    joints = [{"alpha": float(m.alpha[j]), "d": float(m.d[j]), "r": float(m.r[j]), "theta_offset": 0.0}
              for j in range(3)]
    joints[0] = {"alpha": alpha1, "d": d1, "r": r1, "theta_offset": theta1}
    return {"convention": "mdh", "joints": joints, "point": m.point.tolist()}


def _dh_doc(d1=0.0, theta1=0.0) -> dict:
    dh = to_dh(chain_from_design(FIG2A))
    assert np.array_equal(dh.base, np.eye(4))
    joints = [{"a": float(dh.a[j]), "alpha": float(dh.alpha[j]), "d": float(dh.d[j]),
               "theta_offset": float(dh.theta_offset[j])} for j in range(3)]
    joints[0]["d"] += d1
    joints[0]["theta_offset"] += theta1
    return {"convention": "dh", "joints": joints, "point": dh.point.tolist()}


def _rotation(axis, angle) -> np.ndarray:
    h = np.asarray(axis, dtype=float)
    return axis_rotation(h / np.linalg.norm(h), angle)


def _moved_poe(R: np.ndarray, b: np.ndarray) -> dict:
    """The Fig. 2a chain moved by x -> R x + b, as a POE document (IK-Geo: axes and offsets in the base frame)."""
    poe = to_poe(chain_from_design(FIG2A))
    P = poe.P @ R.T
    P[0] += b
    return {"convention": "poe", "H": (poe.H @ R.T).tolist(), "P": P.tolist()}


def _shifted(points, dz: float) -> np.ndarray:
    return np.array(points, dtype=float).reshape(-1, 2) + [0.0, dz]


def test_the_fig2a_design_has_the_published_cusps_on_both_paths(tmp_path):
    single = _record(tmp_path, _mdh_doc())["numeric"]
    assert single["frame"] == "base" and single["non_generic"] == [] and single["generic"]
    np.testing.assert_allclose(single["cusp_points"], PUBLISHED, rtol=0, atol=TOL_PUBLISHED)
    csv = tmp_path / "rows.csv"
    csv.write_text("alpha2,d2,r2,alpha3,d3,r3,d4,r4\n" + ",".join(repr(v) for v in (
        -HALF_PI, FIG2A.d2, FIG2A.r2, HALF_PI, FIG2A.d3, 0.0, FIG2A.d4, 0.0)) + "\n")
    status, out = _run(["classify", "--chains-csv", str(csv), "--json"])
    batch = json.loads(out)["numeric"]
    assert status == 0 and batch["frame"] == "base" and batch["non_generic"] == []
    np.testing.assert_allclose(batch["cusp_points"], PUBLISHED, rtol=0, atol=TOL_PUBLISHED)


@pytest.mark.parametrize("doc, dz", [
    (_dh_doc(d1=0.75, theta1=0.4), 0.75),  # DH d1: everything after joint 1 raised along axis 1
    (_dh_doc(d1=-2.5), -2.5),
    (_mdh_doc(r1=0.6, theta1=-1.0), 0.6),  # MDH r1: frame 1 raised along axis 1
    (_mdh_doc(d1=3.0, r1=-0.2), -0.2),  # MDH d1 moves axis 1 off the origin, normal to it: z unchanged
    (_mdh_doc(alpha1=0.7, d1=1.5, r1=0.3), 0.3),  # axis 1 tilted about the base x axis, through (d1, 0, 0)
], ids=["dh-d1", "dh-d1-negative", "mdh-r1", "mdh-d1", "mdh-tilted"])
def test_a_document_offset_along_axis_1_shifts_the_cusps_by_it(tmp_path, doc, dz):
    got = _record(tmp_path, doc)["numeric"]
    assert got["frame"] == "base" and got["cusps"] == len(PUBLISHED)
    ref = _record(tmp_path, _mdh_doc())["numeric"]["cusp_points"]
    np.testing.assert_allclose(got["cusp_points"], _shifted(ref, dz), rtol=0, atol=TOL_SHIFT)
    np.testing.assert_allclose(got["cusp_points"], _shifted(PUBLISHED, dz), rtol=0, atol=TOL_PUBLISHED)


@pytest.mark.parametrize("axis, angle, b", [
    ([1.0, 0.0, 0.0], HALF_PI, [0.0, 0.0, 0.0]),  # axis 1 along -y: z is the coordinate along -y
    ([1.0, 2.0, -0.5], 1.1, [0.3, -1.2, 2.0]),
    ([0.0, 0.0, 1.0], 0.8, [4.0, -3.0, 1.25]),  # rotation about z and a translation: z shifts by b_z only
], ids=["axis-1-along-y", "general", "about-z"])
def test_a_poe_chain_moved_rigidly_keeps_rho_and_shifts_z_by_the_base_offset_along_axis_1(tmp_path, axis, angle, b):
    R, b = _rotation(axis, angle), np.array(b)
    got = _record(tmp_path, _moved_poe(R, b))["numeric"]
    assert got["frame"] == "base" and got["cusps"] == len(PUBLISHED)
    dz = float(b @ R[:, 2])  # b . h1, h1 = R e_z
    np.testing.assert_allclose(sorted(got["cusp_points"], key=lambda p: p[1]), _shifted(PUBLISHED, dz), rtol=0,
                               atol=TOL_PUBLISHED)


def test_a_dh_base_moves_the_cusps_as_the_base_moves_axis_1():
    """DHChain with a ``base``: a rotation about z and a translation (lift 1.7 along z), then a general one."""
    dh = to_dh(chain_from_design(FIG2A))
    ref = np.array(chain_record({}, dh)["numeric"]["cusp_points"])
    for R, b in ((_rotation([0, 0, 1], -2.0), np.array([0.5, 0.25, 1.7])),
                 (_rotation([0.3, -1.0, 0.4], 2.2), np.array([-1.0, 0.6, 0.9]))):
        base = np.eye(4)
        base[:3, :3], base[:3, 3] = R, b
        moved = DHChain(a=dh.a, alpha=dh.alpha, d=dh.d, theta_offset=dh.theta_offset, point=dh.point, base=base)
        got = chain_record({}, moved)["numeric"]["cusp_points"]
        np.testing.assert_allclose(sorted(got, key=lambda p: p[1]), _shifted(ref, float(b @ R[:, 2])), rtol=0,
                                   atol=TOL_SHIFT)


def _poe_forward(poe: POEChain, q: np.ndarray) -> np.ndarray:
    """IK-Geo's fwdkin: p = p01 + R1 (p12 + R2 (p23 + R3 p3T)), written out (not kinematics.chains.forward)."""
    H, P = poe.H, poe.P
    R1, R2, R3 = (axis_rotation(H[j], q[j]) for j in range(3))
    return P[0] + R1 @ (P[1] + R2 @ (P[2] + R3 @ P[3]))


def _dh_forward(dh: DHChain, q: np.ndarray) -> np.ndarray:
    T = dh.base.copy()
    for j in range(3):
        T = T @ dh_transform(dh.a[j], dh.alpha[j], dh.d[j], q[j] + dh.theta_offset[j])
    return (T @ np.append(dh.point, 1.0))[:3]


def test_the_cusp_configuration_is_one_point_in_the_document_and_in_the_canonical_form(tmp_path):
    """The canonical MDH form (with theta offsets) and the document share the joint angles: the cusp's 3-D point
    by the document's own FK is the canonical form's, det(J) of the document vanishes there, and its (rho, z) from
    the document's axis 1 (H[0] through P[0]) is base_cross_section's."""
    R, b = _rotation([1.0, 2.0, -0.5], 1.1), np.array([0.3, -1.2, 2.0])
    _, poe, _ = parse_chain_document(_moved_poe(R, b))
    d = to_dh(poe)
    dh = DHChain(a=d.a, alpha=d.alpha, d=d.d + [0.4, 0.0, 0.0], theta_offset=d.theta_offset + [0.9, 0.0, 0.0],
                 point=d.point, base=d.base)  # a DH chain with a base, a d1 and a theta offset
    for chain, forward in ((poe, _poe_forward), (dh, _dh_forward)):
        canonical = to_mdh(chain)
        assert np.any(canonical.theta_offset != 0)
        cusps = analyse_chain(chain).cusps
        assert len(cusps) == len(PUBLISHED)
        h1, o1 = to_poe(chain).H[0], to_poe(chain).P[0]
        for c in cusps:
            p = forward(chain, c.q)
            np.testing.assert_allclose(p, chain_forward(canonical, c.q), rtol=0, atol=TOL_FK)
            assert abs(np.linalg.det(chain_jacobian(chain, c.q))) <= TOL_DET
            v = p - o1
            rho_z = [np.linalg.norm(v - (v @ h1) * h1), p @ h1]
            np.testing.assert_allclose(base_cross_section(chain, c.q)[0], rho_z, rtol=0, atol=TOL_FK)


def test_the_text_output_prints_the_base_cross_section(tmp_path):
    path = tmp_path / "dh.json"
    path.write_text(json.dumps(_dh_doc(d1=0.75)))
    status, out = _run(["classify", "--chain", str(path)])
    assert status == 0
    found = [(float(r), float(z)) for r, z in re.findall(r"rho=(\S+) z=(\S+)", out)]
    np.testing.assert_allclose(sorted(found, key=lambda p: p[1]), _shifted(PUBLISHED, 0.75), rtol=0,
                               atol=TOL_PUBLISHED)


def test_the_text_output_gives_the_reasons_of_a_non_generic_chain(tmp_path):
    """Axes 2 and 3 parallel (MDH alpha3 = 0): the record's reasons, each on the text output too."""
    doc = {"convention": "mdh", "point": [0.6, 0.0, -0.3],
           "joints": [{"alpha": 0.0, "d": 0.0, "r": 0.0, "theta_offset": 0.0},
                      {"alpha": -1.1, "d": 0.5, "r": 0.4, "theta_offset": 0.0},
                      {"alpha": 0.0, "d": 0.8, "r": 0.0, "theta_offset": 0.0}]}
    n = _record(tmp_path, doc)["numeric"]
    assert not n["generic"] and n["non_generic"] and n["cusps"] == 0
    status, out = _run(["classify", "--chain", str(tmp_path / "chain.json")])
    assert status == 0 and all(reason in out for reason in n["non_generic"])
    generic = _record(tmp_path, _mdh_doc())["numeric"]
    _, text = _run(["classify", "--chain", str(tmp_path / "chain.json")])
    assert generic["non_generic"] == [] and not any(reason in text for reason in n["non_generic"])


def test_the_oracle_reports_the_cusps_in_the_base_frame_as_classify_does(tmp_path):
    doc = _dh_doc(d1=0.75, theta1=0.4)
    path = tmp_path / "offset.json"
    path.write_text(json.dumps(doc))
    status, out = _run(["oracle", "--chain", str(path), "--json", "--seed", "0"])
    assert status == 0
    points = sorted(json.loads(out)["evidence"]["cusp_points"], key=lambda rz: rz[1])
    np.testing.assert_allclose(points, _shifted(PUBLISHED, 0.75), rtol=0, atol=TOL_PUBLISHED)
