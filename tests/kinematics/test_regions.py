"""Tree code (holes, 2-IKS regions, 4-IKS regions) from the exact arrangement, against an IK raster oracle."""

import numpy as np
import pytest
from scipy import ndimage

from kinematics import Design, inverse_kinematics
from kinematics.regions import tree_code
from tests._topology_designs import WT_EXAMPLES

#: The paper's tree codes of WT1..WT9 (the code's convention: voids touching the axis are not holes).
PAPER_TREE_CODES = {1: (1, 1, 0), 2: (1, 1, 2), 3: (0, 1, 1), 4: (0, 1, 3), 5: (0, 1, 2), 6: (0, 2, 2),
                    7: (0, 2, 3), 8: (0, 1, 1), 9: (0, 2, 1)}
#: Raster components smaller than this many pixels are rasterisation noise along the curves.
MIN_PIXELS = 12


def _raster_oracle(design: Design, n: int):
    """(holes, regions2, regions4, axis voids) by labelling an n x 2n raster of IK counts (independent oracle)."""
    R = 1.02 * design.reach
    rho = (np.arange(n) + 0.5) * R / n
    z = (np.arange(2 * n) + 0.5) * R / n - R
    RR, ZZ = np.meshgrid(rho, z, indexing="ij")
    count = inverse_kinematics(design, np.stack([RR, np.zeros_like(RR), ZZ], axis=-1)).count
    out = {"holes": 0, "axis": 0, 2: 0, 4: 0}
    for k in (0, 2, 4):
        lab, m = ndimage.label(count == k)
        for i in range(1, m + 1):
            mask = lab == i
            if mask.sum() < MIN_PIXELS:
                continue
            if k:
                out[k] += 1
            elif not (mask[-1].any() or mask[:, 0].any() or mask[:, -1].any()):
                out["axis" if mask[0].any() else "holes"] += 1
    return out["holes"], out[2], out[4], out["axis"]


@pytest.mark.parametrize("wt", sorted(WT_EXAMPLES))
def test_paper_examples_have_the_paper_tree_code(wt):
    d3, d4, r2 = WT_EXAMPLES[wt]
    tc = tree_code(Design(d3=d3, d4=d4, r2=r2))
    assert tc.consistent
    assert tc.code == PAPER_TREE_CODES[wt]


@pytest.mark.parametrize("wt", [1, 3, 8, 9])
def test_tree_code_equals_a_raster_of_the_ik_far_from_transitions(wt):
    d3, d4, r2 = WT_EXAMPLES[wt]
    design = Design(d3=d3, d4=d4, r2=r2)
    tc = tree_code(design)
    assert _raster_oracle(design, 150) == (tc.holes, tc.regions2, tc.regions4, tc.axis_voids)


def test_tree_code_is_invariant_under_scaling_and_mirror_r2():
    for wt in (2, 6, 7):
        d3, d4, r2 = WT_EXAMPLES[wt]
        design = Design(d3=d3, d4=d4, r2=r2)
        ref = tree_code(design)
        for other in (design.scaled(13.0), Design(d3=d3, d4=d4, r2=-r2)):
            tc = tree_code(other)
            assert (tc.holes, tc.regions2, tc.regions4, tc.axis_voids) == (ref.holes, ref.regions2, ref.regions4,
                                                                            ref.axis_voids)


def test_bad_input():
    from kinematics.errors import DegenerateDesignError, InvalidInputError
    from kinematics.regions import tree_codes

    with pytest.raises(DegenerateDesignError):
        tree_code(Design(d3=2.0, d4=1.0, r2=0.0))
    with pytest.raises(InvalidInputError):
        tree_codes([1.0], [0.0], [1.0])


@pytest.mark.parametrize("d3,r2", [(1.9619, 2.842), (1.6, 2.8), (2.4, 2.6), (1.14, 1.67)])
def test_cusp_next_to_the_turning_point_at_c2_minus_one_over_d3(d3, r2):
    """At c2 = -1/d3 (a = 1 + c2 d3 = 0) rho is extremal on both curves; the cusp function of
    S1 there, d4 r2^2 (d3^2 - 1) / d3^2 - r2^3 / d3^2, vanishes at d4 = r2 / (d3^2 - 1): next to
    it a cusp sits within ~1e-11 (or less) in rho of that turning point, and the short piece
    between them must still separate its faces (it got an inconsistent count before)."""
    from kinematics.topology import topology_batch

    S = r2 / (d3 * d3 - 1.0)
    rel = np.array([-1e-2, -1e-3, -1e-5, -1e-8, 1e-8, 1e-5, 1e-3, 1e-2])
    b = topology_batch(1.0, d3, S * (1 + rel), r2, tree_codes=True)
    for wt, code in zip(b.numeric, zip(b.holes, b.regions2, b.regions4)):
        assert code == PAPER_TREE_CODES[int(wt)]


def test_tree_code_is_unknown_outside_its_supported_ratios():
    from kinematics.regions import TREE_CODE_RATIOS, tree_codes

    lo, hi = TREE_CODE_RATIOS
    d3, d4, r2 = WT_EXAMPLES[6]
    out = tree_codes([d3, d3, d3 * hi * 2, d3], [d4, d4 * hi * 2, d4, d4], [r2, r2, r2, lo / 2])
    assert out[0].code == PAPER_TREE_CODES[6]
    assert [t.code for t in out[1:]] == [None, None, None]


def test_ik_root_count_equals_the_inverse_kinematics():
    from kinematics.face_graph import ik_root_count

    rng = np.random.default_rng(5)
    for wt in (2, 4, 7, 9):
        d3, d4, r2 = WT_EXAMPLES[wt]
        design = Design(d3=d3, d4=d4, r2=r2)
        R = design.reach
        rho, z = rng.uniform(0, R, 300), rng.uniform(-R, R, 300)
        ref = inverse_kinematics(design, np.stack([rho, np.zeros_like(rho), z], axis=-1)).count
        got = ik_root_count(rho, z, np.full(300, d3), np.full(300, d4), np.full(300, r2))
        assert np.mean(got == ref) >= 0.99  # a point within rounding of a singular curve may differ
