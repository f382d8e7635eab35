"""OPW and Craig chain documents (kinematics.chains.documents): read, checked, written, and the same answer as the
robot's MDH, DH and POE documents.

* an OPW document's chain at the controller's joint values qs is opw_kinematics' forward (written out from
  opw_kinematics_impl.h) at q = qs * sign_correction - offset;
* a Craig table (Craig's modified DH, robotics-toolbox-matlab's ``'modified'`` links) is the MDH chain: its FK is
  the product Rot(x, alpha_{i-1}) Trans(x, a_{i-1}) Rot(z, theta_i) Trans(z, d_i), written out here;
* every catalogue arm with an OPW form, written as OPW / Craig / MDH / DH / POE documents, gets one classify
  answer (the CLI's ``classify --chain --json``).
"""

import contextlib
import io
import json

import numpy as np
import pytest

from cuspidal.cli import main
from kinematics.chains import CATALOGUE, chain_document, chain_forward, to_dh, to_poe
from kinematics.chains.documents import craig_chain, opw_document, parse_chain_document
from kinematics.errors import InvalidInputError

#: FK of two writings of one chain agree to this, relative to its length scale.
TOL_FK = 1e-12
#: opw_kinematics' parameter sets of the catalogue's arms (opw_parameters_examples.h), with their joint maps.
OPW = {"abb-irb2400": ((0.100, -0.135, 0.000, 0.615, 0.705, 0.755, 0.085), [0, 0, -np.pi / 2, 0, 0, 0],
                       [1] * 6),
       "kuka-kr6-r700-sixx": ((0.025, -0.035, 0.000, 0.400, 0.315, 0.365, 0.080), [0, -np.pi / 2, 0, 0, 0, 0],
                              [-1, 1, 1, -1, 1, -1]),
       "staubli-tx40": ((0.000, 0.000, 0.035, 0.320, 0.225, 0.225, 0.065), [0, 0, -np.pi / 2, 0, 0, 0], [1] * 6),
       "puma-560": ((0.0, -0.0203, 0.15005, 0.672, 0.4318, 0.4318, 0.0), [0.3, -0.7, 1.1, 0, 0, 0],
                    [1, -1, -1, 1, 1, 1])}


def _opw_forward(a1, a2, b, c1, c2, c3, q):
    """The wrist centre of opw_kinematics' forward() (opw_kinematics_impl.h) at geometric angles q (n, 3)."""
    psi3, k = np.arctan2(a2, c3), np.hypot(a2, c3)
    cx1 = c2 * np.sin(q[:, 1]) + k * np.sin(q[:, 1] + q[:, 2] + psi3) + a1
    cz1 = c2 * np.cos(q[:, 1]) + k * np.cos(q[:, 1] + q[:, 2] + psi3)
    return np.stack([cx1 * np.cos(q[:, 0]) - b * np.sin(q[:, 0]), cx1 * np.sin(q[:, 0]) + b * np.cos(q[:, 0]),
                     cz1 + c1], -1)


@pytest.mark.parametrize("name", sorted(OPW))
def test_opw_document_joint_values_are_the_controllers(name):
    p, offsets, signs = OPW[name]
    given, chain, unit = parse_chain_document(opw_document(*p, offsets=offsets, sign_corrections=signs))
    assert given["offsets"] == [float(v) for v in offsets] and given["sign_corrections"] == signs
    qs = np.random.default_rng(5).uniform(-np.pi, np.pi, (40, 3))
    q = qs * np.array(signs[:3], dtype=float) - np.array(offsets[:3])
    assert np.abs(chain_forward(chain, qs) * unit - _opw_forward(*p[:6], q)).max() <= TOL_FK * sum(map(abs, p))


def test_craig_table_is_the_modified_dh_product():
    # the Puma 560 of Armstrong, Khatib, Burdick (robotics-toolbox-matlab models/mdl_puma560akb.m, commit
    # 45e5a0b4544bf24b818ddc63aebb221a91dcb13a): 'modified' links (theta, d, a, alpha) are Craig's rows
    rows = [(0.0, 0.0, 0.0), (0.2435, 0.0, -np.pi / 2), (-0.0934, 0.4318, 0.0)]  # (d_i, a_{i-1}, alpha_{i-1})
    doc = {"convention": "craig", "point": [-0.0203, -0.4331, 0.0],
           "joints": [{"a": a, "alpha": al, "d": d, "theta_offset": 0.0} for d, a, al in rows]}
    given, chain, unit = parse_chain_document(doc)
    q = np.random.default_rng(6).uniform(-np.pi, np.pi, (30, 3))
    T = np.broadcast_to(np.eye(4), (len(q), 4, 4))
    for j, (d, a, al) in enumerate(rows):
        ct, st, ca, sa = np.cos(q[:, j]), np.sin(q[:, j]), np.cos(al), np.sin(al)
        A = np.zeros((len(q), 4, 4))
        A[:, 0] = np.stack([ct, -st, np.zeros_like(ct), np.full_like(ct, a)], -1)
        A[:, 1] = np.stack([st * ca, ct * ca, np.full_like(ct, -sa), np.full_like(ct, -sa * d)], -1)
        A[:, 2] = np.stack([st * sa, ct * sa, np.full_like(ct, ca), np.full_like(ct, ca * d)], -1)
        A[:, 3, 3] = 1.0
        T = T @ A
    p = T[:, :3, :3] @ np.array(doc["point"]) + T[:, :3, 3]
    assert np.abs(chain_forward(chain, q) * unit - p).max() <= TOL_FK
    assert parse_chain_document(chain_document(chain, "craig"))[1] == chain


def test_bad_opw_and_craig_documents_are_one_line():
    good = opw_document(0.1, -0.1, 0.0, 0.5, 0.6, 0.7, 0.1)
    for bad in ({**good, "sign_corrections": [1, 0, 1, 1, 1, 1]}, {**good, "offsets": [0.0] * 5},
                {k: v for k, v in good.items() if k != "c4"}, {**good, "b": "x"}, {**good, "extra": 1},
                {**good, "offsets": [90.0, 0, 0, 0, 0, 0]}):
        with pytest.raises(InvalidInputError) as exc:
            parse_chain_document(bad)
        assert "\n" not in str(exc.value)
    with pytest.raises(InvalidInputError):
        chain_document(to_poe(CATALOGUE["puma-560"].chain), "craig")


def _classify(doc: dict, tmp_path) -> dict:
    path = tmp_path / "chain.json"
    path.write_text(json.dumps(doc))
    out = io.TextIOWrapper(io.BytesIO(), encoding="utf-8")
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        assert main(["classify", "--chain", str(path), "--json"]) == 0
    out.flush()
    return json.loads(out.buffer.getvalue().decode())


@pytest.mark.parametrize("name", sorted(OPW))
def test_one_robot_in_every_document_gets_one_classify_answer(name, tmp_path):
    p, offsets, signs = OPW[name]
    mdh = CATALOGUE[name].conventions()["mdh-opw"]
    docs = {"opw": opw_document(*p, offsets=offsets, sign_corrections=signs),
            "craig": chain_document(mdh, "craig"), "mdh": chain_document(mdh), "dh": chain_document(to_dh(mdh)),
            "poe": chain_document(to_poe(mdh))}
    answers = {}
    for label, doc in docs.items():
        n = _classify(doc, tmp_path)["numeric"]
        answers[label] = (n["cuspidal"], n["cusps"], n["max_iks"], n["aspects"], n["nodes"], n["non_generic"])
    assert len(set(map(str, answers.values()))) == 1, answers
    assert answers["opw"][0] is False
