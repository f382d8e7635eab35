"""Task-space paths p(s), s in [0, 1]: line, circular arc, helix, polyline, sampled points (cubic spline).

Every path is a :class:`TaskPath` with

* ``point(s)`` (n,) -> (n, 3) and ``tangent(s)`` = dp/ds (n, 3), in the manipulator's length unit;
* ``accel_bound(s0, s1)`` (n,) -> (n,): an upper bound of |d^2 p / ds^2| on each [s0_i, s1_i], which the
  tracker's error bound uses (:mod:`planning.tracking`); exact for these kinds: 0 for a line and on each
  piece of a polyline, ``angle^2 radius`` for an arc or a helix, and for the spline the larger |p''| at the
  ends of the interval (p'' is linear on each spline piece, so its norm is convex there);
* ``breaks``: the interior s where p is not twice differentiable (polyline corners, spline knots); the
  tracker puts a sample on each, so every segment lies on one smooth piece;
* ``closed`` (|p(1) - p(0)| <= TOL_CLOSED * length), ``length``, ``describe()`` (JSON-able) and
  ``transformed(R, o)`` (the path R p + o, same kind).

Parametrisations: line ``p0 + s (p1 - p0)``; arc ``c + h n + cos(s angle) u + sin(s angle) n x u`` with
``n`` the unit axis, ``h n`` the axial part and ``u`` the radial part of ``start - c``; helix the same plus
``n pitch s angle / (2 pi)`` (pitch: advance per turn); polyline and spline by chord length (the knots at
the cumulative chord lengths over the total).

Bad input raises :class:`PathError` (an :class:`~kinematics.errors.InvalidInputError`, so a ValueError):
NaN or infinite numbers, wrong shapes, fewer than two points, zero length, a zero axis, zero radius,
a zero angle, a matrix that is not a rotation.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import numpy as np

from kinematics.errors import InvalidInputError, UnreachablePointError

__all__ = ["TaskPath", "PathError", "UnreachablePathError", "line_path", "arc_path", "helix_path",
           "polyline_path", "sampled_path", "TOL_CLOSED", "TOL_ROTATION"]

#: A path is closed when |p(1) - p(0)| <= TOL_CLOSED * its length.
TOL_CLOSED = 1e-9
#: transformed(R, o) accepts R with |R R^T - I| <= TOL_ROTATION (max entry) and det R > 0.
TOL_ROTATION = 1e-9
#: Two consecutive points closer than TOL_POINTS times the path's size are a zero-length piece.
TOL_POINTS = 1e-12


class PathError(InvalidInputError):
    """A task path is malformed: NaN, wrong shape, fewer than two points, zero length, ..."""


class UnreachablePathError(PathError, UnreachablePointError):
    """The start or the end point of a task path has no IK solution."""


def _vector(name: str, value: object, shape: tuple = (3,)) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise PathError(f"{name} must be numbers of shape {shape}, got {value!r}"[:200]) from None
    if a.shape != shape and not (len(shape) == 2 and a.ndim == 2 and a.shape[1] == 3 and shape[0] == -1):
        raise PathError(f"{name} must have shape {shape if shape[0] != -1 else '(n, 3)'}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise PathError(f"{name} must hold finite numbers only (no NaN or inf)")
    return a


def _scalar(name: str, value: object) -> float:
    if isinstance(value, bool):
        raise PathError(f"{name} must be a real number, got a bool")
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise PathError(f"{name} must be a real number, got {value!r}"[:200]) from None
    if not math.isfinite(x):
        raise PathError(f"{name} must be finite, got {x!r}")
    return x


def _as_s(s: object) -> np.ndarray:
    a = np.atleast_1d(np.asarray(s, dtype=float))
    if a.ndim != 1 or not np.all(np.isfinite(a)):
        raise PathError("s must be a 1-D array of finite numbers")
    return a


def _rotation(R: object) -> np.ndarray:
    M = _vector("R", R, (3, 3))
    if np.max(np.abs(M @ M.T - np.eye(3))) > TOL_ROTATION or np.linalg.det(M) <= 0:
        raise PathError("R must be a rotation matrix (orthonormal, det +1)")
    return M


class TaskPath(ABC):
    """A task-space path p(s), s in [0, 1] (module docstring)."""

    kind: str = ""
    breaks: np.ndarray = np.zeros(0)

    @abstractmethod
    def point(self, s: object) -> np.ndarray: ...

    @abstractmethod
    def tangent(self, s: object) -> np.ndarray: ...

    @abstractmethod
    def accel_bound(self, s0: object, s1: object) -> np.ndarray: ...

    @property
    @abstractmethod
    def length(self) -> float: ...

    @abstractmethod
    def _parameters(self) -> dict: ...

    @abstractmethod
    def transformed(self, R: object, o: object) -> "TaskPath": ...

    @property
    def closed(self) -> bool:
        ends = self.point(np.array([0.0, 1.0]))
        return bool(np.linalg.norm(ends[1] - ends[0]) <= TOL_CLOSED * self.length)

    def describe(self) -> dict:
        """JSON-able description: {"kind", ...parameters..., "length", "closed"}."""
        return {"kind": self.kind, **self._parameters(), "length": self.length, "closed": self.closed}

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self._parameters()})"


class _Line(TaskPath):
    kind = "line"

    def __init__(self, p0: np.ndarray, p1: np.ndarray):
        self.p0, self.p1 = p0, p1
        self.d = p1 - p0
        self._length = float(np.linalg.norm(self.d))
        if not self._length > TOL_POINTS * max(1.0, float(np.abs(p0).max()), float(np.abs(p1).max())):
            raise PathError("a line needs two different points (zero length)")

    def point(self, s):
        return self.p0 + _as_s(s)[:, None] * self.d

    def tangent(self, s):
        return np.broadcast_to(self.d, (_as_s(s).size, 3)).copy()

    def accel_bound(self, s0, s1):
        return np.zeros(_as_s(s0).size)

    @property
    def length(self):
        return self._length

    def _parameters(self):
        return {"start": self.p0.tolist(), "end": self.p1.tolist()}

    def transformed(self, R, o):
        M, t = _rotation(R), _vector("o", o)
        return _Line(M @ self.p0 + t, M @ self.p1 + t)


class _Helix(TaskPath):
    """Arc (pitch 0) or helix about the axis through ``centre`` (module docstring)."""

    def __init__(self, centre, start, axis, angle, pitch):
        self.c, self.start = centre, start
        n = float(np.linalg.norm(axis))
        if not n > 0:
            raise PathError("the axis must be a nonzero vector")
        self.n = axis / n
        self.angle, self.pitch = angle, pitch
        if angle == 0.0:
            raise PathError("the angle must be nonzero (zero length)")
        w = start - centre
        self.h = float(w @ self.n)
        self.u = w - self.h * self.n
        self.radius = float(np.linalg.norm(self.u))
        if not self.radius > TOL_POINTS * max(1.0, float(np.abs(w).max())):
            raise PathError("the start point lies on the axis (zero radius)")
        self.v = np.cross(self.n, self.u)
        self.kind = "arc" if pitch == 0.0 else "helix"

    def point(self, s):
        th = _as_s(s)[:, None] * self.angle
        axial = self.h + self.pitch * th / (2 * np.pi)
        return self.c + axial * self.n + np.cos(th) * self.u + np.sin(th) * self.v

    def tangent(self, s):
        th = _as_s(s)[:, None] * self.angle
        return self.angle * (-np.sin(th) * self.u + np.cos(th) * self.v + self.pitch / (2 * np.pi) * self.n)

    def accel_bound(self, s0, s1):
        return np.full(_as_s(s0).size, self.angle**2 * self.radius * (1 + 1e-12))

    @property
    def length(self):
        return abs(self.angle) * math.hypot(self.radius, self.pitch / (2 * np.pi))

    def _parameters(self):
        out = {"centre": self.c.tolist(), "start": self.start.tolist(), "axis": self.n.tolist(), "angle": self.angle}
        if self.kind == "helix":
            out["pitch"] = self.pitch
        return out

    def transformed(self, R, o):
        M, t = _rotation(R), _vector("o", o)
        return _Helix(M @ self.c + t, M @ self.start + t, M @ self.n, self.angle, self.pitch)


def _knots(points: np.ndarray) -> tuple[np.ndarray, float]:
    chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
    size = max(1.0, float(np.abs(points).max()))
    if np.any(chords <= TOL_POINTS * size):
        i = int(np.flatnonzero(chords <= TOL_POINTS * size)[0])
        raise PathError(f"points {i} and {i + 1} coincide (a zero-length piece)")
    total = float(chords.sum())
    knots = np.concatenate([[0.0], np.cumsum(chords) / total])
    knots[-1] = 1.0
    return knots, total


def _points(name: str, points: object) -> np.ndarray:
    P = _vector(name, points, (-1, 3))
    if P.shape[0] < 2:
        raise PathError(f"{name} needs at least two points, got {P.shape[0]}")
    return P


class _ThroughPoints(TaskPath):
    """A path given by its points P (n, 3): the length, the JSON parameters and the transform they share."""

    P: np.ndarray
    _length: float

    @property
    def length(self):
        return self._length

    def _parameters(self):
        return {"points": self.P.tolist()}

    def transformed(self, R, o):
        M, t = _rotation(R), _vector("o", o)
        return type(self)(self.P @ M.T + t)


class _Polyline(_ThroughPoints):
    kind = "polyline"

    def __init__(self, points: np.ndarray):
        self.P = points
        self.knots, self._length = _knots(points)
        self.breaks = self.knots[1:-1]

    def _piece(self, s):
        return np.clip(np.searchsorted(self.knots, s, side="right") - 1, 0, len(self.knots) - 2)

    def point(self, s):
        s = _as_s(s)
        i = self._piece(s)
        t = (s - self.knots[i]) / (self.knots[i + 1] - self.knots[i])
        return self.P[i] + t[:, None] * (self.P[i + 1] - self.P[i])

    def tangent(self, s):
        i = self._piece(_as_s(s))
        return (self.P[i + 1] - self.P[i]) / (self.knots[i + 1] - self.knots[i])[:, None]

    def accel_bound(self, s0, s1):
        """0 on an interval inside one piece; inf on one that contains a corner (the tracker avoids those)."""
        s0, s1 = _as_s(s0), _as_s(s1)
        span = self._piece(s0) != self._piece(np.maximum(s0, np.nextafter(s1, -np.inf)))
        return np.where(span, np.inf, 0.0)



class _Sampled(_ThroughPoints):
    """Cubic spline through the points at chord-length knots (periodic when the points close, else natural)."""

    kind = "sampled"

    def __init__(self, points: np.ndarray):
        from scipy.interpolate import CubicSpline  # deferred: only a sampled path needs scipy.interpolate

        self.P = points
        self.knots, chord = _knots(points)
        size = max(1.0, float(np.abs(points).max()))
        periodic = points.shape[0] >= 4 and np.linalg.norm(points[-1] - points[0]) <= TOL_POINTS * size
        P = points.copy()
        if periodic:
            P[-1] = P[0]
        self.spline = CubicSpline(self.knots, P, axis=0, bc_type="periodic" if periodic else "natural")
        self.breaks = self.knots[1:-1]
        g, w = np.polynomial.legendre.leggauss(16)  # on 16 sub-intervals per piece: |p'| may nearly vanish
        edges = (self.knots[:-1, None] + np.diff(self.knots)[:, None] * np.linspace(0, 1, 17)).ravel()
        edges = np.unique(np.append(edges, 1.0))
        a, b = edges[:-1, None], edges[1:, None]
        x = 0.5 * (a + b) + 0.5 * (b - a) * g
        speed = np.linalg.norm(self.spline(x.ravel(), 1), axis=-1).reshape(x.shape)
        self._length = float(np.sum(0.5 * (b - a)[:, 0] * (speed @ w)))

    def point(self, s):
        return self.spline(_as_s(s))

    def tangent(self, s):
        return self.spline(_as_s(s), 1)

    def accel_bound(self, s0, s1):
        s0, s1 = _as_s(s0), _as_s(s1)
        a0 = np.linalg.norm(self.spline(s0, 2), axis=-1)
        a1 = np.linalg.norm(self.spline(s1, 2), axis=-1)
        out = np.maximum(a0, a1)
        inner = np.searchsorted(self.knots, s1, side="left") - np.searchsorted(self.knots, s0, side="right")
        for i in np.flatnonzero(inner > 0):  # the interval contains knots: their |p''| too
            k = self.knots[(self.knots > s0[i]) & (self.knots < s1[i])]
            out[i] = max(out[i], float(np.linalg.norm(self.spline(k, 2), axis=-1).max()))
        return out * (1 + 1e-9) + 1e-12 * max(1.0, float(np.abs(self.P).max()))



def line_path(p0: object, p1: object) -> TaskPath:
    """The straight line p0 -> p1 (3-vectors, length unit)."""
    return _Line(_vector("p0", p0), _vector("p1", p1))


def arc_path(centre: object, start: object, axis: object, angle: object) -> TaskPath:
    """The circular arc about the axis through ``centre`` from ``start``, turning ``angle`` rad (right hand)."""
    return _Helix(_vector("centre", centre), _vector("start", start), _vector("axis", axis),
                  _scalar("angle", angle), 0.0)


def helix_path(centre: object, start: object, axis: object, angle: object, pitch: object) -> TaskPath:
    """The helix: the arc of :func:`arc_path` advancing ``pitch`` (length unit) along the axis per turn."""
    pitch = _scalar("pitch", pitch)
    if pitch == 0.0:
        raise PathError("a helix needs a nonzero pitch (use arc_path)")
    return _Helix(_vector("centre", centre), _vector("start", start), _vector("axis", axis),
                  _scalar("angle", angle), pitch)


def polyline_path(points: object) -> TaskPath:
    """The polyline through ``points`` (n >= 2, 3), by chord length."""
    return _Polyline(_points("points", points))


def sampled_path(points: object) -> TaskPath:
    """The cubic spline through ``points`` (n >= 2, 3), by chord length (periodic if the last equals the first)."""
    return _Sampled(_points("points", points))
