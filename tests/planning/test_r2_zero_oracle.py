"""Orthogonal designs with r2 = 0 (non-generic: S1 and S2 meet) are noncuspidal; the oracle says so.

The truth, established here independently of the oracle (kinematics.chains.structure states it: orthogonal_r2_zero):
with A = d3 + d4 cos q3, det(J) = d4 sin q3 A (d2 + d3 cos q2), and the IK of a point (R = |p|^2, z) is the
quadratic Q(w) = X^2 + z^2 - A^2 in w = cos q3, X = (R - d2^2 - d3^2 - d4^2 - 2 d3 d4 w) / (2 d2) = cos q2 A,
with dQ/dw = -(2 d4 / d2)(d2 + d3 cos q2) A. Two IK solutions of one point therefore differ in the sign of
sin q3, or of A, or of d2 + d3 cos q2: the aspects (the sign boxes of the three factors, each one connected
rectangle of the torus) hold at most one IK solution of any point, so no nonsingular posture change exists.
The tests check each step numerically (FK and det(J) of kinematics, the closed-form IK written here), then
the oracle's verdict on designs across d3 < d2, d3 > d2, d3 = d2, d3 = d4 and small and large d4, the same
for the design and its chain, through the CLI single and batch, and the tolerance of the theorem at both sides.
"""

import json

import numpy as np
import pytest

from cuspidal.cli import main
from kinematics import Design, det_jacobian, forward_kinematics
from kinematics.chains import MDHChain, chain_from_design, to_dh, to_poe
from planning import cuspidality_oracle, posture_change
from kinematics.chains import chain_structure
from kinematics.chains.structure import TOL_STRUCTURE

#: (d2, d3, d4): d3 < d2, d3 > d2, d3 = d2, d3 = d4, small and large d4, other units.
DESIGNS = [(1.0, 0.5, 0.3), (1.0, 0.5, 2.0), (1.0, 0.5, 0.5), (1.0, 2.0, 1.0), (1.0, 2.0, 3.0), (1.0, 3.0, 3.0),
           (1.0, 1.0, 2.0), (1.0, 1.5, 0.05), (1.0, 1.5, 20.0), (1.0, 0.2, 8.0), (2.5, 7.0, 7.0), (1.0, 1.2, 0.1)]
#: FK residual accepted for an IK solution of the closed form below (relative to the reach).
TOL_FK = 1e-9
#: Smallest |factor of det(J)| (relative to d2 + d3 + d4) of a sampled configuration: its aspect is read from the
#: signs, and the closed-form IK (ill-conditioned next to the singular lines) finds it back to 1e-6 rad.
MARGIN = 1e-3


def _factors(d2, d3, d4, q):
    return np.sin(q[..., 2]), d3 + d4 * np.cos(q[..., 2]), d2 + d3 * np.cos(q[..., 1])


def _ik(d2, d3, d4, p):
    """Every IK solution of p by the quadratic in w = cos q3 (module docstring); (n, 3) rad."""
    R, z, rho = float(p @ p), float(p[2]), float(np.hypot(p[0], p[1]))
    a, b = (R - d2**2 - d3**2 - d4**2) / (2 * d2), -d3 * d4 / d2  # X = a + b w
    coeffs = [b * b - d4 * d4, 2 * a * b - 2 * d3 * d4, a * a + z * z - d3 * d3]
    ws = np.roots(coeffs) if abs(coeffs[0]) > 1e-12 else np.array([-coeffs[2] / coeffs[1]])
    out = []
    for w in ws:
        if abs(w.imag) > 1e-9 or abs(w.real) > 1.0:
            continue
        w = float(w.real)
        A, X = d3 + d4 * w, a + b * w
        q2 = np.arctan2(-z / A, X / A)
        for s in (1.0, -1.0):
            q3 = s * np.arccos(w)
            u, v = d2 + np.cos(q2) * A, np.sin(q3) * d4
            q1 = np.arctan2(p[1], p[0]) - np.arctan2(v, u) if rho > 0 else 0.0
            out.append((q1, q2, q3))
    return np.array(out).reshape(-1, 3)


@pytest.mark.parametrize("lengths", DESIGNS[:6])
def test_det_j_factors_into_three_line_factors(lengths):
    d2, d3, d4 = lengths
    q = np.random.default_rng(15).uniform(-np.pi, np.pi, (500, 3))
    s, A, L = _factors(d2, d3, d4, q)
    det = det_jacobian(Design(d2=d2, d3=d3, d4=d4, r2=0.0), q)
    assert np.allclose(det, d4 * s * A * L, atol=1e-12 * (d2 + d3 + d4) ** 3)


