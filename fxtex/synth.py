"""Synthetic LOD2 city scenes with known textures: the test oracle of fxtex.

``write_synthetic_scene(out, spec)`` writes a scene folder exactly as shared/scene-format.md
describes (scene.toml, buildings.obj, calibration.xml, exterior.txt, images/*.jpg) and the ground
truth beside it in ``out/truth/`` (truth.json and one PNG per textured planar face).
``load_truth(path)`` reads that truth back as a ``Truth``: the true texture at any world point
(``sample``, ``sample_lowpass``), a projection oracle (``project``) and a visibility oracle
(``visible``).

The city: a grid of blocks, one building per lot, flat / gable / hip roofs and at least one
L-shaped footprint, heights 8-40 m across narrow streets (8-12 m), so neighbours occlude each
other. Every building is a closed mesh written with outward winding except a seeded ~10 % of its
polygons, which are written reversed (``flipped_in_obj`` in truth.json), as real exports do. Quads
are written either as quads or as two triangles; gable ends (pentagons) and L outlines (concave
hexagons, starting at a convex corner, so a plain fan would fold over) as n-gons. A ground plane (not in buildings.obj), optional occluders (trees, cars: in the
photos and the visibility oracle, not in buildings.obj) complete the photographed world.

Photos are unlit: a photo pixel is the texture seen there (times the photo's gain, 1 by default),
so a baked texture compares directly with ``Truth.sample_lowpass``. truth.json also records, per
face, the photos that see it (``seen_by``: share of its samples visible at under 80 degrees
incidence); the height layout is lowered until every wall has two.

Texture frames follow fxtex.facades: ``u = normalize(z x n)`` (east when the face is horizontal),
``v = n x u``; texel (row, col) has its centre at
``origin + (col + 0.5) * texel_size * u + (height - row - 0.5) * texel_size * v``, row 0 at the top
of the PNG.

How the photographer stays independent of fxtex.camera
------------------------------------------------------
The photos are the ground truth *for* fxtex's camera model (fxtex/camera.py and its GLSL twin
shaders/include/camera.glsl), so this module imports neither and shares none of their code:

- Orientations are built from a perspective centre C and a look-at target: the rows of R_cv are
  the camera's x (right), y (down) and z (forward) axes in world; ``M = FLIP @ R_cv``; omega, phi,
  kappa come from M with the atan2 formulas of conventions.md §1 (``_opk_from_m``, own code).
- GL renders an *undistorted pinhole* view with its own program ``shaders/synth_photo.glsl``, whose
  only input is a 4x4 matrix built here in numpy from R_cv, C and a pinhole K
  (``_gl_view_projection``); there is no lens model on the GPU.
- The lens is applied by OpenCV alone (conventions.md §5 mapping: ``K = [[f + B1, 0, w/2 + cx - 0.5],
  [0, f, h/2 + cy - 0.5], [0, 0, 1]]``, ``dist = [K1, K2, P2, P1, K3]``): for every distorted pixel
  centre of a 2x supersampled photo, ``cv2.undistortPoints`` gives the undistorted ray, ``cv2.remap``
  samples the pinhole render there, and ``cv2.resize(INTER_AREA)`` averages each 2x2 block.
- ``Truth.project`` is ``cv2.projectPoints`` with the same mapping (+0.5 px to Metashape pixels)
  and ``Truth.visible`` a numpy Moller-Trumbore ray cast against every triangle of the scene
  (buildings, ground, occluders): no fxtex renderer takes part.
Hence B2 = K4 = P3 = P4 = 0 always (OpenCV cannot express them).
"""
from __future__ import annotations

import json
import logging
import math
import os
import shutil
import tempfile
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from .errors import FxtexError, OutputError

log = logging.getLogger(__name__)

__all__ = [
    "SynthSpec", "PRESETS", "write_synthetic_scene", "load_truth", "Truth", "TruthFace", "TruthCamera",
    "register_cli",
]

FLIP = np.diag([1.0, -1.0, -1.0])
TRUTH_FORMAT = "fxtex-synth-truth/1"
#: look azimuth of each view direction, degrees clockwise from north (a camera looking N sits south of the city).
DIRECTION_AZIMUTH_DEG = {"N": 0.0, "E": 90.0, "S": 180.0, "W": 270.0}
#: fixed calibration date, so that two runs with the same seed write identical files.
CALIBRATION_DATE = "2024-05-01T12:00:00Z"
#: Truth.sample: a point belongs to a face when its plane distance is below this (metres) ...
PLANE_TOLERANCE_M = 0.02
#: ... its normal is within acos(this) of the face normal ...
NORMAL_AGREEMENT_COS = 0.9
#: ... and it lies inside the polygon or closer than this to its outline (metres).
EDGE_TOLERANCE_M = 1e-3
#: visibility: an obstacle must be this much nearer than the point itself to hide it (metres).
OCCLUSION_TOLERANCE_M = 0.01
#: GL clip planes of the pinhole render, metres from the camera.
GL_NEAR_M, GL_FAR_M = 10.0, 20000.0
#: extra pinhole-render pixels around the undistorted footprint of the photo (bilinear support).
PINHOLE_MARGIN_PX = 3
#: cv2.undistortPoints iteration (it runs a fixed 5 iterations otherwise: too few at the corners).
UNDISTORT_ITERATIONS, UNDISTORT_EPS_PX = 100, 1e-10
#: the undistortion map must reproduce every distorted pixel centre this well (pixels).
UNDISTORT_CHECK_PX = 1e-4
#: ground: near texture (roads, kerbs, markings) around the grid, then a repeated field tile.
GROUND_TEXEL_M = 0.1
GROUND_NEAR_MARGIN_M = 45.0
GROUND_FAR_HALF_EXTENT_M = 2500.0
GROUND_TILE_TEXELS = 512
#: true textures use every TEXTURE_LEVEL_STEP-th grey level only (PNGs a third smaller; the truth
#: is whatever the PNG holds, the photos are rendered from exactly these values).
TEXTURE_LEVEL_STEP = 2
#: storeys of the facade texture (metres).
GROUND_FLOOR_M, STOREY_M, SILL_M = 3.8, 3.2, 0.9
#: coverage samples per face for truth.json's seen_by; a sample counts when visible at an
#: incidence below COVERAGE_MAX_INCIDENCE_DEG (the bake's default threshold).
COVERAGE_SAMPLES = 64
COVERAGE_MAX_INCIDENCE_DEG = 80.0
#: wall tops fall by this times the mean street width per lot away from the tower; each retry
#: (a wall seen by fewer than MIN_VIEWS_PER_WALL photos) multiplies it by HEIGHT_STEP_RETRY.
HEIGHT_STEP_PER_GAP = 1.0
HEIGHT_STEP_RETRY = 0.8
HEIGHT_STEP_ATTEMPTS = 6
#: ... and lowers the tower by this (metres)
TOWER_DROP_RETRY_M = 1.5
PITCHED_EAVE_MAX_M = 30.0
MIN_VIEWS_PER_WALL = 2
SKY_RGB = (0.62, 0.72, 0.86)


