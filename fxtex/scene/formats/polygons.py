"""Polygons of city models (CityJSON, CityGML): triangulation with interior rings, and planarity.

Polygons come as flat arrays (no Python object per polygon), the layout both city-model readers
build:

    corners    (K,) int64   vertex index of every ring corner, all rings one after the other
    ring_sizes (R,) int64   corners per ring (rings open: the first corner is not repeated)
    poly_rings (P,) int64   rings per polygon, the exterior ring first, then its interior rings

``triangulate_polygons`` returns triangles of vertex indices (the vertices are never moved: a
non-planar polygon is triangulated as given, not flattened) and the polygon of each triangle.
Each polygon is triangulated in its own plane (Newell's normal of its exterior ring: the plane
onto which the polygon has the largest projected area, the least-squares plane for planar and
near-planar rings, and the one where its outline folds least):

- one ring, strictly convex: a fan from the first corner (vectorised over all such polygons);
- one ring, concave, at most SAME_AS_OBJ_CORNERS corners: ``_ear_clip``, the OBJ reader's ear
  clipping (mesh.py uses it), so such a polygon gives the same triangles from a city model as from
  an OBJ (a synthetic city bakes to the same texels either way);
- interior rings, or more corners: mapbox_earcut (the C++ earcut of Mapbox, hole bridging by
  its eliminate-holes step; maintained, wheels for current Pythons; far faster than Python
  ear clipping, which costs corners² steps).

Triangles keep the exterior ring's winding. Zero-area triangles (collinear corners) are dropped;
a polygon whose area is below topology.DEGENERATE_AREA_M2 gets no triangles (``degenerate``).

``non_planarity`` is each polygon's largest distance (metres) from its least-squares plane.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from ...errors import SceneError
from ..topology import DEGENERATE_AREA_M2

#: A polygon corner is strictly convex if its turn exceeds this fraction of |e1| |e2| (unitless).
CONVEX_CORNER_FRACTION = 1e-9
#: Largest |coordinate| of a vertex, metres: projected coordinates on Earth stay below ~2e7 m, and
#: areas and normals of 1e300 m coordinates overflow float64.
MAX_COORDINATE_M = 1e9
#: Most corners of a concave polygon: ear clipping costs ~corners² Python steps (1000 corners ~0.3 s),
#: so one hostile polygon of 100,000 corners would take hours. Convex polygons (fans) have no limit.
MAX_EAR_CLIP_CORNERS = 1000
#: City-model polygons (one ring, concave) of at most this many corners are ear-clipped as the OBJ
#: reader does (same triangles: the synthetic city's L outlines are hexagons); larger ones go to
#: mapbox_earcut (C++: Python ear clipping costs about a millisecond a polygon, earcut microseconds).
SAME_AS_OBJ_CORNERS = 6


def _default_describe(p: int) -> str:
    return f"polygon {p}"


def ring_offsets(ring_sizes: np.ndarray, poly_rings: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ring_start (R,), poly_first_ring (P,)) int64: where each ring starts in ``corners`` and
    the index of each polygon's exterior ring."""
    ring_sizes = np.asarray(ring_sizes, np.int64)
    poly_rings = np.asarray(poly_rings, np.int64)
    return (np.r_[0, np.cumsum(ring_sizes)[:-1]].astype(np.int64),
            np.r_[0, np.cumsum(poly_rings)[:-1]].astype(np.int64))


