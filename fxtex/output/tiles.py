"""3D Tiles 1.1 of a finished output folder: ``write_tiles(out)`` -> ``OUT/tiles/tileset.json``.

Works from OUT's own files, so ``fxtex tiles OUT`` needs nothing else: report.json (the CRS, the
local origin, each building's name / id / attributes, each facade's chart and coverage, the farm's
chunks and their buildings), model.obj (the exact float64 vertices, per building, with the atlas
texel position of every textured corner), the atlas pages and model.glb's materials (alpha).

    tiles/tileset.json     3D Tiles 1.1: root tile with the transform local ENU frame -> ECEF, a tile
                           per render-farm chunk (grouped under parent tiles by CHILDREN_PER_PARENT
                           when there are many), box bounding volumes in the ENU frame
    tiles/<K>-of-<N>.glb   glTF 2.0 binary of the chunk's buildings: positions in the ENU frame
                           (metres, float32, relative to the tile's centre in its node's float64
                           translation, Y up as glTF wants: (E, U, -N)), the chunk's charts repacked
                           into its own texture page(s) (JPEG when the materials are opaque, PNG
                           with alpha when model.glb's use it), EXT_mesh_features (_FEATURE_ID_0:
                           the building) and EXT_structural_metadata (one row per building: id, name,
                           facade counts, coverage and its attributes), KHR_materials_unlit (the
                           photos' own light; PBR as fallback)

Coordinates: every vertex goes through pyproj from the scene's CRS to ECEF (EPSG:4978) in float64
and then into the east-north-up frame at the local origin (so the curvature of the Earth and the
projection's scale are those of the CRS). A 2D projected CRS's heights are taken as ellipsoidal
heights (PROJ's default); a compound CRS with a vertical datum is transformed by PROJ, which falls
back to the same when its geoid grid is not installed.
"""
from __future__ import annotations

import json
import logging
import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import OutputError, SceneError, write_error
from . import outdir
from .export import GLB_FILE, OBJ_FILE, REPORT_FILE, remove_path
from .report import fxtex_version
from .tiles_content import (
    AtlasPages,
    chart_of_triangles,
    charts_of,
    glb_materials,
    read_model_obj,
    tile_glb,
)

log = logging.getLogger(__name__)

TILES_FOLDER = "tiles"
TILESET_FILE = "tileset.json"

#: Chunk tiles per parent tile: a city of many chunks gets a tree, not one root with hundreds of children.
CHILDREN_PER_PARENT = 8


# --------------------------------------------------------------------------- coordinate frame


@dataclass(frozen=True)
class Frame:
    """The tileset's local east-north-up frame. origin_ecef : (3,) float64 metres; rotation :
    (3, 3) float64 whose columns are east, north and up in ECEF."""

    crs: str
    origin_ecef: np.ndarray
    rotation: np.ndarray
    transformer: object

    def to_enu(self, xyz: np.ndarray) -> np.ndarray:
        """(n, 3) float64 world coordinates in the CRS -> (n, 3) float64 ENU metres."""
        xyz = np.asarray(xyz, np.float64).reshape(-1, 3)
        x, y, z = self.transformer.transform(xyz[:, 0], xyz[:, 1], xyz[:, 2])
        ecef = np.column_stack([x, y, z])
        if not np.all(np.isfinite(ecef)):
            bad = int(np.flatnonzero(~np.isfinite(ecef).all(axis=1))[0])
            raise SceneError(f"{self.crs}: vertex {xyz[bad].tolist()} cannot be transformed to Earth-centred "
                             "coordinates (outside the CRS's area?)")
        return (ecef - self.origin_ecef) @ self.rotation

    def matrix(self) -> list[float]:
        """The 4x4 ENU -> ECEF transform, column-major as tileset.json wants."""
        m = np.eye(4)
        m[:3, :3] = self.rotation
        m[:3, 3] = self.origin_ecef
        return [float(v) for v in m.T.ravel()]