# --------------------------------------------------------------------------------------------
# Specification
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SynthSpec:
    """What ``write_synthetic_scene`` makes. Lengths in metres, image quantities in pixels.

    n_buildings : lots of the block grid (ceil(sqrt(n)) columns), one building each.
    width, height : photo size. focal_px : f (None: 1.25 * width, about 44 degrees across).
    gsd_m : slant range / f at each photo's ground target (sets the flying distance).
    off_nadir_deg : tilt of the optical axis from the vertical (jittered by +-3 degrees).
    directions, photos_per_direction : view azimuths (look directions N, E, S, W) and stations each.
    k1, k2, k3, p1, p2 (Metashape order), b1, cx, cy : calibration written and photographed
        (B2 = K4 = P3 = P4 = 0: OpenCV, the photographer's lens, has no such terms).
    truth_texel_m : metres per texel of the true textures (keep below gsd_m / 4).
    supersample : the pinhole render and the remap run at this multiple of the photo size.
    origin : (E, N, H) near which the city lies (a seeded offset of a few hundred metres is added).
    city_rotation_deg : the street grid's rotation from grid north.
    flipped_fraction : share of polygons written with reversed winding (at least one).
    triangulated_fraction : share of quads written as two triangles.
    jpeg_quality : photo JPEG quality.
    position_noise_m, angle_noise_deg : Gaussian errors of the *written* exterior orientation
        (photos always use the true pose; truth.json has both).
    gain_jitter : standard deviation of a per-photo, per-channel colour gain (1 = unchanged).
    occluders : trees and cars rendered into the photos and the visibility oracle, not into
        buildings.obj or the texture truth.
    seed : every random choice derives from it; same spec, same files, byte for byte."""

    n_buildings: int = 6
    width: int = 1600
    height: int = 1200
    focal_px: float | None = None
    gsd_m: float = 0.15
    off_nadir_deg: float = 45.0
    directions: tuple[str, ...] = ("N", "E", "S", "W")
    photos_per_direction: int = 2
    k1: float = -0.1
    k2: float = 0.04
    k3: float = -0.008
    p1: float = 0.0004
    p2: float = -0.0003
    b1: float = 0.4
    cx: float = 6.5
    cy: float = -4.25
    truth_texel_m: float = 0.025
    supersample: int = 2
    origin: tuple[float, float, float] = (500000.0, 4400000.0, 50.0)
    city_rotation_deg: float = 7.0
    flipped_fraction: float = 0.10
    triangulated_fraction: float = 0.3
    jpeg_quality: int = 92
    position_noise_m: float = 0.0
    angle_noise_deg: float = 0.0
    gain_jitter: float = 0.0
    occluders: int = 0
    seed: int = 0

    def __post_init__(self):
        def bad(name, why):
            raise ValueError(f"SynthSpec.{name} = {getattr(self, name)!r}: {why}")

        if self.n_buildings < 1:
            bad("n_buildings", "need at least one building")
        if self.width < 64 or self.height < 64:
            bad("width", "photos must be at least 64 x 64 pixels")
        if self.focal_px is not None and not self.focal_px > 0:
            bad("focal_px", "must be positive")
        if not 0.01 <= self.gsd_m <= 2.0:
            bad("gsd_m", "expected 0.01 .. 2 m")
        if not 20.0 <= self.off_nadir_deg <= 60.0:
            bad("off_nadir_deg", "oblique views need 20 .. 60 degrees")
        if not self.directions or any(d not in DIRECTION_AZIMUTH_DEG for d in self.directions):
            bad("directions", "use N, E, S, W")
        if self.photos_per_direction < 1:
            bad("photos_per_direction", "need at least one")
        if not 0 < self.truth_texel_m <= self.gsd_m / 2:
            bad("truth_texel_m", f"must be positive and well below the GSD {self.gsd_m} m")
        if self.supersample < 1 or int(self.supersample) != self.supersample:
            bad("supersample", "a positive integer")
        if not 0 <= self.flipped_fraction <= 1 or not 0 <= self.triangulated_fraction <= 1:
            bad("flipped_fraction", "fractions are 0 .. 1")
        if not 1 <= self.jpeg_quality <= 100:
            bad("jpeg_quality", "1 .. 100")
        if self.position_noise_m < 0 or self.angle_noise_deg < 0 or self.gain_jitter < 0 or self.occluders < 0:
            bad("position_noise_m", "noise terms and occluder count must be >= 0")

    @property
    def focal(self) -> float:
        """f in pixels."""
        return float(self.focal_px) if self.focal_px is not None else 1.25 * self.width

    @property
    def n_photos(self) -> int:
        return len(self.directions) * self.photos_per_direction

    @property
    def bake_texel_m(self) -> float:
        """The [bake] texel_size written to scene.toml: the photos' GSD at their targets, to 1 cm."""
        return round(self.gsd_m, 2)

    @classmethod
    def preset(cls, name: str, **overrides) -> "SynthSpec":
        """``small`` (the demo: 6 buildings, 8 photos of 1000 x 750), ``medium`` (9 buildings, 12
        photos of 1600 x 1200) or ``large`` (16 buildings, 12 photos of 1600 x 1200)."""
        if name not in PRESETS:
            raise ValueError(f"unknown synth size {name!r} (one of {', '.join(PRESETS)})")
        return replace(cls(**PRESETS[name]), **overrides)


PRESETS: dict[str, dict] = {
    "small": dict(n_buildings=6, width=1000, height=750, photos_per_direction=2, truth_texel_m=0.035),
    "medium": dict(n_buildings=9, width=1600, height=1200, photos_per_direction=3),
    "large": dict(n_buildings=16, width=1600, height=1200, photos_per_direction=3),
}


def _cv2():
    try:
        import cv2
    except ImportError:
        raise FxtexError('the synthetic photographer needs OpenCV: pip install "fxtex[synth]"') from None
    return cv2


def _rng(seed: int, *stream: int) -> np.random.Generator:
    """An independent random stream per purpose, so changing one part never shifts another."""
    return np.random.default_rng([int(seed), *[int(s) for s in stream]])


# --------------------------------------------------------------------------------------------
# Geometry
# --------------------------------------------------------------------------------------------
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


# --------------------------------------------------------------------------------------------
# Procedural textures (numpy, seeded)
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


def _smooth_noise(rng, h: int, w: int, cell: int) -> np.ndarray:
    """(h, w) float32 smooth noise, about unit variance, features ~cell texels wide."""
    cv2 = _cv2()
    cell = max(int(cell), 1)
    gh, gw = h // cell + 3, w // cell + 3
    g = rng.standard_normal((gh, gw)).astype(np.float32)
    big = cv2.resize(g, (gw * cell, gh * cell), interpolation=cv2.INTER_CUBIC)
    return np.ascontiguousarray(big[cell:cell + h, cell:cell + w])


def _rows_cols(u0, u1, v0, v1, ts, w, h):
    """Texel slices covering texture-frame rectangle [u0, u1) x [v0, v1) (v up, row 0 at the top)."""
    c0, c1 = int(round(u0 / ts)), int(round(u1 / ts))
    r0, r1 = int(round(h - v1 / ts)), int(round(h - v0 / ts))
    return slice(max(r0, 0), max(min(r1, h), 0)), slice(max(c0, 0), max(min(c1, w), 0))


def _fill(img, u0, u1, v0, v1, rgb, ts):
    h, w = img.shape[:2]
    rs, cs = _rows_cols(u0, u1, v0, v1, ts, w, h)
    img[rs, cs] = rgb


def _glass(img, u0, u1, v0, v1, rgb, ts):
    """A pane with a vertical sky-reflection gradient and a diagonal highlight."""
    h, w = img.shape[:2]
    rs, cs = _rows_cols(u0, u1, v0, v1, ts, w, h)
    nr, nc = rs.stop - rs.start, cs.stop - cs.start
    if nr <= 0 or nc <= 0:
        return
    t = (np.arange(nr, dtype=np.float32)[:, None] + 0.5) / nr       # 0 at the top
    s = (np.arange(nc, dtype=np.float32)[None, :] + 0.5) / nc
    shade = np.broadcast_to(1.35 - 0.6 * t, (nr, nc))
    hi = ((s * (u1 - u0) + t * (v1 - v0)) / 1.1) % 1.0 < 0.2
    img[rs, cs] = rgb * shade[..., None] + np.where(hi, 28.0, 0.0)[..., None]


def _window(img, u0, u1, v0, v1, style, ts, muntins=True):
    fw = 0.1
    _fill(img, u0 - fw, u1 + fw, v0 - fw, v1 + fw, style["frame"], ts)
    _fill(img, u0 - fw - 0.05, u1 + fw + 0.05, v0 - fw - 0.12, v0 - fw, style["facade"] * 0.72, ts)  # sill shadow
    _glass(img, u0, u1, v0, v1, style["glass"], ts)
    if muntins:
        um = (u0 + u1) / 2
        _fill(img, um - 0.03, um + 0.03, v0, v1, style["frame"], ts)
        vm = v0 + 0.62 * (v1 - v0)
        _fill(img, u0, u1, vm - 0.03, vm + 0.03, style["frame"], ts)


def _door(img, u0, u1, v0, v1, style, ts):
    _fill(img, u0 - 0.12, u1 + 0.12, v0, v1 + 0.12, style["frame"], ts)
    _fill(img, u0, u1, v0, v1, style["door"], ts)
    du = (u1 - u0)
    for a, b in ((0.12, 0.44), (0.56, 0.88)):
        _fill(img, u0 + a * du, u0 + b * du, v0 + 0.25, v0 + 0.48 * (v1 - v0), style["door"] * 0.78, ts)
        _fill(img, u0 + a * du, u0 + b * du, v0 + 0.55 * (v1 - v0), v1 - 0.25, style["door"] * 0.78, ts)
    _fill(img, u0 + 0.8 * du, u0 + 0.86 * du, v0 + 1.0, v0 + 1.1, (210, 190, 90), ts)


def _texel_grid(w, h, ts):
    U = ((np.arange(w, dtype=np.float64) + 0.5) * ts)[None, :]
    V = ((h - np.arange(h, dtype=np.float64) - 0.5) * ts)[:, None]
    return U, V