@pytest.mark.parametrize("lengths", DESIGNS)
def test_no_two_ik_solutions_of_a_point_share_an_aspect(lengths):
    """Points of random configurations: the closed-form IK finds the configuration back, and its solutions
    have pairwise different sign triples of the det(J) factors (so lie in different aspects)."""
    d2, d3, d4 = lengths
    design = Design(d2=d2, d3=d3, d4=d4, r2=0.0)
    rng = np.random.default_rng(2026)
    checked = 0
    for q in rng.uniform(-np.pi, np.pi, (400, 3)):
        if min(abs(f) for f in _factors(d2, d3, d4, q)) <= MARGIN * (d2 + d3 + d4):
            continue
        p = forward_kinematics(design, q)
        sols = _ik(d2, d3, d4, p)
        sols = sols[np.linalg.norm(forward_kinematics(design, sols) - p, axis=1) <= TOL_FK * design.reach]
        assert np.any(np.linalg.norm(np.angle(np.exp(1j * (sols - q))), axis=1) <= 1e-6)  # q is found back
        signs = {tuple(np.sign(f)) for f in zip(*_factors(d2, d3, d4, sols))}
        assert len(signs) == len(sols)  # one solution per aspect
        checked += 1
    assert checked >= 300


@pytest.mark.parametrize("lengths", DESIGNS)
def test_the_ik_quadratic_has_the_det_factor_as_derivative(lengths):
    """dQ/dw = -(2 d4 / d2)(d2 + d3 cos q2) A at every solution: distinct roots of Q have opposite signs."""
    d2, d3, d4 = lengths
    q = np.random.default_rng(7).uniform(-np.pi, np.pi, (200, 3))
    p = forward_kinematics(Design(d2=d2, d3=d3, d4=d4, r2=0.0), q)
    R, z, w = np.sum(p * p, axis=1), p[:, 2], np.cos(q[:, 2])
    a, b = (R - d2**2 - d3**2 - d4**2) / (2 * d2), -d3 * d4 / d2
    X, A = a + b * w, d3 + d4 * w
    assert np.allclose(X, np.cos(q[:, 1]) * A, atol=1e-12 * (d2 + d3 + d4))  # X = cos q2 A on the solution
    assert np.allclose(X**2 + z**2 - A**2, 0.0, atol=1e-11 * (d2 + d3 + d4) ** 2)  # Q(w) = 0
    dQ = 2 * X * b - 2 * A * d4
    _, _, L = _factors(d2, d3, d4, q)
    assert np.allclose(dQ, -(2 * d4 / d2) * L * A, atol=1e-11 * (d2 + d3 + d4) ** 2)


@pytest.mark.parametrize("lengths", DESIGNS)
def test_oracle_says_noncuspidal_for_the_design_and_its_chain(lengths):
    d2, d3, d4 = lengths
    design = Design(d2=d2, d3=d3, d4=d4, r2=0.0)
    r = cuspidality_oracle(design, seed=0)
    assert r.verdict == "noncuspidal" and r.witness is None, r.evidence
    assert r.evidence["sample"]["points_with_two_solutions_in_one_aspect"] == 0
    assert r.evidence["sample"]["planner_successes"] == 0
    assert r.evidence["cusps"] == 0 and r.evidence["cusp_points"] == []
    d = r.as_dict()
    assert d["design"] == design.as_dict() and "chain" not in d
    c = cuspidality_oracle(chain_from_design(design), seed=0)
    assert (c.verdict, c.evidence) == (r.verdict, r.evidence)


def test_every_convention_of_the_chain_gives_the_same_verdict():
    chain = chain_from_design(Design(d2=1.0, d3=3.0, d4=3.0, r2=0.0))
    for form in (chain, to_dh(chain), to_poe(chain)):
        assert chain_structure(form).orthogonal_r2_zero
        assert cuspidality_oracle(form, seed=1).verdict == "noncuspidal"


@pytest.mark.parametrize("field, inside", [("r2", True), ("r2", False), ("alpha3", True), ("alpha3", False),
                                           ("pz", True), ("pz", False)])
def test_theorem_tolerance_is_decided_from_the_parameters_at_both_sides(field, inside):
    """Within TOL_STRUCTURE (relative to the length scale, or of cos alpha) the theorem applies; at 1000 times
    it, it does not (the chain is then an ordinary chain: r2 != 0 can be cuspidal)."""
    base = dict(alpha=[0.0, -np.pi / 2, np.pi / 2], d=[0.0, 1.0, 2.0], r=[0.0, 0.0, 0.0], point=[3.0, 0.0, 0.0])
    scale = 6.0  # length_scale of the base chain
    eps = (0.5 if inside else 1000.0) * TOL_STRUCTURE
    if field == "r2":
        base["r"] = [0.0, eps * scale, 0.0]
    elif field == "alpha3":
        base["alpha"] = [0.0, -np.pi / 2, np.pi / 2 - eps]
    else:
        base["point"] = [3.0, 0.0, eps * scale]
    assert chain_structure(MDHChain(**base)).orthogonal_r2_zero is inside


