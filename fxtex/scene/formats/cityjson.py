"""CityJSON 1.0, 1.1 and 2.0 and CityJSONSeq (``.city.jsonl``, as 3DBAG serves it) into Buildings.

``read_cityjson(path, lod=None) -> CityModel`` (citymodel.py). Gzip files are read too.

- Vertices: ``world = vertex * transform.scale + transform.translate`` in float64 (integer vertices);
  a 1.0 file without ``transform`` has its coordinates as given. The file's vertices are never
  changed (the writer gives them back as read).
- City objects textured: TEXTURED_TYPES (Building, BuildingPart, BuildingInstallation and the
  bridge ones); one Building per such object with surface geometry, named by its id, with its
  ``attributes``. Others (terrain, roads, vegetation, extensions "+...") are kept for the writer
  and not textured.
- Geometry: MultiSurface, CompositeSurface, Solid, MultiSolid, CompositeSolid (every shell of a
  solid: the exterior and interior ones); MultiPoint, MultiLineString and GeometryInstance are not
  surfaces and are skipped; any other type is an error. LOD: per object the geometry of ``lod``
  ("2.2"; exact) or, by default, its highest LOD2 ("2" < "2.0" < "2.1" < "2.2" < "2.3"), else its
  highest LOD; the first such geometry where an object has several.
- Each polygon is a SourceSurface with id = its boundary path "g/s" (Multi/CompositeSurface),
  "g/shell/s" (Solid), "g/solid/shell/s" (Multi/CompositeSolid), g the geometry's index in the
  object's "geometry" list; its semantic type from ``semantics`` (surfaces[values[...]].type).
- CRS: metadata.referenceSystem -> "EPSG:<code>" (citymodel.epsg_from_reference).

Errors are SceneError naming the file (and line: broken JSON, a CityJSONSeq feature) and the
city object, geometry and surface at fault: broken JSON, not CityJSON, an unsupported version,
a ring with fewer than 3 points, a vertex index out of range, an unknown geometry type, a
semantics value out of range, a malformed vertex.
"""
from __future__ import annotations

import gzip
import json
import math
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...errors import SceneError
from ..building import SourceSurface
from .citymodel import CityModel, CityObjectInfo, epsg_from_reference, make_buildings
from .polygons import MAX_COORDINATE_M

#: city object types that get textures (one Building each)
TEXTURED_TYPES = ("Building", "BuildingPart", "BuildingInstallation", "Bridge", "BridgePart",
                  "BridgeInstallation")
#: geometry types with surfaces, and the depth of their boundaries above the surface level
SURFACE_DEPTH = {"MultiSurface": 1, "CompositeSurface": 1, "Solid": 2, "MultiSolid": 3, "CompositeSolid": 3}
#: geometry types without surfaces, skipped
NON_SURFACE_TYPES = ("MultiPoint", "MultiLineString", "GeometryInstance")
SUPPORTED_VERSIONS = ("1.0", "1.1", "2.0")