def _wall_texture(rng, size, ts, poly2d, zoff, bld: _Building) -> np.ndarray:
    """A facade: stone courses with mortar and stains, storeys of framed windows, doors below.

    zoff : height of the texture's bottom edge above the ground (metres)."""
    w, h = size
    st = bld.style
    U, V = _texel_grid(w, h, ts)
    Z = V + zoff
    ch, bl = st["course_m"], st["block_m"]
    mort = max(0.03, ts)
    course = np.floor(Z / ch)
    uu = (U + np.mod(course, 2) * 0.5 * bl) / bl
    blk = np.floor(uu)
    table = rng.uniform(-1.0, 1.0, (97, 89)).astype(np.float32)
    jit = table[np.mod(course, 97).astype(np.int64), np.mod(blk, 89).astype(np.int64)]
    mortar = ((Z / ch - course) < mort / ch) | ((uu - blk) < mort / bl)
    stain = _smooth_noise(rng, h, w, int(2.5 / ts))
    factor = 1.0 + 0.07 * jit + 0.05 * stain
    factor = np.where(mortar, 0.8 + 0.03 * stain, factor)
    factor = np.where(Z < 0.45, factor * 0.78, factor)  # plinth
    img = st["facade"][None, None, :] * factor[..., None].astype(np.float32)

    eave = bld.eave_z - bld.ground_z
    u_lo, u_hi = poly2d[:, 0].min(), poly2d[:, 0].max()
    length = u_hi - u_lo
    pitch = st["pitch"]
    ncol = max(int((length - 1.2) // pitch), 1 if length > 2.2 else 0)
    centres = [u_lo + length / 2 + (i - (ncol - 1) / 2) * pitch for i in range(ncol)]
    ww, wh = min(st["window_w"], 0.6 * pitch), st["window_h"]
    # storey bands (cornices) help stereo/NCC along the wall
    z = GROUND_FLOOR_M
    while z < eave - 0.3:
        _fill(img, u_lo, u_hi, z - zoff - 0.08, z - zoff + 0.08, st["facade"] * 1.12, ts)
        z += STOREY_M
    door_at = int(rng.integers(ncol)) if ncol and length >= 4.0 and rng.random() < 0.8 else -1
    for i, uc in enumerate(centres):
        if i == door_at:
            _door(img, uc - 0.6, uc + 0.6, -zoff, 2.4 - zoff, st, ts)
        elif GROUND_FLOOR_M <= eave:
            sw = min(1.8, 0.75 * pitch)
            _window(img, uc - sw / 2, uc + sw / 2, 0.7 - zoff, 3.0 - zoff, st, ts, muntins=False)
        zs = GROUND_FLOOR_M
        while zs + SILL_M + wh <= eave - 0.5:
            _window(img, uc - ww / 2, uc + ww / 2, zs + SILL_M - zoff, zs + SILL_M + wh - zoff, st, ts)
            zs += STOREY_M
    top = poly2d[:, 1].max() + zoff
    if top - eave >= 2.6:  # gable end: an attic window
        um = (u_lo + u_hi) / 2
        z0 = eave + 0.3 * (top - eave) - 0.4
        _window(img, um - 0.4, um + 0.4, z0 - zoff, z0 + 0.8 - zoff, st, ts, muntins=False)
    return img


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


def _rect_inside(rng, poly2d, rw, rh, clearance, tries=40):
    """A random axis-aligned rectangle (u0, u1, v0, v1) of rw x rh inside the polygon, or None."""
    lo, hi = poly2d.min(axis=0), poly2d.max(axis=0)
    for _ in range(tries):
        u0 = rng.uniform(lo[0], max(hi[0] - rw, lo[0]))
        v0 = rng.uniform(lo[1], max(hi[1] - rh, lo[1]))
        cu = np.array([u0, u0 + rw, u0 + rw, u0, u0 + rw / 2])
        cv = np.array([v0, v0, v0 + rh, v0 + rh, v0 + rh / 2])
        if _inside_2d(cu, cv, poly2d).all() and _edge_distance(cu, cv, poly2d).min() > clearance:
            return u0, u0 + rw, v0, v0 + rh
    return None


def _pitched_roof_texture(rng, size, ts, poly2d, bld: _Building) -> np.ndarray:
    """Roof tiles: rows up the slope with a shadow at each row's lower edge, staggered joints."""
    w, h = size
    st = bld.style
    U, V = _texel_grid(w, h, ts)
    th, tw = st["tile_row"], st["tile_w"]
    row = np.floor(V / th)
    fr = V / th - row
    cu = (U + np.mod(row, 2) * 0.5 * tw) / tw
    col = np.floor(cu)
    table = rng.uniform(-1.0, 1.0, (97, 89)).astype(np.float32)
    jit = table[np.mod(row, 97).astype(np.int64), np.mod(col, 89).astype(np.int64)]
    stain = _smooth_noise(rng, h, w, int(3.0 / ts))
    shade = np.where(fr < max(0.1, ts / th), 0.58, 0.86 + 0.22 * fr)
    shade = np.where((cu - col) < max(0.05, ts / tw), shade * 0.8, shade)
    factor = shade * (1.0 + 0.08 * jit) + 0.06 * stain
    img = st["roof"][None, None, :] * factor[..., None].astype(np.float32)
    area = 0.5 * abs(np.sum(poly2d[:, 0] * np.roll(poly2d[:, 1], -1) - np.roll(poly2d[:, 0], -1) * poly2d[:, 1]))
    if area > 30.0 and rng.random() < 0.7:
        r = _rect_inside(rng, poly2d, 0.9, 1.3, 0.8)
        if r:
            u0, u1, v0, v1 = r
            _fill(img, u0 - 0.08, u1 + 0.08, v0 - 0.08, v1 + 0.08, (200, 200, 196), ts)
            _glass(img, u0, u1, v0, v1, st["glass"], ts)
    return img


def _flat_roof_texture(rng, size, ts, poly2d, bld: _Building) -> np.ndarray:
    """A flat roof: concrete slabs, stains, a light coping along the outline, rooftop units."""
    w, h = size
    st = bld.style
    U, V = _texel_grid(w, h, ts)
    slab = 1.0
    su, sv = U / slab, V / slab
    table = rng.uniform(-1.0, 1.0, (97, 89)).astype(np.float32)
    jit = table[np.mod(np.floor(sv), 97).astype(np.int64), np.mod(np.floor(su), 89).astype(np.int64)]
    seam = ((su - np.floor(su)) < max(0.03, ts / slab)) | ((sv - np.floor(sv)) < max(0.03, ts / slab))
    stain = _smooth_noise(rng, h, w, int(4.0 / ts))
    factor = np.where(seam, 0.8, 1.0 + 0.05 * jit) + 0.08 * stain
    d = _edge_distance(U, V, poly2d)
    factor = np.where(d < 0.35, 1.28, np.where(d < 0.47, 0.7, factor))
    img = st["roof"][None, None, :] * factor[..., None].astype(np.float32)
    for _ in range(int(rng.integers(1, 4))):
        r = _rect_inside(rng, poly2d, rng.uniform(1.5, 3.5), rng.uniform(1.2, 3.0), 1.2)
        if r:
            u0, u1, v0, v1 = r
            _fill(img, u0, u1, v0, v1, st["roof"] * 0.62, ts)
            _fill(img, u0 + 0.15, u1 - 0.15, v0 + 0.15, v1 - 0.15, (188, 190, 192), ts)
            _fill(img, (u0 + u1) / 2 - 0.35, (u0 + u1) / 2 + 0.35, (v0 + v1) / 2 - 0.35, (v0 + v1) / 2 + 0.35, (40, 40, 44), ts)
    return img


def _to_u8(img: np.ndarray, step: int = 1) -> np.ndarray:
    """float RGB -> uint8, optionally on a grid of ``step`` levels."""
    if step > 1:
        img = np.rint(np.asarray(img) / step) * step
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)


def _ground_textures(spec: SynthSpec, city: _City):
    """Near-ground texture over the grid (city frame, axis aligned) and a periodic field tile."""
    cv2 = _cv2()
    rng = _rng(spec.seed, 3)
    ts = GROUND_TEXEL_M
    a0, a1, b0, b1 = city.grid
    m = GROUND_NEAR_MARGIN_M
    ext = (a0 - m, a1 + m, b0 - m, b1 + m)
    w, h = int(round((ext[1] - ext[0]) / ts)), int(round((ext[3] - ext[2]) / ts))
    ext = (ext[0], ext[0] + w * ts, ext[2], ext[2] + h * ts)
    A = ext[0] + (np.arange(w) + 0.5) * ts
    B = ext[3] - (np.arange(h) + 0.5) * ts       # row 0 at the top (largest b)
    A2, B2 = A[None, :], B[:, None]
    stain = _smooth_noise(rng, h, w, int(6.0 / ts))
    grit = _smooth_noise(rng, h, w, 4)
    asphalt = np.array([80, 80, 84], np.float32)
    img = asphalt * (1.0 + 0.07 * stain + 0.04 * grit)[..., None]
    walk = 2.5
    for (la0, la1, lb0, lb1) in city.lots:
        rs = slice(int(round((ext[3] - lb1 - walk) / ts)), int(round((ext[3] - lb0 + walk) / ts)))
        cs = slice(int(round((la0 - walk - ext[0]) / ts)), int(round((la1 + walk - ext[0]) / ts)))
        aa, bb = A2[:, cs], B2[rs, :]
        seam = ((aa / 0.8) % 1.0 < 0.06) | ((bb / 0.8) % 1.0 < 0.06)
        pav = np.where(seam, 0.82, 1.0 + 0.04 * stain[rs, cs])
        inner = (aa > la0) & (aa < la1) & (bb > lb0) & (bb < lb1)
        colour = np.where(inner[..., None], np.array([128, 124, 112], np.float32), np.array([168, 162, 152], np.float32))
        img[rs, cs] = colour * pav[..., None]
    # beyond the ring road: fields like the far tile
    outside = (A2 < a0 - 10.0 - walk) | (A2 > a1 + 10.0 + walk) | (B2 < b0 - 10.0 - walk) | (B2 > b1 + 10.0 + walk)
    field_rgb = np.array([86, 112, 62], np.float32) * (1.0 + 0.12 * stain)[..., None]
    img = np.where(outside[..., None], field_rgb, img)
    # markings: dashed centre lines, solid edge lines
    road_a = (B2 > b0 - 10.0) & (B2 < b1 + 10.0)
    road_b = (A2 > a0 - 10.0) & (A2 < a1 + 10.0)
    white = np.array([228, 228, 222], np.float32)
    for sa in city.streets_a:
        line = (np.abs(A2 - sa) < 0.08) & ((B2 / 6.0) % 1.0 < 0.5) & road_a
        img[line] = white
    for sb in city.streets_b:
        line = (np.abs(B2 - sb) < 0.08) & ((A2 / 6.0) % 1.0 < 0.5) & road_b
        img[line] = white
    near = _to_u8(img)

    n = GROUND_TILE_TEXELS
    cell = 16
    g = rng.standard_normal((n // cell, n // cell)).astype(np.float32)
    big = cv2.resize(np.tile(g, (3, 3)), (3 * n, 3 * n), interpolation=cv2.INTER_CUBIC)[n:2 * n, n:2 * n]
    g2 = rng.standard_normal((n // 4, n // 4)).astype(np.float32)
    fine = cv2.resize(np.tile(g2, (3, 3)), (3 * n, 3 * n), interpolation=cv2.INTER_CUBIC)[n:2 * n, n:2 * n]
    green = np.array([86, 112, 62], np.float32)
    brown = np.array([128, 112, 82], np.float32)
    mix = np.clip(0.5 + 0.45 * big, 0, 1)[..., None]
    tile = _to_u8((green * mix + brown * (1 - mix)) * (1.0 + 0.06 * fine)[..., None])
    return near, ext, tile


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


def _occluder_textures(spec: SynthSpec) -> dict[str, np.ndarray]:
    rng = _rng(spec.seed, 5)
    n = 128
    blot = _smooth_noise(rng, n, n, 8)
    fine = _smooth_noise(rng, n, n, 2)
    foliage = np.array([52, 92, 40], np.float32) * (1.0 + 0.22 * blot + 0.12 * fine)[..., None]
    bark = np.array([92, 70, 50], np.float32) * (1.0 + 0.1 * _smooth_noise(rng, 32, 32, 4))[..., None]
    tex = {"foliage": _to_u8(foliage), "bark": _to_u8(bark)}
    body = [(170, 30, 30), (220, 220, 224), (30, 50, 110), (40, 40, 44)]
    for k, rgb in enumerate(body):
        img = np.tile(np.array(rgb, np.float32), (64, 64, 1))
        rows = (np.arange(64) + 0.5) / 64 * 1.5          # metres below the roof (t = 1 - z / 1.5)
        img[(rows > 0.12) & (rows < 0.55)] = (28, 34, 42)
        img[rows > 1.25] = (20, 20, 20)
        tex[f"car{k}"] = _to_u8(img)
    return tex


def _occluder_uv(kind: str, P: np.ndarray, axis: np.ndarray, base_z: float) -> np.ndarray:
    if kind == "car":
        s = (P[:, :2] - P[:, :2].min(axis=0)) @ axis[:2] / 4.4
        return np.column_stack([s, 1.0 - (P[:, 2] - base_z) / 1.5])
    return np.column_stack([(P[:, 0] + P[:, 1]) * 0.35, P[:, 2] * 0.35])


# --------------------------------------------------------------------------------------------
# Cameras
# --------------------------------------------------------------------------------------------
@dataclass
class _Cam:
    label: str
    position: np.ndarray          # (3,) true C
    rotation_cv: np.ndarray       # (3, 3) true R_cv (rows: camera x right, y down, z forward in world)
    written_position: np.ndarray
    written_rotation: np.ndarray  # M written to exterior.txt
    gain: np.ndarray              # (3,) per-channel gain applied to the photo

    @property
    def rotation(self) -> np.ndarray:
        return FLIP @ self.rotation_cv


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _opk_from_m(M: np.ndarray) -> tuple[float, float, float]:
    """conventions.md §1: omega = atan2(-M[2,1], M[2,2]), phi = asin(M[2,0]), kappa = atan2(-M[1,0], M[0,0]) (degrees)."""
    return (math.degrees(math.atan2(-M[2, 1], M[2, 2])), math.degrees(math.asin(max(-1.0, min(1.0, M[2, 0])))),
            math.degrees(math.atan2(-M[1, 0], M[0, 0])))


def _m_from_opk(o: float, p: float, k: float) -> np.ndarray:
    return (_rx(math.radians(o)) @ _ry(math.radians(p)) @ _rz(math.radians(k))).T


def _look_at(C: np.ndarray, target: np.ndarray, roll_deg: float) -> np.ndarray:
    """R_cv whose rows are camera x (right), y (down), z (forward) in world."""
    z = target - C
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    r = math.radians(roll_deg)
    x, y = math.cos(r) * x + math.sin(r) * y, -math.sin(r) * x + math.cos(r) * y
    return np.stack([x, y, z])


def _make_cameras(spec: SynthSpec, city: _City) -> list[_Cam]:
    rng = _rng(spec.seed, 2)
    noise = _rng(spec.seed, 6)
    rng_m = spec.gsd_m * spec.focal
    k = spec.photos_per_direction
    cams = []
    for d in spec.directions:
        for j in range(k):
            lateral = (j - (k - 1) / 2) * (0.6 * city.radius / max(k - 1, 1)) if k > 1 else 0.0
            along = (0.15 * city.radius) * (1 if j % 2 else -1) if k > 1 else 0.0
            az = math.radians(DIRECTION_AZIMUTH_DEG[d] + rng.uniform(-4.0, 4.0))
            tilt = math.radians(spec.off_nadir_deg + rng.uniform(-3.0, 3.0))
            roll = rng.uniform(-1.5, 1.5)
            dh = np.array([math.sin(az), math.cos(az), 0.0])
            right = np.array([math.cos(az), -math.sin(az), 0.0])
            target = city.centre + lateral * right + along * dh
            C = target - rng_m * math.sin(tilt) * dh + np.array([0.0, 0.0, rng_m * math.cos(tilt)])
            C = np.round(C, 4)  # written exactly by the 10-decimal position fields
            R_cv = _look_at(C, target, roll)
            M = FLIP @ R_cv
            Cw = np.round(C + noise.normal(0.0, 1.0, 3) * spec.position_noise_m, 4)
            if spec.angle_noise_deg > 0:
                o, p, kk = np.array(_opk_from_m(M)) + noise.normal(0.0, spec.angle_noise_deg, 3)
                Mw = _m_from_opk(o, p, kk)
            else:
                noise.normal(0.0, 1.0, 3)
                Mw = M.copy()
            gain = np.clip(1.0 + noise.normal(0.0, 1.0, 3) * spec.gain_jitter, 0.5, 1.5)
            cams.append(_Cam(f"OBL_{d}{j + 1:02d}", C, R_cv, Cw, Mw, gain))
    return cams


def _calibration(spec: SynthSpec) -> dict:
    return dict(width=spec.width, height=spec.height, f=spec.focal, cx=spec.cx, cy=spec.cy, b1=spec.b1, b2=0.0,
                k1=spec.k1, k2=spec.k2, k3=spec.k3, k4=0.0, p1=spec.p1, p2=spec.p2, p3=0.0, p4=0.0)


def _cv_intrinsics(cal: dict):
    """conventions.md §5: OpenCV K and dist (k1, k2, p1_cv = P2, p2_cv = P1, k3)."""
    K = np.array([[cal["f"] + cal["b1"], 0.0, cal["width"] / 2 + cal["cx"] - 0.5],
                  [0.0, cal["f"], cal["height"] / 2 + cal["cy"] - 0.5], [0.0, 0.0, 1.0]])
    if cal.get("b2", 0.0) or cal.get("k4", 0.0) or cal.get("p3", 0.0) or cal.get("p4", 0.0):
        raise FxtexError("B2, K4, P3, P4 have no OpenCV equivalent; the synthetic camera keeps them 0")
    dist = np.array([cal["k1"], cal["k2"], cal["p2"], cal["p1"], cal["k3"]])
    return K, dist


# --------------------------------------------------------------------------------------------
# The photographer: GL pinhole render + OpenCV distortion
# --------------------------------------------------------------------------------------------
@dataclass
class _Pinhole:
    fp: float
    cxp: float
    cyp: float
    size: tuple[int, int]
    map_x: np.ndarray   # (S h, S w) float32 pinhole-render column of each supersampled photo pixel
    map_y: np.ndarray


def _undistortion_map(spec: SynthSpec, cal: dict) -> _Pinhole:
    """For every pixel centre of the S-times supersampled distorted photo, its place in the pinhole render."""
    cv2 = _cv2()
    S = spec.supersample
    K, dist = _cv_intrinsics(cal)
    W, H = cal["width"], cal["height"]
    # OpenCV pixel coordinates (centre of the top-left photo pixel at 0, 0) of the sub-pixel centres
    us = (np.arange(S * W) + 0.5) / S - 0.5
    vs = (np.arange(S * H) + 0.5) / S - 0.5
    uu, vv = np.meshgrid(us, vs)
    pts = np.stack([uu.ravel(), vv.ravel()], axis=1).reshape(-1, 1, 2)
    crit = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, UNDISTORT_ITERATIONS, UNDISTORT_EPS_PX)
    if hasattr(cv2, "undistortPointsIter"):
        xy = cv2.undistortPointsIter(pts, K, dist, None, None, crit)
    else:
        xy = cv2.undistortPoints(pts, K, dist, None, None, None, crit)
    xy = xy.reshape(-1, 2)
    # check: re-distorting the rays must give the pixel centres back (a sparse subset)
    sub = np.arange(0, len(xy), max(len(xy) // 20000, 1))
    obj = np.column_stack([xy[sub], np.ones(len(sub))])
    back, _ = cv2.projectPoints(obj, np.zeros(3), np.zeros(3), K, dist)
    err = float(np.max(np.abs(back.reshape(-1, 2) - pts.reshape(-1, 2)[sub])))
    if not err < UNDISTORT_CHECK_PX:
        raise FxtexError(f"cv2.undistortPoints did not converge (max {err:.3g} px): distortion too strong for the frame")
    fp = S * cal["f"]
    xmin, ymin = xy.min(axis=0)
    xmax, ymax = xy.max(axis=0)
    cxp = -xmin * fp + PINHOLE_MARGIN_PX
    cyp = -ymin * fp + PINHOLE_MARGIN_PX
    size = (int(math.ceil((xmax - xmin) * fp)) + 2 * PINHOLE_MARGIN_PX + 1, int(math.ceil((ymax - ymin) * fp)) + 2 * PINHOLE_MARGIN_PX + 1)
    map_x = (xy[:, 0] * fp + cxp).reshape(S * H, S * W).astype(np.float32)
    map_y = (xy[:, 1] * fp + cyp).reshape(S * H, S * W).astype(np.float32)
    log.debug("pinhole render %s px, undistortion check %.2g px", size, err)
    return _Pinhole(fp, cxp, cyp, size, map_x, map_y)


def _gl_view_projection(R_cv: np.ndarray, C: np.ndarray, origin: np.ndarray, ph: _Pinhole) -> np.ndarray:
    """4x4 float64 clip <- local (world - origin) for the pinhole render.

    Eye frame = GL's (x right, y up, z backward) = FLIP @ R_cv. Window x = fp X/Z + cxp + 0.5, so a
    render pixel's centre sits at OpenCV column fp X/Z + cxp; y is mirrored so that the image read
    back and flipped upside down has row fp Y/Z + cyp."""
    Wp, Hp = ph.size
    E = FLIP @ R_cv
    view = np.eye(4)
    view[:3, :3] = E
    view[:3, 3] = -E @ (C - origin)
    n, f = GL_NEAR_M, GL_FAR_M
    proj = np.zeros((4, 4))
    proj[0, 0] = 2 * ph.fp / Wp
    proj[0, 2] = -(2 * (ph.cxp + 0.5) / Wp - 1)
    proj[1, 1] = 2 * ph.fp / Hp
    proj[1, 2] = -(1 - 2 * (ph.cyp + 0.5) / Hp)
    proj[2, 2] = -(f + n) / (f - n)
    proj[2, 3] = -2 * f * n / (f - n)
    proj[3, 2] = -1.0
    return proj @ view


@dataclass
class _DrawItem:
    vertices: np.ndarray   # (3k, 5) float32: local xyz, u, t
    texture: str           # key into the texture dict
    ground: bool = False


def _textured_triangles(P: np.ndarray, tris: np.ndarray, uv: np.ndarray, origin: np.ndarray) -> np.ndarray:
    loc = (P - origin)[tris.ravel()]
    return np.column_stack([loc, uv[tris.ravel()]]).astype(np.float32)


def _photograph(spec: SynthSpec, cal: dict, cams: list[_Cam], items: list[_DrawItem], textures: dict, origin: np.ndarray,
                repeat: set[str], images_dir: Path) -> None:
    """Render, distort and write one JPEG per camera."""
    cv2 = _cv2()
    from .gl.context import GLContext

    t0 = time.perf_counter()
    ph = _undistortion_map(spec, cal)
    log.info("undistortion map %dx%d -> pinhole %dx%d (%.1f s)", ph.map_x.shape[1], ph.map_x.shape[0], *ph.size, time.perf_counter() - t0)
    gl = GLContext.shared()
    ctx = gl.ctx
    prog = gl.program("synth_photo")
    previous_fbo = ctx.fbo   # bound again before ours is released (moderngl rebinds ctx.fbo after creating one)
    made = []
    try:
        gltex = {}
        for key, img in textures.items():
            tex = ctx.texture((img.shape[1], img.shape[0]), 3, np.ascontiguousarray(img).tobytes(), alignment=1)
            made.append(tex)
            tex.build_mipmaps()
            tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
            tex.anisotropy = 16.0
            tex.repeat_x = tex.repeat_y = key in repeat
            gltex[key] = tex
        ground = [it for it in items if it.ground]
        solid = sorted((it for it in items if not it.ground), key=lambda it: it.texture)
        ordered = ground + solid
        data = np.concatenate([it.vertices for it in ordered])
        ranges, first = [], 0
        for it in ordered:
            ranges.append((first, len(it.vertices), gltex[it.texture], it.ground))
            first += len(it.vertices)
        vbo = ctx.buffer(data.tobytes())
        made.append(vbo)
        vao = ctx.vertex_array(prog, [(vbo, "3f 2f", "in_pos", "in_uv")])
        made.append(vao)
        colour = ctx.renderbuffer(ph.size, 4)
        made.append(colour)
        depth = ctx.depth_renderbuffer(ph.size)
        made.append(depth)
        fbo = ctx.framebuffer([colour], depth)
        made.append(fbo)
        sampler = prog.get("synth_texture", None)
        if sampler is not None:
            sampler.value = 0
        S = spec.supersample
        for cam in cams:
            t1 = time.perf_counter()
            mvp = _gl_view_projection(cam.rotation_cv, cam.position, origin, ph)
            prog["synth_mvp"].write(mvp.T.astype("f4").tobytes())
            fbo.use()
            ctx.viewport = (0, 0, *ph.size)
            fbo.clear(*SKY_RGB, 1.0, depth=1.0)
            ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE)
            for first, count, tex, is_ground in ranges:
                if is_ground:
                    tex.use(location=0)
                    vao.render(ctx.TRIANGLES, vertices=count, first=first)
            ctx.enable(ctx.DEPTH_TEST)
            for first, count, tex, is_ground in ranges:
                if not is_ground:
                    tex.use(location=0)
                    vao.render(ctx.TRIANGLES, vertices=count, first=first)
            ctx.disable(ctx.DEPTH_TEST)
            gl.check("synth photo render")
            raw = np.frombuffer(fbo.read(components=3, alignment=1), dtype=np.uint8).reshape(ph.size[1], ph.size[0], 3)
            pin = np.ascontiguousarray(raw[::-1])
            big = cv2.remap(pin, ph.map_x, ph.map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
            photo = cv2.resize(big, (spec.width, spec.height), interpolation=cv2.INTER_AREA) if S > 1 else big
            if np.any(cam.gain != 1.0):
                photo = _to_u8(photo.astype(np.float32) * cam.gain.astype(np.float32))
            ok, buf = cv2.imencode(".jpg", cv2.cvtColor(photo, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, spec.jpeg_quality])
            if not ok:
                raise FxtexError(f"JPEG encoding failed for {cam.label}")
            (images_dir / f"{cam.label}.jpg").write_bytes(buf.tobytes())
            log.info("photo %s (%.1f s)", cam.label, time.perf_counter() - t1)
    finally:
        ctx.disable(ctx.DEPTH_TEST)
        if previous_fbo is not None:
            previous_fbo.use()
        for obj in reversed(made):
            obj.release()


# --------------------------------------------------------------------------------------------
# Writers
# --------------------------------------------------------------------------------------------
def _r(x) -> str:
    """repr-exact decimal of a float64 (round-trips bit for bit)."""
    return repr(float(x))


def _written_polys(spec: SynthSpec, city: _City):
    """Per building, per polygon: (flipped, triangulated) as written to buildings.obj."""
    rng = _rng(spec.seed, 7)
    polys = [(bi, pi, p) for bi, b in enumerate(city.buildings) for pi, p in enumerate(b.polys)]
    n = len(polys)
    n_flip = max(1, int(round(spec.flipped_fraction * n))) if spec.flipped_fraction > 0 else 0
    flip = set(int(i) for i in rng.choice(n, size=min(n_flip, n), replace=False))
    tri = set()
    for i, (bi, pi, p) in enumerate(polys):
        if len(p.verts) == 4 and rng.random() < spec.triangulated_fraction:
            tri.add(i)
    out = {}
    for i, (bi, pi, p) in enumerate(polys):
        out[(bi, pi)] = (i in flip, i in tri)
    return out


def _write_obj(path: Path, spec: SynthSpec, city: _City, written) -> dict:
    """buildings.obj; returns {(building, poly): first 1-based 'f' line}."""
    lines = [f"# fxtex synthetic city (fxtex.synth, seed {spec.seed}): {len(city.buildings)} buildings",
             "# projected metres (E, N, H), float64 written repr-exact; polygons and triangles mixed"]
    lines_of = {}
    base = 1
    for bi, b in enumerate(city.buildings):
        lines.append(f"o {b.name}")
        for x, y, z in b.vertices:
            lines.append(f"v {_r(x)} {_r(y)} {_r(z)}")
        for pi, p in enumerate(b.polys):
            flipped, triangulated = written[(bi, pi)]
            vs = list(p.verts)
            if flipped:
                vs = [vs[0]] + vs[1:][::-1]
            if p.concave:
                vs = vs[1:] + vs[:1]   # start at a convex corner: a naive fan would fold over
            lines_of[(bi, pi)] = len(lines) + 1
            if triangulated:
                for t in ((vs[0], vs[1], vs[2]), (vs[0], vs[2], vs[3])):
                    lines.append("f " + " ".join(str(base + i) for i in t))
            else:
                lines.append("f " + " ".join(str(base + i) for i in vs))
        base += len(b.vertices)
    path.write_text("\n".join(lines) + "\n")
    return lines_of


def _write_calibration(path: Path, cal: dict) -> None:
    # b2, k4, p3, p4 are 0 and left out, as Metashape leaves out terms it did not fit
    body = [("projection", "frame"), ("width", str(cal["width"])), ("height", str(cal["height"]))]
    body += [(k, _r(cal[k])) for k in ("f", "cx", "cy", "b1", "k1", "k2", "k3", "p1", "p2")]
    body.append(("date", CALIBRATION_DATE))
    text = '<?xml version="1.0" encoding="UTF-8"?>\n<calibration>\n'
    text += "".join(f"  <{k}>{v}</{k}>\n" for k, v in body) + "</calibration>\n"
    path.write_text(text)


def _write_exterior(path: Path, cams: list[_Cam]) -> None:
    out = [f"# Cameras ({len(cams)})", "# PhotoID, X, Y, Z, Omega, Phi, Kappa, r11, r12, r13, r21, r22, r23, r31, r32, r33"]
    for c in cams:
        M = c.written_rotation
        o, p, k = _opk_from_m(M)
        vals = [f"{x:.10f}" for x in c.written_position] + [f"{a:.16f}" for a in (o, p, k)] + [f"{m:.16f}" for m in M.ravel()]
        out.append("\t".join([c.label] + vals))
    path.write_text("\n".join(out) + "\n")


def _write_toml(path: Path, spec: SynthSpec) -> None:
    path.write_text(
        f"# Synthetic scene written by fxtex.synth (seed {spec.seed}, {spec.n_buildings} buildings, {spec.n_photos} photos);\n"
        "# ground truth textures and poses in truth/.\n"
        '[buildings]\npath = "buildings.obj"\n\n'
        '[[sensors]]\ncalibration = "calibration.xml"\nimages = "images/*.jpg"\n\n'
        '[exterior]\npath = "exterior.txt"\n\n'
        f"[bake]\ntexel_size = {spec.bake_texel_m!r}\n")


def _write_png(path: Path, img: np.ndarray) -> None:
    cv2 = _cv2()
    ok, buf = cv2.imencode(".png", cv2.cvtColor(img, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_PNG_COMPRESSION, 6])
    if not ok:
        raise FxtexError(f"PNG encoding failed for {path.name}")
    path.write_bytes(buf.tobytes())


def _vec(a) -> list[float]:
    return [float(x) for x in np.asarray(a).ravel()]


# --------------------------------------------------------------------------------------------
# The scene writer
# --------------------------------------------------------------------------------------------
def write_synthetic_scene(out: Path, spec: SynthSpec | None = None, overwrite: bool = False) -> Path:
    """Write a synthetic scene folder and its ground truth to ``out``; returns ``out``.

    The folder is assembled in a temporary sibling and renamed into place, so ``out`` is never left
    half written. An existing non-empty ``out`` is refused (OutputError) unless ``overwrite``."""
    _cv2()
    spec = spec or SynthSpec()
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise OutputError(f"{out}: exists and is not a folder")
    if out.is_dir() and any(out.iterdir()) and not overwrite:
        raise OutputError(f"{out}: folder exists and is not empty (use --overwrite)")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent))
    try:
        os.chmod(tmp, 0o755)
        _write_scene_into(tmp, spec)
        if out.exists():
            old = out.with_name(f".{out.name}.old-{os.getpid()}")
            out.rename(old)
            tmp.rename(out)
            shutil.rmtree(old)
        else:
            tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


def _face_records(city: _City, ts: float) -> list[dict]:
    """truth.json face entries (geometry and texture frame) of every wall and roof polygon."""
    faces = []
    for bi, b in enumerate(city.buildings):
        for pi, p in enumerate(b.polys):
            if p.kind == "floor":
                continue
            P = b.vertices[p.verts]
            o, u, v, n, size, _ = _frame(P, ts)
            faces.append(dict(id=len(faces), building=b.name, building_shape=b.shape, kind=p.kind, polygon=[_vec(q) for q in P],
                              normal=_vec(n), origin=_vec(o), u_axis=_vec(u), v_axis=_vec(v), texel_size=ts, size=list(size),
                              png=f"textures/{b.name}_f{pi:02d}.png", _key=(bi, pi)))
    return faces


def _far_ground(city: _City) -> np.ndarray:
    R, c, z = GROUND_FAR_HALF_EXTENT_M, city.centre, city.ground_z
    return np.array([[c[0] - R, c[1] - R, z], [c[0] + R, c[1] - R, z], [c[0] + R, c[1] + R, z], [c[0] - R, c[1] + R, z]])


def _truth_dict(spec: SynthSpec, city: _City, cams: list[_Cam], cal: dict, faces: list[dict], occluders: list[dict]) -> dict:
    return dict(
        format=TRUTH_FORMAT,
        spec={k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(spec).items()},
        origin=_vec(city.origin), ground_z=city.ground_z,
        ground=dict(z=city.ground_z, polygon=[_vec(q) for q in _far_ground(city)]),
        calibration=cal,
        texture_convention="texel (row, col) centre = origin + (col + 0.5) * texel_size * u_axis + "
                           "(height - row - 0.5) * texel_size * v_axis; row 0 = top row of the png; size = [width, height]",
        buildings=[dict(name=b.name, shape=b.shape, ground_z=b.ground_z, eave_z=b.eave_z, top_z=b.top_z) for b in city.buildings],
        faces=[{k: v for k, v in f.items() if not k.startswith("_")} for f in faces],
        cameras=[dict(label=cm.label, image=f"images/{cm.label}.jpg", position=_vec(cm.position), rotation=[_vec(r) for r in cm.rotation],
                      rotation_cv=[_vec(r) for r in cm.rotation_cv], opk_deg=list(_opk_from_m(cm.rotation)),
                      written_position=_vec(cm.written_position), written_rotation=[_vec(r) for r in cm.written_rotation],
                      gain=_vec(cm.gain)) for cm in cams],
        occluders=[dict(kind=oc["kind"], vertices=[_vec(q) for q in oc["vertices"]], triangles=oc["triangles"].tolist()) for oc in occluders],
    )


def _plan(spec: SynthSpec):
    """City, cameras, faces and occluders such that every wall is seen by MIN_VIEWS_PER_WALL photos
    (lowering the height steps between neighbours until it is, or giving up with a warning)."""
    cal = _calibration(spec)
    step = HEIGHT_STEP_PER_GAP
    for attempt in range(HEIGHT_STEP_ATTEMPTS):
        city = _make_city(spec, step, attempt * TOWER_DROP_RETRY_M)
        cams = _make_cameras(spec, city)
        faces = _face_records(city, spec.truth_texel_m)
        occluders = _make_occluders(spec, city)
        truth = Truth(Path("."), _truth_dict(spec, city, cams, cal, faces, occluders))
        for f in faces:
            f["seen_by"] = truth.coverage(f["id"])
        lacking = [f"{f['building']} face {f['id']}" for f in faces if f["kind"] == "wall" and len(f["seen_by"]) < MIN_VIEWS_PER_WALL]
        if not lacking:
            break
        log.info("height step %.2f: %d walls seen by fewer than %d photos; lowering", step, len(lacking), MIN_VIEWS_PER_WALL)
        step *= HEIGHT_STEP_RETRY
    else:
        log.warning("walls seen by fewer than %d photos: %s", MIN_VIEWS_PER_WALL, ", ".join(lacking))
    return city, cams, cal, faces, occluders


def _write_scene_into(root: Path, spec: SynthSpec) -> None:
    t0 = time.perf_counter()
    city, cams, cal, faces, occluders = _plan(spec)
    origin = city.origin
    log.info("layout: %d buildings, %d faces, %d photos (%.1f s)", len(city.buildings), len(faces), len(cams), time.perf_counter() - t0)
    (root / "images").mkdir()
    tdir = root / "truth"
    (tdir / "textures").mkdir(parents=True)

    written = _written_polys(spec, city)
    obj_lines = _write_obj(root / "buildings.obj", spec, city, written)
    _write_calibration(root / "calibration.xml", cal)
    _write_exterior(root / "exterior.txt", cams)
    _write_toml(root / "scene.toml", spec)

    ts = spec.truth_texel_m
    textures: dict[str, np.ndarray] = {}
    items: list[_DrawItem] = []
    for face in faces:
        bi, pi = face["_key"]
        b = city.buildings[bi]
        P = b.vertices[b.polys[pi].verts]
        o, u, v, n, size, poly2d = _frame(P, ts)
        frng = _rng(spec.seed, 8, bi, pi)
        if face["kind"] == "wall":
            img = _wall_texture(frng, size, ts, poly2d, float(o[2] - b.ground_z), b)
        elif b.shape in ("gable", "hip"):
            img = _pitched_roof_texture(frng, size, ts, poly2d, b)
        else:
            img = _flat_roof_texture(frng, size, ts, poly2d, b)
        img = _to_u8(img, TEXTURE_LEVEL_STEP)
        _write_png(tdir / face["png"], img)
        key = Path(face["png"]).stem
        textures[key] = img
        w, h = size
        uv = np.column_stack([poly2d[:, 0] / (w * ts), 1.0 - poly2d[:, 1] / (h * ts)])
        fan = np.array([[0, i, i + 1] for i in range(1, len(P) - 1)])
        items.append(_DrawItem(_textured_triangles(P, fan, uv, origin), key))
        face["obj_line"] = obj_lines[(bi, pi)]
        face["flipped_in_obj"], face["triangulated_in_obj"] = written[(bi, pi)]
    log.info("%d faces textured (%.1f s)", len(faces), time.perf_counter() - t0)

    near, ext, tile = _ground_textures(spec, city)
    textures["ground_near"], textures["ground_far"] = near, tile
    a0, a1, b0, b1 = ext
    Pn = city.to_world(np.array([[a0, b0], [a1, b0], [a1, b1], [a0, b1]]), city.ground_z)
    uvn = np.array([[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]])
    quad = np.array([[0, 1, 2], [0, 2, 3]])
    Pf = _far_ground(city)
    uvf = (Pf[:, :2] - Pf[0, :2]) / (GROUND_TILE_TEXELS * GROUND_TEXEL_M)
    items.insert(0, _DrawItem(_textured_triangles(Pf, quad, uvf, origin), "ground_far", ground=True))
    items.insert(1, _DrawItem(_textured_triangles(Pn, quad, uvn, origin), "ground_near", ground=True))
    if occluders:
        textures.update(_occluder_textures(spec))
        for oc in occluders:
            axis = city.rotation[:, 0]
            if oc["kind"] == "car":
                d = (oc["vertices"][1] - oc["vertices"][0])[:2]
                axis = np.append(d / np.linalg.norm(d), 0.0)
            uv = _occluder_uv(oc["kind"], oc["vertices"], axis, city.ground_z)
            items.append(_DrawItem(_textured_triangles(oc["vertices"], oc["triangles"], uv, origin), oc["texture"]))

    _photograph(spec, cal, cams, items, textures, origin, {"ground_far", "foliage", "bark"}, root / "images")

    truth = _truth_dict(spec, city, cams, cal, faces, occluders)
    (tdir / "truth.json").write_text(json.dumps(truth, indent=1) + "\n")
    log.info("synthetic scene: %d buildings, %d faces, %d photos (%.1f s)", len(city.buildings), len(faces), len(cams), time.perf_counter() - t0)


# --------------------------------------------------------------------------------------------
# Ground truth
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TruthFace:
    """One textured planar face (a wall or roof polygon of buildings.obj).

    polygon : (k, 3) float64 world metres, outward counter-clockwise. normal, origin, u_axis,
    v_axis : (3,) float64 (texture frame, see the module docstring). size : (width, height) texels."""

    id: int
    building: str
    kind: str
    polygon: np.ndarray
    normal: np.ndarray
    origin: np.ndarray
    u_axis: np.ndarray
    v_axis: np.ndarray
    texel_size: float
    size: tuple[int, int]
    png: str
    polygon_2d: np.ndarray    # (k, 2) float64 texture-frame metres (u, v) from origin

    def to_frame(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World points (n, 3) -> (u, v, plane distance) in metres."""
        rel = np.asarray(points, dtype=np.float64).reshape(-1, 3) - self.origin
        return rel @ self.u_axis, rel @ self.v_axis, rel @ self.normal

    def to_world(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return self.origin + np.multiply.outer(u, self.u_axis) + np.multiply.outer(v, self.v_axis)


@dataclass(frozen=True)
class TruthCamera:
    """A photo's true pose (the one photographed) and the pose written to exterior.txt.

    position : (3,) float64 C; rotation : (3, 3) M = world -> PATB; rotation_cv = FLIP @ M."""

    label: str
    image: str
    position: np.ndarray
    rotation: np.ndarray
    written_position: np.ndarray
    written_rotation: np.ndarray
    gain: np.ndarray

    @property
    def rotation_cv(self) -> np.ndarray:
        return FLIP @ self.rotation


class Truth:
    """The ground truth of a synthetic scene (``load_truth``)."""

    def __init__(self, folder: Path, data: dict):
        if data.get("format") != TRUTH_FORMAT:
            raise FxtexError(f"{folder}: not a {TRUTH_FORMAT} truth (format {data.get('format')!r})")
        self.folder = Path(folder)
        self.data = data
        self.origin = np.array(data["origin"], dtype=np.float64)
        self.calibration = dict(data["calibration"])
        self.faces: list[TruthFace] = []
        for f in data["faces"]:
            P = np.array(f["polygon"], dtype=np.float64)
            o, u, v = (np.array(f[k], dtype=np.float64) for k in ("origin", "u_axis", "v_axis"))
            rel = P - o
            self.faces.append(TruthFace(int(f["id"]), f["building"], f["kind"], P, np.array(f["normal"], dtype=np.float64), o, u, v,
                                        float(f["texel_size"]), tuple(f["size"]), f["png"], np.column_stack([rel @ u, rel @ v])))
        self.cameras: list[TruthCamera] = [
            TruthCamera(c["label"], c["image"], np.array(c["position"], dtype=np.float64), np.array(c["rotation"], dtype=np.float64),
                        np.array(c["written_position"], dtype=np.float64), np.array(c["written_rotation"], dtype=np.float64),
                        np.array(c["gain"], dtype=np.float64)) for c in data["cameras"]]
        self._textures: dict[int, np.ndarray] = {}
        self._lowpass: dict[tuple[int, float], np.ndarray] = {}
        self._triangles = self._scene_triangles()

    # ---- textures -----------------------------------------------------------------------
    def texture(self, face: int) -> np.ndarray:
        """(h, w, 3) uint8 RGB true texture of a face, row 0 at the top."""
        if face not in self._textures:
            from PIL import Image

            with Image.open(self.folder / self.faces[face].png) as im:
                self._textures[face] = np.asarray(im.convert("RGB"))
        return self._textures[face]

    def face_at(self, points: np.ndarray, normals: np.ndarray) -> np.ndarray:
        """(n,) int64 id of the truth face containing each point, -1 for none.

        points : (n, 3) float64 world metres; normals : (n, 3) or (3,) (any length, outward).
        Contained = plane distance < PLANE_TOLERANCE_M, normal within acos(NORMAL_AGREEMENT_COS)
        and inside the polygon (or within EDGE_TOLERANCE_M of its outline)."""
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        N = np.broadcast_to(np.asarray(normals, dtype=np.float64), P.shape)
        with np.errstate(invalid="ignore", divide="ignore"):
            N = N / np.linalg.norm(N, axis=1, keepdims=True)
        out = np.full(len(P), -1, dtype=np.int64)
        for face in self.faces:
            todo = out < 0
            if not todo.any():
                break
            u, v, d = face.to_frame(P)
            cand = todo & (np.abs(d) < PLANE_TOLERANCE_M) & (N @ face.normal > NORMAL_AGREEMENT_COS)
            if not cand.any():
                continue
            idx = np.flatnonzero(cand)
            uu, vv = u[idx], v[idx]
            inside = _inside_2d(uu, vv, face.polygon_2d) | (_edge_distance(uu, vv, face.polygon_2d) < EDGE_TOLERANCE_M)
            out[idx[inside]] = face.id
        return out

    def sample(self, points: np.ndarray, normals: np.ndarray) -> np.ndarray:
        """(n, 3) float64 RGB in [0, 255]: the true texture (bilinear between texel centres) at
        each world point; NaN where no truth face contains the point (see ``face_at``)."""
        return self._sample(points, normals, None)

    def sample_lowpass(self, points: np.ndarray, normals: np.ndarray, sigma_m: float) -> np.ndarray:
        """Like ``sample`` on the true texture blurred by a Gaussian of ``sigma_m`` metres (standard
        deviation on the facade): the reference for a bake at a coarser resolution (PSNR tests)."""
        if not sigma_m > 0:
            raise ValueError(f"sigma_m = {sigma_m!r}: must be positive")
        return self._sample(points, normals, float(sigma_m))

    def _sample(self, points, normals, sigma_m):
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        ids = self.face_at(P, normals)
        out = np.full((len(P), 3), np.nan)
        for fid in np.unique(ids[ids >= 0]):
            face = self.faces[int(fid)]
            sel = np.flatnonzero(ids == fid)
            u, v, _ = face.to_frame(P[sel])
            img = self._texture_f(int(fid), sigma_m)
            out[sel] = _bilinear(img, u / face.texel_size - 0.5, face.size[1] - v / face.texel_size - 0.5)
        return out

    def _texture_f(self, fid: int, sigma_m: float | None) -> np.ndarray:
        if sigma_m is None:
            return self.texture(fid)
        key = (fid, sigma_m)
        if key not in self._lowpass:
            cv2 = _cv2()
            sig = sigma_m / self.faces[fid].texel_size
            self._lowpass[key] = cv2.GaussianBlur(self.texture(fid).astype(np.float32), (0, 0), sigmaX=sig, sigmaY=sig,
                                                  borderType=cv2.BORDER_REPLICATE)
        return self._lowpass[key]

    def interior_points(self, face: int, spacing_m: float, inset_m: float = 0.0) -> np.ndarray:
        """(n, 3) float64 world points on a regular grid of the face, at least ``inset_m`` inside its outline."""
        f = self.faces[face]
        lo, hi = f.polygon_2d.min(axis=0), f.polygon_2d.max(axis=0)
        us = np.arange(lo[0] + spacing_m / 2, hi[0], spacing_m)
        vs = np.arange(lo[1] + spacing_m / 2, hi[1], spacing_m)
        uu, vv = (a.ravel() for a in np.meshgrid(us, vs))
        keep = _inside_2d(uu, vv, f.polygon_2d) & (_edge_distance(uu, vv, f.polygon_2d) >= inset_m)
        return f.to_world(uu[keep], vv[keep]).reshape(-1, 3)

    # ---- cameras ------------------------------------------------------------------------
    def camera(self, which: int | str) -> TruthCamera:
        """A camera by index or label (with or without the image extension)."""
        if isinstance(which, (int, np.integer)):
            return self.cameras[int(which)]
        for c in self.cameras:
            if which in (c.label, Path(c.image).name, Path(c.image).stem):
                return c
        raise KeyError(f"no camera {which!r} in {self.folder}")

    def project(self, points: np.ndarray, camera: int | str) -> np.ndarray:
        """World points (n, 3) -> (n, 2) float64 Metashape pixels of the *true* pose, by
        cv2.projectPoints with the conventions.md §5 mapping; NaN where Z_cv <= 0."""
        cv2 = _cv2()
        cam = self.camera(camera)
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        R_cv = cam.rotation_cv
        K, dist = _cv_intrinsics(self.calibration)
        rvec = cv2.Rodrigues(R_cv)[0]
        tvec = -R_cv @ (cam.position - self.origin)
        if len(P) == 0:
            return np.zeros((0, 2))
        uv, _ = cv2.projectPoints(P - self.origin, rvec, tvec, K, dist)
        uv = uv.reshape(-1, 2) + 0.5
        z = (P - cam.position) @ R_cv[2]
        uv[~(z > 0)] = np.nan
        return uv

    def visible(self, points: np.ndarray, camera: int | str, normals: np.ndarray | None = None) -> np.ndarray:
        """(n,) bool: the point shows in the camera's photo: in front, inside the frame, facing the
        camera (when normals (n, 3) are given) and not hidden by any scene triangle (buildings,
        ground, occluders; numpy ray cast, tolerance OCCLUSION_TOLERANCE_M)."""
        cam = self.camera(camera)
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        uv = self.project(P, camera)
        W, H = self.calibration["width"], self.calibration["height"]
        with np.errstate(invalid="ignore"):
            ok = (uv[:, 0] >= 0) & (uv[:, 0] <= W) & (uv[:, 1] >= 0) & (uv[:, 1] <= H)
        if normals is not None:
            N = np.broadcast_to(np.asarray(normals, dtype=np.float64), P.shape)
            ok &= np.einsum("ij,ij->i", N, cam.position - P) > 0
        idx = np.flatnonzero(ok)
        if idx.size:
            ok[idx] = ~_segments_blocked(cam.position - self.origin, P[idx] - self.origin, self._triangles)
        return ok

    def coverage(self, face: int) -> dict[str, float]:
        """{camera label: share of the face's interior samples it sees at an incidence below
        COVERAGE_MAX_INCIDENCE_DEG}, for the cameras seeing any."""
        f = self.faces[face]
        area = 0.5 * abs(np.sum(f.polygon_2d[:, 0] * np.roll(f.polygon_2d[:, 1], -1) - np.roll(f.polygon_2d[:, 0], -1) * f.polygon_2d[:, 1]))
        spacing = max(math.sqrt(area / COVERAGE_SAMPLES), 0.05)
        pts = self.interior_points(face, spacing, inset_m=min(0.2, 0.25 * spacing))
        if len(pts) == 0:
            return {}
        out = {}
        cos_max = math.cos(math.radians(COVERAGE_MAX_INCIDENCE_DEG))
        for c in self.cameras:
            to_cam = c.position - pts
            facing = (to_cam @ f.normal) / np.linalg.norm(to_cam, axis=1) > cos_max
            share = float(np.mean(self.visible(pts, c.label, f.normal) & facing))
            if share > 0:
                out[c.label] = round(share, 3)
        return out

    def _scene_triangles(self) -> np.ndarray:
        """(t, 3, 3) float64 local metres: every face polygon (fan from vertex 0, which the
        writer keeps fan-safe), the ground and the occluders."""
        tris = []
        for f in self.faces:
            P = f.polygon - self.origin
            tris += [np.stack([P[0], P[i], P[i + 1]]) for i in range(1, len(P) - 1)]
        G = np.array(self.data["ground"]["polygon"], dtype=np.float64) - self.origin
        tris += [np.stack([G[0], G[1], G[2]]), np.stack([G[0], G[2], G[3]])]
        for oc in self.data.get("occluders", []):
            V = np.array(oc["vertices"], dtype=np.float64) - self.origin
            tris += [V[list(t)] for t in oc["triangles"]]
        return np.array(tris)


def _bilinear(img: np.ndarray, col: np.ndarray, row: np.ndarray) -> np.ndarray:
    """(h, w, 3) image sampled at fractional (col, row) texel centres, edge clamped -> (n, 3) float64."""
    h, w = img.shape[:2]
    col = np.clip(col, 0.0, w - 1.0)
    row = np.clip(row, 0.0, h - 1.0)
    c0 = np.minimum(np.floor(col).astype(np.int64), w - 2) if w > 1 else np.zeros(len(col), np.int64)
    r0 = np.minimum(np.floor(row).astype(np.int64), h - 2) if h > 1 else np.zeros(len(row), np.int64)
    fc = (col - c0)[:, None]
    fr = (row - r0)[:, None]
    c1 = np.minimum(c0 + 1, w - 1)
    r1 = np.minimum(r0 + 1, h - 1)
    im = img.astype(np.float64) if img.dtype != np.float64 else img
    return ((im[r0, c0] * (1 - fc) + im[r0, c1] * fc) * (1 - fr) + (im[r1, c0] * (1 - fc) + im[r1, c1] * fc) * fr)


def _segments_blocked(origin: np.ndarray, targets: np.ndarray, tris: np.ndarray, chunk_elems: int = 2_000_000) -> np.ndarray:
    """(n,) bool: a triangle crosses the segment origin -> target before OCCLUSION_TOLERANCE_M of its end.

    Moller-Trumbore with the shared origin: s = O - v0 and q = s x e1 are per triangle only."""
    v0 = tris[:, 0]
    e1 = tris[:, 1] - v0
    e2 = tris[:, 2] - v0
    s = origin - v0
    q = np.cross(s, e1)
    e2q = np.einsum("tk,tk->t", e2, q)
    D = targets - origin
    L = np.linalg.norm(D, axis=1)
    t_max = 1.0 - OCCLUSION_TOLERANCE_M / np.maximum(L, 1e-12)
    blocked = np.zeros(len(D), dtype=bool)
    step = max(1, chunk_elems // max(len(tris), 1))
    for a in range(0, len(D), step):
        d = D[a:a + step]
        p = np.cross(d[:, None, :], e2[None, :, :])
        det = np.einsum("ntk,tk->nt", p, e1)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            u = np.einsum("ntk,tk->nt", p, s) * inv
            v = (d @ q.T) * inv
            t = e2q[None, :] * inv
        hit = (np.abs(det) > 1e-12) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-9) & (t < t_max[a:a + step, None])
        blocked[a:a + step] = hit.any(axis=1)
    return blocked


def load_truth(path: Path) -> Truth:
    """The ground truth of a synthetic scene: ``path`` is the scene folder, its truth/ folder or truth.json."""
    path = Path(path)
    if path.is_dir():
        path = path / "truth.json" if (path / "truth.json").is_file() else path / "truth" / "truth.json"
    if not path.is_file():
        raise FxtexError(f"{path}: no synthetic-scene truth here")
    return Truth(path.parent, json.loads(path.read_text()))


# --------------------------------------------------------------------------------------------
# CLI
# --------------------------------------------------------------------------------------------
def register_cli(sub) -> None:
    """Add ``fxtex synth OUT [--size S | --buildings N] [--photos-per-direction N] [--seed N] [--overwrite]``."""
    p = sub.add_parser("synth", help="write a synthetic city scene with known textures (the test oracle)",
                       description="Write a synthetic scene folder (scene.toml, buildings.obj, calibration.xml, exterior.txt, "
                                   "images/) with its ground truth in OUT/truth/. Needs OpenCV: pip install \"fxtex[synth]\".")
    p.add_argument("out", type=Path, metavar="OUT", help="scene folder to write")
    p.add_argument("--size", choices=sorted(PRESETS), default="small",
                   help="small: 6 buildings, 8 photos 1000x750; medium: 9, 12 of 1600x1200; large: 16, 12 (default small)")
    p.add_argument("--buildings", type=int, metavar="N", help="number of buildings (overrides the size's)")
    p.add_argument("--photos-per-direction", type=int, metavar="N", help="stations per view direction N/E/S/W")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing non-empty OUT")
    p.set_defaults(func=_cli_synth)


def _cli_synth(args) -> int:
    over = {"seed": args.seed}
    if args.buildings is not None:
        over["n_buildings"] = args.buildings
    if args.photos_per_direction is not None:
        over["photos_per_direction"] = args.photos_per_direction
    try:
        spec = SynthSpec.preset(args.size, **over)
    except ValueError as exc:
        raise FxtexError(str(exc)) from None
    out = write_synthetic_scene(args.out, spec, overwrite=args.overwrite)
    print(out)
    return 0


if __name__ == "__main__":
    import argparse
    import sys

    _parser = argparse.ArgumentParser(prog="python -m fxtex.synth")
    _parser.add_argument("-v", "--verbose", action="store_true")
    _sub = _parser.add_subparsers(dest="command")
    register_cli(_sub)
    _argv = sys.argv[1:]
    _args = _parser.parse_args(["synth", *[a for a in _argv if a not in ("-v", "--verbose")]])
    logging.basicConfig(level=logging.INFO if ("-v" in _argv or "--verbose" in _argv) else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    try:
        sys.exit(_args.func(_args))
    except FxtexError as _exc:
        print(f"fxtex synth: error: {_exc}", file=sys.stderr)
        sys.exit(2)
