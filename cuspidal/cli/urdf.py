"""``--urdf FILE`` (with ``--joints J1 J2 J3``, ``--point-link LINK``): a robot's positioning 3R from a URDF file.

The library reads the file (:func:`kinematics.chains.urdf.load_urdf`); here the options, the chain as the POE
chain document it equals, with the URDF's joint limits as its ``"limits"`` (so ``--urdf F`` answers exactly as
``--chain`` of that document), and the ``"urdf"`` field of the records (the file, the robot, the joints, the
point and the joint limits read).

The limits: a revolute joint's ``lower``, ``upper`` (rad, as the URDF specification defines them), a continuous
joint none (null). They apply by default; an explicit ``--limits`` replaces them (``--limits none none none
none none none``: none at all). A URDF's values are radians by the specification, so the degrees check of a
chain document's angles (|angle| <= 2 pi) does not apply: an interval wider than 2 pi (a UR5's +-2 pi) is a real
interval of the unwrapped joint angle, the joint turning more than a full turn between its stops: every
configuration of that joint is within it (at one representative or more: no IK solution is cut by it), and a
path still cannot turn the joint past either stop.
"""

from __future__ import annotations

import argparse
from functools import lru_cache

from kinematics.chains.documents import chain_document, parse_chain_document
from kinematics.chains.urdf import UrdfRobot, load_urdf
from kinematics.errors import InvalidInputError

__all__ = ["add_urdf_arguments", "urdf_document", "urdf_fields", "urdf_head", "urdf_limits", "urdf_robot"]


def add_urdf_arguments(group: argparse._ArgumentGroup) -> None:
    """--urdf FILE, --joints J1 J2 J3, --point-link LINK on ``group``."""
    group.add_argument("--urdf", metavar="FILE", help="a robot as a URDF file: its first three revolute joints "
                       "from the root, the wrist centre as the point, its joint limits (unless --limits)")
    group.add_argument("--joints", nargs=3, metavar=("J1", "J2", "J3"), help="with --urdf: the three joints")
    group.add_argument("--point-link", metavar="LINK",
                       help="with --urdf: the origin of this link as the point (a URDF without a wrist centre)")


@lru_cache(maxsize=4)
def _robot(path: str, joints: tuple[str, ...] | None, point_link: str | None) -> UrdfRobot:
    return load_urdf(path, joints, point_link)


def _loaded(args: argparse.Namespace) -> UrdfRobot | None:
    """The URDF robot of the options, None without --urdf; InvalidInputError for --joints / --point-link alone."""
    if getattr(args, "urdf", None) is None:
        given = [f for f, k in (("--joints", "joints"), ("--point-link", "point_link")) if getattr(args, k, None)]
        if given:
            raise InvalidInputError(f"{' and '.join(given)} only go with --urdf FILE")
        return None
    return _robot(args.urdf, None if args.joints is None else tuple(args.joints), args.point_link)


def urdf_robot(args: argparse.Namespace) -> UrdfRobot | None:
    """The robot of ``--urdf`` (name, source, chain, limits read), None without it."""
    return _loaded(args)


def urdf_document(args: argparse.Namespace) -> tuple[dict, object, float] | None:
    """(the POE chain document, the chain in its unit, the unit) of ``--urdf``, as
    :func:`kinematics.chains.documents.parse_chain_document` gives them for that document, the document with the
    URDF's limits as ``"limits"`` unless ``--limits`` is given (module docstring); None without --urdf."""
    robot = _loaded(args)
    if robot is None:
        return None
    given, chain, unit = parse_chain_document(chain_document(robot.chain))
    limits = urdf_limits(robot)
    if limits is not None and getattr(args, "limits", None) is None:
        given = {**given, "limits": limits}
    return given, chain, unit


def urdf_limits(robot: UrdfRobot) -> list | None:
    """The limits ``[[lo, hi] or None] x 3`` (rad) of the robot's three joints, None where all three are free;
    InvalidInputError (one line, naming the joint) for a revolute joint with lower >= upper."""
    for name, lim in zip(robot.joints, robot.limits):
        if lim is not None and not lim[0] < lim[1]:
            raise InvalidInputError(f"{robot.source}: joint {name} has lower = {lim[0]:g} >= upper = {lim[1]:g} "
                                    "(rad): it cannot turn; give the limits with --limits")
    pairs = [None if lim is None else [float(lim[0]), float(lim[1])] for lim in robot.limits]
    return None if all(p is None for p in pairs) else pairs


def urdf_fields(args: argparse.Namespace) -> dict:
    """``{"urdf": {...}}`` of ``--urdf`` (:meth:`UrdfRobot.as_dict`) for a record, ``{}`` without it."""
    robot = _loaded(args)
    return {} if robot is None else {"urdf": robot.as_dict()}


def urdf_head(args: argparse.Namespace) -> str | None:
    """The text line of ``--urdf``: the file, robot, joints, point and limits; None without it."""
    robot = _loaded(args)
    if robot is None:
        return None
    d = robot.as_dict()
    point = ("wrist centre of " + " ".join(d["point"]["wrist_centre"]) if "wrist_centre" in d["point"]
             else "origin of link " + d["point"]["link"])
    limits = ", ".join("none" if lim is None else f"[{lim[0]:g}, {lim[1]:g}]" for lim in d["limits"])
    return f"urdf     {d['source']} robot {d['robot']}: joints {' '.join(d['joints'])}; point {point}; limits {limits}"
