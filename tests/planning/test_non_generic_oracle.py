"""The oracle answers every chain that classify accepts: parallel axes 2 and 3, an IK polynomial of degree 1.

Independent truths used here (not the oracle's code):

* axes 2 and 3 parallel (decided by :func:`kinematics.chains.structure.chain_structure`, checked here from the
  MDH alpha3): det(J) = e(q) s(q) with the elbow factor ``e = z2 . ((o3 - o2) x (P - o3))`` (the planar 2R arm
  normal to axis 2 is straight), so every aspect lies in one class of (sign e, sign det / e); the IK solutions
  of a point lying in pairwise different classes, no two share an aspect;
* the FK map T^3 -> R^3 has degree 0 (a point beyond the reach has no preimage), so the signs of det(J) over
  the IK solutions of a regular point sum to 0: with at most two solutions (degree-1 IK polynomial) they are
  of opposite signs.
"""

from __future__ import annotations

import numpy as np
import pytest

from kinematics.chains import CATALOGUE, DHChain, MDHChain, POEChain, analyse_chain, chain_forward, chain_frames, chain_inverse, \
    chain_jacobian, to_dh, to_mdh, to_poe
from kinematics.chains.structure import TOL_STRUCTURE, chain_structure
from kinematics.errors import DegenerateDesignError
from planning import OracleBudget, cuspidality_oracle, posture_change

EX, EY, EZ = np.eye(3)
#: |e| and |det / e| above this times the length scale^k at a solution: its class is decided with margin.
TOL_CLASS = 1e-6
#: |FK(q) - p| of an IK solution, relative to the length scale.
TOL_FK = 1e-9


def irb140() -> DHChain:
    """ABB IRB 140 positioning chain (standard DH a = 0.07, 0.36, 0 m, alpha = -90, 0, -90 deg, d1 = 0.352 m,
    theta2 offset -90 deg), the wrist centre d4 = 0.38 m along axis 4 (a test fixture, not the catalogue's)."""
    return DHChain(a=[0.07, 0.36, 0.0], alpha=[-np.pi / 2, 0.0, -np.pi / 2], d=[0.352, 0.0, 0.0],
                   theta_offset=[0.0, -np.pi / 2, 0.0], point=[0.0, 0.0, 0.38])


def kr6_r700() -> POEChain:
    """KUKA KR6 R700 positioning chain from its OPW parameters a1 = 0.025, a2 = -0.035, b = 0, c1 = 0.4,
    c2 = 0.315, c3 = 0.365 m (c4 = 0.08 is beyond the wrist centre): axis 1 = z through 0, axes 2 and 3 along y
    through (a1, b, c1) and (a1, b, c1 + c2), the wrist centre at (a1 + a2, b, c1 + c2 + c3)."""
    a1, a2, b, c1, c2, c3 = 0.025, -0.035, 0.0, 0.4, 0.315, 0.365
    return POEChain(H=[EZ, EY, EY], P=[np.zeros(3), [a1, b, c1], [0.0, 0.0, c2], [a2, 0.0, c3]])


def random_parallel(seed: int) -> MDHChain:
    """A seeded chain with alpha3 in {0, pi, -pi} (axes 2 and 3 parallel), axes 1 and 2 neither parallel nor
    meeting, the point off axis 3."""
    rng = np.random.default_rng(seed)
    alpha2 = rng.choice([-1.0, 1.0]) * rng.uniform(0.2, np.pi - 0.2)
    return MDHChain(alpha=[0.0, alpha2, float(rng.choice([0.0, np.pi, -np.pi]))],
                    d=[0.0, *rng.uniform(0.2, 2.0, 2)], r=[0.0, *rng.uniform(-1.0, 1.0, 2)],
                    point=[rng.uniform(0.2, 2.0), rng.uniform(-0.5, 0.5), rng.uniform(-1.0, 1.0)])


PARALLEL = {"puma-like-offset": CATALOGUE["puma-like-offset"].chain, "irb140": irb140(), "kr6-r700": kr6_r700(),
            **{f"random-{s}": random_parallel(s) for s in range(6)}}
FORMS = {"given": lambda c: c, "mdh": to_mdh, "dh": to_dh, "poe": to_poe}