def crs_frame(crs: str | None, origin, where: str) -> Frame:
    """The ENU frame at ``origin`` (3,) world metres in ``crs``; SceneError naming ``where`` when the
    scene has no CRS, or one pyproj does not know or cannot take to ECEF."""
    if not crs:
        raise SceneError(f"{where}: the scene has no coordinate reference system, and 3D Tiles need one: add "
                         "[crs] epsg = CODE to scene.toml (a CityJSON/CityGML model names its own) and bake again, "
                         "or give it: fxtex tiles OUT --crs EPSG:CODE")
    import pyproj  # here: only tiles need it

    try:
        source = pyproj.CRS.from_user_input(crs)
        to_ecef = pyproj.Transformer.from_crs(source, pyproj.CRS.from_epsg(4978), always_xy=True)
    except pyproj.exceptions.ProjError as exc:      # CRSError is one
        raise SceneError(f"{where}: unknown coordinate reference system {crs!r} ({exc})") from None
    if source.is_geographic:
        raise SceneError(f"{where}: {crs!r} is geographic (degrees); the buildings are in projected metres")
    o = np.asarray(origin, np.float64).reshape(3)
    c = np.array(to_ecef.transform(o[0], o[1], o[2]), np.float64)
    if not np.all(np.isfinite(c)):
        raise SceneError(f"{where}: the local origin {o.tolist()} cannot be transformed from {crs} to "
                         "Earth-centred coordinates (outside the CRS's area, or the wrong CRS?)")
    lon, lat, _ = pyproj.Transformer.from_crs(pyproj.CRS.from_epsg(4978), pyproj.CRS.from_epsg(4979),
                                              always_xy=True).transform(*c)
    lam, phi = math.radians(lon), math.radians(lat)
    east = [-math.sin(lam), math.cos(lam), 0.0]
    north = [-math.sin(phi) * math.cos(lam), -math.sin(phi) * math.sin(lam), math.cos(phi)]
    up = [math.cos(phi) * math.cos(lam), math.cos(phi) * math.sin(lam), math.sin(phi)]
    return Frame(str(crs), c, np.array([east, north, up], np.float64).T, to_ecef)


# --------------------------------------------------------------------------- tileset


def _box(lo: np.ndarray, hi: np.ndarray) -> list[float]:
    """3D Tiles box of the axis-aligned (lo, hi): centre, then the three half-axes (a zero-thickness
    side gets 1 cm: a box must not be degenerate)."""
    c = 0.5 * (lo + hi)
    half = np.maximum(0.5 * (hi - lo), 0.01)
    return [float(v) for v in (*c, half[0], 0, 0, 0, half[1], 0, 0, 0, half[2])]


def _read_report(out: Path) -> dict:
    path = out / REPORT_FILE
    try:
        report = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise OutputError(f"{path}: not found: {out} is not a finished fxtex output (bake or merge it first)") from None
    except (OSError, ValueError) as exc:
        raise OutputError(f"{path}: cannot read it ({exc})") from None
    if not isinstance(report, dict) or "fxtex_version" not in report:
        raise OutputError(f"{path}: not an fxtex report.json")
    return report


def _building_rows(report: dict, names: list[str]) -> list[dict]:
    """Per building (report.json "buildings", else model.obj's names): the property table row."""
    info = report.get("buildings")
    if not isinstance(info, list) or len(info) != len(names):
        info = [{"name": n, "id": None, "attributes": {}} for n in names]
    rows = []
    for b in info:
        name = str(b.get("name") or "")
        rows.append({"id": str(b.get("id") or name), "name": name, "walls": 0, "roofs": 0, "facades_baked": 0,
                     "coverage": 0.0, "attributes": dict(b.get("attributes") or {}), "_texels": 0, "_covered": 0})
    for f in report.get("facades", []):
        bi = int(f.get("building_index", -1))
        if not 0 <= bi < len(rows):
            continue
        r = rows[bi]
        kind = f.get("kind")
        if kind == "wall":
            r["walls"] += 1
        elif kind == "roof":
            r["roofs"] += 1
        if f.get("baked"):
            r["facades_baked"] += 1
            r["_texels"] += int(f.get("polygon_texels") or 0)
            r["_covered"] += int(f.get("covered_texels") or 0)
    for r in rows:
        r["coverage"] = r["_covered"] / r["_texels"] if r["_texels"] else 0.0
    return rows