def test_a_cuspidal_design_near_r2_zero_is_not_taken_by_the_theorem():
    """Fig. 2a with r2 = 1 is cuspidal; its chain is far from r2 = 0 and gets no theorem."""
    chain = chain_from_design(Design(d2=1.0, d3=2.0, d4=1.5, r2=1.0))
    assert not chain_structure(chain).orthogonal_r2_zero


def test_cli_oracle_on_r2_zero_is_a_verdict_with_exit_0(capsys):
    code = main(["oracle", "--d3", "2", "--d4", "1", "--r2", "0", "--json"])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    obj = json.loads(out)
    assert obj["design"] == {"d2": 1.0, "d3": 2.0, "d4": 1.0, "r2": 0.0}
    assert obj["verdict"] == "noncuspidal" and obj["witness"] is None


def test_cli_csv_rows_with_r2_zero_equal_the_single_answer(capsys, tmp_path):
    rows = [(1.0, 2.0, 3.0), (1.0, 3.0, 3.0), (1.0, 0.5, 0.3)]
    f = tmp_path / "r2zero.csv"
    f.write_text("d2,d3,d4,r2\n" + "".join(f"{a},{b},{c},0\n" for a, b, c in rows) + "1,2,1.5,1\n")
    code = main(["oracle", "--csv", str(f), "--json"])
    out, _ = capsys.readouterr()
    assert code == 0
    batch = [json.loads(line) for line in out.splitlines()]
    for (d2, d3, d4), got in zip(rows, batch):
        single = {**cuspidality_oracle(Design(d2=d2, d3=d3, d4=d4, r2=0.0), seed=0).as_dict(), "limits": None}
        assert json.loads(json.dumps(single)) == got
    assert batch[3]["verdict"] == "cuspidal"


def test_posture_change_on_r2_zero_finds_none_and_keeps_the_design():
    design = Design(d2=1.0, d3=2.0, d4=3.0, r2=0.0)
    p = forward_kinematics(design, np.array([0.3, 0.7, 1.1]))
    r = posture_change(design, p, seed=0)
    assert not r.success and r.path is None
    assert r.as_dict()["design"] == design.as_dict()
    assert not posture_change(design, seed=0).success


@pytest.mark.parametrize("lengths", DESIGNS)
def test_the_oracles_aspects_are_the_sign_boxes_of_the_det_factors(lengths):
    """sin q3 and A = d3 + d4 cos q3 change sign at 2 + 2 [d4 > d3] values of q3 (A's zero is double, at pi,
    for d4 = d3), d2 + d3 cos q2 at 2 [d3 > d2] values of q2 (a double zero for d3 = d2): the aspects are the
    (2 + 2 [d4 > d3]) * max(1, 2 [d3 > d2]) boxes."""
    d2, d3, d4 = lengths
    expected = (2 + 2 * (d4 > d3)) * (2 if d3 > d2 else 1)
    assert cuspidality_oracle(Design(d2=d2, d3=d3, d4=d4, r2=0.0), seed=0).evidence["aspects"]["count"] == expected


@pytest.mark.parametrize("alpha", [[0.0, np.pi / 2, -np.pi / 2], [0.0, np.pi / 2, np.pi / 2], [0.3, -np.pi / 2, -np.pi / 2]])
def test_mirrored_and_offset_forms_are_noncuspidal_with_the_sample_agreeing(alpha):
    """The theorem's scope (signs of alpha2, alpha3, offsets of q2 and q3, a point off the x axis of frame 3,
    a base offset): the sample finds no aspect with two IK solutions, and the aspects are the 4 * 2 sign boxes
    (d4 = |point| = 2.5 > d3 = 2 > d2 = 1)."""
    from planning.budget import OracleBudget

    chain = MDHChain(alpha=alpha, d=[0.4, 1.0, 2.0], r=[0.3, 0.0, 0.0], theta_offset=[0.2, 0.4, 0.7],
                     point=[2.0, 1.5, 0.0])
    r = cuspidality_oracle(chain, seed=4, budget=OracleBudget(sample_points=200))
    assert chain_structure(chain).orthogonal_r2_zero and r.verdict == "noncuspidal"
    assert r.evidence["sample"]["solutions_examined"] >= 400
    assert r.evidence["sample"]["points_with_two_solutions_in_one_aspect"] == 0
    assert r.evidence["aspects"]["count"] == 8
