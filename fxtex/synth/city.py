"""The synthetic city's geometry: buildings, their styles (materials), the ground and occluders.

Takes a ``SynthSpec``; gives ``_make_city(spec, step_factor, tower_drop) -> _City`` (buildings as
closed polygon meshes in world metres, with a style dict each), ``_make_occluders(spec, city)``
(trees and cars: in the photos and the visibility oracle, never in buildings.obj or the texture
truth), ``_far_ground(city)`` and the planar-polygon helpers the textures and the truth share
(``_frame``, ``_newell``, ``_inside_2d``, ``_edge_distance``).

The city: a grid of blocks, one building per lot, flat / gable / hip roofs and at least one
L-shaped footprint, heights 8-40 m across narrow streets (8-12 m), so neighbours occlude each
other. Every polygon is listed with outward winding, fan-safe from its first vertex (L outlines
start at the reflex corner); scene_files writes some of them reversed or triangulated."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .spec import SynthSpec, _rng

#: eaves of gable and hip roofs stay at or below this height above the ground (metres).
PITCHED_EAVE_MAX_M = 30.0
#: the far ground plane: a square of this half side around the city centre (metres).
GROUND_FAR_HALF_EXTENT_M = 2500.0


@dataclass
class _Poly:
    verts: list[int]   # building-vertex indices, outward (counter-clockwise seen from outside); fan-safe from verts[0]
    kind: str          # "wall", "roof", "floor"
    concave: bool = False


@dataclass
class _Building:
    name: str
    shape: str                 # "flat", "L", "gable", "hip"
    vertices: np.ndarray       # (k, 3) float64 world metres
    polys: list[_Poly]
    ground_z: float
    eave_z: float
    top_z: float
    style: dict


@dataclass
class _City:
    buildings: list[_Building]
    centre: np.ndarray          # (3,) float64 world: grid centre on the ground
    rotation: np.ndarray        # (2, 2) city frame (a, b) -> world (E, N)
    ground_z: float
    origin: np.ndarray          # (3,) float64 local origin for GL (rounded centre)
    lots: list[tuple[float, float, float, float]]   # (a0, a1, b0, b1) city frame
    grid: tuple[float, float, float, float]         # outer lot bounds (a0, a1, b0, b1)
    streets_a: list[float]      # a of the street centres between columns (and around)
    streets_b: list[float]
    radius: float               # horizontal radius of the built area

    def to_world(self, ab: np.ndarray, z) -> np.ndarray:
        ab = np.asarray(ab, dtype=np.float64).reshape(-1, 2)
        xy = self.centre[:2] + ab @ self.rotation.T
        zz = np.broadcast_to(np.asarray(z, dtype=np.float64), (len(ab),))
        return np.column_stack([xy, zz])


def _make_city(spec: SynthSpec, step_factor: float = 1.0, tower_drop: float = 0.0) -> _City:
    rng = _rng(spec.seed, 1)
    n = spec.n_buildings
    cols = int(math.ceil(math.sqrt(n)))
    rows = int(math.ceil(n / cols))
    lot_w = rng.uniform(18.0, 26.0, cols)
    lot_d = rng.uniform(16.0, 24.0, rows)
    gap_a = rng.uniform(8.0, 12.0, max(cols - 1, 0))
    gap_b = rng.uniform(8.0, 12.0, max(rows - 1, 0))
    a_edges = [0.0]
    for c in range(cols):
        a_edges.append(a_edges[-1] + lot_w[c])
        if c < cols - 1:
            a_edges.append(a_edges[-1] + gap_a[c])
    b_edges = [0.0]
    for r in range(rows):
        b_edges.append(b_edges[-1] + lot_d[r])
        if r < rows - 1:
            b_edges.append(b_edges[-1] + gap_b[r])
    a_mid, b_mid = a_edges[-1] / 2, b_edges[-1] / 2
    a_edges = [x - a_mid for x in a_edges]
    b_edges = [x - b_mid for x in b_edges]
    lots = [(a_edges[2 * c], a_edges[2 * c + 1], b_edges[2 * r], b_edges[2 * r + 1]) for r in range(rows) for c in range(cols)][:n]
    cells = [(r, c) for r in range(rows) for c in range(cols)][:n]

    ring = 10.0  # street around the grid
    streets_a = [a_edges[0] - ring / 2] + [(a_edges[2 * c + 1] + a_edges[2 * c + 2]) / 2 for c in range(cols - 1)] + [a_edges[-1] + ring / 2]
    streets_b = [b_edges[0] - ring / 2] + [(b_edges[2 * r + 1] + b_edges[2 * r + 2]) / 2 for r in range(rows - 1)] + [b_edges[-1] + ring / 2]

    # shapes: every kind at least once (when there are enough lots), the rest drawn
    required = ["L", "gable", "hip", "flat"][: min(n, 4)]
    shapes = required + list(rng.choice(["flat", "flat", "gable", "hip", "L"], size=n - len(required)))
    shapes = [str(s) for s in rng.permutation(shapes)]

    # heights: a corner lot holds a tower and wall tops (eaves) fall by about step_factor times
    # the street width per lot away from it, so that facing walls keep a band the 45-degree views
    # see over the neighbour (write_synthetic_scene lowers step_factor until every wall is seen twice)
    corner_lots = [i for i, (r, c) in enumerate(cells) if r in (0, rows - 1) and c in (0, cols - 1)]
    tower = int(corner_lots[int(rng.integers(len(corner_lots)))])
    if shapes[tower] not in ("flat", "L"):
        j = next((i for i, s in enumerate(shapes) if s in ("flat", "L")), tower)
        shapes[tower], shapes[j] = shapes[j], shapes[tower]
    rise = [float(rng.uniform(3.0, 6.0)) if s in ("gable", "hip") else 0.0 for s in shapes]
    jitter = rng.uniform(-0.25, 0.25, n)
    tower_eave = float(rng.uniform(36.0, 40.0)) - tower_drop
    mean_gap = float(np.mean(np.concatenate([gap_a, gap_b, [10.0]])))
    top = []
    for i in range(n):
        k = abs(cells[i][0] - cells[tower][0]) + abs(cells[i][1] - cells[tower][1])
        eave = tower_eave - (k + jitter[i] * (k > 0)) * step_factor * mean_gap
        eave = min(max(eave, 8.0), 40.0 if shapes[i] in ("flat", "L") else PITCHED_EAVE_MAX_M)
        top.append(eave + rise[i])

    theta = math.radians(spec.city_rotation_deg)
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    centre = np.array(spec.origin, dtype=np.float64) + np.array([rng.uniform(150.0, 850.0), rng.uniform(150.0, 850.0), 0.0])
    ground_z = float(spec.origin[2] + rng.uniform(0.1, 0.9))
    centre[2] = ground_z
    origin = np.round(centre)
    city = _City([], centre, rot, ground_z, origin, lots, (a_edges[0], a_edges[-1], b_edges[0], b_edges[-1]),
                 streets_a, streets_b, 0.0)

    for i in range(n):
        a0, a1, b0, b1 = lots[i]
        sb = rng.uniform(0.0, 1.5, 4)
        fp = (a0 + sb[0], a1 - sb[1], b0 + sb[2], b1 - sb[3])
        style = _building_style(rng, shapes[i])
        city.buildings.append(_make_building(city, f"building_{i:03d}", shapes[i], fp, top[i], rise[i], style, rng))
    xy = np.concatenate([b.vertices[:, :2] for b in city.buildings]) - centre[:2]
    city.radius = float(np.max(np.hypot(xy[:, 0], xy[:, 1])))
    return city


def _make_building(city: _City, name: str, shape: str, fp, top: float, rise: float, style: dict, rng) -> _Building:
    x0, x1, y0, y1 = fp
    g = city.ground_z
    if shape in ("flat", "L"):
        if shape == "flat":
            outline = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
            concave = False
        else:
            outline = _l_outline(fp, int(rng.integers(4)), rng.uniform(0.4, 0.55), rng.uniform(0.4, 0.55))
            concave = True
        V, polys = _prism(outline, concave)
        Z = np.where(np.arange(len(V)) < len(outline), g, g + top)
        verts = city.to_world(V, Z)
        return _Building(name, shape, verts, polys, g, g + top, g + top, style)

    along_a = (x1 - x0) >= (y1 - y0)
    ctr = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
    L, W = ((x1 - x0) / 2, (y1 - y0) / 2) if along_a else ((y1 - y0) / 2, (x1 - x0) / 2)
    e = np.array([1.0, 0.0]) if along_a else np.array([0.0, 1.0])
    f = np.array([-e[1], e[0]])
    if shape == "hip" and L - W < 2.0:
        W = L - 2.0  # a hip roof needs a ridge; narrow the building
    rise = float(min(rise, 0.9 * W, top - 8.0))
    eave = top - rise
    corners = np.array([ctr - L * e - W * f, ctr + L * e - W * f, ctr + L * e + W * f, ctr - L * e + W * f])
    inset = W if shape == "hip" else 0.0
    ridge = np.array([ctr - (L - inset) * e, ctr + (L - inset) * e])
    ab = np.concatenate([corners, corners, ridge])
    Z = np.array([g] * 4 + [g + eave] * 4 + [g + top] * 2)
    verts = city.to_world(ab, Z)
    P = _Poly
    polys = [P([3, 2, 1, 0], "floor"), P([0, 1, 5, 4], "wall"), P([2, 3, 7, 6], "wall")]
    if shape == "gable":
        polys += [P([1, 2, 6, 9, 5], "wall"), P([3, 0, 4, 8, 7], "wall"), P([4, 5, 9, 8], "roof"), P([6, 7, 8, 9], "roof")]
    else:
        polys += [P([1, 2, 6, 5], "wall"), P([3, 0, 4, 7], "wall"), P([4, 5, 9, 8], "roof"), P([6, 7, 8, 9], "roof"),
                  P([5, 6, 9], "roof"), P([7, 4, 8], "roof")]
    return _Building(name, shape, verts, polys, g, g + eave, g + top, style)


def _l_outline(fp, corner: int, fa: float, fb: float) -> np.ndarray:
    """Rectangle minus one corner quadrant, counter-clockwise, starting at the reflex corner
    (a fan from there is a valid triangulation)."""
    x0, x1, y0, y1 = fp
    P = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    k = corner
    prev, cur, nxt, opp = P[(k - 1) % 4], P[k], P[(k + 1) % 4], P[(k + 2) % 4]
    A = cur + (prev - cur) * (fa if k % 2 else fb)    # on edge prev -> cur
    B = cur + (nxt - cur) * (fb if k % 2 else fa)     # on edge cur -> nxt
    Q = A + B - cur
    return np.array([Q, B, nxt, opp, prev, A])


def _prism(outline: np.ndarray, concave: bool):
    """Vertices (2k, 2) (bottom ring then top ring) and polygons of a vertical prism."""
    k = len(outline)
    V = np.concatenate([outline, outline])
    polys = [_Poly(list(range(k, 2 * k)), "roof", concave), _Poly([0] + list(range(k - 1, 0, -1)), "floor", concave)]
    for i in range(k):
        j = (i + 1) % k
        polys.append(_Poly([i, j, j + k, i + k], "wall"))
    return V, polys


def _newell(P: np.ndarray) -> np.ndarray:
    """Unit normal of a planar polygon (k, 3), right-handed with its vertex order."""
    P = P - P.mean(axis=0)
    Q = np.roll(P, -1, axis=0)
    n = np.array([np.sum((P[:, 1] - Q[:, 1]) * (P[:, 2] + Q[:, 2])),
                  np.sum((P[:, 2] - Q[:, 2]) * (P[:, 0] + Q[:, 0])),
                  np.sum((P[:, 0] - Q[:, 0]) * (P[:, 1] + Q[:, 1]))])
    return n / np.linalg.norm(n)


def _frame(P: np.ndarray, ts: float, margin_texels: int = 2):
    """Texture frame of a planar polygon: origin, u, v, normal, (w, h), polygon in texture metres."""
    n = _newell(P)
    u = np.cross([0.0, 0.0, 1.0], n)
    if np.linalg.norm(u) < 1e-9:
        u = np.array([1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(n, u)
    v /= np.linalg.norm(v)
    rel = P - P[0]
    pu, pv = rel @ u, rel @ v
    m = margin_texels * ts
    umin, vmin = pu.min() - m, pv.min() - m
    w = int(math.ceil((pu.max() + m - umin) / ts))
    h = int(math.ceil((pv.max() + m - vmin) / ts))
    origin = P[0] + umin * u + vmin * v
    poly2d = np.column_stack([pu - umin, pv - vmin])
    return origin, u, v, n, (w, h), poly2d


def _inside_2d(x: np.ndarray, y: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon test; x, y broadcast, poly (k, 2)."""
    inside = np.zeros(np.broadcast(x, y).shape, dtype=bool)
    k = len(poly)
    for i in range(k):
        xa, ya = poly[i]
        xb, yb = poly[(i + 1) % k]
        if ya == yb:
            continue
        cond = (ya > y) != (yb > y)
        xc = xa + (y - ya) * (xb - xa) / (yb - ya)
        inside ^= cond & (x < xc)
    return inside


