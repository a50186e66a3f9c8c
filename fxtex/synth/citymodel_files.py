"""Synthetic photos of a given city model (issue 13): ``photograph_city_model(model, out)``.

Takes a CityJSON file (the real samples of shared/data/citymodels) and gives a scene
folder whose photos show its buildings, each polygon textured with the synthetic city's
procedural textures (walls, pitched and flat roofs; ground surfaces grey), photographed by the
synthetic photographer (fxtex.synth.photographer: its camera pattern per cluster of buildings,
GL pinhole render, OpenCV lens) -- so a real model can be baked end to end with no real photos
(benchmarks/citymodels.py, tests/test_cityjson.py). The photographer reads the model itself
(``_read_cityjson``: fxtex's reader is what is under test); cameras, textures and photos are its
own, as for the synthetic city. The synthetic city written as a city model (``fxtex synth
--model-format``) is citymodel_grid's, re-exported here.
"""
from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path
from types import SimpleNamespace

import mapbox_earcut
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .city import _Building, _building_style
from .citymodel_grid import (  # noqa: F401
    MODEL_FORMATS,
    check_model_format,
    on_model_grid,
    write_city_model,
)
from .photographer import (
    _calibration,
    _DrawItem,
    _make_cameras,
    _photograph,
    _textured_triangles,
)
from .scene_files import _write_calibration, _write_exterior
from .spec import SynthSpec, _rng
from .textures import (
    TEXTURE_LEVEL_STEP,
    _flat_roof_texture,
    _pitched_roof_texture,
    _smooth_noise,
    _to_u8,
    _wall_texture,
)

#: buildings closer than this (metres, bounding boxes) are photographed together
CLUSTER_GAP_M = 25.0
#: the photos' flying distance is at least this many cluster radii (the footprint covers it)
RANGE_PER_RADIUS = 2.6


def _clusters(boxes: np.ndarray) -> np.ndarray:
    """(n,) int64 cluster of each building bounding box ((n, 2, 3) float64 metres): buildings
    whose boxes come within CLUSTER_GAP_M horizontally are in one cluster."""
    lo, hi = boxes[:, 0, :2], boxes[:, 1, :2]
    gap = np.maximum(0.0, np.maximum(lo[:, None] - hi[None, :], lo[None, :] - hi[:, None])).max(axis=2)
    a, b = np.nonzero(np.triu(gap <= CLUSTER_GAP_M, 1))
    graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(len(boxes), len(boxes)))
    return connected_components(graph, directed=False)[1].astype(np.int64)


#: CityJSON geometry types with surfaces: depth of their boundaries above the surface level
_DEPTH = {"MultiSurface": 1, "CompositeSurface": 1, "Solid": 2, "MultiSolid": 3, "CompositeSolid": 3}
_TEXTURED = ("Building", "BuildingPart", "BuildingInstallation", "Bridge", "BridgePart", "BridgeInstallation")


@dataclasses.dataclass
class _ModelBuilding:
    """One city object as the photographer draws it: world vertices (k, 3) float64, triangles
    (t, 3) int64, and per triangle its polygon's index and semantic type."""

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    polygon: np.ndarray
    semantic: list


