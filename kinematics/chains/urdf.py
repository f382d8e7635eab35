"""A robot's positioning 3R read from a URDF file (parsed by ``urdf_parser_py``, ROS's URDF parser
(PyPI ``urdfdom-py``); no XML walking here).

The chain: the first three revolute (or continuous) joints on the serial path from the root link (or the
three joints named), composed at the zero configuration into a POE chain (:func:`kinematics.chains.published.
origins_poe`, the composition of :func:`~kinematics.chains.published.urdf_poe`): every fixed joint before
joint 1 (the base offset) and between the joints is folded into the next joint's origin, exactly as the
transforms compose (``T = T @ origin``); the axes are the joints' ``<axis>`` in the root link's frame, and a
joint value q_k of the URDF is the chain's q_k (no offset, no sign change).

The point: the wrist centre, the common point of the next three revolute joint axes (J4, J5, J6 at the
zero configuration, in the root frame), when

    axes 4 and 5 are not parallel:   |u4 x u5| > TOL_WRIST_PARALLEL  (unit directions), and
    the point C closest to axes 4 and 5 lies on all three:   max_k dist(C, axis k) <= TOL_WRIST * L,

with L the length scale of the arm (the sum of the lengths of the joint origins' translations from the root
to J6), so the verdict is decided from the URDF's numbers, not from rounding. Else ``point_link``: the origin
of that link, which must be fixed in joint 3's child link (only fixed joints between them, or a revolute /
continuous last joint, whose child origin lies on its own axis and so does not move with it).

Joint limits are read as the file writes them (``UrdfRobot.limits``): revolute lower/upper (rad, the URDF
specification's unit, taken as written even beyond +-2 pi: an interval wider than 2 pi is a joint that turns
more than once between its stops), continuous none; the CLI applies them (cuspidal.cli.urdf).
Every failure is one InvalidInputError line naming why.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError
from .description import POEChain
from .published import origin_transform, origins_poe

__all__ = ["UrdfRobot", "load_urdf", "TOL_WRIST", "TOL_WRIST_PARALLEL"]

#: Relative tolerance of the wrist-centre test: the axes of J4, J5, J6 meet when each passes within
#: TOL_WRIST * L of the common point (L the arm's length scale: module docstring).
TOL_WRIST = 1e-9
#: Axes 4 and 5 are parallel (no common point decided) when |u4 x u5| <= TOL_WRIST_PARALLEL.
TOL_WRIST_PARALLEL = 1e-9

_MOVING = ("revolute", "continuous")
_LOG = logging.getLogger(__name__)


@dataclass(frozen=True)
class UrdfRobot:
    """A URDF's positioning 3R: ``chain`` (POEChain, metres, the root link's frame), ``limits`` (three
    (lower, upper) in rad, None for a continuous joint or a revolute one without both bounds), ``joints``
    (the three joint names), ``point`` ({"wrist_centre": [J4, J5, J6]} or {"link": name}), ``source`` (the
    file), ``robot`` (the URDF's robot name)."""

    chain: POEChain
    limits: tuple
    joints: tuple[str, str, str]
    point: dict
    source: str
    robot: str

    def as_dict(self) -> dict:
        """The JSON-ready description of where the chain came from (the ``"urdf"`` field of the CLI's records)."""
        return {"source": self.source, "robot": self.robot, "joints": list(self.joints), "point": self.point,
                "limits": [None if lim is None else [float(lim[0]), float(lim[1])] for lim in self.limits]}


def _read(path: str):
    """The URDF model of ``path`` (``urdf_parser_py.urdf.Robot``); InvalidInputError if it cannot be read.

    The parser's warnings (unknown tags, e.g. a vendor's extensions) go to the ``kinematics.chains.urdf`` log at
    DEBUG, not to stderr: a file it cannot read is one error line below, a file it reads is answered.
    """
    from urdf_parser_py import urdf as urdf_parser  # imported only when a URDF is read
    from urdf_parser_py.xml_reflection import core

    def to_log(message: str) -> None:
        _LOG.debug("%s: %s", path, message)

    shown, core.on_error = core.on_error, to_log
    try:
        with open(path, "rb") as handle:
            text = handle.read()
        return urdf_parser.URDF.from_xml_string(text)
    except OSError as exc:
        raise InvalidInputError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    except Exception as exc:  # noqa: BLE001 - lxml / urdf_parser_py raise many kinds for a malformed file
        raise InvalidInputError(f"{path} is not a readable URDF ({type(exc).__name__}: {exc})".splitlines()[0]) \
            from None
    finally:
        core.on_error = shown


class _Tree:
    """The joints of a URDF model by child link and by parent link, and its root link."""

    def __init__(self, model, path: str):
        self.path = path
        self.joints = {j.name: j for j in model.joints}
        self.by_child = {j.child: j for j in model.joints}
        self.by_parent: dict[str, list] = {}
        for j in model.joints:
            self.by_parent.setdefault(j.parent, []).append(j)
        roots = [link.name for link in model.links if link.name not in self.by_child]
        if len(roots) != 1:
            raise InvalidInputError(f"{path}: the URDF has {len(roots)} root links ({', '.join(roots[:5])}), not one")
        self.root = roots[0]
        self.name = str(model.name)

    def _moves(self, link: str) -> bool:
        """Whether a non-fixed joint lies below ``link``."""
        return any(j.type != "fixed" or self._moves(j.child) for j in self.by_parent.get(link, []))

    def serial(self, link: str) -> list:
        """The joints below ``link`` along its single moving branch (stops at a leaf or where nothing moves)."""
        out = []
        while True:
            branches = [j for j in self.by_parent.get(link, []) if j.type != "fixed" or self._moves(j.child)]
            if not branches:
                return out
            if len(branches) > 1:
                raise InvalidInputError(f"{self.path}: link {link} branches into joints "
                                        f"{', '.join(j.name for j in branches)}: name the arm's joints (--joints)")
            out.append(branches[0])
            link = branches[0].child

    def path_to(self, link: str, start: str) -> list:
        """The joints from link ``start`` down to ``link``, in order; InvalidInputError if not below it."""
        out = []
        while link != start:
            if link not in self.by_child:
                raise InvalidInputError(f"{self.path}: link {link} is not below link {start}")
            out.append(self.by_child[link])
            link = self.by_child[link].parent
        return out[::-1]


def _origin(joint) -> np.ndarray:
    """The 4x4 transform of a joint's ``<origin xyz rpy>`` (identity where absent, zeros where a part is)."""
    pose = joint.origin
    if pose is None:
        return np.eye(4)
    xyz = [0.0, 0.0, 0.0] if pose.xyz is None else pose.xyz
    rpy = [0.0, 0.0, 0.0] if pose.rpy is None else pose.rpy
    return origin_transform(np.asarray(xyz, dtype=float), np.asarray(rpy, dtype=float))


def _axis(joint) -> np.ndarray:
    return np.array([1.0, 0.0, 0.0]) if joint.axis is None else np.asarray(joint.axis, dtype=float)


def _limits(joint) -> tuple[float, float] | None:
    """(lower, upper) of a revolute joint (rad), None for a continuous one or a revolute one without ``<limit>``
    (the specification requires it; an attribute ``lower`` or ``upper`` left out is 0, as the specification says)."""
    lim = joint.limit
    if joint.type == "continuous" or lim is None or lim.lower is None or lim.upper is None:
        return None
    return float(lim.lower), float(lim.upper)


def _arm_joints(tree: _Tree, names) -> tuple[list, list]:
    """(the three arm joints, the joints from the root to joint 3 in order) of the named or the first three."""
    if names is None:
        path = tree.serial(tree.root)
        moving = [j for j in path if j.type != "fixed"]
        bad = [j for j in moving[:3] if j.type not in _MOVING]
        if bad:
            raise InvalidInputError(f"{tree.path}: joint {bad[0].name} among the first three moving joints is "
                                    f"{bad[0].type}, not revolute: a 3R chain has three revolute joints")
        if len(moving) < 3:
            raise InvalidInputError(f"{tree.path}: the URDF has {len(moving)} revolute joint(s) on its arm, not the "
                                    "three of a 3R chain")
        return moving[:3], path[:path.index(moving[2]) + 1]
    missing = [n for n in names if n not in tree.joints]
    if missing:
        raise InvalidInputError(f"{tree.path}: no joint named {missing[0]}")
    arm = [tree.joints[n] for n in names]
    path = tree.path_to(arm[2].child, tree.root)
    for j in path:
        if j.type != "fixed" and j not in arm:
            raise InvalidInputError(f"{tree.path}: joint {j.name} ({j.type}) moves between the root and "
                                    f"{names[2]} but is not one of the joints named")
    if [j for j in path if j in arm] != arm or len(set(names)) != 3:
        raise InvalidInputError(f"{tree.path}: the joints {', '.join(names)} are not three joints in order "
                                "from the root")
    bad = [j for j in arm if j.type not in _MOVING]
    if bad:
        raise InvalidInputError(f"{tree.path}: joint {bad[0].name} is {bad[0].type}, not revolute: a 3R chain "
                                "has three revolute joints")
    return arm, path


def _wrist_centre(tree: _Tree, T3: np.ndarray, arm_length: float, after: list) -> np.ndarray:
    """The common point of the axes of the next three revolute joints (``after``: the joints below joint 3),
    in joint 3's child frame; InvalidInputError naming why the arm is not wrist-partitioned."""
    lines, T, length = [], T3, arm_length
    for j in after:
        if j.type not in _MOVING and j.type != "fixed":
            raise InvalidInputError(f"{tree.path}: not a wrist-partitioned arm (joint {j.name} after joint 3 is "
                                    f"{j.type}): give the point link (--point-link)")
        T = T @ _origin(j)
        length += float(np.linalg.norm(_origin(j)[:3, 3]))
        if j.type in _MOVING:
            u = T[:3, :3] @ _axis(j)
            lines.append((j.name, T[:3, 3].copy(), u / np.linalg.norm(u)))
        if len(lines) == 3:
            break
    if len(lines) < 3:
        raise InvalidInputError(f"{tree.path}: not a wrist-partitioned arm ({len(lines)} revolute joint(s) after "
                                "joint 3, not three): give the point link (--point-link)")
    (n4, o4, u4), (n5, o5, u5), (n6, o6, u6) = lines
    n = np.cross(u4, u5)
    if np.linalg.norm(n) <= TOL_WRIST_PARALLEL:
        raise InvalidInputError(f"{tree.path}: not a wrist-partitioned arm (the axes of {n4} and {n5} are "
                                "parallel): give the point link (--point-link)")
    # the points of axes 4 and 5 closest to each other: o4 + s u4, o5 + t u5; C their midpoint
    A = np.array([[u4 @ u4, -(u4 @ u5)], [u4 @ u5, -(u5 @ u5)]])
    s, t = np.linalg.solve(A, [(o5 - o4) @ u4, (o5 - o4) @ u5])
    C = 0.5 * ((o4 + s * u4) + (o5 + t * u5))
    gap = max(float(np.linalg.norm(np.cross(C - o, u))) for o, u in ((o4, u4), (o5, u5), (o6, u6)))
    if gap > TOL_WRIST * length:
        raise InvalidInputError(f"{tree.path}: not a wrist-partitioned arm (the axes of {n4}, {n5}, {n6} do not "
                                f"meet: {gap:.3g} m apart, tolerance {TOL_WRIST:g} x {length:.3g} m): give the "
                                "point link (--point-link)")
    return T3[:3, :3].T @ (C - T3[:3, 3])


def _link_steps(tree: _Tree, link: str, start: str) -> list[np.ndarray]:
    """The origins from link ``start`` (joint 3's child) to ``link``, which must be fixed in ``start``."""
    if link not in tree.by_child and link != tree.root:
        raise InvalidInputError(f"{tree.path}: no link named {link}")
    path = tree.path_to(link, start)
    moving = [j for j in path[:-1] if j.type != "fixed"] + [j for j in path[-1:] if j.type not in _MOVING + ("fixed",)]
    if moving:
        raise InvalidInputError(f"{tree.path}: the origin of link {link} moves with joint {moving[0].name} "
                                f"({moving[0].type}): the point must be fixed in link {start}")
    return [_origin(j) for j in path]


def load_urdf(path: str, joints: tuple[str, str, str] | None = None, point_link: str | None = None) -> UrdfRobot:
    """The positioning 3R of the URDF at ``path`` (module docstring): the first three revolute joints from the
    root (or ``joints``), the wrist centre as the point (or the origin of ``point_link``).

    InvalidInputError (one line, naming why) if the file cannot be read, has no three revolute joints, has a
    prismatic joint among them, or has no wrist centre and no ``point_link``.
    """
    if joints is not None and len(joints) != 3:
        raise InvalidInputError(f"give three joints, got {len(joints)}")
    tree = _Tree(_read(path), path)
    arm, to_j3 = _arm_joints(tree, None if joints is None else tuple(joints))
    steps, T = [], np.eye(4)
    for j in to_j3:  # fixed joints fold into the next arm joint's origin
        T = T @ _origin(j)
        if j in arm:
            steps.append((T, _axis(j)))
            T = np.eye(4)
    T3 = np.eye(4)
    for step, _ in steps:
        T3 = T3 @ step
    if point_link is not None:
        wrist, point = _link_steps(tree, point_link, arm[2].child), {"link": point_link}
    else:
        after = tree.serial(arm[2].child)
        length = sum(float(np.linalg.norm(_origin(j)[:3, 3])) for j in to_j3)
        centre = _wrist_centre(tree, T3, length, after)
        step = np.eye(4)
        step[:3, 3] = centre
        moving = [j.name for j in after if j.type in _MOVING][:3]
        wrist, point = [step], {"wrist_centre": moving}
    chain = origins_poe(steps, wrist)
    return UrdfRobot(chain=chain, limits=tuple(_limits(j) for j in arm), joints=tuple(j.name for j in arm),
                     point=point, source=path, robot=tree.name)
