"""Industrial arms from public robot-model libraries and IK solvers: the positioning 3R of each (data only).

Each arm's first three joints with the wrist centre (the common point of axes 4, 5, 6) as the operation point,
read from its sources and written in each source's own convention by that convention's class
(kinematics.chains.description), never converted from another form:

* ``dh``: the standard DH table as published (robotics-toolbox), joints 1-3, and the wrist centre at
  (0, 0, d4) in frame 3 (a4 = a5 = d5 = 0 in every table used: the origin of frames 4 and 5).
* ``mdh``: a modified DH table as published (robotics-toolbox for MATLAB, ``'modified'`` links: their ``a``
  is the x offset ``d`` here, their ``d`` the z offset ``r``).
* ``poe-urdf``: the joint origins and axes of a ROS-Industrial URDF/xacro, composed at the zero
  configuration (:func:`urdf_poe`); the wrist centre is the origin of ``joint_5`` (axes 4, 5, 6 meet there).
* ``poe-ikgeo``: IK-Geo's ``kin.H``, ``kin.P`` (columns there, rows here).
* ``poe-opw``, ``mdh-opw``: the ortho-parallel geometry of opw_kinematics (Brandstoetter, Angerer, Hofbaur
  2014) with parameters (a1, a2, b, c1, c2, c3), or read off a table or URDF as such parameters
  (:func:`opw_poe`, :func:`opw_mdh`; c4, the wrist-to-flange length, plays no part).

The OPW wrist centre (opw_kinematics ``forward``, include/opw_kinematics/opw_kinematics_impl.h) is, with
psi3 = atan2(a2, c3) and k = hypot(a2, c3),

    C = Rot(z, q1) (a1 + c2 sin q2 + k sin(q2 + q3 + psi3), b, c1 + c2 cos q2 + k cos(q2 + q3 + psi3)),

i.e. axis 1 = the z axis; axes 2 and 3 parallel to y through (a1, 0, c1) and (a1, 0, c1 + c2) at q = 0;
C - (axis-3 point) = Rot(y, q2 + q3) (a2, b, c3). In MDH: frame 1 at height r1 = c1; alpha2 = -pi/2 makes
z2 = +y1 (so theta2 turns about +y like q2), d2 = a1, theta2 = q2 - pi/2 points x2 up the upper arm at
q2 = 0; alpha3 = 0, d3 = c2, theta3 = q3 puts x3 = Rot(y, q2 + q3) e_z along the OPW forearm direction,
y3 = Rot(y, q2 + q3) e_x and z3 = e_y, so C = (c3, a2, b) in frame 3.
Here q are OPW's geometric angles: opw_kinematics maps a controller's joint value qs to
q = qs * sign_correction - offset.

Every arm here has axes 2 and 3 parallel and axes 1 and 2 perpendicular; at a distance a1 > 0 for most, meeting
(a1 = 0, kinematics.chains.meeting) for the Puma 560 and the Staubli TX40, whose offset b along axis 2 keeps the
wrist centre off axis 1.
"""

from __future__ import annotations

import numpy as np

from .description import DHChain, MDHChain, POEChain

__all__ = ["opw_poe", "opw_mdh", "urdf_poe", "origin_transform", "origins_poe", "PUBLISHED_FORMS"]

_PI2 = np.pi / 2


def opw_poe(a1: float, a2: float, b: float, c1: float, c2: float, c3: float) -> POEChain:
    """The OPW positioning chain in POE form (module docstring): H = [ez, ey, ey], lengths in the source's unit."""
    ex, ey, ez = np.eye(3)
    return POEChain(H=[ez, ey, ey], P=[np.zeros(3), a1 * ex + c1 * ez, c2 * ez, a2 * ex + b * ey + c3 * ez])


def opw_mdh(a1: float, a2: float, b: float, c1: float, c2: float, c3: float) -> MDHChain:
    """The OPW positioning chain as an MDH table (module docstring): q_mdh = OPW's geometric q."""
    return MDHChain(alpha=[0.0, -_PI2, 0.0], d=[0.0, a1, c2], r=[c1, 0.0, 0.0], theta_offset=[0.0, -_PI2, 0.0],
                    point=[c3, a2, b])


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    """URDF fixed-axis roll-pitch-yaw: Rot(z, y) Rot(y, p) Rot(x, r)."""
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    Ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    Rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    return Rz @ Ry @ Rx


