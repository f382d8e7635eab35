"""The cuspidality oracle against the analytic classification (condition (7)), on all five domains."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import DegenerateDesignError, Design, InvalidInputError, det_jacobian, forward_kinematics
from kinematics.cusps import find_cusps
from kinematics.surfaces import analytic_domain, c2, c4, condition7
from kinematics.angles import wrap_angle
from planning.certify import certify_path
from planning.exact import snap
from planning.lens import lens_pair, lens_site
from planning.oracle import OracleBudget, cuspidality_oracle

from tests._designs import HARD, random_design
from tests.planning.test_exact import fk_dh


def _sample():
    rng = np.random.default_rng(2004)
    return HARD + [random_design(rng, dom) for dom in (1, 2, 3, 4, 5) for _ in range(16)]


SAMPLE = _sample()


def _check_witness(design, w):
    """Independent re-check of everything the JSON promises about a witness."""
    d = w.as_dict()
    assert set(d) == {"point", "start", "goal", "path", "det_sign", "min_abs_det", "certified"}
    path = np.array(d["path"])
    assert d["certified"] is True and d["det_sign"] in (1, -1)
    assert np.array_equal(path[0], d["start"])
    assert np.allclose(wrap_angle(path[-1] - np.array(d["goal"])), 0.0, atol=1e-12)
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).max() <= 0.1
    fk = forward_kinematics(design, np.array([d["start"], d["goal"]]))
    assert np.allclose(fk, d["point"], atol=1e-9 * design.reach)
    assert np.max(np.abs(wrap_angle(np.subtract(d["start"], d["goal"])))) > 1e-6
    cert = certify_path(design, path, sign=d["det_sign"], point=d["point"], max_step=0.1)
    assert cert.certified, cert.reason
    dets = det_jacobian(design, path)
    assert np.all(np.sign(dets) == d["det_sign"])
    assert d["min_abs_det"] == pytest.approx(np.abs(dets).min())


@pytest.mark.parametrize("design", SAMPLE, ids=lambda d: f"{d.d3:.4g}-{d.d4:.6g}-{d.r2:.4g}")
def test_oracle_agrees_with_condition_7(design):
    domain = int(analytic_domain(1.0, design.d3, design.d4, design.r2)[0][()])
    cuspidal = bool(condition7(1.0, design.d3, design.d4, design.r2))
    assert domain in (1, 2, 3, 4, 5)
    r = cuspidality_oracle(design, seed=0)
    if cuspidal:
        assert r.verdict == "cuspidal", r.evidence
        _check_witness(design, r.witness)
    else:
        assert r.verdict == "noncuspidal", r.evidence
        assert r.witness is None
        s = r.evidence["sample"]
        assert s["points_with_two_solutions_in_one_aspect"] == 0 and s["planner_successes"] == 0
        assert r.evidence["cusps"] == 0


def test_every_part_of_the_cuspidal_domains_is_sampled():
    doms = [int(analytic_domain(1.0, d.d3, d.d4, d.r2)[0][()]) for d in SAMPLE]
    assert {1, 2, 3, 4, 5} <= set(doms)
    cusp = [d for d in SAMPLE if condition7(1.0, d.d3, d.d4, d.r2)]
    assert any(d.d3 < 1 for d in cusp) and any(d.d3 > 1 for d in cusp)


def test_json_object_and_reproducibility():
    design = HARD[0]
    a = cuspidality_oracle(design, seed=3).as_dict()
    b = cuspidality_oracle(design, seed=3).as_dict()
    assert a == b
    assert set(a) == {"design", "verdict", "witness", "evidence"}
    assert a["design"] == {"d2": 1.0, "d3": design.d3, "d4": design.d4, "r2": design.r2}
    json.dumps(a, allow_nan=False)
    n = cuspidality_oracle(Design(d3=0.5, d4=2.0, r2=0.5), seed=3).as_dict()
    assert n["witness"] is None and n["verdict"] == "noncuspidal"
    json.dumps(n, allow_nan=False)


def test_scale_invariance():
    d = Design(d3=2.0, d4=1.5, r2=1.0)
    r = cuspidality_oracle(d.scaled(7.5))
    assert r.verdict == "cuspidal"
    _check_witness(d.scaled(7.5), r.witness)


def test_time_limit_gives_inconclusive_not_a_wrong_verdict():
    r = cuspidality_oracle(Design(d3=0.5, d4=2.0, r2=0.5), budget=OracleBudget(time_limit=1e-6))
    assert r.verdict == "inconclusive" and r.witness is None
    assert "time limit" in r.evidence["reason"]


def test_optimisation_is_skipped_when_its_time_cap_does_not_fit():
    r = cuspidality_oracle(Design(d3=2.0, d4=1.5, r2=1.0),
                           budget=OracleBudget(time_limit=5.0, optimize_time_limit=5.0, optimize=True))
    assert r.verdict == "cuspidal" and not r.witness.optimized
    assert r.evidence["search"]["optimization"]["status"].startswith("skipped")
    _check_witness(Design(d3=2.0, d4=1.5, r2=1.0), r.witness)


@pytest.mark.parametrize("design", [Design(d3=2.0, d4=1.5, r2=1.0), HARD[0]], ids=["fig2a", "hard0"])
def test_the_witness_is_the_certified_planner_path_unless_optimisation_is_asked(design):
    plain = cuspidality_oracle(design, seed=0)
    assert plain.verdict == "cuspidal" and plain.witness.optimized is False
    assert plain.evidence["witness_optimized"] is False and "optimization" not in plain.evidence["search"]
    _check_witness(design, plain.witness)
    opt = cuspidality_oracle(design, seed=0, budget=OracleBudget(optimize=True))
    assert opt.verdict == "cuspidal" and "optimization" in opt.evidence["search"]
    assert opt.witness.optimized is opt.evidence["search"]["optimization"]["success"]
    _check_witness(design, opt.witness)
    # the same planner search: same ends and point; the optimised path is another certified path between them
    assert np.array_equal(plain.witness.start, opt.witness.start) and np.array_equal(plain.witness.goal, opt.witness.goal)


def test_bad_inputs():
    with pytest.raises(InvalidInputError):
        cuspidality_oracle(HARD[0], seed=-1)
    with pytest.raises(InvalidInputError):
        cuspidality_oracle(HARD[0], budget=5.0)
    with pytest.raises(InvalidInputError):
        cuspidality_oracle((2.0, 1.0, 1.0))
    for bad in (dict(time_limit=0.0), dict(tau_levels=0), dict(sample_points=True), dict(planner_iterations=1.5),
                dict(optimize_time_limit=-1.0), dict(optimize_time_limit=float("inf")), dict(time_limit=True)):
        with pytest.raises(InvalidInputError):
            OracleBudget(**bad)


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 5), st.integers(0, 2**32 - 1))
def test_oracle_on_hypothesis_designs(domain, seed):
    design = random_design(np.random.default_rng(seed), domain)
    r = cuspidality_oracle(design, seed=seed % 1000)
    assert r.verdict == ("cuspidal" if domain in (2, 3, 4) else "noncuspidal"), (design, r.evidence)
    if r.witness is not None:
        _check_witness(design, r.witness)


def test_same_seed_same_path_across_processes():
    """OMPL is re-seeded before every search: a fresh process gives the very same witness."""
    import subprocess
    import sys

    design = Design(d3=2.0, d4=1.5, r2=1.0)
    here = cuspidality_oracle(design, seed=5).as_dict()
    code = ("import json; from kinematics import Design; from planning.oracle import cuspidality_oracle; "
            "print(json.dumps(cuspidality_oracle(Design(d3=2.0, d4=1.5, r2=1.0), seed=5).as_dict()))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert json.loads(out) == json.loads(json.dumps(here))


def _just_below_c4(seed, n, d3_range, r2_range, log_rel_range):
    """n seeded designs with d4 = C4 (1 - rel), rel log-uniform (condition (7): cuspidal)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        d3, r2, rel = rng.uniform(*d3_range), rng.uniform(*r2_range), 10 ** rng.uniform(*log_rel_range)
        out.append(Design(d3=d3, d4=float(c4(1.0, d3, r2)) * (1 - rel), r2=r2))
    return out


