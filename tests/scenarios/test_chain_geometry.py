"""The static geometry of the chain scenarios (scenarios.bodies, scenarios.analysis), checked
against independent computations: the seed's closed forms through ``chain_from_design``, det(J) on the
singular components, FK of the section points, and a chain placed by a base transform."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import Design, det_jacobian, forward_kinematics, inverse_kinematics
from kinematics.chains import MDHChain, analyse_chain, chain_forward, chain_from_design, chain_inverse, to_poe
from scenarios.analysis import ik_count_grid, ik_solutions, pick_section_point, section_to_world, singular_components_drawn
from scenarios.bodies import body_of, section_coordinates

from .conftest import CHAIN_ROWS

#: Tolerances relative to the length scale (float64 kinematics through different code paths).
TOL_POINT = 1e-12
#: |det(J)| on the sampled singular components, relative to L^3 (the components are refined to 1e-12 rad).
TOL_DET = 1e-9
DESIGN = Design(d3=2.0, d4=1.5, r2=1.0)
rows = pytest.mark.parametrize("row", CHAIN_ROWS, ids=lambda r: r.name)


def _configurations(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, (n, 3))


def test_body_of_the_seed_designs_chain_is_its_closed_form_body():
    q = _configurations(50, 1)
    chain, design = body_of(chain_from_design(DESIGN)), body_of(DESIGN)
    assert np.allclose(chain.forward(q), forward_kinematics(DESIGN, q), atol=TOL_POINT * DESIGN.reach)
    assert np.allclose(chain.det(q), det_jacobian(DESIGN, q), atol=TOL_POINT * DESIGN.reach**3)
    assert np.allclose(chain.links(q)[:, -1], design.forward(q), atol=TOL_POINT * DESIGN.reach)
    (o_c, u_c), (o_d, u_d) = chain.axes(q), design.axes(q)
    assert np.allclose(u_c, u_d, atol=1e-12)
    # the same axes: each chain origin lies on the design's axis line
    offset = o_c - o_d
    assert np.allclose(offset - np.sum(offset * u_d, axis=-1, keepdims=True) * u_d, 0.0, atol=TOL_POINT)


@rows
def test_links_join_the_frames_and_end_at_the_point(row):
    body, q = body_of(row.manipulator), _configurations(40, 2)
    links = body.links(q)
    origins, directions = body.axes(q)
    assert np.allclose(links[:, -1], chain_forward(row.manipulator, q), atol=TOL_POINT)
    assert np.allclose(links[:, [1, 3, 5]], origins, atol=TOL_POINT)
    assert np.allclose(np.linalg.norm(directions, axis=-1), 1.0)
    # the foot of the common normal on axis j lies on axis j and is d_j from the previous axis' origin
    for foot, j in ((2, 1), (4, 2)):
        along = links[:, foot + 1] - links[:, foot]
        assert np.allclose(np.cross(along, directions[:, j]), 0.0, atol=TOL_POINT)
        assert np.allclose(np.linalg.norm(links[:, foot] - links[:, foot - 1], axis=-1), abs(row.manipulator.d[j]))


@rows
def test_extent_bounds_every_point(row):
    body = body_of(row.manipulator)
    sec = body.section(chain_forward(row.manipulator, _configurations(20000, 3)))
    assert sec[:, 0].max() <= body.reach and np.abs(sec[:, 1]).max() <= body.zmax
    assert sec[:, 0].max() >= 0.97 * body.reach  # not a loose bound


def test_section_coordinates_invert_section_to_world_with_a_base():
    poe = to_poe(CHAIN_ROWS[0].manipulator)
    R = np.array([[0.0, -1.0, 0.0], [0.6, 0.0, -0.8], [0.8, 0.0, 0.6]])  # axis 1 no longer vertical
    moved = type(poe)(H=poe.H @ R.T, P=np.vstack([poe.P[0] @ R.T + [0.3, -0.2, 0.5], poe.P[1:] @ R.T]))
    q = _configurations(30, 4)
    p = chain_forward(moved, q)
    rz = section_coordinates(moved, p)
    phi = np.random.default_rng(5).uniform(-np.pi, np.pi, 30)
    back = section_to_world(moved, rz[:, 0], rz[:, 1], phi)
    assert np.allclose(section_coordinates(moved, back), rz, atol=TOL_POINT)
    # the section of a configuration does not depend on q1
    q_other = q.copy()
    q_other[:, 0] += 1.3
    assert np.allclose(section_coordinates(moved, chain_forward(moved, q_other)), rz, atol=TOL_POINT)


def test_ik_count_grid_of_the_seed_design_equals_the_closed_form_counts():
    chain = chain_from_design(DESIGN)
    grid = ik_count_grid(chain, 48)
    rho0, _, _, z1 = grid.extent
    rows_, cols = np.indices(grid.counts.shape)
    rho = rho0 + grid.pixel * (cols + 0.5)
    z = z1 - grid.pixel * (rows_ + 0.5)
    pts = np.stack([rho, np.zeros_like(rho), z], axis=-1)
    assert np.array_equal(grid.counts, inverse_kinematics(DESIGN, pts).count)
    assert set(np.unique(grid.counts)) == {0, 2, 4}


@rows
def test_picked_point_has_the_largest_count_and_its_solutions_reach_it(row):
    body = body_of(row.manipulator)
    grid = ik_count_grid(row.manipulator, 48)
    assert grid.extent[3] == body.zmax and np.isclose(grid.extent[1], body.reach, rtol=1e-12)  # the body's box
    rho, z, phi = pick_section_point(grid, 0)
    point = section_to_world(row.manipulator, rho, z, phi)
    q = ik_solutions(row.manipulator, point)
    assert len(q) == grid.counts.max() == chain_inverse(row.manipulator, point).count
    assert np.allclose(chain_forward(row.manipulator, q), point, atol=1e-9 * row.manipulator.length_scale)


@rows
def test_curves_are_singular_and_their_images_are_their_points(row):
    a = analyse_chain(row.manipulator)
    curves = singular_components_drawn(row.manipulator, a)
    L3 = row.manipulator.length_scale**3
    assert len(curves) == len(a.components)
    for curve, comp in zip(curves, a.components):
        q23 = np.concatenate(curve.torus)
        assert np.all(np.abs(q23) <= np.pi + 1e-12)
        q = np.stack([np.zeros(len(q23)), q23[:, 0], q23[:, 1]], axis=-1)
        assert np.abs(body_of(row.manipulator).det(q)).max() <= TOL_DET * L3
        assert len(curve.image) == len(comp.q) + 1  # closed
        assert np.allclose(curve.image[:-1], section_coordinates(row.manipulator, chain_forward(
            row.manipulator, np.stack([np.zeros(len(comp.q)), comp.q[:, 0], comp.q[:, 1]], axis=-1))), atol=TOL_POINT)


def test_chain_rows_have_the_kind_of_their_numeric_verdict():
    for row in CHAIN_ROWS:
        a = analyse_chain(row.manipulator)
        assert row.kind == ("posture change" if a.cuspidal else "no posture change")
    skew = CHAIN_ROWS[0].manipulator
    assert isinstance(skew, MDHChain) and abs(skew.alpha[2] - np.pi / 2) > 0.3 and skew.r[2] != 0
    assert analyse_chain(skew).generic and len(analyse_chain(skew).cusps) == 4
    puma = CHAIN_ROWS[1].manipulator
    assert abs(np.sin(puma.alpha[2])) < 1e-15  # axes 2 and 3 parallel
