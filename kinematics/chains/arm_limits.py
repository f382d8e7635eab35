"""The industrial arms' joint limits (joints 1-3) as their sources write them, and the joint maps between forms.

Each arm of :data:`kinematics.chains.published.PUBLISHED_FORMS` has either a :class:`LimitsSource` (the file, its
commit, the values as written there, in the joint values of one of the arm's forms: the source's own) or, in
:data:`NO_LIMITS_FOUND`, why no limits are given (then none are: never a number that no source writes).

The joint map of a form to the arm's ``mdh-opw`` form (OPW's geometric angles) is

    q_opw = sign * q + quarter * pi/2            (sign in {1, -1}, quarter an integer, per joint),

found by the sources' zero poses and checked by FK (tests/kinematics/chains/test_published_robots.py). A limit
interval [lo, hi] of the source's form S maps to form F through q_F = s q_S + k pi/2 with the integer map
s = sign_F sign_S, k = sign_F (quarter_S - quarter_F) (one multiply-add per value: no rounding of a chain of
maps); a sign -1 swaps the ends. The interval is then moved by a whole number m of turns, k -> k + 4m, so that its
midpoint lies in [-pi, pi]: q_j and q_j + 2 pi m are one configuration, so [lo, hi] and [lo, hi] + 2 pi m are
one set of configurations with one connectivity (a chain document's angles lie in [-2 pi, 2 pi]). The source's
own form keeps the values as written (degrees times pi/180 where it writes degrees).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LimitsSource", "ARM_LIMITS", "NO_LIMITS_FOUND", "JOINT_MAPS", "joint_map", "form_limits"]

_DEG = np.pi / 180.0
_ID = ((1, 1, 1), (0, 0, 0))
_OPW_FORMS = {"mdh-opw": _ID, "poe-opw": _ID}

#: Per arm, per form but the OPW ones: (sign, quarter) of q_opw = sign * q + quarter * pi/2 (module docstring).
#: DH and URDF tables put the upper arm or the forearm horizontal at q = 0, OPW both vertical; a URDF axis -z or
#: -y, or a DH alpha = pi, reverses the joint. For abb-irb2400 and kuka-kr6-r700-sixx the poe-urdf maps are
#: opw_kinematics' own (q = qs * sign_corrections - offsets; KR6: sign_corrections[0] = -1, offsets[1] = -pi/2;
#: IRB2400: offsets[2] = -pi/2): the OPW parameter set and the URDF, two sources, agree.
JOINT_MAPS: dict[str, dict[str, tuple[tuple[int, int, int], tuple[int, int, int]]]] = {
    "abb-irb140": {"mdh": ((1, -1, -1), (0, 1, 1)), "dh": ((1, 1, 1), (0, 1, 1))},
    "kuka-kr5-arc": {"dh": ((1, 1, 1), (0, 1, 1)), "poe-urdf": ((-1, 1, 1), (0, 1, 0))},
    "abb-irb2400": {"poe-urdf": ((1, 1, 1), (0, 0, 1))},
    "kuka-kr6-r700-sixx": {"poe-urdf": ((-1, 1, 1), (0, 1, 0))},
    "fanuc-r2000ib-200r": {},
    "fanuc-m16ib20": {"poe-urdf": ((1, 1, -1), (0, 0, 1))},
    "fanuc-m16-rtb": {"dh": ((1, 1, -1), (0, 1, 1))},
    "abb-s4-2.8": {"dh": ((1, 1, 1), (0, 1, 1))},
    "fanuc-am120ib-10l": {"dh": ((1, 1, -1), (0, 1, 1))},
    "abb-irb6640-ikgeo": {"poe-ikgeo": ((1, 1, 1), (0, 0, 1))},
    "abb-irb6640-185-280": {"poe-urdf": ((1, 1, 1), (0, 0, 1))},
    "abb-irb2600-12-165": {"poe-urdf": ((1, 1, 1), (0, 0, 1))},
    "fanuc-lrmate200ic": {"poe-urdf": ((1, 1, -1), (0, 0, 1))},
    "puma-560": {"dh": ((1, 1, 1), (2, 3, 1))},  # found by trying every sign and quarter turn (FK to 1e-12)
    "staubli-tx40": {},
    "staubli-tx90": {"poe-urdf": ((1, 1, 1), (0, 0, 0))},
}


def joint_map(name: str, label: str) -> tuple[tuple[int, int, int], tuple[int, int, int]]:
    """(sign, quarter) of form ``label`` of arm ``name`` (:data:`JOINT_MAPS`; the OPW forms: the identity)."""
    return _OPW_FORMS[label] if label in _OPW_FORMS else JOINT_MAPS[name][label]


@dataclass(frozen=True)
class LimitsSource:
    """An arm's joint limits as a source writes them.

    form : the arm's form whose joint values the source's are (the same file, or the same joint zeros)
    values : ((lo, hi) x 3) of joints 1-3, as written, in ``unit`` ('rad' or 'deg')
    written : the text of the three limits as the file writes them
    source : repository, path and commit
    """

    form: str
    values: tuple[tuple[float, float], tuple[float, float], tuple[float, float]]
    unit: str
    written: str
    source: str

    def radians(self) -> list[list[float]]:
        """The values in rad ([[lo, hi] x 3]): as written, or degrees times pi/180 as the sources compute it (xacro's
        ``radians(x)`` = x * (pi/180); kuka_resources' DEG2RAD = 0.017453292519943295, the double of pi/180;
        robotics-toolbox's ``deg = pi/180``)."""
        if self.unit == "deg":
            return [[float(lo) * _DEG, float(hi) * _DEG] for lo, hi in self.values]
        return [[float(lo), float(hi)] for lo, hi in self.values]


_ROSI = "github ros-industrial/{}, {}, commit {}"
_RTB_PY = "github petercorke/robotics-toolbox-python, roboticstoolbox/models/DH/{}, commit {}"


def _urdf_rad(repo: str, path: str, commit: str, values: tuple) -> LimitsSource:
    written = "; ".join(f'joint_{j + 1} lower="{lo:g}" upper="{hi:g}"' for j, (lo, hi) in enumerate(values))
    return LimitsSource("poe-urdf", values, "rad", written, _ROSI.format(repo, path, commit))


def _deg(form: str, source: str, values: tuple, pattern: str) -> LimitsSource:
    written = "; ".join(pattern.format(j=j + 1, lo=lo, hi=hi) for j, (lo, hi) in enumerate(values))
    return LimitsSource(form, values, "deg", written, source)


_XACRO_RADIANS = 'joint_{j} lower="${{radians({lo:g})}}" upper="${{radians({hi:g})}}"'
_QLIM = "L{j} qlim=[{lo:g} * deg, {hi:g} * deg]"

#: Per arm with a source: its joint 1-3 limits as written (module docstring).
ARM_LIMITS: dict[str, LimitsSource] = {
    "abb-irb140": _deg("dh", _RTB_PY.format("IRB140.py", "72e2f5238e61c19ee12fe47338d70c2752ebb173"),
                       ((-180, 180), (-100, 100), (-220, 60)), _QLIM),
    "kuka-kr5-arc": _deg("poe-urdf", _ROSI.format("kuka_experimental", "kuka_kr5_support/urdf/kr5_arc_macro.xacro",
                                                  "652600df1f2e0ec53988c84ebe77e9bf3446a52e"),
                         ((-155, 155), (-180, 65), (-15, 158)), _XACRO_RADIANS.replace("joint_", "joint_a")),
    "abb-irb2400": _urdf_rad("abb", "abb_irb2400_support/urdf/irb2400_macro.xacro",
                             "7f6a1b189991b00fc64948c7def652629519ae88",
                             ((-3.1416, 3.1416), (-1.7453, 1.9199), (-1.0472, 1.1345))),
    "kuka-kr6-r700-sixx": _deg("poe-urdf", _ROSI.format("kuka_experimental",
                                                        "kuka_kr6_support/urdf/kr6r700sixx_macro.xacro",
                                                        "c5337c29ac1573b9d4df1cc9fc931c176a054cb4"),
                               ((-170, 170), (-190, 45), (-120, 156)),
                               'joint_a{j} lower="${{{lo:g} * DEG2RAD}}" upper="${{{hi:g} * DEG2RAD}}"'),
    "fanuc-m16ib20": _urdf_rad("fanuc", "fanuc_m16ib_support/urdf/m16ib20_macro.xacro",
                               "e9bafced8e1f22c0d6310848dfd583fdf7dd5aa2",
                               ((-2.9671, 2.9671), (-1.5708, 2.7925), (-2.9671, 5.0615))),
    "abb-irb6640-185-280": _urdf_rad("abb", "abb_irb6640_support/urdf/irb6640_185_280_macro.xacro",
                                     "d7348925ea5aa8518ee70b36b2fa311f5c27aca6",
                                     ((-2.967, 2.967), (-1.134, 1.4855), (-3.142, 1.222))),
    "abb-irb2600-12-165": _urdf_rad("abb", "abb_irb2600_support/urdf/irb2600_12_165_macro.xacro",
                                    "db63260f5994af86f2c0f603f43a5833d00f62a1",
                                    ((-3.14159, 3.14159), (-2.705, 1.658), (-2.705, 1.309))),
    "fanuc-lrmate200ic": _urdf_rad("fanuc", "fanuc_lrmate200ic_support/urdf/lrmate200ic_macro.xacro",
                                   "e9bafced8e1f22c0d6310848dfd583fdf7dd5aa2",
                                   ((-2.9671, 2.9671), (-1.0472, 2.4435), (-2.4784, 4.0143))),
    "puma-560": _deg("dh", _RTB_PY.format("Puma560.py", "078064ded7a20389f87f0b903bd6cddc3d53d8ea"),
                     ((-160, 160), (-45, 225), (-225, 45)), "L{j} qlim=[{lo:g}*deg, {hi:g}*deg]"),
    "staubli-tx90": _deg("poe-urdf", _ROSI.format("staubli_experimental", "staubli_tx90_support/urdf/tx90_macro.xacro",
                                                  "079b04a42b8c54d752e34082744af0126752faf9"),
                         ((-180, 180), (-130, 147.5), (-145, 145)), _XACRO_RADIANS),
}

#: Per arm without limits: why none are given (no number is written for it).
NO_LIMITS_FOUND: dict[str, str] = {
    "fanuc-r2000ib-200r": "no source found: opw_kinematics' parameter set has no limits and no ROS-Industrial URDF "
                          "of the R-2000iB/200R was found",
    "fanuc-m16-rtb": "no source found: robotics-toolbox-matlab's mdl_M16.m has no qlim (the M-16iB/20 URDF's "
                     "limits belong to another table: fanuc-m16ib20)",
    "abb-s4-2.8": "no source found: robotics-toolbox-matlab's mdl_S4ABB2p8.m has no qlim",
    "fanuc-am120ib-10l": "no source found: robotics-toolbox-matlab's mdl_fanuc10L.m has no qlim",
    "abb-irb6640-ikgeo": "no source found: IK-Geo's IRB_6640 kin has no limits (its c3 = 1.1425 m is none of the "
                         "ROS-Industrial IRB 6640 URDFs')",
    "staubli-tx40": "no source found: opw_kinematics' parameter set has no limits and no ROS-Industrial URDF of "
                    "the TX40 was found",
}

_HALF_PI = np.pi / 2


def form_limits(name: str, label: str) -> list[list[float]] | None:
    """The limits ``[[lo, hi] x 3]`` (rad) of arm ``name`` in the joint values of its form ``label`` (module
    docstring), None for an arm without a source. KeyError for an unknown arm or form."""
    sign_f, quarter_f = joint_map(name, label)
    src = ARM_LIMITS.get(name)
    if src is None:
        return None
    values = src.radians()
    if label == src.form:
        return values
    sign_s, quarter_s = joint_map(name, src.form)
    out = []
    for j, (lo, hi) in enumerate(values):
        s, k = sign_f[j] * sign_s[j], sign_f[j] * (quarter_s[j] - quarter_f[j])
        a, b = sorted((s * lo, s * hi))
        mid = 0.5 * (a + b) + k * _HALF_PI
        k -= 4 * int(np.round(mid / (2.0 * np.pi)))
        out.append([a + k * _HALF_PI, b + k * _HALF_PI])
    return out