#: d3 near d2 and d4 a few thousandths below C4: the two cusps of WS1 sit beside the singular line
#: theta3 = arccos(-d3/d4) near theta2 = pi (lens construction of planning.oracle); closer to C4 no
#: float64 witness passes the Newton-Kantorovich check of the ends (module docstring of planning.oracle).
NEAR_C4 = _just_below_c4(31, 4, (0.9, 0.98), (0.1, 0.4), (-2.3, -2.0))


@pytest.mark.parametrize("design", NEAR_C4, ids=lambda d: f"{d.d3:.4g}-{d.d4:.6g}-{d.r2:.4g}")
def test_just_below_c4_with_d3_near_d2_is_cuspidal(design):
    assert condition7(1.0, design.d3, design.d4, design.r2)
    r = cuspidality_oracle(design, seed=0)
    assert r.verdict == "cuspidal", r.evidence
    _check_witness(design, r.witness)
    assert "lens" in r.witness.source
    # ends comfortably away from the singular set (above the rounding allowance of the certificate)
    assert min(abs(det_jacobian(design, np.stack([r.witness.start, r.witness.goal])))) > 1e-9
    assert r.evidence["search"]["lens_sites"] >= 1


def test_lens_pair_is_two_solutions_of_one_point_in_one_aspect():
    design = NEAR_C4[1]
    cusps = find_cusps(design, samples=512)
    site = lens_site(design, cusps[0])
    assert site is not None and site.theta0 == pytest.approx(np.pi)
    a, b = lens_pair(design, site, 0.0765, 1.067)
    assert np.linalg.norm(forward_kinematics(design, a) - forward_kinematics(design, b)) < 1e-12 * design.reach
    A = design.d3 + design.d4 * np.cos(np.array([a[2], b[2]]))
    assert np.all(A * site.mu > 0)  # the same side of the singular line
    dets = det_jacobian(design, np.stack([a, b]))
    assert np.sign(dets[0]) == np.sign(dets[1])
    assert np.linalg.norm(wrap_angle(a - b)) > 1e-3
    # the snapped goal reaches the start's exact point far below float64 rounding (checked with the
    # independent 80-digit DH-product evaluation, not with planning.exact itself)
    g = snap(design, b, a)
    fa, _ = fk_dh(design, a)
    fg, _ = fk_dh(design, g)
    assert float(max(abs(x - y) for x, y in zip(fa, fg))) < 1e-17 * design.reach
    fb, _ = fk_dh(design, b)
    assert max(abs(x - y) for x, y in zip(fa, fg)) < max(abs(x - y) for x, y in zip(fa, fb))


