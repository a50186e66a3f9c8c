"""Small building meshes for tests, with their true facade counts and areas.

Each maker returns a ``MeshCase``: vertices (n, 3) float64 world metres at ``origin``, outward
counter-clockwise polygons, their fan triangulation (every polygon here is star-shaped from its
first corner), and what a correct facade extraction must find. Reuse freely.

    case = l_shape(origin=(500000.0, 4400000.0, 30.0), roof="hipped")
    building = case.building()                   # fxtex.scene.Building
    text = obj_text([case, box(...)])            # OBJ with one `o` per case
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fxtex.scene.load import Building

LARGE_ORIGIN = (500000.0, 4400000.0, 0.0)   # a realistic projected origin (E, N, H), metres


@dataclass(frozen=True)
class MeshCase:
    """vertices (n, 3) float64 world metres; polygons: outward (CCW seen from outside) corner
    index tuples; faces (m, 3) int64 fan triangles of the polygons, in polygon order; face_polygon
    (m,) polygon of each triangle; expected counts and areas (square metres), volume (m³)."""

    name: str
    vertices: np.ndarray
    polygons: tuple[tuple[int, ...], ...]
    walls: int
    roofs: int
    floors: int
    wall_area: float
    roof_area: float
    floor_area: float
    volume: float

    @property
    def faces(self) -> np.ndarray:
        return fan(self.polygons)

    @property
    def face_polygon(self) -> np.ndarray:
        return np.repeat(np.arange(len(self.polygons)), [len(p) - 2 for p in self.polygons])

    def building(self, faces: np.ndarray | None = None, name: str | None = None) -> Building:
        f = self.faces if faces is None else np.asarray(faces, np.int64)
        return Building(name=name or self.name, vertices=self.vertices.copy(), faces=f, source=f"test: {self.name}")


def fan(polygons) -> np.ndarray:
    """(m, 3) int64 fan triangles (first corner, i, i+1) of each polygon, in polygon order."""
    return np.array([(p[0], p[i], p[i + 1]) for p in polygons for i in range(1, len(p) - 1)],
                    dtype=np.int64).reshape(-1, 3)


def flip_some(faces: np.ndarray, fraction: float = 0.1, seed: int = 0) -> np.ndarray:
    """A copy of faces with a seeded random ``fraction`` of triangles reversed (at least one)."""
    rng = np.random.default_rng(seed)
    out = np.array(faces, dtype=np.int64, copy=True)
    k = max(1, round(fraction * len(out)))
    pick = rng.choice(len(out), size=k, replace=False)
    out[pick] = out[pick, ::-1]
    return out


def invert(faces: np.ndarray) -> np.ndarray:
    """All triangles reversed (a wholly inside-out mesh)."""
    return np.array(faces, dtype=np.int64)[:, ::-1].copy()


def obj_text(cases, names=None, float_format: str = "{!r}") -> str:
    """OBJ text with one ``o NAME`` per case, its vertices and its (untriangulated) polygons."""
    lines, base = [], 0
    for i, case in enumerate(cases):
        lines.append(f"o {names[i] if names else case.name}")
        for x, y, z in case.vertices.tolist():
            lines.append("v " + " ".join(float_format.format(c) for c in (x, y, z)))
        for p in case.polygons:
            lines.append("f " + " ".join(str(base + j + 1) for j in p))
        base += len(case.vertices)
    return "\n".join(lines) + "\n"


def _prism(footprint, height, origin, floor):
    """Vertical walls on a CCW footprint (k, 2) from z=0 to z=height: vertices and wall polygons.
    Vertices 0..k-1 bottom, k..2k-1 top."""
    fp = np.asarray(footprint, dtype=np.float64)
    k = len(fp)
    o = np.asarray(origin, dtype=np.float64)
    verts = [o + (x, y, 0.0) for x, y in fp] + [o + (x, y, height) for x, y in fp]
    walls = [(i, (i + 1) % k, k + (i + 1) % k, k + i) for i in range(k)]
    floor_poly = [(0,) + tuple(range(k - 1, 0, -1))] if floor else []   # fan from corner 0
    return verts, walls, floor_poly


def _shoelace(fp) -> float:
    fp = np.asarray(fp, dtype=np.float64)
    x, y = fp[:, 0], fp[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _perimeter(fp) -> float:
    fp = np.asarray(fp, dtype=np.float64)
    return float(np.linalg.norm(np.roll(fp, -1, axis=0) - fp, axis=1).sum())


def box(origin=(0.0, 0.0, 0.0), size=(10.0, 6.0, 8.0), floor: bool = True) -> MeshCase:
    """An axis-aligned box with its minimum corner at origin: 4 walls, 1 flat roof, 1 floor."""
    dx, dy, h = size
    fp = [(0, 0), (dx, 0), (dx, dy), (0, dy)]
    verts, walls, fl = _prism(fp, h, origin, floor)
    roof = [(4, 5, 6, 7)]
    return MeshCase("box", np.array(verts), tuple(walls + roof + fl), 4, 1, int(floor),
                    2 * (dx + dy) * h, dx * dy, dx * dy if floor else 0.0, dx * dy * h)


L_FOOTPRINT = ((0.0, 0.0), (20.0, 0.0), (20.0, 8.0), (8.0, 8.0), (8.0, 20.0), (0.0, 20.0))


def l_shape(origin=(0.0, 0.0, 0.0), height: float = 9.0, roof: str = "flat", pitch_deg: float = 30.0,
            floor: bool = True) -> MeshCase:
    """An L-shaped building (footprint L_FOOTPRINT, 6 corners, arms 8 m wide) with walls up to
    ``height``: a flat roof (1 plane) or a hipped roof of ``pitch_deg`` (6 planes, ridges 4 m in
    from the eaves, meeting over (4, 4) with a valley to the inner corner)."""
    fp = L_FOOTPRINT
    verts, walls, fl = _prism(fp, height, origin, floor)
    foot = _shoelace(fp)
    wall_area = _perimeter(fp) * height
    if roof == "flat":
        roofs = [(6, 7, 8, 9, 10, 11)]       # star-shaped from corner (0, 0): a valid fan
        return MeshCase("l_flat", np.array(verts), tuple(walls + roofs + fl), 6, 1, int(floor),
                        wall_area, foot, foot if floor else 0.0, foot * height)
    if roof != "hipped":
        raise ValueError(f"roof must be 'flat' or 'hipped', got {roof!r}")
    t = math.tan(math.radians(pitch_deg))
    rise = 4.0 * t
    o = np.asarray(origin, dtype=np.float64)
    verts += [o + (4.0, 4.0, height + rise), o + (16.0, 4.0, height + rise), o + (4.0, 16.0, height + rise)]
    R1, R2, R3 = 12, 13, 14
    A = [6, 7, 8, 9, 10, 11]
    roofs = [(A[0], A[1], R2, R1), (A[1], A[2], R2), (A[2], A[3], R1, R2),
             (A[3], A[4], R3, R1), (A[4], A[5], R3), (A[5], A[0], R1, R3)]
    roof_area = foot / math.cos(math.radians(pitch_deg))
    # roof volume: integral of height above the eaves = sum over planes of (projected area x mean rise)
    roof_volume = _roof_volume(np.array(verts), roofs, height + o[2])
    return MeshCase("l_hipped", np.array(verts), tuple(walls + roofs + fl), 6, 6, int(floor),
                    wall_area, roof_area, foot if floor else 0.0, foot * height + roof_volume)


def _roof_volume(verts, roofs, eave_z) -> float:
    """Volume between the eave plane and roof polygons (divergence theorem on the prism cap)."""
    vol = 0.0
    for p in roofs:
        pts = verts[list(p)]
        for i in range(1, len(p) - 1):
            a, b, c = pts[0], pts[i], pts[i + 1]
            proj = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
            vol += proj * ((a[2] + b[2] + c[2]) / 3.0 - eave_z)
    return vol


def gable_house(origin=(0.0, 0.0, 0.0), size=(12.0, 8.0, 6.0), ridge: float = 3.0,
                floor: bool = True) -> MeshCase:
    """A box of size (dx, dy, eave height) with a gable roof whose ridge runs along x at y = dy/2,
    ``ridge`` metres above the eaves: 4 walls (two of them pentagons with the gable), 2 roof planes."""
    dx, dy, h = size
    o = np.asarray(origin, dtype=np.float64)
    fp = [(0, 0), (dx, 0), (dx, dy), (0, dy)]
    verts, _, fl = _prism(fp, h, origin, floor)
    verts += [o + (0.0, dy / 2, h + ridge), o + (dx, dy / 2, h + ridge)]   # 8 west ridge end, 9 east
    walls = [(0, 1, 5, 4), (1, 2, 6, 9, 5), (2, 3, 7, 6), (3, 0, 4, 8, 7)]
    roofs = [(4, 5, 9, 8), (6, 7, 8, 9)]
    slope = math.hypot(dy / 2, ridge)
    wall_area = 2 * (dx + dy) * h + dy * ridge
    return MeshCase("gable", np.array(verts), tuple(walls + roofs + fl), 4, 2, int(floor),
                    wall_area, 2 * dx * slope, dx * dy if floor else 0.0, dx * dy * h + dx * dy * ridge / 2)