def _edge_distance(x: np.ndarray, y: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance to the polygon's outline; x, y broadcast, poly (k, 2)."""
    d = np.full(np.broadcast(x, y).shape, np.inf)
    k = len(poly)
    for i in range(k):
        a, b = poly[i], poly[(i + 1) % k]
        ab = b - a
        t = np.clip(((x - a[0]) * ab[0] + (y - a[1]) * ab[1]) / float(ab @ ab), 0.0, 1.0)
        d = np.minimum(d, np.hypot(x - a[0] - t * ab[0], y - a[1] - t * ab[1]))
    return d


# --------------------------------------------------------------------------------------------
# Building styles (the materials the procedural textures paint with)
# --------------------------------------------------------------------------------------------
_FACADE_RGB = [(200, 180, 150), (215, 200, 170), (172, 164, 154), (160, 88, 66), (192, 152, 108),
               (150, 168, 182), (224, 218, 202), (142, 120, 98)]
_FRAME_RGB = [(236, 236, 230), (62, 62, 64), (112, 78, 52)]
_DOOR_RGB = [(92, 56, 36), (42, 72, 52), (122, 34, 32), (52, 52, 62)]
_PITCHED_RGB = [(168, 76, 54), (132, 72, 52), (78, 82, 92), (104, 62, 46)]
_FLAT_RGB = [(142, 142, 136), (122, 126, 132), (160, 154, 144)]


def _pick(rng, palette, jitter=10.0) -> np.ndarray:
    base = np.array(palette[int(rng.integers(len(palette)))], dtype=np.float32)
    return np.clip(base + rng.uniform(-jitter, jitter, 3), 0, 255).astype(np.float32)


def _building_style(rng, shape: str) -> dict:
    return dict(
        facade=_pick(rng, _FACADE_RGB), frame=_pick(rng, _FRAME_RGB, 6), door=_pick(rng, _DOOR_RGB, 8),
        glass=np.array([44, 58, 74], np.float32) + rng.uniform(-8, 8, 3).astype(np.float32),
        roof=_pick(rng, _PITCHED_RGB if shape in ("gable", "hip") else _FLAT_RGB, 8),
        course_m=float(rng.uniform(0.25, 0.4)), block_m=float(rng.uniform(0.45, 0.9)),
        window_w=float(rng.uniform(1.0, 1.4)), window_h=float(rng.uniform(1.3, 1.7)),
        pitch=float(rng.uniform(2.6, 3.6)), tile_row=float(rng.uniform(0.3, 0.4)), tile_w=float(rng.uniform(0.25, 0.35)),
    )


# --------------------------------------------------------------------------------------------
# Occluders (photos and visibility oracle only)
# --------------------------------------------------------------------------------------------
def _icosahedron():
    t = (1.0 + 5 ** 0.5) / 2
    V = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
                  [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], dtype=np.float64)
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    F = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6],
                  [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
                  [8, 6, 7], [9, 8, 1]])
    return V, F