def test_lens_witness_at_theta2_zero():
    """Just below C2 the same lens forms at theta2 = 0 (S1 beside a singular line): the construction works there."""
    import time

    from planning.witness import SearchStats, _lens_witness

    design = Design(d3=0.243, d4=float(c2(1.0, 0.243, 1.792)) * (1 - 1e-2), r2=1.792)
    sites = [(c, lens_site(design, c)) for c in find_cusps(design, samples=512)]
    c, site = next((c, s) for c, s in sites if s is not None and s.theta0 == 0.0)
    w = _lens_witness(design, c, site, budget=OracleBudget(optimize=False), deadline=time.perf_counter() + 10,
                      stats=SearchStats())
    assert w is not None
    _check_witness(design, w)


def test_closer_to_c4_is_never_a_wrong_verdict():
    """1e-5 below C4 with d3 = 0.95: every witness would have |det J| ~ 1e-11, too close to singular to be
    proven with float64 ends, so 'inconclusive' is expected; a verdict, if any, must be right and certified."""
    design = _just_below_c4(0, 1, (0.95, 0.95), (0.3, 0.3), (-5.0, -5.0))[0]
    r = cuspidality_oracle(design, seed=0)
    assert r.verdict in ("cuspidal", "inconclusive")
    assert r.evidence["search"]["lens_sites"] >= 1
    if r.witness is not None:
        _check_witness(design, r.witness)
