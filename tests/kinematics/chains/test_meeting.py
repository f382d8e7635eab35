"""Axes 1 and 2 meeting (kinematics.chains.meeting): the theorem checked against independent truth.

* det(J) = (rho'(q3) / 2) dZ/dq2 (MEET-2) against a finite-difference Jacobian, rho and Z from the FK;
* the IK (all solutions) against a dense Newton search from a grid of starts;
* noncuspidal: the IK solutions of one point lie in different aspects of a periodic grid labelling of
  sign(det J) (and that labelling counts the aspects the theorem states);
* decided at both sides of TOL_STRUCTURE; the Puma-like case with axes 2 and 3 parallel as well.
"""

import numpy as np
import pytest
from scipy import ndimage

from kinematics.chains import MDHChain, analyse_chain, count_aspects, chain_forward, chain_inverse, chain_jacobian, to_dh, to_poe
from kinematics.chains.batch import analyse_chains, analyse_mdh_columns
from kinematics.chains.structure import TOL_STRUCTURE, chain_structure
from kinematics.errors import DegenerateDesignError
from kinematics.transforms import mdh_transform

from ._labels import periodic_components

#: Central-difference step (rad) and the tolerance of a finite-difference identity (times L^3).
H_FD, TOL_FD = 1e-5, 1e-7
#: FK residual of an IK solution and the distance (rad) under which two Newton solutions are one.
TOL_SOLUTION, TOL_SAME = 1e-9, 1e-6
SIDE = 100.0
GRID = 256
#: Cells within this many of a sign change are not labelled (_aspect_labels).
ERODE = 4


def _meeting(alpha2=1.1, alpha3=0.7, d3=1.0, r2=0.4, r3=0.2, point=(0.8, 0.3, 0.5), d2=0.0):
    return MDHChain(alpha=[0.0, alpha2, alpha3], d=[0.0, d2, d3], r=[0.0, r2, r3], point=list(point))


#: Axes 2 and 3 parallel as well (the Puma's shape, its upper arm longer, so the point keeps off axis 2 by 0.17: a
#: 256 grid resolves its aspects; the Puma itself passes within 0.5 mm of axis 2).
BOTH = _meeting(alpha2=np.pi / 2, alpha3=0.0, d3=0.6, r2=0.0, r3=0.15005, point=(0.0203, 0.4318, 0.0))
CHAINS = [_meeting(), _meeting(alpha2=-0.6, alpha3=2.0, d3=0.5, r2=-0.3, point=(1.2, -0.4, 0.1)), BOTH]


def _origin(c):
    """O: the origin of frame 1 (axis 2 passes through it where d2 = 0), and axis 1's direction, from the MDH frames."""
    T = c.base @ mdh_transform(c.alpha[0], c.d[0], 0.0, c.r[0])
    return T[:3, 3], T[:3, 2]


def _fd(f, q, j):
    e = np.zeros(3)
    e[j] = H_FD
    return (f(q + e) - f(q - e)) / (2 * H_FD)


@pytest.mark.parametrize("c", CHAINS)
def test_det_factorises_as_rho_prime_times_dz_dq2(c):
    O, h1 = _origin(c)
    rho = lambda q: np.sum((chain_forward(c, q) - O) ** 2, axis=-1)  # noqa: E731
    Z = lambda q: (chain_forward(c, q) - O) @ h1  # noqa: E731
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, (200, 3))
    J = np.stack([_fd(lambda x: chain_forward(c, x), q, j) for j in range(3)], axis=-1)
    L = c.length_scale
    assert np.max(np.abs(np.linalg.det(J) - _fd(rho, q, 2) / 2 * _fd(Z, q, 1))) <= TOL_FD * L**3
    # rho depends on q3 alone
    q2 = q.copy()
    q2[:, :2] = 0.0
    assert np.max(np.abs(rho(q) - rho(q2))) <= 1e-12 * L**2


def _newton_solutions(c, p, starts=8, steps=40):
    """Distinct solutions of FK(q) = p by damped Newton from a starts^3 grid (independent of chain_inverse)."""
    g = -np.pi + 2 * np.pi * (np.arange(starts) + 0.5) / starts
    q = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    for _ in range(steps):
        r = p - chain_forward(c, q)
        dq = np.einsum("nij,nj->ni", np.linalg.pinv(chain_jacobian(c, q), rcond=1e-10), r)
        q = q + np.clip(dq, -0.3, 0.3)
    ok = np.linalg.norm(p - chain_forward(c, q), axis=-1) <= TOL_SOLUTION * c.length_scale
    out = []
    for x in np.angle(np.exp(1j * q[ok])):
        if all(np.max(np.abs(np.angle(np.exp(1j * (x - y))))) > TOL_SAME for y in out):
            out.append(x)
    return out