def urdf_poe(joints: list[tuple], wrist: list[tuple]) -> POEChain:
    """POE chain of a URDF's joints 1-3 at the zero configuration.

    ``joints``: three (origin xyz, origin rpy, axis xyz) of joint_1..joint_3, each origin in its parent link
    frame; ``wrist``: the (origin xyz, origin rpy) of the following joints up to the wrist centre (joint_4,
    joint_5). The axes are the joint axes in the base_link frame, P[0] the origin of joint_1, P[1], P[2] the
    origins of joint_2, joint_3 relative to the previous one, P[3] the wrist centre relative to joint_3.
    """
    return origins_poe([(origin_transform(xyz, rpy), axis) for xyz, rpy, axis in joints],
                       [origin_transform(xyz, rpy) for xyz, rpy in wrist])


def origin_transform(xyz, rpy) -> np.ndarray:
    """The 4x4 transform of a URDF ``<origin xyz rpy>``."""
    step = np.eye(4)
    step[:3, :3], step[:3, 3] = _rpy(*rpy), xyz
    return step


def origins_poe(joints: list[tuple], wrist: list[np.ndarray]) -> POEChain:
    """:func:`urdf_poe` of joint origins given as 4x4 transforms: ``joints`` three (origin (4, 4), axis (3,)),
    each origin in the previous joint's child frame (fixed joints before it composed in), ``wrist`` the
    transforms (4, 4) from joint 3's child frame to the point, composed in order."""
    T = np.eye(4)
    H, points = [], []
    for step, axis in joints:
        T = T @ step
        H.append(T[:3, :3] @ np.asarray(axis, dtype=float))
        points.append(T[:3, 3].copy())
    for step in wrist:
        T = T @ step
    points.append(T[:3, 3].copy())
    P = [points[0]] + [points[k] - points[k - 1] for k in range(1, 4)]
    return POEChain(H=H, P=P)


_Z, _Y, _MY, _MZ, _0 = (0, 0, 1), (0, 1, 0), (0, -1, 0), (0, 0, -1), (0.0, 0.0, 0.0)

_RTB_PY = "github petercorke/robotics-toolbox-python, roboticstoolbox/models/DH/{}, commit {}"
_RTB_M = "github petercorke/robotics-toolbox-matlab, models/{}, commit {}"
_ROSI = "github ros-industrial/{}, {}, commit {}"
_OPW = ("github Jmeyer1292/opw_kinematics (ROS-Industrial's opw_kinematics), include/opw_kinematics/"
        "opw_parameters_examples.h, commit b8e7d88dc79d7c2de22e8bc3c8f7fdc54f2c78bb, {}")
_RTB_PY_PUMA = ("github petercorke/robotics-toolbox-python, roboticstoolbox/models/DH/Puma560.py, commit "
                "078064ded7a20389f87f0b903bd6cddc3d53d8ea (d1 = 0.672, a2 = 0.4318, d3 = 0.15005, a3 = 0.0203, "
                "alpha = pi/2, 0, -pi/2; d4 = 0.4318: the wrist centre is (0, 0, d4) in frame 3)")
_IKGEO = "github rpiRobotics/ik-geo, +hardcoded_IK_setups/IRB_6640.m, commit c68a4f4563de0160555e6ee7dd39aaaa20c2ebf0"
_READ = "this catalogue's reading of {} as OPW parameters (a1, a2, b, c1, c2, c3) = {}"


def _urdf(repo: str, path: str, commit: str, heights: tuple, axes: tuple, offsets: tuple) -> tuple:
    """(chain, source) of a URDF whose joint_1..joint_5 origins have rpy = 0: ``heights`` the origins of joint_1..3,
    ``offsets`` those of joint_4, joint_5; ``axes`` the axis xyz of joint_1..3."""
    joints = [(xyz, _0, axis) for xyz, axis in zip(heights, axes)]
    return urdf_poe(joints, [(xyz, _0) for xyz in offsets]), _ROSI.format(repo, path, commit)


def _opw(p: tuple, what: str, poe: bool = False) -> dict:
    """The mdh-opw (and poe-opw) forms of OPW parameters p = (a1, a2, b, c1, c2, c3) read from ``what``."""
    source = what if what.startswith("github") else _READ.format(what, p)
    out = {"mdh-opw": (opw_mdh(*p), source)}
    if poe:
        out["poe-opw"] = (opw_poe(*p), source)
    return out


