"""The URDF loader (kinematics.chains.urdf): the chain against the catalogue and against yourdfpy's own forward
kinematics (independent truth), fixed joints and the base folded in, limits, the wrist-centre tolerance at both
sides, and the one-line errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yourdfpy

from kinematics.chains.forward import chain_forward
from kinematics.chains.published import PUBLISHED_FORMS
from kinematics.chains.urdf import TOL_WRIST, load_urdf
from kinematics.errors import InvalidInputError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "urdf"
IRB2400, UR5 = str(EXAMPLES / "abb_irb2400.urdf"), str(EXAMPLES / "ur5_robot.urdf")
#: Chains composed in a different float order (fixed joints multiplied first) agree to this (metres).
TOL_CHAIN = 1e-12
#: The chain's operation point and yourdfpy's link origin agree to this (metres, arms of ~2 m).
TOL_FK = 1e-12


def _link_origins(path: str, link: str, joints: list[str], q: np.ndarray) -> np.ndarray:
    """yourdfpy's forward kinematics: the origin of ``link`` in the root frame at each row of q (the joints in
    ``joints`` set to a row, the others at 0)."""
    model = yourdfpy.URDF.load(path, load_meshes=False, load_collision_meshes=False)
    out = []
    for row in q:
        model.update_cfg(dict(zip(joints, row)))
        out.append(model.get_transform(frame_to=link, frame_from=model.base_link)[:3, 3])
    return np.array(out)


def test_irb2400_equals_the_catalogue_urdf_form():
    robot = load_urdf(IRB2400)
    poe = PUBLISHED_FORMS["abb-irb2400"][1]["poe-urdf"][0]
    np.testing.assert_allclose(robot.chain.H, poe.H, rtol=0, atol=TOL_CHAIN)
    np.testing.assert_allclose(robot.chain.P, poe.P, rtol=0, atol=TOL_CHAIN)
    assert robot.joints == ("joint_1", "joint_2", "joint_3")
    assert robot.point == {"wrist_centre": ["joint_4", "joint_5", "joint_6"]}
    assert robot.limits == ((-3.1416, 3.1416), (-1.7453, 1.9199), (-1.0472, 1.1345))


@pytest.mark.parametrize("path, link, kwargs, wrist", [
    (IRB2400, "link_5", {}, ["joint_4", "joint_5", "joint_6"]),
    (UR5, "wrist_1_link", {"point_link": "wrist_1_link"}, ["wrist_1_joint"]),
])
def test_chain_forward_equals_yourdfpy_forward(path, link, kwargs, wrist):
    robot = load_urdf(path, **kwargs)
    rng = np.random.default_rng(17)
    q = rng.uniform(-np.pi, np.pi, size=(12, 3 + len(wrist)))  # the wrist joints move too: the point does not
    truth = _link_origins(path, link, list(robot.joints) + wrist, q)
    np.testing.assert_allclose(chain_forward(robot.chain, q[:, :3]), truth, rtol=0, atol=TOL_FK)


def _urdf(tmp_path, joints: list[tuple], name: str = "arm.urdf", base: str = "") -> str:
    """A URDF of a serial chain: ``joints`` (name, type, xyz, rpy, axis) from link l0; ``base`` an extra joint
    text (the world link above l0)."""
    links = "".join(f'<link name="l{k}"/>' for k in range(len(joints) + 1))
    body = "".join(
        f'<joint name="{n}" type="{t}"><parent link="l{k}"/><child link="l{k + 1}"/>'
        f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
        + ('<limit lower="-1.5" upper="2" effort="1" velocity="1"/>' if t in ("revolute", "prismatic") else "")
        + "</joint>" for k, (n, t, xyz, rpy, axis) in enumerate(joints))
    path = tmp_path / name
    path.write_text(f'<robot name="arm">{links}{base}{body}</robot>')
    return str(path)


def _wrist(offset: float) -> list[tuple]:
    """Joints 4-6 of a spherical wrist whose axis 6 is moved ``offset`` (m) off the common point."""
    return [("j4", "revolute", "0.3 0 0", "0 0 0", "1 0 0"), ("j5", "revolute", "0.4 0 0", "0 0 0", "0 1 0"),
            ("j6", "revolute", f"0.1 {float(offset)!r} 0", "0 0 0", "1 0 0")]


ARM = [("j1", "revolute", "0 0 0.5", "0 0 0", "0 0 1"), ("f", "fixed", "0.1 0 0", "0.2 0.3 0.4", "1 0 0"),
       ("j2", "continuous", "0.2 0.1 0", "1.5707963267948966 0 0", "0 0 1"),
       ("j3", "revolute", "0.7 0 0", "0 0 0", "0 0 1")]


def test_fixed_joints_and_a_rotated_base_fold_in_exactly(tmp_path):
    base = ('<link name="world"/><joint name="w" type="fixed"><parent link="world"/><child link="l0"/>'
            '<origin xyz="0.3 -0.2 0.1" rpy="0.1 -0.7 2.0"/></joint>')
    path = _urdf(tmp_path, ARM + _wrist(0.0), base=base)
    robot = load_urdf(path)
    assert robot.joints == ("j1", "j2", "j3")
    assert robot.limits == ((-1.5, 2.0), None, (-1.5, 2.0))
    q = np.random.default_rng(3).uniform(-np.pi, np.pi, size=(10, 6))
    truth = _link_origins(path, "l6", ["j1", "j2", "j3", "j4", "j5", "j6"], q)  # l6: the child of j5
    np.testing.assert_allclose(chain_forward(robot.chain, q[:, :3]), truth, rtol=0, atol=TOL_FK)


def test_the_wrist_tolerance_is_decided_at_both_sides(tmp_path):
    length = 0.5 + 0.1 + np.hypot(0.2, 0.1) + 0.7 + 0.3 + 0.4  # the arm's length scale up to J6 (the docstring)
    inside = load_urdf(_urdf(tmp_path, ARM + _wrist(0.1 * TOL_WRIST * length), "in.urdf"))
    assert inside.point == {"wrist_centre": ["j4", "j5", "j6"]}
    with pytest.raises(InvalidInputError):
        load_urdf(_urdf(tmp_path, ARM + _wrist(10 * TOL_WRIST * length), "out.urdf"))


def test_ur5_is_not_wrist_partitioned_but_loads_with_a_point_link():
    with pytest.raises(InvalidInputError):
        load_urdf(UR5)
    assert load_urdf(UR5, point_link="wrist_1_link").point == {"link": "wrist_1_link"}


@pytest.mark.parametrize("joints", [
    ARM[:2] + [("p", "prismatic", "0 0 0.2", "0 0 0", "0 0 1")] + ARM[2:] + _wrist(0.0),  # prismatic among 1-3
    ARM[:3],  # two revolute joints
    ARM + [("p", "prismatic", "0.3 0 0", "0 0 0", "1 0 0")] + _wrist(0.0)[1:],  # a prismatic wrist joint
    ARM + _wrist(0.0)[:2],  # two wrist joints
])
def test_a_urdf_without_a_3r_arm_and_wrist_is_one_error(tmp_path, joints):
    with pytest.raises(InvalidInputError):
        load_urdf(_urdf(tmp_path, joints))


def test_named_joints_and_bad_names(tmp_path):
    path = _urdf(tmp_path, ARM + _wrist(0.0))
    assert load_urdf(path, joints=("j1", "j2", "j3")).chain == load_urdf(path).chain
    for names in (("j1", "j3", "j2"), ("j1", "j2", "nope"), ("j2", "j3", "j4")):  # order, name, j1 left moving
        with pytest.raises(InvalidInputError):
            load_urdf(path, joints=names)
    with pytest.raises(InvalidInputError):
        load_urdf(path, point_link="l6")  # the origin of l6 (the child of j5) moves with j4
    assert load_urdf(path, point_link="l5").point == {"link": "l5"}  # j4's child: its origin is on j4's axis


def test_unreadable_files(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot")
    for path in (str(bad), str(tmp_path / "missing.urdf")):
        with pytest.raises(InvalidInputError):
            load_urdf(path)
