"""fdasrsf's elastic (square-root velocity) shape distance of closed planar curves, the baseline of shape analysts.

fdasrsf (jdtuck/fdasrsf_python, in the ``bench`` extra: ``pip install -e ".[bench]"``, which ``make bench``
installs) registers two curves by a dynamic programme over reparametrizations from every fourth starting point,
each at its best rotation, and returns the arc cosine of the square-root velocity functions' inner product:
the elastic metric with a = 1, b = 1/2 in the notation of the paper's introduction, not the paper's metric
(a = b), so its distances are not comparable with curvelib's, only its cost and what its distances classify.
"""

from __future__ import annotations

import warnings

import numpy as np

__all__ = ["available", "srv_distance"]


def available() -> bool:
    """Whether fdasrsf can be imported (the ``bench`` extra is installed)."""
    try:
        import fdasrsf.curve_functions  # noqa: F401
    except ImportError:
        return False
    return True


def srv_distance(c1, c2) -> float:
    """fdasrsf's shape distance (``elastic_distance_curve``, closed, modulo rotations, starting point and
    reparametrization, scale removed) of two closed planar polygons ``(n, 2)`` with the same ``n``."""
    from fdasrsf.curve_functions import elastic_distance_curve

    def curve(c):                                   # fdasrsf's closed curves: (2, n + 1), the first point repeated
        c = np.asarray(c, dtype=float)
        return np.ascontiguousarray(np.vstack([c, c[:1]]).T)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")             # fdasrsf's own deprecation and runtime warnings
        return float(elastic_distance_curve(curve(c1), curve(c2), closed=1, rotation=True, scale=False)[0])