@dataclass
class CityJSONDocument:
    """A CityJSON file as read, for the writer (fxtex.output.cityjson).

    header : the CityJSON object (for a plain file the whole document, its CityObjects and
    vertices included; for CityJSONSeq the first line). features : the documents holding city
    objects and vertices: [header] for a plain file, the CityJSONFeature lines for a sequence
    (feature vertex indices are local to the feature). seq : whether the file is CityJSONSeq.
    feature_lines : 1-based line of each feature (1 for a plain file).
    vertex_offset : (len(features),) int64 first global vertex index of each feature.
    chosen : {(feature index, object id): geometry index} of every textured object's geometry,
    in the order of the scene's buildings (keys of objects that got a Building).
    texts : the text each document was parsed from ([file] for a plain file, [header line,
    feature lines...] for a sequence), for the writer, which changes only what it must."""

    header: dict
    features: list[dict]
    seq: bool
    feature_lines: list[int]
    vertex_offset: np.ndarray
    chosen: dict[tuple[int, str], int] = field(default_factory=dict)
    texts: list[str] | None = None

    @property
    def version(self) -> str:
        return str(self.header.get("version", ""))

    def transform(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(scale (3,), translate (3,)) float64 of the header's transform, None without one."""
        t = self.header.get("transform")
        if not t:
            return None
        return np.asarray(t["scale"], np.float64), np.asarray(t["translate"], np.float64)

    def world_vertices(self, feature: int) -> np.ndarray:
        """(n, 3) float64 world metres of one feature's vertices (the reader's arithmetic)."""
        return _world(self.features[feature].get("vertices", []), self.transform(), "", 0)


def _open_text(path: Path) -> str:
    try:
        raw = path.read_bytes()
        if raw[:2] == b"\x1f\x8b":
            raw = gzip.decompress(raw)
    except (OSError, EOFError, zlib.error) as e:
        raise SceneError(f"{path}: cannot read: {getattr(e, 'strerror', None) or e}") from e
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = raw[:e.start].count(b"\n") + 1
        raise SceneError(f"{path}:{line}: not UTF-8 text (byte {e.start}): not a CityJSON file") from e


def _loads(path: Path, text: str, line0: int = 0) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise SceneError(f"{path}:{line0 + e.lineno}: broken JSON: {e.msg} (column {e.colno})") from None
    except RecursionError:
        raise SceneError(f"{path}:{line0 + 1}: broken JSON: nested too deep") from None


def _lod_key(lod: str) -> tuple:
    parts = []
    for p in lod.split("."):
        try:
            parts.append(int(p))
        except ValueError:
            parts.append(-1)
    return tuple(parts)


def normalise_lod(value: Any) -> str:
    """A geometry's lod as a string: "2.2" stays, 1.0's numbers become strings (2 -> "2",
    2.0 -> "2", 2.2 -> "2.2")."""
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, (int, float)):
        if isinstance(value, float) and math.isfinite(value) and value == int(value):
            return str(int(value))
        return repr(value) if isinstance(value, float) else str(value)
    return str(value)


def _world(vertices: Any, transform, where: str, line: int) -> np.ndarray:
    """(n, 3) float64 world metres of a CityJSON vertex list, SceneError naming the first bad one."""
    if not isinstance(vertices, list):
        raise SceneError(f"{where}: 'vertices' is not a list")
    if not vertices:
        return np.zeros((0, 3))
    try:
        raw = np.array(vertices)
        ok = raw.ndim == 2 and raw.shape[1] == 3 and raw.dtype.kind in ("iu" if transform is not None else "iuf")
    except (ValueError, TypeError, OverflowError):
        ok = False
    if ok:
        arr = raw.astype(np.float64)
        ok = bool(np.isfinite(arr).all())
    if not ok:
        for i, v in enumerate(vertices):     # only on failure: name the vertex
            good = (isinstance(v, list) and len(v) == 3 and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v)
                and (transform is None or all(isinstance(x, int) for x in v)))
            if not good:
                want = "3 integers (the file has a transform)" if transform is not None else "3 numbers"
                raise SceneError(f"{where}: vertex {i} is {json.dumps(v)[:60]}, expected {want}")
        raise SceneError(f"{where}: malformed vertices")
    if transform is not None:
        scale, translate = transform
        arr = arr * scale + translate
    if arr.size and np.abs(arr).max() > MAX_COORDINATE_M:
        i = int(np.argmax(np.abs(arr).max(axis=1)))
        raise SceneError(f"{where}: vertex {i} lies beyond +-{MAX_COORDINATE_M:g} m (projected metres expected)")
    return arr


