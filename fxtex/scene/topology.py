"""Mesh topology of one building: vertices welded by exact coordinates, edge-connected components,
manifold edge pairs, degenerate triangles, and a consistent outward winding (``orient_faces``).
Vectorised over all triangles (no per-triangle Python); the facade extraction and the mesh reader
build on it.
"""
from __future__ import annotations

import numpy as np

from ..errors import SceneError
from .building import Building

#: A triangle (or input polygon) with less area than this is degenerate (square metres).
DEGENERATE_AREA_M2 = 1e-8
#: A patch whose |signed volume| is below this fraction of (area x component diagonal) is treated
#: as flat (no volume to decide by); it is then turned away from its component's centre (unitless).
FLAT_PATCH_VOLUME_FRACTION = 1e-9


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product over the last axis (..., 3) float64: np.cross without its per-call overhead."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def weld_vertices(vertices: np.ndarray) -> np.ndarray:
    """Vertex ids where vertices with bit-identical coordinates share one id.

    vertices : (n, 3) float64. Returns (n,) int64: the index of the first vertex with the same
    coordinates (so ids are stable and a mesh without duplicates maps to arange(n))."""
    v = np.ascontiguousarray(vertices, dtype=np.float64)
    if len(v) == 0:
        return np.zeros(0, np.int64)
    v = v + 0.0                                          # -0.0 -> 0.0 so both weld
    keys = v.view(np.dtype((np.void, 24))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    return first.astype(np.int64)[inverse.ravel()]


def vertex_components(faces: np.ndarray, n_vertices: int, weld: np.ndarray | None = None) -> np.ndarray:
    """Connected components of faces that share vertices (union-find, vectorised).

    faces : (m, 3) int64 vertex indices. weld : optional (n_vertices,) int64 ids from
    ``weld_vertices`` (vertices at the same coordinates then connect). Returns (m,) int64
    component label per face, numbered 0, 1, ... in the order of each component's first face."""
    faces = np.asarray(faces, dtype=np.int64)
    if len(faces) == 0:
        return np.zeros(0, np.int64)
    f = faces if weld is None else weld[faces]
    parent = np.arange(n_vertices, dtype=np.int64)
    a = np.concatenate([f[:, 0], f[:, 0]])
    b = np.concatenate([f[:, 1], f[:, 2]])
    while True:
        ra, rb = parent[a], parent[b]
        diff = ra != rb
        if not diff.any():
            break
        lo = np.minimum(ra[diff], rb[diff])
        hi = np.maximum(ra[diff], rb[diff])
        np.minimum.at(parent, hi, lo)                  # hook roots onto smaller roots
        while True:                                    # pointer jumping to the roots
            pp = parent[parent]
            if np.array_equal(pp, parent):
                break
            parent = pp
    root = parent[f[:, 0]]
    _, first, inverse = np.unique(root, return_index=True, return_inverse=True)
    rank = np.empty(len(first), np.int64)
    rank[np.argsort(first, kind="stable")] = np.arange(len(first))
    return rank[inverse.ravel()]


def triangle_vector_areas(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Half cross products ``(b - a) x (c - a) / 2``: (m, 3) float64, square metres, along the
    right-hand normal of each face (vertices (n, 3) float64, faces (m, 3) int64)."""
    a = vertices[faces[:, 0]]
    return 0.5 * cross3(vertices[faces[:, 1]] - a, vertices[faces[:, 2]] - a)


def check_degenerate(vertices: np.ndarray, faces: np.ndarray, where: str,
                     face_lines: np.ndarray | None = None) -> None:
    """Raise SceneError for the first triangle with area < DEGENERATE_AREA_M2 (or out-of-range
    index). ``where`` names the file/building; the message adds the face index and, where
    ``face_lines`` knows it, the input line."""
    faces = np.asarray(faces)
    if len(faces) and (faces.min() < 0 or faces.max() >= len(vertices)):
        i = int(np.flatnonzero((faces < 0).any(1) | (faces >= len(vertices)).any(1))[0])
        raise SceneError(f"{where}: face {i}: vertex index out of range (0..{len(vertices) - 1})")
    if len(faces) == 0:
        return
    local = vertices - vertices.min(axis=0)
    area = np.linalg.norm(triangle_vector_areas(local, faces), axis=1)
    bad = np.flatnonzero(~(area >= DEGENERATE_AREA_M2))
    if len(bad):
        i = int(bad[0])
        line = int(face_lines[i]) if face_lines is not None and face_lines[i] > 0 else 0
        loc = f"{where}: face {i}" + (f" (line {line})" if line else "")
        raise SceneError(f"{loc}: degenerate (zero-area) face (area {area[i]:.3g} m²)")


def canonical_faces(faces: np.ndarray) -> np.ndarray:
    """Rotate each triangle so its smallest vertex index comes first (orientation kept): makes
    the computed cross products bit-identical whatever the input's starting corner."""
    r = np.argmin(faces, axis=1)
    cols = (r[:, None] + np.arange(3)[None, :]) % 3
    return np.take_along_axis(faces, cols, axis=1)


def edge_pairs(wfaces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Triangle pairs sharing an (undirected, welded) edge.

    Returns (t1, t2, same_direction, manifold): pairs with t1 < t2, whether both traverse the edge
    the same way (inconsistent winding), and whether the edge has exactly these two triangles."""
    m = len(wfaces)
    s = np.concatenate([wfaces[:, 0], wfaces[:, 1], wfaces[:, 2]])
    t = np.concatenate([wfaces[:, 1], wfaces[:, 2], wfaces[:, 0]])
    tri = np.tile(np.arange(m, dtype=np.int64), 3)
    lo, hi = np.minimum(s, t), np.maximum(s, t)
    n = int(max(s.max(), t.max())) + 1 if m else 1
    key = lo * n + hi
    order = np.lexsort((tri, key))
    key, tri, fwd = key[order], tri[order], (s == lo)[order]
    starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    counts = np.diff(np.r_[starts, len(key)])
    # exactly two triangles on the edge: the common, manifold case (vectorised)
    two = starts[counts == 2]
    t1, t2 = tri[two], tri[two + 1]
    same = fwd[two] == fwd[two + 1]
    manifold = np.ones(len(two), bool)
    extra = [], [], []
    for st, c in zip(starts[counts > 2].tolist(), counts[counts > 2].tolist()):
        for i in range(st, st + c):
            for j in range(i + 1, st + c):
                extra[0].append(tri[i]); extra[1].append(tri[j]); extra[2].append(fwd[i] == fwd[j])
    if extra[0]:
        t1 = np.r_[t1, extra[0]]; t2 = np.r_[t2, extra[1]]
        same = np.r_[same, np.array(extra[2], bool)]
        manifold = np.r_[manifold, np.zeros(len(extra[0]), bool)]
    keep = t1 != t2
    return t1[keep], t2[keep], same[keep], manifold[keep]


def csr(m: int, t1: np.ndarray, t2: np.ndarray, data: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Symmetric adjacency in CSR form: (ptr (m + 1,), neighbours, data), int64 / data's dtype;
    the neighbours of triangle t are nbr[ptr[t]:ptr[t + 1]], ascending."""
    src = np.r_[t1, t2].astype(np.int64)
    dst = np.r_[t2, t1].astype(np.int64)
    dat = np.r_[data, data]
    order = np.lexsort((dst, src))
    src, dst, dat = src[order], dst[order], dat[order]
    ptr = np.searchsorted(src, np.arange(m + 1))
    return ptr, dst, dat


def gather_neighbours(ptr: np.ndarray, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The CSR entries of ``nodes``: (entry indices into nbr, the position in ``nodes`` of each
    entry's node), vectorised."""
    starts = ptr[nodes]
    counts = ptr[nodes + 1] - starts
    total = int(counts.sum())
    if total == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    owner = np.repeat(np.arange(len(nodes)), counts)
    offset = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
    return starts[owner] + offset, owner


def edge_components(n: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Connected components of n nodes joined by edges (a[i], b[i]) (vectorised union-find):
    (n,) int64 label, numbered in the order of each component's smallest node."""
    parent = np.arange(n, dtype=np.int64)
    while True:
        ra, rb = parent[a], parent[b]
        diff = ra != rb
        if not diff.any():
            break
        np.minimum.at(parent, np.maximum(ra[diff], rb[diff]), np.minimum(ra[diff], rb[diff]))
        while True:                                    # pointer jumping to the roots
            pp = parent[parent]
            if np.array_equal(pp, parent):
                break
            parent = pp
    # roots are each component's smallest node: rank them in node order
    is_root = parent == np.arange(n)
    rank = np.cumsum(is_root) - 1
    return rank[parent]


def orient_faces(building: Building) -> np.ndarray:
    """The building's faces with consistent, outward winding: (m, 3) int64 vertex indices.

    Each row is the input triangle, possibly reversed, rotated so its smallest vertex index comes
    first. The result is the same whatever the input winding (see the module docstring)."""
    return orient_patches(building)[0]


def orient_patches(building: Building) -> tuple[np.ndarray, np.ndarray, tuple]:
    """(oriented faces, local vertices (n, 3) float64, (t1, t2) edge-adjacent triangle pairs)."""
    vertices = np.asarray(building.vertices, dtype=np.float64)
    faces = np.asarray(building.faces, dtype=np.int64)
    m = len(faces)
    check_degenerate(vertices, faces, building.source or building.name, building.face_lines)
    local = vertices - vertices.min(axis=0)
    weld = weld_vertices(vertices)
    t1, t2, same, manifold = edge_pairs(weld[faces])

    # (a) consistent winding: BFS over manifold edges from each patch's lowest-index triangle,
    # level by level for all patches at once (vectorised; on an orientable patch the parity of
    # a path does not depend on the path, so this is the triangle-by-triangle BFS's result)
    mt1, mt2 = t1[manifold], t2[manifold]
    patch = edge_components(m, mt1, mt2)
    n_patches = int(patch.max()) + 1 if m else 0
    ptr, nbr, flag = csr(m, mt1, mt2, same[manifold].astype(np.int8))
    flip = np.full(m, -1, np.int8)
    seeds = np.unique(patch, return_index=True)[1].astype(np.int64)   # each patch's lowest triangle
    flip[seeds] = 0
    frontier = seeds
    while len(frontier):
        entry, owner = gather_neighbours(ptr, frontier)
        u = nbr[entry]
        new = flip[u] < 0
        u, entry, owner = u[new], entry[new], owner[new]
        keep = np.argsort(u, kind="stable")                # one parent per newly reached triangle
        u = u[keep]
        first = np.r_[True, u[1:] != u[:-1]] if len(u) else np.zeros(0, bool)
        u, keep = u[first], keep[first]
        flip[u] = flip[frontier[owner[keep]]] ^ flag[entry[keep]]
        frontier = u
    oriented = faces.copy()
    f = flip.astype(bool)
    oriented[f, 1], oriented[f, 2] = faces[f, 2], faces[f, 1]
    oriented = canonical_faces(oriented)

    # (b) outward: signed volume of each patch relative to its vertex component's reference point
    comp = vertex_components(faces, len(vertices), weld)
    n_comp = int(comp.max()) + 1
    lo, hi = segment_min_max(local[faces].reshape(-1, 3), np.repeat(comp, 3), n_comp)
    centre = 0.5 * (lo + hi)
    ref = np.column_stack([centre[:, 0], centre[:, 1], lo[:, 2]])[comp]   # (m, 3) per face
    a, b, c = (local[oriented[:, k]] for k in range(3))
    vol6 = np.einsum("ij,ij->i", a - ref, cross3(b - ref, c - ref))
    vec = triangle_vector_areas(local, oriented)
    area = np.linalg.norm(vec, axis=1)
    patch_vol = np.bincount(patch, vol6 / 6.0, n_patches)
    patch_area = np.bincount(patch, area, n_patches)
    diag = np.linalg.norm(hi - lo, axis=1)[comp]
    patch_diag = segment_min_max(diag, patch, n_patches)[1]
    # flat patches (no volume to judge by): turn away from the component's bbox centre
    away = np.einsum("ij,ij->i", vec, (a + b + c) / 3.0 - centre[comp])
    patch_away = np.bincount(patch, away, n_patches)
    flat = np.abs(patch_vol) <= FLAT_PATCH_VOLUME_FRACTION * patch_area * patch_diag
    inward = np.where(flat, patch_away < 0, patch_vol < 0)
    g = inward[patch]
    oriented[g, 1], oriented[g, 2] = oriented[g, 2].copy(), oriented[g, 1].copy()
    oriented = canonical_faces(oriented)
    return oriented, local, (t1, t2)


def segment_min_max(values: np.ndarray, groups: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Per group 0..n-1 (each present in ``groups``): the min and the max of ``values`` (rows),
    by segment reductions over the values sorted by group (ufunc.at is ~10x slower; min and max
    are exact in any order, so the result is ufunc.at's)."""
    order = np.argsort(groups, kind="stable")
    starts = np.searchsorted(groups[order], np.arange(n))
    v = values[order]
    return np.minimum.reduceat(v, starts, axis=0), np.maximum.reduceat(v, starts, axis=0)


def unique_sorted(a: np.ndarray) -> np.ndarray:
    """Sorted distinct values of an int64 array (sort-based: numpy's hash-based unique costs
    ~0.3 ms a call even on a few values)."""
    a = np.sort(a)
    if len(a) < 2:
        return a
    keep = np.empty(len(a), bool)
    keep[0] = True
    np.not_equal(a[1:], a[:-1], out=keep[1:])
    return a[keep]


def sorted_isin(keys: np.ndarray, sorted_set: np.ndarray) -> np.ndarray:
    """keys (any order) in the ascending array ``sorted_set``: (len(keys),) bool."""
    if len(sorted_set) == 0:
        return np.zeros(len(keys), bool)
    i = np.minimum(np.searchsorted(sorted_set, keys), len(sorted_set) - 1)
    return sorted_set[i] == keys