def _read_cityjson(path: Path) -> list[_ModelBuilding]:
    """The photographer's own reading of a CityJSON file (kept apart from fxtex's reader, which is
    under test): per textured object its highest-LOD surface geometry, every polygon (holes
    included) triangulated by mapbox_earcut in its Newell plane."""
    doc = json.loads(path.read_text(encoding="utf-8"))
    t = doc.get("transform") or {"scale": [1.0, 1.0, 1.0], "translate": [0.0, 0.0, 0.0]}
    V = np.asarray(doc["vertices"], np.float64) * np.asarray(t["scale"]) + np.asarray(t["translate"])
    out = []
    for oid, obj in doc["CityObjects"].items():
        geoms = [g for g in obj.get("geometry") or [] if g.get("type") in _DEPTH]
        if obj.get("type") not in _TEXTURED or not geoms:
            continue
        geom = max(geoms, key=lambda g: str(g.get("lod")))
        sem = geom.get("semantics") or {}
        polys: list = []

        def walk(node, path, depth):
            if len(path) == depth:
                val = sem.get("values")
                for i in path:
                    val = val[i] if isinstance(val, list) and i < len(val) else None
                kind = sem["surfaces"][val].get("type") if isinstance(val, int) else None
                polys.append((node, kind))
                return
            for i, child in enumerate(node):
                walk(child, path + [i], depth)

        walk(geom["boundaries"], [], _DEPTH[geom["type"]])
        tris, owner = [], []
        kinds = [kind for _, kind in polys]
        for k, (rings, kind) in enumerate(polys):
            idx = np.concatenate([np.asarray(r, np.int64) for r in rings])
            P = V[idx] - V[idx[0]]
            q = P[:len(rings[0])]
            n = np.cross(q, np.roll(q, -1, axis=0)).sum(axis=0)
            if not np.linalg.norm(n) > 1e-12:
                continue
            n /= np.linalg.norm(n)
            e1 = np.cross(n, np.eye(3)[int(np.argmin(np.abs(n)))])
            e1 /= np.linalg.norm(e1)
            xy = np.column_stack([P @ e1, P @ np.cross(n, e1)])
            ends = np.cumsum([len(r) for r in rings]).astype(np.uint32)
            local = np.asarray(mapbox_earcut.triangulate_float64(xy, ends), np.int64).reshape(-1, 3)
            tris.append(idx[local])
            owner += [k] * len(local)
        if not tris:
            continue
        faces = np.concatenate(tris)
        used, inverse = np.unique(faces, return_inverse=True)
        out.append(_ModelBuilding(str(oid), V[used], inverse.reshape(-1, 3), np.asarray(owner, np.int64), kinds))
    return out