def read_cityjson(path: Path, lod: str | None = None) -> CityModel:
    """Read a CityJSON or CityJSONSeq file (module docstring). lod : "2.2" etc., None for the
    highest LOD2 per object."""
    path = Path(path)
    text = _open_text(path)
    want = None if lod is None else normalise_lod(lod)
    stripped = text.lstrip()
    first_line, _, rest = stripped.partition("\n")
    lead = text[:len(text) - len(stripped)].count("\n")
    seq = False
    if rest.strip():
        try:
            head = json.loads(first_line)
            seq = isinstance(head, dict) and head.get("type") == "CityJSON" and \
                rest.lstrip().startswith("{") and '"CityJSONFeature"' in rest.split("\n", 1)[0]
        except json.JSONDecodeError:
            seq = False
    if seq:
        header = head
        features, lines = [], []
        texts = [first_line]
        for i, line in enumerate(text.split("\n")[lead + 1:], start=lead + 2):
            if not line.strip():
                continue
            feat = _loads(path, line, i - 1)
            if not isinstance(feat, dict) or feat.get("type") != "CityJSONFeature":
                raise SceneError(f"{path}:{i}: expected a CityJSONFeature, got "
                                 f"{(feat.get('type') if isinstance(feat, dict) else type(feat).__name__)!r}")
            features.append(feat)
            lines.append(i)
            texts.append(line)
    else:
        header = _loads(path, text)
        features, lines = [header], [1]
        texts = [text]
    if not isinstance(header, dict) or header.get("type") != "CityJSON":
        got = header.get("type") if isinstance(header, dict) else type(header).__name__
        raise SceneError(f"{path}:1: not a CityJSON file (\"type\" is {got!r}, expected \"CityJSON\")")
    version = str(header.get("version", ""))
    if not any(version == v or version.startswith(v + ".") for v in SUPPORTED_VERSIONS):
        raise SceneError(f"{path}:1: CityJSON version {version!r} is not supported "
                         f"(fxtex reads {', '.join(SUPPORTED_VERSIONS)})")
    transform = None
    t = header.get("transform")
    if t is not None:
        try:
            scale = np.asarray(t["scale"], np.float64)
            translate = np.asarray(t["translate"], np.float64)
            if scale.shape != (3,) or translate.shape != (3,) or not (np.isfinite(scale).all() and np.isfinite(translate).all()):
                raise ValueError
        except (KeyError, TypeError, ValueError):
            raise SceneError(f"{path}:1: malformed \"transform\" (expected \"scale\" and \"translate\", "
                             "3 numbers each)") from None
        transform = (scale, translate)
    elif not version.startswith("1.0"):
        raise SceneError(f"{path}:1: CityJSON {version} without \"transform\" (required since 1.1)")
    md = header.get("metadata") or {}
    crs = epsg_from_reference(md.get("referenceSystem") if isinstance(md, dict) else None,
                              f"{path}:1: metadata.referenceSystem")

    # world vertices of all features, one global index space
    worlds, offsets = [], []
    n = 0
    for fi, feat in enumerate(features):
        where = f"{path}:{lines[fi]}" + (f": feature {feat.get('id')!r}" if seq else "")
        if not isinstance(feat.get("CityObjects"), dict):
            raise SceneError(f"{where}: no \"CityObjects\" object")
        w = _world(feat.get("vertices", []), transform, where, lines[fi])
        offsets.append(n)
        n += len(w)
        worlds.append(w)
    V = np.concatenate(worlds) if worlds else np.zeros((0, 3))
    doc = CityJSONDocument(header=header, features=features, seq=seq, feature_lines=lines,
                           vertex_offset=np.asarray(offsets, np.int64), texts=texts)

    corners: list = []
    ring_sizes: list[int] = []
    ring_base: list[int] = []
    poly_rings: list[int] = []
    poly_object: list[int] = []
    poly_line: list[int] = []
    surfaces: list[SourceSurface] = []
    objects: list[CityObjectInfo] = []
    by_type: dict[str, int] = {}
    lods_found: dict[str, int] = {}
    lods_used: dict[str, int] = {}
    without_lod2 = 0
    for fi, feat in enumerate(features):
        base = int(offsets[fi])
        line = lines[fi] if seq else 0
        loc = f"{path}:{lines[fi]}" if seq else f"{path}"
        for oid, obj in feat["CityObjects"].items():
            if not isinstance(obj, dict):
                raise SceneError(f"{loc}: CityObject {oid!r} is not an object")
            otype = str(obj.get("type"))
            by_type[otype] = by_type.get(otype, 0) + 1
            geoms = obj.get("geometry") or []
            if not isinstance(geoms, list):
                raise SceneError(f"{loc}: CityObject {oid!r}: \"geometry\" is not a list")
            cands = []
            for g, geom in enumerate(geoms):
                if not isinstance(geom, dict):
                    raise SceneError(f"{loc}: CityObject {oid!r} geometry {g}: not an object")
                gtype = geom.get("type")
                if gtype in NON_SURFACE_TYPES:
                    continue
                if gtype not in SURFACE_DEPTH:
                    raise SceneError(f"{loc}: CityObject {oid!r} geometry {g}: unknown geometry type {gtype!r} "
                                     f"(expected one of {', '.join(list(SURFACE_DEPTH) + list(NON_SURFACE_TYPES))})")
                glod = normalise_lod(geom.get("lod"))
                lods_found[glod] = lods_found.get(glod, 0) + 1
                cands.append((g, glod))
            if otype not in TEXTURED_TYPES or not cands:
                continue
            if want is not None:
                pick = [c for c in cands if c[1] == want]
            else:
                pick = [c for c in cands if c[1].split(".")[0] == "2"]
                if not pick:
                    without_lod2 += 1
                    pick = cands
                best = max(_lod_key(c[1]) for c in pick)
                pick = [c for c in pick if _lod_key(c[1]) == best]
            if not pick:
                continue
            g, glod = pick[0]
            geom = geoms[g]
            o = len(objects)
            objects.append(CityObjectInfo(object_id=str(oid), type=otype, attributes=obj.get("attributes") or {},
                                          source=f"{loc}: CityObject {oid!r}"))
            lods_used[glod] = lods_used.get(glod, 0) + 1
            doc.chosen[(fi, str(oid))] = g
            n0 = len(poly_rings)
            _walk(geom, g, base, f"{loc}: CityObject {oid!r} geometry {g}", corners, ring_sizes, ring_base,
                  poly_rings, surfaces)
            k = len(poly_rings) - n0
            poly_object += [o] * k
            poly_line += [line] * k
    if want is not None and not objects:
        raise SceneError(f"{path}: no geometry of LOD {want} in a textured city object "
                         f"(LODs found: {', '.join(sorted(lods_found, key=_lod_key)) or 'none'})")
    def describe(p: int) -> str:
        sid = surfaces[p].id
        return f"{objects[poly_object[p]].source} geometry {sid.split('/')[0]} surface {sid}"

    try:
        flat = np.array(corners) if corners else np.zeros(0, np.int64)
        ok = flat.ndim == 1 and flat.dtype.kind in "iu"
    except (ValueError, TypeError, OverflowError):
        ok = False
    if not ok:       # name the first corner that is not a whole number (a Python step only here)
        k = next(i for i, c in enumerate(corners) if not (isinstance(c, int) and not isinstance(c, bool)))
        r = int(np.searchsorted(np.cumsum(ring_sizes), k, side="right"))
        p = int(np.searchsorted(np.cumsum(poly_rings), r, side="right"))
        raise SceneError(f"{describe(p)}: vertex index {json.dumps(corners[k])[:40]} is not a whole number")
    flat = flat.astype(np.int64)
    if seq and len(flat):
        flat = flat + np.repeat(np.asarray(ring_base, np.int64), ring_sizes)

    buildings, stats = make_buildings(path, V, flat, np.asarray(ring_sizes, np.int64),
                                      np.asarray(poly_rings, np.int64), np.asarray(poly_object, np.int64),
                                      surfaces, objects, np.asarray(poly_line, np.int64), describe)
    stats.update({
        "city_objects": sum(by_type.values()),
        "objects_by_type": dict(sorted(by_type.items())),
        "textured_objects": len(buildings),
        "vertices": int(len(V)),
        "lods_found": {k: lods_found[k] for k in sorted(lods_found, key=_lod_key)},
        "lods_used": {k: lods_used[k] for k in sorted(lods_used, key=_lod_key)},
        "objects_without_lod2": without_lod2,
        "cityjsonseq_features": len(features) if seq else None,
        "appearance_themes": _themes(features),
        "transform": transform is not None,
    })
    return CityModel(format="CityJSONSeq" if seq else "CityJSON", version=version, path=path, crs=crs,
                     buildings=buildings, document=doc, lod=want, stats=stats)