def _box(c: np.ndarray, half: np.ndarray, axis_a: np.ndarray):
    """Closed box: centre c (3,), half sizes (3,) along (axis_a, axis_b, z)."""
    axis_a = np.array([axis_a[0], axis_a[1], 0.0])
    axis_b = np.array([-axis_a[1], axis_a[0], 0.0])
    z = np.array([0.0, 0.0, 1.0])
    s = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1], [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=np.float64)
    V = c + (s[:, :1] * half[0]) * axis_a + (s[:, 1:2] * half[1]) * axis_b + (s[:, 2:] * half[2]) * z
    F = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6],
                  [3, 0, 4], [3, 4, 7]])
    return V, F


def _make_occluders(spec: SynthSpec, city: _City) -> list[dict]:
    """Trees on the sidewalks and cars on the streets: {"kind", "vertices" (k,3) world, "triangles" (t,3), "texture"}."""
    rng = _rng(spec.seed, 4)
    out = []
    a0, a1, b0, b1 = city.grid
    ax = city.rotation[:, 0]
    ay = city.rotation[:, 1]
    for i in range(spec.occluders):
        along_a = bool(rng.random() < 0.5)
        streets = city.streets_b if along_a else city.streets_a
        s = float(streets[int(rng.integers(len(streets)))])
        t = float(rng.uniform(a0, a1) if along_a else rng.uniform(b0, b1))
        is_tree = (i % 3) != 2
        side = 1.0 if rng.random() < 0.5 else -1.0
        off = side * (3.2 if is_tree else 1.6)
        ab = np.array([t, s + off]) if along_a else np.array([s + off, t])
        base = city.to_world(ab, city.ground_z)[0]
        if is_tree:
            r = float(rng.uniform(1.4, 1.9))
            Vi, Fi = _icosahedron()
            crown = base + Vi * np.array([r, r, 1.25 * r]) + np.array([0.0, 0.0, rng.uniform(4.2, 5.2)])
            Vt, Ft = _box(base + np.array([0.0, 0.0, 1.6]), np.array([0.18, 0.18, 1.6]), ax)
            out.append(dict(kind="tree_crown", vertices=crown, triangles=Fi, texture="foliage"))
            out.append(dict(kind="tree_trunk", vertices=Vt, triangles=Ft, texture="bark"))
        else:
            d = ax if along_a else ay
            Vc, Fc = _box(base + np.array([0.0, 0.0, 0.75]), np.array([2.2, 0.9, 0.75]), d)
            out.append(dict(kind="car", vertices=Vc, triangles=Fc, texture=f"car{int(rng.integers(4))}"))
    return out


def _far_ground(city: _City) -> np.ndarray:
    R, c, z = GROUND_FAR_HALF_EXTENT_M, city.centre, city.ground_z
    return np.array([[c[0] - R, c[1] - R, z], [c[0] + R, c[1] - R, z], [c[0] + R, c[1] + R, z], [c[0] - R, c[1] + R, z]])