def check_polygons(n_vertices: int, corners: np.ndarray, ring_sizes: np.ndarray, poly_rings: np.ndarray,
                   describe: Callable[[int], str] = _default_describe) -> None:
    """SceneError "<describe(p)>: ..." for the first polygon with a ring of fewer than 3 corners,
    no ring, or a vertex index outside 0..n_vertices-1."""
    corners = np.asarray(corners, np.int64)
    ring_sizes = np.asarray(ring_sizes, np.int64)
    poly_rings = np.asarray(poly_rings, np.int64)
    if len(ring_sizes) != int(poly_rings.sum()) or len(corners) != int(ring_sizes.sum()):
        raise ValueError("corners, ring_sizes and poly_rings do not match")
    if (poly_rings < 1).any():
        p = int(np.flatnonzero(poly_rings < 1)[0])
        raise SceneError(f"{describe(p)}: polygon without a ring")
    ring_poly = np.repeat(np.arange(len(poly_rings)), poly_rings)
    _, first_ring = ring_offsets(ring_sizes, poly_rings)
    short = np.flatnonzero(ring_sizes < 3)
    if len(short):
        r = int(short[0])
        p = int(ring_poly[r])
        which = "exterior ring" if r == first_ring[p] else f"interior ring {r - first_ring[p]}"
        raise SceneError(f"{describe(p)}: {which} has {int(ring_sizes[r])} points (need at least 3)")
    bad = np.flatnonzero((corners < 0) | (corners >= n_vertices))
    if len(bad):
        k = int(bad[0])
        p = int(ring_poly[np.searchsorted(np.cumsum(ring_sizes), k, side="right")])
        raise SceneError(f"{describe(p)}: vertex index {int(corners[k])} out of range "
                         f"({n_vertices} vertices)")


