"""The model's edges that show in a photo: creases between facades, outer boundaries (the ground
line of a model without floors), and points sampled along them at a spacing in image pixels.

Frames and units: world metres (E, N, H), float64; pixels are Metashape pixels of the photo's
frame (fxtex.camera). Facade ids are those of ``extract_facades`` (the depth pass's ids)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..camera import Camera, project
from ..scene.building import Building
from ..scene.facades import Facade
from ..scene.topology import weld_vertices

#: two facades meeting at a smaller angle between their normals make no visible crease
MIN_DIHEDRAL_DEG = 20.0
#: edges within this height of their building's lowest vertex are the ground line (left out)
GROUND_BAND_M = 0.3


@dataclass(frozen=True)
class ModelEdges:
    """Straight model edges. a, b : (n, 3) float64 world metres, the end points. facades : (n, 2)
    int64, the facade ids on either side (-1: none, an outer boundary)."""

    a: np.ndarray
    b: np.ndarray
    facades: np.ndarray

    def __len__(self) -> int:
        return len(self.a)


def model_edges(buildings: list[Building], facades: list[Facade], min_dihedral_deg: float = MIN_DIHEDRAL_DEG) -> ModelEdges:
    """Every triangle edge of the buildings where two facades meet at more than
    ``min_dihedral_deg`` (between their normals), or that only one triangle has (a boundary).
    Edges inside one facade (its triangulation) are not edges of the model. Vertices are welded
    by exact coordinates over all buildings."""
    if not buildings:
        return ModelEdges(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 2), np.int64))
    offsets = np.cumsum([0] + [len(b.vertices) for b in buildings])
    verts = np.concatenate([b.vertices for b in buildings]).astype(np.float64)
    faces = np.concatenate([b.faces + o for b, o in zip(buildings, offsets[:-1])])
    fo = np.cumsum([0] + [len(b.faces) for b in buildings])
    tri_facade = np.full(len(faces), -1, np.int64)
    for f in facades:   # per facade (not per triangle): its triangle indices at once
        tri_facade[fo[f.building] + f.triangles] = f.id
    normals = np.stack([f.normal for f in facades]) if facades else np.zeros((0, 3))
    w = weld_vertices(verts)[faces]
    s = np.concatenate([w[:, 0], w[:, 1], w[:, 2]])
    t = np.concatenate([w[:, 1], w[:, 2], w[:, 0]])
    tri = np.tile(np.arange(len(faces), dtype=np.int64), 3)
    lo, hi = np.minimum(s, t), np.maximum(s, t)
    key = lo * (len(verts) + 1) + hi
    order = np.argsort(key, kind="stable")
    key, tri, lo, hi = key[order], tri[order], lo[order], hi[order]
    starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    counts = np.diff(np.r_[starts, len(key)])
    fa = tri_facade[tri[starts]]
    # the second facade: the first triangle of the edge on another facade (-1: none)
    other = np.full(len(starts), -1, np.int64)
    grp = np.repeat(np.arange(len(starts)), counts)
    ff = tri_facade[tri]
    differs = (ff != fa[grp]) & (ff >= 0)
    idx = np.flatnonzero(differs)
    first = np.unique(grp[idx], return_index=True)
    other[first[0]] = ff[idx[first[1]]]
    keep = np.zeros(len(starts), bool)
    crease = other >= 0
    if crease.any():
        cos = np.einsum("ij,ij->i", normals[fa[crease]], normals[other[crease]])
        keep[crease] = cos < np.cos(np.radians(min_dihedral_deg))
    keep |= (counts == 1) & (fa >= 0)
    # Left out, measured to pull the fit off the true pose by 0.2-0.7 px on synthetic cities:
    # creases between two roof planes (ridges and hips: the same tiles on both sides, only
    # shading and tile-row shadows mark them) and the ground line (plinths, kerbs, cars and
    # vegetation; the model's terrain height is its least accurate part anyway).
    kind = np.array([f.kind for f in facades] + ["none"])
    ka, kb = kind[fa], kind[other]
    keep &= ~((ka == "roof") & (kb == "roof")) & (ka != "floor") & (kb != "floor")
    bottom = np.concatenate([np.full(len(b.vertices), b.vertices[:, 2].min()) for b in buildings])
    low = (verts[lo[starts], 2] - bottom[lo[starts]] < GROUND_BAND_M) & (verts[hi[starts], 2] - bottom[hi[starts]] < GROUND_BAND_M)
    keep &= ~low
    sel = starts[keep]
    return ModelEdges(verts[lo[sel]], verts[hi[sel]], np.stack([fa[keep], other[keep]], axis=1))


@dataclass(frozen=True)
class EdgePoints:
    """Points sampled on model edges for one photo. points : (m, 3) float64 world metres;
    direction : (m, 3) unit edge direction; facades : (m, 2) int64 (as ModelEdges.facades);
    edge : (m,) int64 index of the point's edge in ModelEdges."""

    points: np.ndarray
    direction: np.ndarray
    facades: np.ndarray
    edge: np.ndarray

    def __len__(self) -> int:
        return len(self.points)

    def subset(self, keep: np.ndarray) -> "EdgePoints":
        return EdgePoints(self.points[keep], self.direction[keep], self.facades[keep], self.edge[keep])


def sample_edges(edges: ModelEdges, camera: Camera, spacing_px: float, max_points: int,
                 end_margin_px: float = 2.0) -> EdgePoints:
    """Points every ``spacing_px`` image pixels along each edge as ``camera`` sees it (from its end
    points' projection), leaving ``end_margin_px`` free at both ends (corners match two edges);
    at most ``max_points`` (the spacing grows to fit). Edges not projectable at both ends or
    wholly off the frame give none."""
    if not len(edges):
        return EdgePoints(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 2), np.int64), np.zeros(0, np.int64))
    cal = camera.calibration
    ua = project(edges.a, camera)
    ub = project(edges.b, camera)
    length = np.linalg.norm(ub - ua, axis=1)
    with np.errstate(invalid="ignore"):
        off = (np.maximum(ua[:, 0], ub[:, 0]) < 0) | (np.minimum(ua[:, 0], ub[:, 0]) > cal.width) | \
              (np.maximum(ua[:, 1], ub[:, 1]) < 0) | (np.minimum(ua[:, 1], ub[:, 1]) > cal.height)
        ok = np.isfinite(length) & ~off & (length > 2 * end_margin_px + 1.0)
    length = np.where(ok, length, 0.0)
    usable = np.maximum(length - 2 * end_margin_px, 0.0)
    spacing = max(float(spacing_px), float(usable.sum()) / max(int(max_points), 1))
    n = np.where(ok, np.floor(usable / spacing).astype(np.int64) + 1, 0)
    n = np.minimum(n, max_points)
    total = int(n.sum())
    e = np.repeat(np.arange(len(n)), n)
    k = np.arange(total) - np.repeat(np.cumsum(n) - n, n)
    # evenly over the usable part of the edge, fractions of its (image) length
    frac = (end_margin_px + (k + 0.5) * usable[e] / n[e]) / np.maximum(length[e], 1e-9)
    d = edges.b - edges.a
    pts = edges.a[e] + frac[:, None] * d[e]
    direction = d[e] / np.linalg.norm(d[e], axis=1, keepdims=True)
    return EdgePoints(pts, direction, edges.facades[e], e)
