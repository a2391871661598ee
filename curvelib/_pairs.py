r"""Validated polygons for the distance routes: checked once at the public boundary, never again.

:func:`pair_of` turns two arrays into a :class:`PolygonPair`, :func:`polygon_set` many arrays into a
:class:`PolygonSet`.  Their first stage is one compiled pass over the edges of planar polygons
(:func:`curvelib._compiled.pair_edges`, :func:`curvelib._compiled.many_edges`), which measures every edge as
it goes: a finite length with no edge below ``1e-14`` of it proves the polygon finite and immersed
(:func:`curvelib._compiled.edges_clean`).  The arrays must be plain for that pass (:func:`plain_planar`, the
light check that :func:`curvelib.metric` shares).  Only when that pass fails, or the input is not plain,
do the explaining checks of :func:`curvelib._validation.as_polygon` run, which raise the error that names
the argument and the problem.  Every route takes these values and validates nothing.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._compiled import many_edges, pair_edges
from ._validation import _FLOAT, as_polygon, check_closed

__all__ = ["PolygonPair", "PolygonSet", "pair_of", "polygon_set", "pair_from_set", "plain_planar", "reversed_second",
           "swapped_pair", "ragged_polygon_set"]

#: The named tuples below are made by ``tuple.__new__`` (what ``_make`` calls), in C, no Python frame on the fast path.
_new = tuple.__new__


def plain_planar(c, closed, *fields) -> bool:
    """The light check: ``c`` a C-ordered float64 array ``(n, 2)`` with enough vertices (``n >= 3`` closed, ``>= 2``
    open) and each of ``fields`` a C-ordered float64 array of the same shape.

    What passes goes straight to a compiled pass over the edges, whose verdict
    (:func:`curvelib._compiled.edges_clean`) completes the check; anything else takes the full validation.
    """
    # float64 with strides (16, 8) and two columns: C-ordered (n, 2)
    if not (type(c) is np.ndarray and c.dtype == _FLOAT and c.strides == _PLANAR_STRIDES and c.shape[1] == 2
            and c.shape[0] >= (3 if closed else 2)):
        return False
    for f in fields:
        if not (type(f) is np.ndarray and f.dtype == _FLOAT and f.strides == _PLANAR_STRIDES and f.shape == c.shape):
            return False
    return True


_PLANAR_STRIDES = (16, 8)


class PolygonPair(NamedTuple):
    """Two validated polygons of one shape ``(n, d)`` (not centred) and, if planar, their complex edges and lengths.

    ``e1, e2`` (complex, ``(edges,)``) and ``L1, L2`` (floats) are ``None`` unless ``d = 2``.
    """

    c1: np.ndarray
    c2: np.ndarray
    closed: bool
    e1: object
    L1: object
    e2: object
    L2: object


class PolygonSet(NamedTuple):
    """Validated polygons ``P`` (``(m, n, d)``, not centred) and, if planar, their edges ``E`` and lengths ``L``."""

    P: np.ndarray
    closed: bool
    E: object
    L: object


def pair_of(c1, c2, closed, same_shape=True) -> PolygonPair:
    """Two polygons of one shape, validated: the compiled pass first, the explaining checks only if it fails.

    ``same_shape=False`` (shape space, modulo reparametrization): two planar polygons with any numbers of vertices.
    """
    if same_shape is not True:
        return _any_shapes(c1, c2, closed)
    if (closed is True or closed is False) and plain_planar(c1, closed, c2):
        k = len(c1) if closed else len(c1) - 1
        edges = np.empty(2 * k, complex)
        e1, e2 = edges[:k], edges[k:]
        L1, L2, clean = pair_edges(c1, c2, closed, e1, e2)
        if clean:
            return _new(PolygonPair, (c1, c2, closed, e1, L1, e2, L2))
    closed = check_closed(closed)
    c1 = as_polygon(c1, "c1", closed=closed)
    c2 = as_polygon(c2, "c2", closed=closed)
    if c1.shape != c2.shape:
        raise ValueError(f"c1 and c2 must have the same shape (vertex i corresponds to vertex i); got {c1.shape} "
                         f"and {c2.shape}. Resample both to one number of vertices first (curvelib.resample)"
                         + (", or compare them in shape space (modulo_reparametrization=True)"
                            if c1.shape[1] == c2.shape[1] == 2 else ""))
    return _with_edges(c1, c2, closed)


def _any_shapes(c1, c2, closed):
    """Two planar polygons of any numbers of vertices, validated."""
    if not ((closed is True or closed is False) and plain_planar(c1, closed) and plain_planar(c2, closed)):
        closed = check_closed(closed)
        c1 = as_polygon(c1, "c1", closed=closed)
        c2 = as_polygon(c2, "c2", closed=closed)
        for name, c in (("c1", c1), ("c2", c2)):
            if c.shape[1] != 2:
                raise ValueError(f"modulo_reparametrization needs planar polygons (shape (n, 2)); {name} has shape "
                                 f"{c.shape}")
        c1, c2 = np.ascontiguousarray(c1, dtype=_FLOAT), np.ascontiguousarray(c2, dtype=_FLOAT)
    e1 = np.empty(len(c1) if closed else len(c1) - 1, complex)
    e2 = np.empty(len(c2) if closed else len(c2) - 1, complex)
    L1, L2, clean = pair_edges(c1, c2, closed, e1, e2)
    if not clean:                                               # the explaining checks say what is wrong
        as_polygon(c1, "c1", closed=closed)
        as_polygon(c2, "c2", closed=closed)
    return _new(PolygonPair, (c1, c2, closed, e1, L1, e2, L2))


def reversed_second(pair: PolygonPair) -> PolygonPair:
    """The pair with its second polygon traced backwards (vertex ``j`` becomes vertex ``n - 1 - j``)."""
    c2 = np.ascontiguousarray(pair.c2[::-1])
    e2 = np.empty_like(pair.e2)
    L2 = pair_edges(c2, c2, pair.closed, e2, e2)[0]
    return _new(PolygonPair, (pair.c1, c2, pair.closed, pair.e1, pair.L1, e2, L2))


def swapped_pair(pair: PolygonPair) -> PolygonPair:
    """The pair in the other order."""
    return _new(PolygonPair, (pair.c2, pair.c1, pair.closed, pair.e2, pair.L2, pair.e1, pair.L1))


def _with_edges(c1, c2, closed):
    if c1.shape[1] != 2:
        return _new(PolygonPair, (c1, c2, closed, None, None, None, None))
    c1, c2 = np.ascontiguousarray(c1, dtype=_FLOAT), np.ascontiguousarray(c2, dtype=_FLOAT)
    k = len(c1) if closed else len(c1) - 1
    e1, e2 = np.empty(k, complex), np.empty(k, complex)
    L1, L2, _ = pair_edges(c1, c2, closed, e1, e2)
    return _new(PolygonPair, (c1, c2, closed, e1, L1, e2, L2))


def polygon_set(shapes, closed) -> PolygonSet:
    """Many polygons of one shape, validated once each; an error names the shape by its index (``shapes[k]``)."""
    closed = check_closed(closed)
    if type(shapes) is np.ndarray and shapes.dtype == _FLOAT and shapes.ndim == 3 and shapes.shape[2] == 2 \
            and shapes.shape[1] >= (3 if closed else 2) and len(shapes):
        P = np.ascontiguousarray(shapes)
        E, L = np.empty((len(P), P.shape[1] - (not closed)), complex), np.empty(len(P))
        if many_edges(P, closed, E, L) < 0:
            return _new(PolygonSet, (P, closed, E, L))
    if isinstance(shapes, (str, bytes, dict)) or not hasattr(shapes, "__len__"):
        raise TypeError(f"shapes must be a sequence of polygons (arrays of shape (n, d)), got {type(shapes).__name__}")
    if len(shapes) == 0:
        raise ValueError("shapes must hold at least one polygon")
    checked = [as_polygon(s, f"shapes[{k}]", closed=closed) for k, s in enumerate(shapes)]
    first = checked[0].shape
    for k, s in enumerate(checked):
        if s.shape != first:
            raise ValueError(f"every shape must have the shape {first} of shapes[0] (resample them to one n); shapes[{k}] "
                             f"has {s.shape}")
    P = np.ascontiguousarray(np.array(checked, dtype=_FLOAT))
    if first[1] != 2:
        return _new(PolygonSet, (P, closed, None, None))
    E, L = np.empty((len(P), P.shape[1] - (not closed)), complex), np.empty(len(P))
    many_edges(P, closed, E, L)
    return _new(PolygonSet, (P, closed, E, L))


def ragged_polygon_set(shapes, closed) -> PolygonSet:
    """Planar polygons of any numbers of vertices (shape space), validated once each: ``P``, ``E`` lists, ``L`` an array."""
    closed = check_closed(closed)
    if isinstance(shapes, (str, bytes, dict)) or not hasattr(shapes, "__len__"):
        raise TypeError(f"shapes must be a sequence of polygons (arrays of shape (n, 2)), got {type(shapes).__name__}")
    if len(shapes) == 0:
        raise ValueError("shapes must hold at least one polygon")
    P, E, L = [], [], np.empty(len(shapes))
    for k, s in enumerate(shapes):
        c = as_polygon(s, f"shapes[{k}]", closed=closed)
        if c.shape[1] != 2:
            raise ValueError(f"modulo_reparametrization needs planar polygons (n, 2); shapes[{k}] has shape {c.shape}")
        c = np.ascontiguousarray(c, dtype=_FLOAT)
        e = np.empty(len(c) if closed else len(c) - 1, complex)
        L[k] = pair_edges(c, c, closed, e, e)[0]
        P.append(c)
        E.append(e)
    return _new(PolygonSet, (P, closed, E, L))


def pair_from_set(shapes: PolygonSet, i: int, j: int) -> PolygonPair:
    """The pair ``(shapes[i], shapes[j])`` of a validated set, without validating again."""
    if shapes.E is None:
        return _new(PolygonPair, (shapes.P[i], shapes.P[j], shapes.closed, None, None, None, None))
    return _new(PolygonPair, (shapes.P[i], shapes.P[j], shapes.closed, shapes.E[i], float(shapes.L[i]), shapes.E[j],
                              float(shapes.L[j])))

