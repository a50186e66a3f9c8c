"""Planar facades: building meshes split into planar polygons, outward normals, texture frames.

Stages, per building (``extract_facades``):
1. ``orient_faces``: consistent winding by a BFS over edge-adjacent triangles, then each
   edge-connected patch is turned outward by its signed volume relative to the reference point
   ``p = (centre x, centre y, min z)`` of its vertex-connected component (an open floor lies in
   p's plane and contributes nothing, so floorless LOD2 models orient right too).
2. ``planar_regions``: region growing over edge-adjacent triangles, seeds in triangle order.
3. ``Facade`` per region: area-weighted plane, kind, texture frame and size.

Topology helpers (``weld_vertices``, ``vertex_components``, ``triangle_vector_areas``) are also
used by ``formats/mesh.py``. Vertices are "welded" by exact coordinate equality for adjacency only:
buildings keep their vertex arrays as read.

Geometry is computed in building-local float64 coordinates (world minus the building's minimum
corner) so large projected coordinates (E ~ 5e5, N ~ 4e6) lose no precision; results are world.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .building import Building
from .topology import (
    cross3,
    csr,
    edge_components,
    gather_neighbours,
    orient_faces,
    orient_patches,
    sorted_isin,
    triangle_vector_areas,
    unique_sorted,
    weld_vertices,
)

#: Region growing: a triangle joins a plane if its normal is within this angle of the seed's (degrees)...
PLANE_ANGLE_TOLERANCE_DEG = 1.0
#: ... and each of its vertices is within this distance of the seed triangle's plane (metres).
PLANE_DISTANCE_TOLERANCE_M = 0.02
#: A facade whose normal is within this angle of horizontal is a wall (degrees).
WALL_MAX_TILT_DEG = 15.0
#: |n_z| above this: the facade is (near-)horizontal and its u axis is east (unitless).
HORIZONTAL_NORMAL_MIN_Z = 0.999
#: extent / texel_size within this of an integer counts as that integer: float noise must not add
#: a whole texel column (texels).
TEXEL_COUNT_SLACK = 1e-6
#: The facade kind of a city model's semantic surface type (CityJSON / CityGML, issue 13): the
#: type decides where present; a type not listed (ClosureSurface: a virtual surface, and unknown
#: ones) leaves it to the normal (facade_kind). OuterFloorSurface faces up (a balcony floor, seen
#: from the air like a roof), OuterCeilingSurface faces down (like a floor, not baked by default).
SEMANTIC_KIND = {"WallSurface": "wall", "RoofSurface": "roof", "GroundSurface": "floor",
                 "OuterFloorSurface": "roof", "OuterCeilingSurface": "floor"}
_EAST = np.array([1.0, 0.0, 0.0])
_UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class Facade:
    """One planar polygon of a building (a wall, a roof plane or a floor) and its texture frame.

    The texture is ``size = (width, height)`` texels of ``texel_size`` metres. Texel (row, col) has
    its centre at ``origin + (col + 0.5) * texel_size * u_axis + (height - row - 0.5) * texel_size * v_axis``
    (row 0 at the top, as in an image). u is horizontal (along the wall; along the slope's
    horizontal for roofs; east for flat roofs), v is up the facade, ``normal = u x v`` points out
    of the building.

    id : index of the facade in the scene (stable: buildings in order, then facades by first triangle).
    building : index into Scene.buildings.
    kind : "wall", "roof" or "floor".
    triangles : (k,) int64 indices into the building's faces.
    origin, u_axis, v_axis, normal : (3,) float64, world metres / unit vectors.
    area : polygon area, square metres."""

    id: int
    building: int
    kind: str
    triangles: np.ndarray
    normal: np.ndarray
    origin: np.ndarray
    u_axis: np.ndarray
    v_axis: np.ndarray
    size: tuple[int, int]
    texel_size: float
    area: float

    @property
    def width(self) -> int:
        return self.size[0]

    @property
    def height(self) -> int:
        return self.size[1]

    def texel_centres(self, relative_to: np.ndarray | None = None) -> np.ndarray:
        """Centres of all texels: (height, width, 3) float64, world metres (E, N, H).

        Entry [row, col] is ``origin + (col + 0.5) ts u + (height - row - 0.5) ts v`` (row 0 at
        the top). With ``relative_to`` ((3,) float64 world metres, e.g. the scene's local origin)
        the result is ``centre - relative_to``, subtracted before the sum so it stays exact."""
        w, h = self.size
        ts = self.texel_size
        base = self.origin if relative_to is None else self.origin - np.asarray(relative_to, np.float64)
        cols = (np.arange(w, dtype=np.float64) + 0.5) * ts           # (w,) metres along u
        ups = (h - np.arange(h, dtype=np.float64) - 0.5) * ts         # (h,) metres along v
        return (base[None, None, :] + cols[None, :, None] * self.u_axis[None, None, :]
                + ups[:, None, None] * self.v_axis[None, None, :])

    def texel_centres_at(self, flat: np.ndarray, relative_to: np.ndarray | None = None) -> np.ndarray:
        """``texel_centres(relative_to).reshape(-1, 3)[flat]`` without the whole grid: (n, 3)
        float64, the same values bit for bit (the same operations per texel). flat : (n,) int
        row-major texel indices."""
        w, h = self.size
        ts = self.texel_size
        base = self.origin if relative_to is None else self.origin - np.asarray(relative_to, np.float64)
        flat = np.asarray(flat, np.int64)
        cols = (flat % w + 0.5) * ts
        ups = (h - (flat // w).astype(np.float64) - 0.5) * ts
        return base[None, :] + cols[:, None] * self.u_axis[None, :] + ups[:, None] * self.v_axis[None, :]

    def world_to_texel(self, points: np.ndarray) -> np.ndarray:
        """Continuous texel coordinates of world points.

        points : (n, 3) float64 world metres (projected onto the facade plane along the normal).
        Returns (n, 2) float64 (col, row): texel (row, col) spans [col, col+1) x [row, row+1) and
        its centre is at (col + 0.5, row + 0.5); row grows downward (image convention)."""
        d = np.asarray(points, dtype=np.float64).reshape(-1, 3) - self.origin
        col = (d @ self.u_axis) / self.texel_size
        row = self.size[1] - (d @ self.v_axis) / self.texel_size
        return np.stack([col, row], axis=1)

    def polygon_outline(self, building: Building, faces: np.ndarray | None = None) -> list[np.ndarray]:
        """Boundary loops of the facade's polygon, each (k, 3) float64 world metres.

        Loops run counter-clockwise seen from outside (along the normal) for outer boundaries and
        clockwise for holes; the loop with the largest area comes first. ``faces`` ((m, 3) int64)
        are the building's outward faces from ``orient_faces`` (computed when omitted)."""
        if faces is None:
            faces = orient_faces(building)
        weld = weld_vertices(building.vertices)
        tri = faces[self.triangles]
        a = np.concatenate([tri[:, 0], tri[:, 1], tri[:, 2]])
        b = np.concatenate([tri[:, 1], tri[:, 2], tri[:, 0]])
        wa, wb = weld[a], weld[b]
        n = max(int(weld.max()) + 1, 1)
        fwd = wa * n + wb
        rev = wb * n + wa
        boundary = ~np.isin(fwd, rev)                 # directed edge without its twin: boundary
        nxt: dict[int, list[int]] = {}
        for s, t in zip(a[boundary].tolist(), b[boundary].tolist()):
            nxt.setdefault(int(weld[s]), []).append(t)
        loops = []
        while nxt:
            start = min(nxt)
            loop = [start]
            cur = start
            while True:
                outs = nxt.get(cur)
                if not outs:
                    break
                t = outs.pop(0)
                if not outs:
                    del nxt[cur]
                cur = int(weld[t])
                if cur == start:
                    break
                loop.append(cur)
            loops.append(building.vertices[np.array(loop)])
        loops.sort(key=lambda p: -abs(_loop_area(p, self.normal)))
        return loops


def _loop_area(points: np.ndarray, normal: np.ndarray) -> float:
    p = points - points[0]
    return float(0.5 * cross3(p, np.roll(p, -1, axis=0)).sum(axis=0) @ normal)


def planar_regions(local: np.ndarray, faces: np.ndarray, t1: np.ndarray, t2: np.ndarray,
                   group: np.ndarray | None = None) -> np.ndarray:
    """Region growing of planar facades over edge-adjacent triangles.

    local : (n, 3) float64 metres, faces : (m, 3) int64 outward triangles, (t1, t2) : pairs of
    triangles sharing an edge. A triangle joins the region of a seed (the lowest-index unassigned
    triangle) if its normal is within PLANE_ANGLE_TOLERANCE_DEG of the seed's and all its vertices
    are within PLANE_DISTANCE_TOLERANCE_M of the seed's plane. Returns (m,) int64 region label,
    numbered in the order of each region's smallest triangle index. group : (m,) int64 or None;
    triangles of different groups (a city model's semantic types) never share a region.

    Vectorised, with the result of the seed-by-seed definition above: two triangles whose
    normals differ by more than twice the angle tolerance can never be in one region (both
    would be within the tolerance of its seed), so the edges between them are cut and the
    components left are grown independently. A component whose every triangle passes its
    lowest triangle's test is one region; the others are grown in batches of seeds in index
    order (``_grow``)."""
    m = len(faces)
    if m == 0:
        return np.zeros(0, np.int64)
    vec = triangle_vector_areas(local, faces)
    normal = vec / np.linalg.norm(vec, axis=1)[:, None]
    centroid = local[faces].mean(axis=1)
    corners = local[faces]                                          # (m, 3, 3)
    cos_tol = math.cos(math.radians(PLANE_ANGLE_TOLERANCE_DEG))
    # margin: float rounding of the two seed tests must not let a cut edge into a region
    cos_cut = math.cos(math.radians(2.0 * PLANE_ANGLE_TOLERANCE_DEG) + 1e-6)
    t1 = np.asarray(t1, np.int64)
    t2 = np.asarray(t2, np.int64)
    keep = np.einsum("ij,ij->i", normal[t1], normal[t2]) >= cos_cut
    if group is not None:
        keep &= group[t1] == group[t2]
    comp = edge_components(m, t1[keep], t2[keep])
    n_comp = int(comp.max()) + 1
    seed_of = np.full(n_comp, m, np.int64)
    np.minimum.at(seed_of, comp, np.arange(m))
    s = seed_of[comp]

    def passes(tri: np.ndarray, seed: np.ndarray) -> np.ndarray:
        ns = normal[seed]
        d0 = np.einsum("ij,ij->i", centroid[seed], ns)
        ok = np.einsum("ij,ij->i", normal[tri], ns) > cos_tol
        dist = np.abs(np.einsum("ikj,ij->ik", corners[tri], ns) - d0[:, None]).max(axis=1)
        return ok & (dist < PLANE_DISTANCE_TOLERANCE_M)

    ok = passes(np.arange(m), s) | (s == np.arange(m))
    whole = np.ones(n_comp, bool)
    np.logical_and.at(whole, comp, ok)
    label = np.where(whole[comp], s, -1)                           # region = seed index for now
    rest = np.flatnonzero(label < 0)
    if len(rest):
        ptr, nbr, _ = csr(m, t1[keep], t2[keep], np.zeros(int(keep.sum()), np.int8))
        _grow(label, rest, ptr, nbr, passes)
    # number regions by their seed (= smallest triangle), as the seed-by-seed growth does
    seeds, inverse = np.unique(label, return_inverse=True)
    return inverse.reshape(-1).astype(np.int64)


#: seeds grown together in one batch of ``_grow`` (the first batch, and the least)
_GROW_BATCH = 64
#: (candidate, triangle) pairs a batch may reach; past this it starts again with a quarter of
#: the candidates (bounds memory and the cost of a batch on large, nearly planar regions)
_GROW_PAIRS = 1 << 21


def _grow(label: np.ndarray, todo: np.ndarray, ptr: np.ndarray, nbr: np.ndarray, passes) -> None:
    """Seed-by-seed region growing over the triangles ``todo`` (ascending; label -1), in place:
    label[t] = the region's seed, the result of taking seeds one at a time in index order.

    Each batch takes the next unassigned triangles as candidates c_0 < c_1 < ... and grows, for
    all at once, R(c): the triangles reachable from c through unassigned triangles that pass c's
    test (a breadth-first search of (candidate, triangle) pairs). Then, all at once: c_b is a seed
    unless R of an earlier seed holds it (resolved along the chains of such claims), and a
    triangle goes to the earliest seed whose R holds it. That is the one-at-a-time result as long
    as each seed's share stays connected to it; from the first seed whose share falls apart on,
    that seed keeps its connected part and the later candidates wait for the next batch."""
    m = len(label)
    batch = _GROW_BATCH
    cand_index = np.full(m, -1, np.int64)
    while True:
        todo = todo[label[todo] < 0]
        if not len(todo):
            return
        cand = todo[:batch]
        k = len(cand)
        # breadth-first search of (candidate b, triangle) pairs, keyed b * m + t
        pb = np.arange(k, dtype=np.int64)
        pt = cand.copy()
        seen = pb * m + pt
        fb, ft = pb, pt
        while len(ft) and (len(pb) <= _GROW_PAIRS or k == 1):
            entry, owner = gather_neighbours(ptr, ft)
            nb, nt = fb[owner], nbr[entry]
            free = label[nt] < 0
            key = unique_sorted(nb[free] * m + nt[free])
            key = key[~sorted_isin(key, seen)]
            nb, nt = key // m, key % m
            good = passes(nt, cand[nb])
            nb, nt = nb[good], nt[good]
            # two ascending runs: the stable sort (timsort) merges them in linear time
            seen = np.sort(np.concatenate([seen, nb * m + nt]), kind="stable")
            pb, pt = np.concatenate([pb, nb]), np.concatenate([pt, nt])
            fb, ft = nb, nt
        if len(ft):                        # too many pairs: try again with fewer candidates
            batch = max(1, k // 4)
            continue
        # claims: candidate b' < b whose R holds c_b
        cand_index[cand] = np.arange(k)
        ci = cand_index[pt]
        cl = (ci > pb)
        claimer, claimed = pb[cl], ci[cl]
        cand_index[cand] = -1
        # seed status, settled along the claim graph (a DAG: claimer < claimed) in topological
        # order: a candidate claimed by a seed is not one; one whose claimers all settled as
        # non-seeds is. Each step touches only the claims of the candidates it settled.
        order = np.argsort(claimer, kind="stable")
        claimer, claimed = claimer[order], claimed[order]
        cptr = np.searchsorted(claimer, np.arange(k + 1))
        unsettled = np.bincount(claimed, minlength=k)
        killed = np.zeros(k, bool)
        status = np.where(unsettled == 0, 1, 0)                         # 1 seed, 2 not, 0 open
        front = np.flatnonzero(status == 1)
        while len(front):
            entry, at = gather_neighbours(cptr, front)
            tgt = claimed[entry]
            killed[tgt[status[front[at]] == 1]] = True
            unsettled -= np.bincount(tgt, minlength=k)
            tgt = unique_sorted(tgt)
            new = tgt[(status[tgt] == 0) & (killed[tgt] | (unsettled[tgt] == 0))]
            status[new] = np.where(killed[new], 2, 1)
            front = new
        seed = status == 1
        sel = seed[pb]
        owner = np.full(m, k, np.int64)
        np.minimum.at(owner, pt[sel], pb[sel])
        tris = unique_sorted(pt[sel])
        own = owner[tris]
        # each seed's share must be connected to it: components over edges inside one share
        entry, at = gather_neighbours(ptr, tris)
        u = nbr[entry]
        same = owner[u] == own[at]
        local_u = np.searchsorted(tris, u[same])
        comp = edge_components(len(tris), at[same], local_u)
        seed_comp = comp[np.searchsorted(tris, cand[own])]
        broken = comp != seed_comp
        first_bad = int(own[broken].min()) if broken.any() else k
        accept_mask = (own < first_bad) | ((own == first_bad) & ~broken)
        tris, own = tris[accept_mask], own[accept_mask]
        label[tris] = cand[own]
        # next batch: about twice the seeds this one found (a candidate past them is mostly
        # claimed by one: growing its R(c) is wasted work)
        batch = int(np.clip(2 * len(unique_sorted(own)) + _GROW_BATCH, _GROW_BATCH, 1 << 16))


def texture_frame(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(u, v) unit axes of a facade with outward unit ``normal`` ((3,) float64), u x v = normal.

    u = normalize(z x n), horizontal; for (near-)horizontal facades (|n_z| > HORIZONTAL_NORMAL_MIN_Z)
    u = east projected into the plane. v = n x u (up the facade; north on a flat roof)."""
    u, v = texture_frames(np.asarray(normal, dtype=np.float64)[None, :])
    return u[0], v[0]


def texture_frames(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``texture_frame`` for (k, 3) float64 unit normals: (u, v), each (k, 3) float64."""
    n = np.asarray(normals, dtype=np.float64)
    flat = np.abs(n[:, 2]) > HORIZONTAL_NORMAL_MIN_Z
    u = np.column_stack([-n[:, 1], n[:, 0], np.zeros(len(n))])           # z x n
    u[flat] = _EAST - n[flat, 0:1] * n[flat]                              # east, in the plane
    u /= np.linalg.norm(u, axis=1)[:, None]
    v = cross3(n, u)
    return u, v / np.linalg.norm(v, axis=1)[:, None]


def facade_kind(normal: np.ndarray) -> str:
    """"wall" if the unit normal is within WALL_MAX_TILT_DEG of horizontal, else "roof" (up) or "floor"."""
    nz = float(normal[2])
    if abs(nz) < math.sin(math.radians(WALL_MAX_TILT_DEG)):
        return "wall"
    return "roof" if nz > 0 else "floor"


def extract_facades(buildings: list[Building], texel_size: float) -> list[Facade]:
    """Planar facades of all buildings, with outward normals and texture frames.

    buildings : as read (any winding). texel_size : metres per texel (> 0).
    Returns facades with ids 0..N-1: buildings in order, then each building's facades ordered by
    their smallest triangle index. Raises SceneError for a degenerate triangle."""
    ts = float(texel_size)
    if not (math.isfinite(ts) and ts > 0):
        raise ValueError(f"texel_size must be a positive number of metres, got {texel_size!r}")
    out: list[Facade] = []
    for bi, building in enumerate(buildings):
        if len(building.faces) == 0:
            continue
        faces, local, (t1, t2) = orient_patches(building)
        ref = np.asarray(building.vertices, np.float64).min(axis=0)
        semantic = _semantic_codes(building)
        label = planar_regions(local, faces, t1, t2, None if semantic is None else semantic[0])
        if semantic is not None:
            label = _whole_polygons(label, building.face_surface)
        k = int(label.max()) + 1
        vec = triangle_vector_areas(local, faces)
        area = np.linalg.norm(vec, axis=1)
        centroid = local[faces].mean(axis=1)
        # per region, vectorised: area-weighted plane, frame, extent over the region's corners
        nsum = np.column_stack([np.bincount(label, vec[:, i], k) for i in range(3)])
        normal = nsum / np.linalg.norm(nsum, axis=1)[:, None]
        a = np.bincount(label, area, k)
        c = np.column_stack([np.bincount(label, area * centroid[:, i], k) for i in range(3)]) / a[:, None]
        u, v = texture_frames(normal)
        corner_region = np.repeat(label, 3)
        d = local[faces.ravel()] - c[corner_region]
        du = np.einsum("ij,ij->i", d, u[corner_region])
        dv = np.einsum("ij,ij->i", d, v[corner_region])
        # extents per region by segment reductions (ufunc.at is ~10x slower; min/max are exact
        # in any order); every region has at least one triangle, so no segment is empty
        by_region = np.argsort(corner_region, kind="stable")
        starts = np.searchsorted(corner_region[by_region], np.arange(k))
        du_s, dv_s = du[by_region], dv[by_region]
        lo_u, hi_u = np.minimum.reduceat(du_s, starts), np.maximum.reduceat(du_s, starts)
        lo_v, hi_v = np.minimum.reduceat(dv_s, starts), np.maximum.reduceat(dv_s, starts)
        width = np.maximum(1, np.ceil((hi_u - lo_u) / ts - TEXEL_COUNT_SLACK)).astype(int)
        height = np.maximum(1, np.ceil((hi_v - lo_v) / ts - TEXEL_COUNT_SLACK)).astype(int)
        origin = ref + (c + lo_u[:, None] * u + lo_v[:, None] * v)
        order = np.argsort(label, kind="stable").astype(np.int64)
        bounds = np.searchsorted(label[order], np.arange(k + 1))
        # the per-facade values as Python lists and rows first: the loop only builds the objects
        nz = normal[:, 2]
        kinds = np.where(np.abs(nz) < math.sin(math.radians(WALL_MAX_TILT_DEG)), "wall",
                         np.where(nz > 0, "roof", "floor")).tolist()       # facade_kind, vectorised
        if semantic is not None:                  # the city model's semantic type decides where given
            first = np.full(k, len(label), np.int64)
            np.minimum.at(first, label, np.arange(len(label)))
            given = [semantic[1][c] for c in semantic[0][first].tolist()]
            kinds = [g or kd for g, kd in zip(given, kinds)]
        tris = np.split(order, bounds[1:-1])
        normals, origins, us, vs = list(normal.copy()), list(origin), list(u.copy()), list(v.copy())
        sizes = list(zip(width.tolist(), height.tolist()))
        areas = a.tolist()
        for r in range(k):
            out.append(Facade(id=len(out), building=bi, kind=kinds[r], triangles=tris[r], normal=normals[r],
                              origin=origins[r], u_axis=us[r], v_axis=vs[r], size=sizes[r],
                              texel_size=ts, area=areas[r]))
    return out


def _semantic_codes(building: Building) -> tuple[np.ndarray, list] | None:
    """A city-model building's semantic type per triangle as (m,) int64 codes and the facade kind
    of each code (SEMANTIC_KIND; None: by the normal); None for mesh buildings (no surfaces)."""
    if building.face_surface is None or not building.surfaces:
        return None
    names = sorted({s.semantic or "" for s in building.surfaces})
    code_of = {n: i for i, n in enumerate(names)}
    per_surface = np.array([code_of[s.semantic or ""] for s in building.surfaces], np.int64)
    return per_surface[np.asarray(building.face_surface, np.int64)], [SEMANTIC_KIND.get(n) for n in names]


def _whole_polygons(label: np.ndarray, face_surface: np.ndarray) -> np.ndarray:
    """Region labels merged so that all triangles of one source polygon share a region (a
    non-planar polygon's triangles may fall in several planar regions; its texture coordinates
    are one chart's), renumbered by each region's smallest triangle as planar_regions does."""
    fs = np.asarray(face_surface, np.int64)
    first = np.full(int(fs.max()) + 1, len(label), np.int64)
    np.minimum.at(first, fs, np.arange(len(label)))
    a, b = label, label[first[fs]]
    if np.array_equal(a, b):
        return label
    comp = edge_components(int(label.max()) + 1, a, b)      # numbered by smallest label = smallest triangle
    return comp[label].astype(np.int64)


#: a triangle whose bounding box has this many texels is rasterised on its own by ``texel_masks``
MASK_BIG_TEXELS = 4096
#: texels (triangle bounding-box texels) rasterised per batch by ``texel_masks`` (bounds memory)
MASK_BATCH_TEXELS = 1 << 22


def texel_masks(facades: list[Facade], vertices: list[np.ndarray], faces: list[np.ndarray]) -> list[np.ndarray]:
    """(h, w) bool per facade: texels whose centre lies inside one of the facade's triangles
    (edges included, 1e-9 texel slack) — ``pipeline.texel_mask`` of every facade, all triangles
    rasterised together (no per-triangle Python), with the same arithmetic, so the same masks.

    vertices[b], faces[b] : building b's (n, 3) float64 world vertices and (m, 3) int64 outward
    faces (``orient_faces``), indexed by ``Facade.building``."""
    masks = [np.zeros((f.size[1], f.size[0]), bool) for f in facades]
    if not facades:
        return masks
    # per facade (not per triangle): the triangles' corners in texel coordinates
    tri = [f.world_to_texel(vertices[f.building][faces[f.building][f.triangles]].reshape(-1, 3)).reshape(-1, 3, 2)
           for f in facades]
    owner = np.repeat(np.arange(len(facades)), [len(t) for t in tri])
    tri = np.concatenate(tri)
    w = np.array([f.size[0] for f in facades], np.int64)[owner]
    h = np.array([f.size[1] for f in facades], np.int64)[owner]
    lo = np.floor(tri.min(axis=1)).astype(np.int64)
    hi = np.ceil(tri.max(axis=1)).astype(np.int64)
    c0, r0 = np.maximum(lo[:, 0], 0), np.maximum(lo[:, 1], 0)
    c1, r1 = np.minimum(hi[:, 0], w), np.minimum(hi[:, 1], h)
    bw, bh = np.maximum(c1 - c0, 0), np.maximum(r1 - r0, 0)
    area = bw * bh
    offsets = np.cumsum([0] + [mk.size for mk in masks])
    flat = np.zeros(int(offsets[-1]), bool)
    base = offsets[:-1][owner]
    # a triangle covering many texels is rasterised alone, broadcast over its box (the Python
    # overhead is then per MASK_BIG_TEXELS texels or more, not per triangle); the many small
    # ones together, in batches
    for i in np.flatnonzero(area >= MASK_BIG_TEXELS).tolist():
        cc, rr = np.meshgrid(np.arange(c0[i], c1[i]) + 0.5, np.arange(r0[i], r1[i]) + 0.5)
        p = tri[i]
        d = [(p[(j + 1) % 3, 0] - p[j, 0]) * (rr - p[j, 1]) - (p[(j + 1) % 3, 1] - p[j, 1]) * (cc - p[j, 0])
             for j in range(3)]
        eps = 1e-9
        inside = (((d[0] >= -eps) & (d[1] >= -eps) & (d[2] >= -eps))
                  | ((d[0] <= eps) & (d[1] <= eps) & (d[2] <= eps)))
        o = owner[i]
        masks[o][r0[i]:r1[i], c0[i]:c1[i]] |= inside
    todo = np.flatnonzero((area > 0) & (area < MASK_BIG_TEXELS))
    cum = np.cumsum(area[todo])
    start = 0
    while start < len(todo):
        stop = max(start + 1, int(np.searchsorted(cum, cum[start] - area[todo[start]] + MASK_BATCH_TEXELS, "right")))
        sel = todo[start:stop]
        start = stop
        n = area[sel]
        t = np.repeat(np.arange(len(sel)), n)
        k = np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)
        col = c0[sel][t] + k % bw[sel][t]
        row = r0[sel][t] + k // bw[sel][t]
        cc, rr = col + 0.5, row + 0.5
        p = tri[sel][t]                                               # (texels, 3, 2)
        d = [(p[:, (i + 1) % 3, 0] - p[:, i, 0]) * (rr - p[:, i, 1])
             - (p[:, (i + 1) % 3, 1] - p[:, i, 1]) * (cc - p[:, i, 0]) for i in range(3)]
        eps = 1e-9
        inside = (((d[0] >= -eps) & (d[1] >= -eps) & (d[2] >= -eps))
                  | ((d[0] <= eps) & (d[1] <= eps) & (d[2] <= eps)))
        flat[(base[sel][t] + row * w[sel][t] + col)[inside]] = True
    for i, mk in enumerate(masks):
        mk |= flat[offsets[i]:offsets[i + 1]].reshape(mk.shape)
    return masks
