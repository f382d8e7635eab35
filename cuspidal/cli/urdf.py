"""``--urdf FILE`` (with ``--joints J1 J2 J3``, ``--point-link LINK``): a robot's positioning 3R from a URDF file.

The library reads the file (:func:`kinematics.chains.urdf.load_urdf`); here the options, the chain as the POE
chain document it equals (so ``--urdf F`` answers exactly as ``--chain`` of that document), and the ``"urdf"``
field of the records (the file, the robot, the joints, the point and the joint limits read).
"""

from __future__ import annotations

import argparse
from functools import lru_cache

from kinematics.chains.documents import chain_document, parse_chain_document
from kinematics.chains.urdf import UrdfRobot, load_urdf
from kinematics.errors import InvalidInputError

__all__ = ["add_urdf_arguments", "urdf_document", "urdf_fields", "urdf_head", "urdf_robot"]


def add_urdf_arguments(group: argparse._ArgumentGroup) -> None:
    """--urdf FILE, --joints J1 J2 J3, --point-link LINK on ``group``."""
    group.add_argument("--urdf", metavar="FILE", help="a robot as a URDF file: its first three revolute joints "
                       "from the root, the wrist centre as the point")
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
    :func:`kinematics.chains.documents.parse_chain_document` gives them for that document; None without --urdf."""
    robot = _loaded(args)
    return None if robot is None else parse_chain_document(chain_document(robot.chain))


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