def write_tiles(out: str | Path, *, crs: str | None = None, say: Callable[[str], None] = log.info) -> Path:
    """Write ``OUT/tiles/`` (see the module docstring) from the finished output folder ``out``.

    crs : the buildings' CRS (EPSG code, WKT, PROJ), for an output of a scene without one; given,
    it wins over report.json's. Returns the path of tileset.json. The tiles are written into a temporary folder
    beside and renamed to ``OUT/tiles`` (replacing an older one) when complete. SceneError (exit 2)
    without a CRS or with one pyproj cannot use; OutputError when OUT is not a finished fxtex
    output."""
    out = Path(out)
    report = _read_report(out)
    crs = crs or report.get("crs")
    frame = crs_frame(crs, report.get("local_origin", [0, 0, 0]), str(out / REPORT_FILE))
    files = report.get("files", {})
    atlas = files.get("atlas", [])
    model = read_model_obj(out / files.get("obj", OBJ_FILE))
    pages = AtlasPages(out, atlas)
    rows = _building_rows(report, model.names)
    charts = charts_of(report)
    tri_chart = chart_of_triangles(model, charts, pages.sizes) if len(model.tri_v) else np.zeros(0, np.int64)
    if (tri_chart < 0).any():
        raise OutputError(f"{out / OBJ_FILE}: {int((tri_chart < 0).sum())} textured triangles lie on no chart "
                          f"of {REPORT_FILE}: the files are not of one bake (bake again)")
    enu = frame.to_enu(model.vertices)
    materials = glb_materials(out / files.get("glb", GLB_FILE))

    chunks = report.get("chunks") or {}
    groups = chunks.get("buildings") if isinstance(chunks.get("buildings"), list) else None
    if groups is None:      # an output of an fxtex before report.json listed them: one tile
        groups = [list(range(len(model.names)))]
    n = len(groups)

    outdir.clean_leftovers(out, base=TILES_FOLDER)
    tmp = out / f".{TILES_FOLDER}.tmp-{outdir.owner_tag()}"
    final = out / TILES_FOLDER
    try:
        tmp.mkdir()
        leaves = []
        for k, group in enumerate(groups, start=1):
            group = [int(b) for b in group]
            blob, lo, hi = tile_glb(model, enu, group, [rows[b] for b in group], tri_chart, charts, pages, materials)
            if not blob:
                continue
            name = f"{k}-of-{n}.glb"
            (tmp / name).write_bytes(blob)
            leaves.append({"boundingVolume": {"box": _box(lo, hi)}, "geometricError": 0.0,
                           "content": {"uri": name}, "_lo": lo, "_hi": hi})
        if not leaves:
            raise OutputError(f"{out}: the model has no triangles: nothing to tile")
        level = leaves
        while len(level) > CHILDREN_PER_PARENT:     # chunks are Morton runs: consecutive ones are neighbours
            parents = []
            for i in range(0, len(level), CHILDREN_PER_PARENT):
                kids = level[i:i + CHILDREN_PER_PARENT]
                lo = np.min([t["_lo"] for t in kids], axis=0)
                hi = np.max([t["_hi"] for t in kids], axis=0)
                parents.append({"boundingVolume": {"box": _box(lo, hi)}, "geometricError": float(np.linalg.norm(hi - lo)),
                                "refine": "ADD", "children": kids, "_lo": lo, "_hi": hi})
            level = parents
        lo = np.min([t["_lo"] for t in level], axis=0)
        hi = np.max([t["_hi"] for t in level], axis=0)
        error = max(float(np.linalg.norm(hi - lo)), 1.0)

        def strip(t):
            t.pop("_lo", None)
            t.pop("_hi", None)
            for c in t.get("children", []):
                strip(c)
            return t

        root = {"transform": frame.matrix(), "boundingVolume": {"box": _box(lo, hi)}, "geometricError": error,
                "refine": "ADD", "children": [strip(t) for t in level]}
        tileset = {"asset": {"version": "1.1", "generator": f"fxtex {fxtex_version()}",
                             "extras": {"fxtex": {"crs": frame.crs, "local_origin": report.get("local_origin"),
                                                  "frame": "east-north-up at the local origin"}}},
                   "geometricError": error, "root": root}
        (tmp / TILESET_FILE).write_text(json.dumps(tileset, indent=1, allow_nan=False) + "\n", encoding="utf-8")
        if final.exists() or final.is_symlink():
            aside = out / f".{TILES_FOLDER}.old-{outdir.owner_tag()}"
            os.rename(final, aside)
            os.rename(tmp, final)
            remove_path(aside, missing_ok=True)
        else:
            os.rename(tmp, final)
    except BaseException as exc:
        remove_path(tmp, missing_ok=True)
        if isinstance(exc, OSError) and not isinstance(exc, OutputError):
            raise write_error(final, exc, "cannot write the 3D Tiles") from exc
        raise
    size = sum(p.stat().st_size for p in final.iterdir())
    say(f"tiles: {len(leaves)} tile{'s' * (len(leaves) != 1)}, {size / 1e6:.1f} MB -> {final / TILESET_FILE}")
    return final / TILESET_FILE