def _themes(features: list[dict]) -> list[str]:
    """Texture and material themes found in the geometries (sorted)."""
    themes = set()
    for feat in features:
        for obj in feat.get("CityObjects", {}).values():
            for geom in (obj.get("geometry") or []) if isinstance(obj, dict) else []:
                if isinstance(geom, dict):
                    for key in ("texture", "material"):
                        if isinstance(geom.get(key), dict):
                            themes.update(f"{key}:{t}" for t in geom[key])
    return sorted(themes)


def _walk(geom: dict, g: int, base: int, where: str, corners: list, ring_sizes: list, ring_base: list,
          poly_rings: list, surfaces: list) -> None:
    """Append the polygons of one geometry (boundary order) to the flat lists (corners as in the
    feature; ring_base: the feature's first global vertex index, added to its rings' corners)."""
    depth = SURFACE_DEPTH[geom["type"]]
    boundaries = geom.get("boundaries")
    sem = geom.get("semantics") or {}
    sem_surfaces = sem.get("surfaces") or [] if isinstance(sem, dict) else []
    sem_values = sem.get("values") if isinstance(sem, dict) else None

    def types_at(values, path):
        v = values
        for i in path:
            if not isinstance(v, list) or i >= len(v):
                return None
            v = v[i]
        return v

    def rec(node, path):
        if not isinstance(node, list):
            raise SceneError(f"{where}: boundaries at {'/'.join(map(str, [g, *path])) or g} is not a list")
        if len(path) == depth:
            sid = "/".join(map(str, [g, *path]))
            if not node:
                raise SceneError(f"{where} surface {sid}: polygon without a ring")
            for r, ring in enumerate(node):
                if not isinstance(ring, list):    # its elements are checked in bulk (read_cityjson)
                    raise SceneError(f"{where} surface {sid}: ring {r} is not a list of vertex indices")
                if len(ring) < 3:
                    which = "exterior ring" if r == 0 else f"interior ring {r}"
                    raise SceneError(f"{where} surface {sid}: {which} has {len(ring)} points (need at least 3)")
                corners.extend(ring)
                ring_sizes.append(len(ring))
                ring_base.append(base)
            poly_rings.append(len(node))
            semantic = None
            if sem_values is not None:
                # semantics values stop one level above the rings (a MultiSurface's are a flat list)
                val = types_at(sem_values, path)
                if val is not None:
                    if not isinstance(val, int) or isinstance(val, bool) or not 0 <= val < len(sem_surfaces):
                        raise SceneError(f"{where} surface {sid}: semantics value {val!r} out of range "
                                         f"({len(sem_surfaces)} semantic surfaces)")
                    s = sem_surfaces[val]
                    semantic = str(s.get("type")) if isinstance(s, dict) and s.get("type") else None
            surfaces.append(SourceSurface(id=sid, semantic=semantic))
            return
        for i, child in enumerate(node):
            rec(child, path + [i])

    rec(boundaries, [])