def test_the_fixtures_have_parallel_axes_2_and_3_in_every_form():
    for chain in PARALLEL.values():
        m = to_mdh(chain)
        assert abs(np.sin(m.alpha[2])) <= 1e-15 and abs(np.sin(m.alpha[1])) > 0.1 and abs(m.d[1]) > 0.01
        for form in FORMS.values():
            s = chain_structure(form(chain))
            assert s.axes_23_parallel and not s.degenerate and s.shoulder_reason is None


def _classes(chain, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(sign e, sign det / e) of configurations q (n, 3), and whether both are decided (module docstring)."""
    frames, p = chain_frames(chain, q)
    z2, o2, o3 = frames[:, 1, :3, 2], frames[:, 1, :3, 3], frames[:, 2, :3, 3]
    e = np.einsum("ij,ij->i", z2, np.cross(o3 - o2, p - o3))
    det = np.linalg.det(chain_jacobian(chain, q))
    L = to_mdh(chain).length_scale
    decided = (np.abs(e) > TOL_CLASS * L**2) & (np.abs(det) > TOL_CLASS * L**3)
    return np.stack([np.sign(e), np.sign(det) * np.sign(e)], axis=-1), decided


@pytest.mark.parametrize("name", sorted(PARALLEL))
def test_parallel_axes_ik_solutions_lie_in_different_aspect_classes(name):
    chain = PARALLEL[name]
    L = to_mdh(chain).length_scale
    q = np.random.default_rng(7).uniform(-np.pi, np.pi, (150, 3))
    p = chain_forward(chain, q)
    ik = chain_inverse(chain, p)
    checked = 0
    for i in range(len(p)):
        n = int(ik.count[i])
        sols = ik.q[i, :n]
        assert n in (2, 4) and not ik.continuum[i]
        assert np.linalg.norm(chain_forward(chain, sols) - p[i], axis=-1).max() <= TOL_FK * L
        cls, decided = _classes(chain, sols)
        if decided.all():
            assert len({tuple(c) for c in cls}) == n  # no two solutions can share an aspect
            checked += 1
    assert checked >= 100


@pytest.mark.parametrize("name", sorted(PARALLEL))
def test_parallel_axes_chains_are_noncuspidal_in_every_form_and_seed(name):
    for form in FORMS.values():
        for seed in (0, 5):
            r = cuspidality_oracle(form(PARALLEL[name]), seed=seed)
            ev = r.evidence
            assert r.verdict == "noncuspidal" and r.witness is None
            assert ev["cusps"] == 0 and ev["cusp_points"] == [] and ev["generic"] is False
            assert ev["structure"] == list(chain_structure(PARALLEL[name]).reasons) != []
            assert ev["search"]["points_tried"] == 0  # no witness is searched near a cusp (there is none)
            s = ev["sample"]
            assert s["points_examined"] == OracleBudget().sample_points
            assert s["points_with_two_solutions_in_one_aspect"] == 0 and s["planner_successes"] == 0
            assert s["planner_attempts"] >= 1 or s["same_sign_pairs"] == 0


def _puma(alpha3: float) -> MDHChain:
    base = CATALOGUE["puma-like-offset"].chain
    return MDHChain(alpha=[0.0, base.alpha[1], alpha3], d=base.d, r=base.r, point=base.point)


def test_both_sides_of_the_parallel_tolerance():
    inside = cuspidality_oracle(_puma(0.5 * TOL_STRUCTURE))
    assert chain_structure(_puma(0.5 * TOL_STRUCTURE)).axes_23_parallel
    assert inside.verdict == "noncuspidal" and inside.evidence["structure"] != []
    # well outside the tolerance the twisted Puma is cuspidal: a certified witness (the theorem does not apply)
    outside = cuspidality_oracle(_puma(1e-3))
    assert not chain_structure(_puma(1e-3)).axes_23_parallel and outside.evidence["structure"] == []
    assert outside.verdict == "cuspidal" and outside.witness is not None and outside.witness.certified


DEGREE_1 = CATALOGUE["accuracy-maker-noncuspidal-3r"].chain


def test_degree_1_sample_points_have_two_solutions_of_opposite_signs():
    L = DEGREE_1.length_scale
    q = np.random.default_rng(11).uniform(-np.pi, np.pi, (300, 3))
    p = chain_forward(DEGREE_1, q)
    ik = chain_inverse(DEGREE_1, p)
    assert np.all(ik.count == 2) and not np.any(ik.continuum)
    det = np.linalg.det(chain_jacobian(DEGREE_1, ik.q[:, :2]))
    regular = np.min(np.abs(det), axis=-1) > TOL_CLASS * L**3
    assert np.count_nonzero(regular) >= 280
    assert np.all(np.sign(det[regular, 0]) == -np.sign(det[regular, 1]))


@pytest.mark.parametrize("form", sorted(FORMS))
def test_the_degree_1_chain_is_noncuspidal_in_every_form_and_seed(form):
    chain = FORMS[form](DEGREE_1)
    for seed in (0, 1, 2):
        r = cuspidality_oracle(chain, seed=seed)
        ev = r.evidence
        assert r.verdict == "noncuspidal" and r.witness is None
        assert ev["ik_degree"] == 1 and ev["cusps"] == 0 and ev["search"]["points_tried"] == 0
        s = ev["sample"]
        assert s["points_examined"] == OracleBudget().sample_points and s["solutions_examined"] >= 2
        assert s["same_sign_pairs"] == 0 and s["points_with_two_solutions_in_one_aspect"] == 0


def _degenerate() -> dict[str, MDHChain]:
    return {
        "axes 2 and 3 coincide": MDHChain(alpha=[0.0, -np.pi / 2, 0.0], d=[0.0, 1.0, 0.0], r=[0.0, 0.5, 0.3],
                                          point=[1.0, 0.0, 0.2]),
        "point on axis 3": MDHChain(alpha=[0.0, -np.pi / 2, np.pi / 2], d=[0.0, 1.0, 1.0], r=[0.0, 0.5, 0.3],
                                    point=[0.0, 0.0, 0.7]),
        "point within the tolerance of axis 3": MDHChain(alpha=[0.0, -np.pi / 2, np.pi / 2], d=[0.0, 1.0, 1.0],
                                                         r=[0.0, 0.5, 0.3], point=[1e-10, 0.0, 0.7]),
    }


@pytest.mark.parametrize("name", sorted(_degenerate()))
def test_degenerate_chains_are_refused_in_every_form(name):
    chain = _degenerate()[name]
    for form in FORMS.values():
        assert chain_structure(form(chain)).degenerate
        with pytest.raises(DegenerateDesignError) as exc:
            cuspidality_oracle(form(chain))
        assert "\n" not in str(exc.value)
        with pytest.raises(DegenerateDesignError):
            posture_change(form(chain), [1.0, 0.5, 0.2])


def test_just_outside_the_degenerate_tolerance_the_chain_is_answered():
    chain = MDHChain(alpha=[0.0, -np.pi / 2, np.pi / 2], d=[0.0, 1.0, 1.0], r=[0.0, 0.5, 0.3],
                     point=[1e-2, 0.0, 0.7])
    assert not chain_structure(chain).degenerate
    r = cuspidality_oracle(chain)
    assert r.verdict == ("cuspidal" if analyse_chain(chain).cuspidal else "noncuspidal")


@pytest.mark.parametrize("name", sorted(n for n, e in CATALOGUE.items() if e.cuspidal is not None))
def test_every_catalogue_chain_gets_its_source_statement_in_every_form(name):
    entry = CATALOGUE[name]
    for form in ("mdh", "dh", "poe"):
        r = cuspidality_oracle(FORMS[form](entry.chain), seed=0)
        assert r.verdict == ("cuspidal" if entry.cuspidal else "noncuspidal"), (form, r.evidence.get("reason"))
        assert (r.witness is not None) == entry.cuspidal


def test_a_sample_contradicting_the_theorem_is_inconclusive_not_noncuspidal():
    """A chain within TOL_STRUCTURE of parallel axes but not on them could show two solutions in one aspect; the
    verdict is then 'inconclusive' (never a 'noncuspidal' against the evidence, never a 'cuspidal' by tolerance)."""
    from planning.evidence import SampleSummary
    from planning.verdict import by_theorem
    from planning.witness import SearchStats

    sample = SampleSummary(points_examined=8, solutions_examined=16, unresolved_solutions=0,
                           points_with_two_solutions_in_one_aspect=0, same_sign_pairs=0)
    assert by_theorem("theorem", None, sample, SearchStats(), OracleBudget())[0] == "noncuspidal"
    sample.points_with_two_solutions_in_one_aspect = 1
    assert by_theorem("theorem", None, sample, SearchStats(), OracleBudget())[0] == "inconclusive"