#: Per arm: (title, {convention: (chain, where it was read)}). The entry's ``chain`` is the first MDH form.
PUBLISHED_FORMS: dict[str, tuple[str, dict[str, tuple]]] = {
    "abb-irb140": ("ABB IRB 140", {
        "mdh": (MDHChain(alpha=[0.0, _PI2, 0.0], d=[0.0, 0.070, 0.360], r=[0.352, 0.0, 0.0], point=[0.0, -0.380, 0.0]),
                _RTB_M.format("mdl_irb140_mdh.m", "ffa0b769071ebb11a16ae00f20979f96ff6d8078")
                + " (L(4) d = 0.380 after Rot(x, pi/2): the wrist centre is (0, -0.380, 0) in frame 3)"),
        "dh": (DHChain(a=[0.070, 0.360, 0.0], alpha=[-_PI2, 0.0, -_PI2], d=[0.352, 0.0, 0.0], point=[0.0, 0.0, 0.380]),
               _RTB_PY.format("IRB140.py", "72e2f5238e61c19ee12fe47338d70c2752ebb173")),
        **_opw((0.070, 0.0, 0.0, 0.352, 0.360, 0.380), "the IRB140.py DH table"),
    }),
    "kuka-kr5-arc": ("KUKA KR 5 arc", {
        "dh": (DHChain(a=[0.18, 0.6, 0.12], alpha=[-_PI2, 0.0, _PI2], d=[0.4, 0.0, 0.0], point=[0.0, 0.0, -0.62]),
               _RTB_PY.format("KR5.py", "1c154249baf80cc5a269fd8e36d7e3b95d36db83")),
        "poe-urdf": (urdf_poe([((0, 0, 0.4), (np.pi, 0, 0), _Z), ((0.18, 0, 0), (_PI2, 0, 0), _Z), ((0.6, 0, 0), _0, _Z)],
                              [((0, -0.12, 0), (0, -_PI2, 0)), ((0, 0, -0.62), (0, _PI2, 0))]),
                     _ROSI.format("kuka_experimental", "kuka_kr5_support/urdf/kr5_arc_macro.xacro",
                                  "652600df1f2e0ec53988c84ebe77e9bf3446a52e")),
        **_opw((0.18, -0.12, 0.0, 0.4, 0.6, 0.62), "the KR5.py DH table"),
    }),
    "abb-irb2400": ("ABB IRB 2400/10", {
        **_opw((0.100, -0.135, 0.0, 0.615, 0.705, 0.755), _OPW.format("makeIrb2400_10"), poe=True),
        "poe-urdf": _urdf("abb", "abb_irb2400_support/urdf/irb2400_macro.xacro", "7f6a1b189991b00fc64948c7def652629519ae88",
                          (_0, (0.1, 0, 0.615), (0, 0, 0.705)), (_Z, _Y, _Y), ((0.258, 0, 0.135), (0.497, 0, 0))),
    }),
    "kuka-kr6-r700-sixx": ("KUKA KR 6 R700 sixx (Agilus)", {
        **_opw((0.025, -0.035, 0.0, 0.400, 0.315, 0.365), _OPW.format("makeKukaKR6_R700_sixx"), poe=True),
        "poe-urdf": _urdf("kuka_experimental", "kuka_kr6_support/urdf/kr6r700sixx_macro.xacro",
                          "c5337c29ac1573b9d4df1cc9fc931c176a054cb4", ((0, 0, 0.4), (0.025, 0, 0), (0.315, 0, 0)),
                          (_MZ, _Y, _Y), ((0, 0, 0.035), (0.365, 0, 0))),
    }),
    "fanuc-r2000ib-200r": ("Fanuc R-2000iB/200R", {
        **_opw((0.720, -0.225, 0.0, 0.600, 1.075, 1.280), _OPW.format("makeFanucR2000iB_200R (marked UN-TESTED there)"),
               poe=True),
    }),
    "fanuc-m16ib20": ("Fanuc M-16iB/20 (ROS-Industrial URDF)", {
        "poe-urdf": _urdf("fanuc", "fanuc_m16ib_support/urdf/m16ib20_macro.xacro", "e9bafced8e1f22c0d6310848dfd583fdf7dd5aa2",
                          ((0, 0, 0.525), (0.150, 0, 0), (0, 0, 0.770)), (_Z, _Y, _MY), ((0, 0, 0.100), (0.740, 0, 0))),
        **_opw((0.150, -0.100, 0.0, 0.525, 0.770, 0.740), "the m16ib20 URDF"),
    }),
    "fanuc-m16-rtb": ("Fanuc M16 (robotics-toolbox DH table)", {
        "dh": (DHChain(a=[0.150, 0.770, -0.100], alpha=[-_PI2, np.pi, _PI2], d=[0.524, 0.0, 0.0], point=[0.0, 0.0, 0.740]),
               _RTB_M.format("mdl_M16.m", "ffa0b769071ebb11a16ae00f20979f96ff6d8078")),
        **_opw((0.150, 0.100, 0.0, 0.524, 0.770, 0.740), "the mdl_M16.m DH table"),
    }),
    "abb-s4-2.8": ("ABB S4 2.8 (robotics-toolbox mdl_S4ABB2p8)", {
        "dh": (DHChain(a=[0.188, 0.95, 0.225], alpha=[-_PI2, 0.0, -_PI2], d=[0.9, 0.0, 0.0], point=[0.0, 0.0, 1.705]),
               _RTB_M.format("mdl_S4ABB2p8.m", "c0414b98ce6bfe3d0f80f6128d1331852a01245d")),
        **_opw((0.188, -0.225, 0.0, 0.9, 0.95, 1.705), "the mdl_S4ABB2p8.m DH table"),
    }),
    "fanuc-am120ib-10l": ("Fanuc AM120iB/10L", {
        "dh": (DHChain(a=[0.15, 0.77, 0.1], alpha=[-_PI2, np.pi, -_PI2], d=[0.0, 0.0, 0.0], point=[0.0, 0.0, -0.96]),
               _RTB_M.format("mdl_fanuc10L.m", "c0414b98ce6bfe3d0f80f6128d1331852a01245d")),
        **_opw((0.15, -0.1, 0.0, 0.0, 0.77, 0.96), "the mdl_fanuc10L.m DH table"),
    }),
    "abb-irb6640-ikgeo": ("ABB IRB 6640 (IK-Geo's example)", {
        "poe-ikgeo": (POEChain(H=[_Z, _Y, _Y], P=[_0, (0.32, 0, 0.78), (0, 0, 1.075), (1.1425, 0, 0.2)]), _IKGEO
                      + " (kin.P = [zv, 0.32ex + 0.78ez, 1.075ez, 1.1425ex + 0.2ez, zv, zv, 0.2ex]: p45 = p56 = 0, the "
                      "wrist centre is the point of axis 4)"),
        **_opw((0.32, -0.2, 0.0, 0.78, 1.075, 1.1425), "IK-Geo's IRB_6640 kin"),
    }),
    "abb-irb6640-185-280": ("ABB IRB 6640-185/2.8", {
        "poe-urdf": _urdf("abb", "abb_irb6640_support/urdf/irb6640_185_280_macro.xacro",
                          "d7348925ea5aa8518ee70b36b2fa311f5c27aca6", ((0, 0, 0.780), (0.320, 0, 0), (0, 0, 1.075)),
                          (_Z, _Y, _Y), ((0, 0, 0.2), (1.392, 0, 0))),
        **_opw((0.32, -0.2, 0.0, 0.78, 1.075, 1.392), "the irb6640_185_280 URDF"),
    }),
    "abb-irb2600-12-165": ("ABB IRB 2600-12/1.65", {
        "poe-urdf": _urdf("abb", "abb_irb2600_support/urdf/irb2600_12_165_macro.xacro",
                          "db63260f5994af86f2c0f603f43a5833d00f62a1", ((0, 0, 0.445), (0.15, 0, 0), (0, 0, 0.7)),
                          (_Z, _Y, _Y), ((0, 0, 0.115), (0.795, 0, 0))),
        **_opw((0.15, -0.115, 0.0, 0.445, 0.7, 0.795), "the irb2600_12_165 URDF"),
    }),
    "puma-560": ("Unimation Puma 560", {
        "dh": (DHChain(a=[0.0, 0.4318, 0.0203], alpha=[_PI2, 0.0, -_PI2], d=[0.672, 0.0, 0.15005],
                       point=[0.0, 0.0, 0.4318]), _RTB_PY_PUMA),
        **_opw((0.0, -0.0203, 0.15005, 0.672, 0.4318, 0.4318), "the Puma560.py DH table", poe=True),
    }),
    "staubli-tx40": ("Staubli TX40", {
        **_opw((0.0, 0.0, 0.035, 0.320, 0.225, 0.225), _OPW.format("makeStaubliTX40 (marked UN-TESTED there; its "
                                                                   "offsets 'a guess')"), poe=True),
    }),
    "staubli-tx90": ("Staubli TX90", {
        "poe-urdf": _urdf("staubli_experimental", "staubli_tx90_support/urdf/tx90_macro.xacro",
                          "079b04a42b8c54d752e34082744af0126752faf9", ((0, 0, 0.478), (0.050, 0, 0), (0, 0.05, 0.425)),
                          (_Z, _Y, _Y), (_0, (0, 0, 0.425))),
        **_opw((0.05, 0.0, 0.05, 0.478, 0.425, 0.425), "the tx90 URDF"),
    }),
    "fanuc-lrmate200ic": ("Fanuc LR Mate 200iC", {
        "poe-urdf": _urdf("fanuc", "fanuc_lrmate200ic_support/urdf/lrmate200ic_macro.xacro",
                          "e9bafced8e1f22c0d6310848dfd583fdf7dd5aa2", ((0, 0, 0.330), (0.075, 0, 0), (0, 0, 0.300)),
                          (_Z, _Y, _MY), ((0, 0, 0.075), (0.320, 0, 0))),
        **_opw((0.075, -0.075, 0.0, 0.33, 0.3, 0.32), "the lrmate200ic URDF"),
    }),
}
