r"""Quaternions, component first; private to :mod:`curvelib.planar`.

A quaternion is a 4-tuple ``(w, x, y, z)`` of the components along :math:`1, i, j, k`, each a
float or an array (all of one shape): the same code then serves one target with Python floats
(``math``, a fraction of a microsecond per operation) and a batch with numpy arrays.  The
transcendental functions come from a backend, :data:`MATH` or :data:`NUMPY`.

:math:`\mathbb R^4 = \mathbb H` with the coordinates :math:`(e_1, e_2, e_3, e_4) = (1, i, j, k)`.
Every skew 4x4 matrix is :math:`X = L_u + R_v` (left and right multiplication by pure quaternions
``u, v``), the two parts commute, and :math:`\exp X = L_{\exp u} R_{\exp v}`: rotations of
:math:`\mathbb R^4` in closed form (:math:`\mathfrak{so}(4) = \mathfrak{su}(2)\oplus\mathfrak{su}(2)`).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np


def _sinc(s):
    return math.sin(s) / s if s != 0.0 else 1.0


#: Scalar backend, on Python floats.
MATH = SimpleNamespace(cos=math.cos, sin=math.sin, atan2=math.atan2, sqrt=math.sqrt, sinc=_sinc,
                       where=lambda c, a, b: a if c else b, maximum=max)
#: Array backend.
NUMPY = SimpleNamespace(cos=np.cos, sin=np.sin, atan2=np.arctan2, sqrt=np.sqrt, sinc=lambda s: np.sinc(s / np.pi),
                        where=np.where, maximum=np.maximum)


def mul(p, q):
    """The product ``p q``."""
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return (pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw)


def conj(p):
    return (p[0], -p[1], -p[2], -p[3])


def exp_pure(u, xp):
    """:math:`\\exp u` for the pure quaternion with vector part ``u = (u1, u2, u3)``."""
    s = xp.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
    f = xp.sinc(s)
    return (xp.cos(s), f * u[0], f * u[1], f * u[2])


def right_phase(p, angle, xp):
    """:math:`p\\,e^{i\\,\\mathrm{angle}}`."""
    c, s = xp.cos(angle), xp.sin(angle)
    return (p[0] * c - p[1] * s, p[0] * s + p[1] * c, p[2] * c + p[3] * s, p[3] * c - p[2] * s)


def left_phase(angle, p, xp):
    """:math:`e^{i\\,\\mathrm{angle}}\\,p`."""
    c, s = xp.cos(angle), xp.sin(angle)
    return (p[0] * c - p[1] * s, p[1] * c + p[0] * s, p[2] * c - p[3] * s, p[3] * c + p[2] * s)


def times_i(p):
    """:math:`p\\,i`."""
    return (-p[1], p[0], p[3], -p[2])