def _triangle_set_frame(P: np.ndarray, tris: np.ndarray, ts: float):
    """Texture frame of a set of triangles (a city-model polygon): origin, u, v, (w, h) texels and
    its corners in texture metres (k, 2), as city._frame does for an ordered planar polygon."""
    ref = P.min(axis=0)
    Q = P - ref
    n = np.cross(Q[tris[:, 1]] - Q[tris[:, 0]], Q[tris[:, 2]] - Q[tris[:, 0]]).sum(axis=0)
    n /= np.linalg.norm(n)
    u = np.cross([0.0, 0.0, 1.0], n)
    if np.linalg.norm(u) < 1e-9:
        u = np.array([1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(n, u)
    v /= np.linalg.norm(v)
    pu, pv = Q @ u, Q @ v
    m = 2 * ts
    umin, vmin = pu.min() - m, pv.min() - m
    w = int(np.ceil((pu.max() + m - umin) / ts))
    h = int(np.ceil((pv.max() + m - vmin) / ts))
    origin = ref + umin * u + vmin * v
    return origin, u, v, n, (w, h), np.column_stack([pu - umin, pv - vmin])


def photograph_city_model(model: Path, out: Path, spec: SynthSpec | None = None) -> dict:
    """A scene folder ``out`` whose photos show the buildings of the CityJSON file ``model``
    (copied byte for byte as out/<its name>), textured with the synthetic
    city's procedural textures: every polygon with triangles gets a wall texture (WallSurface and
    polygons without semantics), a pitched or flat roof texture (RoofSurface, OuterFloorSurface);
    ground surfaces are drawn grey. Buildings are photographed in clusters (CLUSTER_GAP_M): per
    cluster ``spec``'s camera pattern (fxtex.synth.photographer) around its centre, flying high
    enough for the footprint to cover it; photos named "C<cluster>_<label>". Writes scene.toml,
    calibration.xml, exterior.txt, images/*.jpg. Returns {"clusters", "photos", "polygons"}.

    The photographer reads the model itself (``_read_cityjson``): fxtex's reader is under test."""
    spec = spec or SynthSpec(width=800, height=600, photos_per_direction=1, truth_texel_m=0.05, supersample=1)
    model, out = Path(model), Path(out)
    buildings = _read_cityjson(model)
    out.mkdir(parents=True, exist_ok=False)
    (out / "images").mkdir()
    shutil.copyfile(model, out / model.name)
    boxes = np.array([[b.vertices.min(axis=0), b.vertices.max(axis=0)] for b in buildings])
    cluster = _clusters(boxes)
    lo_all = boxes[:, 0].min(axis=0)
    origin = np.round(0.5 * (lo_all + boxes[:, 1].max(axis=0)))
    ts = spec.truth_texel_m
    textures: dict[str, np.ndarray] = {}
    items: list = []
    n_poly = 0
    grey = np.full((8, 8, 3), 120, np.uint8)
    textures["grey"] = grey
    for bi, b in enumerate(buildings):
        rng = _rng(spec.seed, 21, bi)
        z0, z1 = float(b.vertices[:, 2].min()), float(b.vertices[:, 2].max())
        fake = _Building(b.name, "flat", b.vertices, [], z0, z0 + 0.8 * (z1 - z0), z1, _building_style(rng, "flat"))
        fs = b.polygon
        order = np.argsort(fs, kind="stable")
        cut = np.flatnonzero(np.r_[True, fs[order][1:] != fs[order][:-1]])
        for tri_idx in np.split(order, cut[1:]):
            s = int(fs[tri_idx[0]])
            sem = b.semantic[s]
            tris = b.faces[tri_idx]
            used, local = np.unique(tris, return_inverse=True)
            P = b.vertices[used]
            local = local.reshape(-1, 3)
            if sem in ("GroundSurface", "OuterCeilingSurface"):
                items.append(_DrawItem(_textured_triangles(P, local, np.zeros((len(P), 2)), origin), "grey"))
                continue
            o, u, v, n, size, poly2d = _triangle_set_frame(P, local, ts)
            prng = _rng(spec.seed, 22, bi, s)
            if sem in ("RoofSurface", "OuterFloorSurface") or (sem is None and abs(n[2]) > 0.26):
                img = _pitched_roof_texture(prng, size, ts, poly2d, fake) if abs(n[2]) < 0.97 else \
                    _flat_roof_texture(prng, size, ts, poly2d, fake)
            else:
                img = _wall_texture(prng, size, ts, poly2d, float(o[2] - z0), fake)
            key = f"b{bi}_s{s}"
            textures[key] = _to_u8(img, TEXTURE_LEVEL_STEP)
            w, h = size
            uv = np.column_stack([poly2d[:, 0] / (w * ts), 1.0 - poly2d[:, 1] / (h * ts)])
            items.append(_DrawItem(_textured_triangles(P, local, uv, origin), key))
            n_poly += 1
    # a ground plane under everything (slightly below the lowest vertex)
    lo, hi = boxes[:, 0].min(axis=0) - 200.0, boxes[:, 1].max(axis=0) + 200.0
    zg = lo_all[2] - 0.3
    Pg = np.array([[lo[0], lo[1], zg], [hi[0], lo[1], zg], [hi[0], hi[1], zg], [lo[0], hi[1], zg]])
    ground = (np.clip(110 + 25 * _smooth_noise(_rng(spec.seed, 23), 256, 256, 16), 0, 255)[..., None]
              * np.array([1.0, 1.0, 0.95])).astype(np.uint8)
    textures["ground"] = ground
    uvg = (Pg[:, :2] - Pg[0, :2]) / 40.0
    items.insert(0, _DrawItem(_textured_triangles(Pg, np.array([[0, 1, 2], [0, 2, 3]]), uvg, origin), "ground", ground=True))

    cal = _calibration(spec)
    cams = []
    for c in range(int(cluster.max()) + 1):
        sel = cluster == c
        clo, chi = boxes[sel, 0].min(axis=0), boxes[sel, 1].max(axis=0)
        centre = np.array([(clo[0] + chi[0]) / 2, (clo[1] + chi[1]) / 2, clo[2]])
        radius = max(float(np.linalg.norm((chi - clo)[:2])) / 2, 10.0)
        cspec = dataclasses.replace(spec, gsd_m=max(spec.gsd_m, RANGE_PER_RADIUS * radius / spec.focal),
                                    seed=spec.seed + c)
        for cam in _make_cameras(cspec, SimpleNamespace(centre=centre, radius=radius)):
            cams.append(dataclasses.replace(cam, label=f"C{c:02d}_{cam.label}"))
    _photograph(spec, cal, cams, items, textures, origin, {"ground"}, out / "images")
    _write_calibration(out / "calibration.xml", cal)
    _write_exterior(out / "exterior.txt", cams)
    (out / "scene.toml").write_text(
        f"# Synthetic photos of {model.name} (fxtex.synth.citymodel_files.photograph_city_model)\n"
        f'[buildings]\npath = "{model.name}"\n\n'
        '[[sensors]]\ncalibration = "calibration.xml"\nimages = "images/*.jpg"\n\n'
        '[exterior]\npath = "exterior.txt"\n\n'
        f"[bake]\ntexel_size = {max(0.05, round(min(spec.gsd_m, 0.25), 2))!r}\nregister = false\n")
    return {"clusters": int(cluster.max()) + 1, "photos": len(cams), "polygons": n_poly}