@pytest.mark.parametrize("c", CHAINS)
def test_ik_finds_every_solution_of_a_dense_newton_search(c):
    rng = np.random.default_rng(2)
    p = chain_forward(c, rng.uniform(-np.pi, np.pi, (12, 3)))
    ik = chain_inverse(c, p)
    for i in range(len(p)):
        sols = _newton_solutions(c, p[i])
        assert ik.count[i] == len(sols) and not ik.continuum[i]
        qi = ik.q[i][ik.multiplicity[i] > 0]
        assert np.max(np.linalg.norm(chain_forward(c, qi) - p[i], axis=-1)) <= TOL_SOLUTION * c.length_scale
        for s in sols:
            assert np.min(np.max(np.abs(np.angle(np.exp(1j * (qi - s)))), axis=-1)) <= TOL_SAME
    assert np.max(ik.count) <= 4


def _aspect_labels(c, n=GRID):
    """Labels (n, n) of the connected components of det(J) > 0 and < 0 on a periodic (q2, q3) grid, and the count.

    Only cells whose (2 ERODE + 1)^2 neighbourhood has one sign are labelled: where a singular curve crosses a
    singular line transversally, 4-connected cells on either side of a steep crossing would bridge opposite
    quadrants (a grid artefact at every resolution)."""
    g = -np.pi + 2 * np.pi * (np.arange(n) + 0.5) / n
    Q2, Q3 = np.meshgrid(g, g, indexing="ij")
    D = np.linalg.det(chain_jacobian(c, np.stack([np.zeros_like(Q2), Q2, Q3], axis=-1)))
    labels, total = np.zeros((n, n), dtype=int), 0
    for sign in (D > 0, D < 0):
        mask = sign.copy()
        for di in range(-ERODE, ERODE + 1):
            for dj in range(-ERODE, ERODE + 1):
                mask &= np.roll(np.roll(sign, di, axis=0), dj, axis=1)
        lab, k = ndimage.label(mask)
        parent = list(range(k + 1))

        def find(a):
            while parent[a] != a:
                a = parent[a]
            return a

        for x, y in list(zip(lab[0], lab[-1])) + list(zip(lab[:, 0], lab[:, -1])):
            if x and y:
                parent[find(x)] = find(y)
        roots = sorted({find(i) for i in range(1, k + 1)})
        for r_i, r in enumerate(roots):
            labels[np.isin(lab, [i for i in range(1, k + 1) if find(i) == r])] = total + r_i + 1
        total += len(roots)
        assert len(roots) == periodic_components(mask, (0, 1))
    return labels, total, D


@pytest.mark.parametrize("c", CHAINS)
def test_solutions_of_a_point_lie_in_different_aspects(c):
    labels, total, D = _aspect_labels(c)
    a = analyse_chain(c)
    assert not a.cuspidal and a.aspects == total == 4 and a.max_iks == 4
    assert count_aspects(c) == 4  # the toolkit's exact count from the sampled singular set (no theorem)
    rng = np.random.default_rng(3)
    p = chain_forward(c, rng.uniform(-np.pi, np.pi, (300, 3)))
    ik = chain_inverse(c, p)
    cell = lambda x: np.floor((np.angle(np.exp(1j * x)) + np.pi) / (2 * np.pi) * GRID).astype(int) % GRID  # noqa
    checked = 0
    for i in range(len(p)):
        qi = ik.q[i][ik.multiplicity[i] > 0]
        ii, jj = cell(qi[:, 1]), cell(qi[:, 2])
        # skip solutions whose cell neighbourhood meets the singular set (the grid cannot label them)
        box = lambda a, b: np.ix_(np.arange(a - ERODE, a + ERODE + 1) % GRID,  # noqa: E731
                                  np.arange(b - ERODE, b + ERODE + 1) % GRID)
        near = [np.any(np.sign(D[box(a, b)]) != np.sign(D[a, b])) for a, b in zip(ii, jj)]
        lab = [labels[a, b] for a, b, bad in zip(ii, jj, near) if not bad]
        checked += len(lab) > 1
        assert len(set(lab)) == len(lab)
    assert checked > 100