def _ring_newell(V: np.ndarray, corners: np.ndarray, ring_sizes: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """(R, 3) float64 Newell vector (2 x vector area, m²) of each ring; ``ref`` (K, 3) the point
    subtracted from each corner first (the polygon's first corner: large coordinates stay exact)."""
    start = np.r_[0, np.cumsum(ring_sizes)[:-1]]
    ring_of = np.repeat(np.arange(len(ring_sizes)), ring_sizes)
    pos = np.arange(len(corners)) - start[ring_of]
    nxt = corners[start[ring_of] + (pos + 1) % ring_sizes[ring_of]]
    p, q = V[corners] - ref, V[nxt] - ref
    c = np.cross(p, q)
    return np.column_stack([np.bincount(ring_of, c[:, i], len(ring_sizes)) for i in range(3)])


def triangulate_polygons(vertices: np.ndarray, corners: np.ndarray, ring_sizes: np.ndarray,
                         poly_rings: np.ndarray, describe: Callable[[int], str] = _default_describe,
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Triangulate polygons with interior rings (module docstring for the layout and method).

    vertices : (n, 3) float64 world metres. describe(p) names polygon p in messages.
    Returns (tri (T, 3) int64 vertex indices, wound like each exterior ring; tri_poly (T,) int64
    polygon of each triangle, ascending; degenerate (P,) bool: polygons with area below
    DEGENERATE_AREA_M2, which have no triangles). SceneError for a ring with fewer than 3
    corners or an index out of range (check_polygons)."""
    V = np.asarray(vertices, np.float64)
    corners = np.asarray(corners, np.int64)
    ring_sizes = np.asarray(ring_sizes, np.int64)
    poly_rings = np.asarray(poly_rings, np.int64)
    check_polygons(len(V), corners, ring_sizes, poly_rings, describe)
    P = len(poly_rings)
    if P == 0:
        return np.zeros((0, 3), np.int64), np.zeros(0, np.int64), np.zeros(0, bool)
    ring_start, first_ring = ring_offsets(ring_sizes, poly_rings)
    ring_poly = np.repeat(np.arange(P), poly_rings)
    corner_ring = np.repeat(np.arange(len(ring_sizes)), ring_sizes)
    corner_poly = ring_poly[corner_ring]
    poly_ref = V[corners[ring_start[first_ring]]]                  # first corner of each polygon
    ref = poly_ref[corner_poly]
    newell = _ring_newell(V, corners, ring_sizes, ref)
    outer_n = newell[first_ring]                                   # (P, 3)
    # area of the exterior ring less its holes' (holes wound either way)
    outer_len = np.linalg.norm(outer_n, axis=1)
    unit = outer_n / np.where(outer_len > 0, outer_len, 1.0)[:, None]
    signed = np.einsum("ij,ij->i", newell, unit[ring_poly])
    is_outer = np.zeros(len(ring_sizes), bool)
    is_outer[first_ring] = True
    area = 0.5 * (outer_len - np.bincount(ring_poly, np.where(is_outer, 0.0, np.abs(signed)), P))
    degenerate = ~(area >= DEGENERATE_AREA_M2) | ~(outer_len > 0)

    simple = (poly_rings == 1) & ~degenerate
    n_outer = ring_sizes[first_ring]
    # strict convexity of the single-ring polygons, vectorised over their corners (mesh.py's test)
    convex = np.zeros(P, bool)
    sel = simple[corner_poly] & is_outer[corner_ring]
    if sel.any():
        k = np.flatnonzero(sel)
        r = corner_ring[k]
        pos = k - ring_start[r]
        n = ring_sizes[r]
        prev = corners[ring_start[r] + (pos - 1) % n]
        nxt = corners[ring_start[r] + (pos + 1) % n]
        e1 = V[corners[k]] - V[prev]
        e2 = V[nxt] - V[corners[k]]
        turn = np.einsum("ij,ij->i", np.cross(e1, e2), unit[corner_poly[k]])
        strict = turn > CONVEX_CORNER_FRACTION * np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1)
        convex = simple.copy()
        np.logical_and.at(convex, corner_poly[k], strict)
    # fans (all convex polygons at once)
    fan_p = np.flatnonzero(convex | (simple & (n_outer == 3)))
    ntri = n_outer[fan_p] - 2
    tp = np.repeat(fan_p, ntri)
    kk = np.arange(len(tp)) - np.repeat(np.cumsum(ntri) - ntri, ntri) + 1
    s = ring_start[first_ring[tp]]
    tris = [np.column_stack([corners[s], corners[s + kk], corners[s + kk + 1]])]
    polys = [tp]
    # the rest one polygon at a time (a Python step per polygon, not per triangle)
    done = np.zeros(P, bool)
    done[fan_p] = True
    rest = np.flatnonzero(~done & ~degenerate)
    for p in rest.tolist():
        r0, nr = int(first_ring[p]), int(poly_rings[p])
        c0 = int(ring_start[r0])
        c1 = int(ring_start[r0 + nr - 1] + ring_sizes[r0 + nr - 1])
        idx = corners[c0:c1]
        pts = V[idx] - poly_ref[p]
        if nr == 1 and len(idx) <= SAME_AS_OBJ_CORNERS:
            local = _ear_clip(pts, outer_n[p])
        else:
            local = _earcut(pts, ring_sizes[r0:r0 + nr], outer_n[p])
        tris.append(idx[local].reshape(-1, 3))
        polys.append(np.full(len(local), p, np.int64))
    tri = np.concatenate(tris).astype(np.int64).reshape(-1, 3)
    tri_poly = np.concatenate(polys).astype(np.int64)
    order = np.argsort(tri_poly, kind="stable")
    tri, tri_poly = tri[order], tri_poly[order]
    # drop zero-area slivers; turn every triangle to its polygon's winding (earcut's output
    # orientation is its own)
    rp = poly_ref[tri_poly]
    a = V[tri[:, 0]] - rp
    cr = np.cross(V[tri[:, 1]] - rp - a, V[tri[:, 2]] - rp - a)
    ok = 0.5 * np.linalg.norm(cr, axis=1) >= DEGENERATE_AREA_M2
    flip = np.einsum("ij,ij->i", cr, outer_n[tri_poly]) < 0
    tri[flip] = tri[flip][:, [0, 2, 1]]
    return tri[ok], tri_poly[ok], degenerate


def _earcut(points: np.ndarray, ring_sizes: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """(t, 3) int64 local corner indices of one polygon with interior rings by mapbox_earcut.

    points : (k, 3) float64 corners of all its rings (exterior first), metres relative to a point
    of the polygon; normal : its exterior ring's Newell vector (any length)."""
    import mapbox_earcut  # on use: only polygons with holes (or huge ones) need it

    n = normal / np.linalg.norm(normal)
    # a frame in the plane: e1 = n x (the axis n is least along), e2 = n x e1 (np.cross's overhead
    # is most of this function's time on small polygons)
    i = int(np.argmin(np.abs(n)))
    j, k = (i + 1) % 3, (i + 2) % 3
    e1 = np.zeros(3)
    e1[j], e1[k] = n[k], -n[j]
    e1 /= np.linalg.norm(e1)
    e2 = np.array([n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2], n[0] * e1[1] - n[1] * e1[0]])
    xy = np.ascontiguousarray(np.column_stack([points @ e1, points @ e2]), dtype=np.float64)
    ends = np.cumsum(np.asarray(ring_sizes, np.int64)).astype(np.uint32)
    out = np.asarray(mapbox_earcut.triangulate_float64(xy, ends), np.int64)
    return out.reshape(-1, 3)


def non_planarity(vertices: np.ndarray, corners: np.ndarray, ring_sizes: np.ndarray,
                  poly_rings: np.ndarray) -> np.ndarray:
    """(P,) float64 metres: each polygon's largest distance of a corner (any ring) from its
    least-squares plane (through the corners' centroid, normal the covariance's least
    eigenvector); 0 for a planar polygon up to float rounding. Vectorised over all polygons."""
    V = np.asarray(vertices, np.float64)
    corners = np.asarray(corners, np.int64)
    ring_sizes = np.asarray(ring_sizes, np.int64)
    poly_rings = np.asarray(poly_rings, np.int64)
    P = len(poly_rings)
    if P == 0:
        return np.zeros(0)
    ring_start, first_ring = ring_offsets(ring_sizes, poly_rings)
    ring_poly = np.repeat(np.arange(P), poly_rings)
    corner_poly = np.repeat(ring_poly, ring_sizes)
    ref = V[corners[ring_start[first_ring]]]
    p = V[corners] - ref[corner_poly]
    count = np.bincount(corner_poly, minlength=P).astype(np.float64)
    mean = np.column_stack([np.bincount(corner_poly, p[:, i], P) for i in range(3)]) / count[:, None]
    d = p - mean[corner_poly]
    cov = np.empty((P, 3, 3))
    for i in range(3):
        for j in range(i, 3):
            cov[:, i, j] = cov[:, j, i] = np.bincount(corner_poly, d[:, i] * d[:, j], P)
    _, vec = np.linalg.eigh(cov)
    normal = vec[:, :, 0]                                          # least eigenvalue's vector
    dist = np.abs(np.einsum("ij,ij->i", d, normal[corner_poly]))
    starts = np.r_[0, np.cumsum(count.astype(np.int64))[:-1]]     # corners run polygon by polygon
    return np.maximum.reduceat(dist, starts)


def _ear_clip(points: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Ear-clipping triangulation of one planar polygon.

    points : (k, 3) float64 corners in order; normal : (3,) its Newell normal (any length).
    Returns (k-2, 3) int64 local corner indices, wound like the polygon. Falls back to a fan
    for what remains if no ear is found (self-intersecting input)."""
    n = normal / np.linalg.norm(normal)
    axis = np.eye(3)[int(np.argmin(np.abs(n)))]
    e1 = np.cross(n, axis)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    p = points - points[0]
    xy = np.column_stack([p @ e1, p @ e2])           # counter-clockwise seen along n
    x, y = xy[:, 0].tolist(), xy[:, 1].tolist()
    scale = max(max(x) - min(x), max(y) - min(y)) or 1.0
    eps = CONVEX_CORNER_FRACTION * scale * scale

    def cross(i, j, k):
        return (x[j] - x[i]) * (y[k] - y[i]) - (y[j] - y[i]) * (x[k] - x[i])

    rem = list(range(len(points)))
    out = []
    while len(rem) > 3:
        m = len(rem)
        for e in range(m):
            i, j, k = rem[e - 1], rem[e], rem[(e + 1) % m]
            if cross(i, j, k) <= eps:
                continue                             # reflex or collinear corner: not an ear
            if any(q not in (i, j, k) and cross(i, j, q) >= -eps and cross(j, k, q) >= -eps
                   and cross(k, i, q) >= -eps for q in rem):
                continue                             # another corner inside or on the ear
            out.append((i, j, k))
            rem.pop(e)
            break
        else:
            out += [(rem[0], rem[t], rem[t + 1]) for t in range(1, len(rem) - 1)]
            rem = []
            break
    if len(rem) == 3:
        out.append(tuple(rem))
    return np.array(out, dtype=np.int64).reshape(-1, 3)
