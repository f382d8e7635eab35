"""FK, Jacobian, det(J) polynomial and IK of generic chains, against independent identities."""

import numpy as np
import pytest

from kinematics import DegenerateDesignError, inverse_kinematics
from kinematics.errors import InvalidDesignError
from kinematics.chains import (MDHChain, chain_forward, chain_from_design, chain_inverse, chain_jacobian,
                               det_polynomial, to_dh, to_poe)

from tests._designs import random_design
from tests.kinematics.chains._chains import random_mdh, random_poe, wrapped

TOL_FD = 1e-7       # central differences, relative to the length scale
TOL_DET = 1e-13     # relative to length scale^3
TOL_IK = 1e-9       # |FK(IK(p)) - p| relative to the length scale
TOL_SAME_Q = 1e-7   # rad, a configuration recovered by the IK


def _generic(rng):
    while True:
        c = random_mdh(rng)
        if abs(np.sin(c.alpha[1])) > 0.05:
            return c


def test_jacobian_matches_central_differences():
    rng = np.random.default_rng(21)
    for _ in range(10):
        chain = random_poe(rng)
        q = rng.uniform(-4, 4, (20, 3))
        h = 1e-6
        fd = np.stack([(chain_forward(chain, q + h * e) - chain_forward(chain, q - h * e)) / (2 * h)
                       for e in np.eye(3)], axis=-1)
        L = np.linalg.norm(chain.P, axis=1).sum()
        assert np.abs(chain_jacobian(chain, q) - fd).max() <= TOL_FD * L


def test_det_polynomial_equals_det_of_the_jacobian_and_ignores_q1():
    rng = np.random.default_rng(22)
    for _ in range(20):
        chain = random_mdh(rng)
        P = det_polynomial(chain)
        q = rng.uniform(-4, 4, (200, 3))
        L3 = chain.length_scale**3
        det = np.linalg.det(chain_jacobian(chain, q))
        assert np.abs(P(q[:, 1], q[:, 2]) - det).max() <= TOL_DET * L3
        q_shift = q.copy()
        q_shift[:, 0] = rng.uniform(-4, 4, 200)
        assert np.abs(np.linalg.det(chain_jacobian(chain, q_shift)) - det).max() <= TOL_DET * L3
        # the derivatives of the polynomial match central differences of det(J)
        h = 1e-6
        for d2, d3, e in ((1, 0, [0, h, 0]), (0, 1, [0, 0, h])):
            fd = (np.linalg.det(chain_jacobian(chain, q + e)) - np.linalg.det(chain_jacobian(chain, q - e))) / (2 * h)
            assert np.abs(P(q[:, 1], q[:, 2], d2=d2, d3=d3) - fd).max() <= 1e-6 * L3


def test_ik_recovers_every_configuration_and_maps_back():
    rng = np.random.default_rng(23)
    for _ in range(15):
        chain = _generic(rng)
        q = rng.uniform(-np.pi, np.pi, (300, 3))
        p = chain_forward(chain, q)
        sol = chain_inverse(chain, p)
        assert np.all(np.isin(sol.count, (2, 4)))  # a random configuration is not singular
        used = sol.multiplicity > 0
        res = np.linalg.norm(chain_forward(chain, np.nan_to_num(sol.q)) - p[:, None, :], axis=-1)
        assert res[used].max() <= TOL_IK * chain.length_scale
        gap = np.abs(wrapped(sol.q - q[:, None, :])).max(axis=-1)
        assert np.all(np.nanmin(gap, axis=-1) <= TOL_SAME_Q)


def test_ik_is_the_same_in_every_convention():
    rng = np.random.default_rng(24)
    chain = _generic(rng)
    p = chain_forward(chain, rng.uniform(-np.pi, np.pi, (100, 3)))
    ref = chain_inverse(chain, p)
    for other in (to_poe(chain), to_dh(chain)):
        sol = chain_inverse(other, p)
        assert np.array_equal(sol.count, ref.count)
        assert np.nanmax(np.abs(wrapped(sol.q - ref.q))) <= TOL_SAME_Q


def test_orthogonal_family_ik_matches_the_seed_solver():
    rng = np.random.default_rng(25)
    for domain in range(1, 6):
        design = random_design(rng, domain)
        chain = chain_from_design(design)
        p = chain_forward(chain, rng.uniform(-np.pi, np.pi, (300, 3)))
        p = np.concatenate([p, rng.uniform(-1, 1, (100, 3)) * design.reach])  # and points that may be unreachable
        ours, seed = chain_inverse(chain, p), inverse_kinematics(design, p)
        assert np.array_equal(ours.count, seed.count)
        assert np.array_equal(ours.multiplicity, seed.multiplicity)
        assert np.nanmax(np.abs(wrapped(ours.q - seed.q)), initial=0.0) <= TOL_SAME_Q


def test_double_roots_on_the_singular_set():
    rng = np.random.default_rng(26)
    from kinematics.chains import singular_components
    for _ in range(5):
        chain = _generic(rng)
        comp = singular_components(chain, 256)[0]
        q = np.concatenate([np.zeros((len(comp.q), 1)), comp.q], axis=1)[::7]
        sol = chain_inverse(chain, chain_forward(chain, q))
        # the singular configuration is a solution of multiplicity >= 2
        gap = np.abs(wrapped(sol.q - q[:, None, :])).max(axis=-1)
        k = np.nanargmin(gap, axis=-1)
        assert np.nanmin(gap, axis=-1).max() <= 1e-5
        # a double root splits into two simple ones within ~sqrt(eps) where the merge test is not met:
        # measured on these seeds, 1 sample in 230 (see the branch report); require 95 %
        assert np.mean(sol.multiplicity[np.arange(len(q)), k] >= 2) >= 0.95


def test_parallel_shoulders_are_refused_and_meeting_ones_solved():
    parallel = MDHChain(alpha=[0.0, 0.0, 1.0], d=[0.0, 1.0, 1.0], r=[0.0, 0.3, 0.0], point=[1.0, 0.0, 0.0])
    with pytest.raises(DegenerateDesignError) as exc:
        chain_inverse(parallel, [[1.0, 0.2, 0.1]])
    assert "np." not in str(exc.value)  # numbers as plain numbers, not numpy reprs such as np.float64(0.0)
    meeting = MDHChain(alpha=[0.0, -np.pi / 2, 0.0], d=[0.0, 0.0, 1.0], r=[0.0, 0.3, 0.0], point=[1.0, 0.0, 0.0])
    p = chain_forward(meeting, np.array([0.3, -0.4, 1.1]))
    sol = chain_inverse(meeting, p)
    assert sol.count >= 1
    assert np.max(np.linalg.norm(chain_forward(meeting, sol.q[sol.multiplicity > 0]) - p, axis=-1)) <= 1e-9


def test_a_bad_parameter_is_reported_without_numpy_reprs():
    with pytest.raises(InvalidDesignError) as exc:
        MDHChain(alpha=[np.float64(0.5), "x", np.float64(1.0)], d=[0.0, 1.0, 1.0], r=[0.0, 0.0, 0.0],
                 point=[1.0, 0.0, 0.0])
    assert "np." not in str(exc.value)