def test_meeting_decided_at_both_sides_of_the_tolerance():
    L = _meeting().length_scale
    near, far = _meeting(d2=TOL_STRUCTURE / SIDE * L), _meeting(d2=TOL_STRUCTURE * SIDE * L)
    assert chain_structure(near).meeting is not None and chain_structure(far).meeting is None
    assert not analyse_chain(near).cuspidal and analyse_chain(near).aspects == 4
    p = chain_forward(near, np.random.default_rng(4).uniform(-np.pi, np.pi, (50, 3)))
    for c in (near, far):
        ik = chain_inverse(c, p)
        # the general elimination (eq. (IK)) divides by d2: just off the tolerance it may lose roots (a known limit,
        # not this module's); what it returns is still checked
        assert np.all(ik.count >= 1) or c is far
        fk = chain_forward(c, np.nan_to_num(ik.q))
        assert np.max(np.where(ik.multiplicity > 0, np.linalg.norm(fk - p[:, None], axis=-1), 0)) <= TOL_SOLUTION * L


def test_axis_3_through_the_common_point_is_degenerate_at_both_sides():
    # r2 = d3 = 0: axis 3 passes through O (the origin of frames 1 and 2); d3 = SIDE TOL L takes it off
    base = dict(alpha2=1.0, alpha3=0.5, r2=0.0, r3=0.0, point=(1.0, 0.2, 0.3))
    L = _meeting(d3=0.0, **base).length_scale
    with pytest.raises(DegenerateDesignError):
        analyse_chain(_meeting(d3=TOL_STRUCTURE / SIDE * L, **base))
    assert not analyse_chain(_meeting(d3=TOL_STRUCTURE * SIDE * L, **base)).cuspidal


def test_points_of_axis_1_have_a_circle_of_solutions_where_the_point_reaches_axis_1():
    # alpha2 = pi/2, alpha3 = pi/2, r2 = 0, point (1, 0, 0.5): w_z = sin theta3 vanishes, P meets axis 1
    c = _meeting(alpha2=np.pi / 2, alpha3=np.pi / 2, r2=0.0, r3=0.0, point=(1.0, 0.0, 0.5))
    s = chain_structure(c)
    assert s.meeting.reach_axis_1 and not s.meeting.reach_axis_2
    O, h1 = _origin(c)
    radius = np.linalg.norm(chain_forward(c, np.array([0.0, 0.0, 0.0])) - O)
    ik = chain_inverse(c, O + radius * h1)
    assert ik.continuum and ik.count > 0
    a = analyse_chain(c)
    assert a.ik_continuum and a.aspects == 4 and not a.cuspidal
    far = _meeting(alpha2=np.pi / 2, alpha3=np.pi / 2, r2=2.0, r3=0.0, point=(1.0, 0.0, 0.5))
    assert not chain_structure(far).meeting.reach_axis_1


@pytest.mark.parametrize("c", CHAINS)
def test_every_convention_and_the_batch_give_the_theorem(c):
    ref = analyse_chain(c)
    for form in (to_dh(c), to_poe(c)):
        a = analyse_chain(form)
        assert (a.cuspidal, a.max_iks, a.aspects, a.non_generic) == (ref.cuspidal, ref.max_iks, ref.aspects,
                                                                      ref.non_generic)
    rows = analyse_chains([c, to_poe(c)])
    assert rows.error == (None, None) and list(rows.max_iks) == [4, 4] and list(rows.aspects) == [4, 4]
    assert list(rows.cusps) == [0, 0] and rows.non_generic[0] == ref.non_generic


def test_the_csv_columns_answer_a_meeting_row_as_the_single_chain():
    c = _meeting(point=(0.8, 0.0, 0.5))
    cols = analyse_mdh_columns([c.alpha[1], 1.0], [0.0, 1.0], [c.r[1], 1.0], [c.alpha[2], 1.0], [c.d[2], 2.0],
                               [c.r[2], 0.0], [0.8, 1.5], [0.5, 0.0])
    a = analyse_chain(c)
    assert cols.error == (None, None) and cols.max_iks[0] == a.max_iks and cols.aspects[0] == a.aspects
    assert cols.cusps[0] == 0 and cols.non_generic[0] == a.non_generic
    alone = analyse_mdh_columns([1.0], [1.0], [1.0], [1.0], [2.0], [0.0], [1.5], [0.0])
    assert alone.cusps[0] == cols.cusps[1] and alone.aspects[0] == cols.aspects[1]
