"""The CityJSON input given back textured: ``OUT/model.city.json`` (``model.city.jsonl`` for a
CityJSONSeq input), ``write_cityjson(result, folder)``.

The input document as read (fxtex.scene.formats.cityjson.CityJSONDocument), with:

- ``appearance.textures``: one entry per atlas page (``{"type": "PNG", "image": "atlas_<k>.png",
  "textureType": "specific"}``, paths relative to the file, which lies beside the pages), appended
  after the input's own textures; ``appearance.vertices-texture``: the texture coordinates of
  every textured ring corner, appended after the input's (u = X / W, v = 1 - Y / H: origin at the
  image's lower left; fxtex.output.texcoords, the OBJ's code path);
- in the geometry each textured object was baked from (its chosen LOD), a ``texture`` entry under
  the theme ``settings.theme`` (default "fxtex"): per ring ``[texture index, vertices-texture
  index per corner]``, ``[[null]]`` for a surface fxtex did not texture (floors, skipped facades,
  degenerate polygons). A theme of that name already there is replaced in those geometries;
- ``appearance["default-theme-texture"]`` set to the theme where the input has none.

Everything else is the input's: CityObjects (ids, attributes, parents/children), every geometry
(boundaries, semantics, other LODs), other themes and materials, metadata, extensions, and the
``vertices`` and ``transform`` untouched (the integer vertices written as read: the geometry is
the input's, bit for bit). For a 2.0 input (and a 1.1 one that needs nothing but its version
changed) the file is the input's text with these values spliced in (``_splice``: the members
found by the C JSON decoder, no Python step per value), so every byte fxtex did not change --
formatting, number spelling such as "3.030000" -- is the input's; otherwise it is written anew
(compact JSON, the same values).

Written as CityJSON 2.0; an older input is upgraded as cjio's ``upgrade`` does (``upgrade``):
1.1 -> 2.0: "version"; "+GenericCityObject" becomes the core "GenericCityObject" (its "Generic"
extension entry dropped); extensions' versionCityJSON is theirs to update. 1.0 -> 1.1 first:
numeric "lod" -> string ("2" / "2.2"); metadata.referenceSystem URN -> OGC URL; metadata keys 1.1
no longer has moved under "+metadata-extended"; CityObjectGroup "members" -> "children"; a 1.0
file without "transform" is quantised to millimetres (transform scale 0.001, translate the
minimum corner) -- the only case in which the geometry changes (to within 0.5 mm).
"""
from __future__ import annotations

import copy
import json
import logging
import re
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..errors import OutputError
from ..scene.formats.cityjson import SURFACE_DEPTH, normalise_lod
from ..scene.formats.citymodel import epsg_from_reference
from .texcoords import SurfaceTexcoords

if TYPE_CHECKING:
    from .result import BakeResult

log = logging.getLogger(__name__)

CITYJSON_FILE = "model.city.json"
CITYJSONSEQ_FILE = "model.city.jsonl"
OUTPUT_VERSION = "2.0"
#: decimal places of the written texture coordinates (as the OBJ's: 2e-5 texel of a 16384 page)
UV_DECIMALS = 9
#: metadata properties of CityJSON 1.1 / 2.0 (others of a 1.0 file go under "+metadata-extended")
METADATA_KEYS = ("identifier", "pointOfContact", "referenceDate", "title", "geographicalExtent",
                 "referenceSystem")
#: quantisation of a 1.0 file without transform (metres)
DEFAULT_SCALE = 0.001


def cityjson_file_name(scene) -> str:
    """The file this writer writes for ``scene``'s input model (CityJSONSeq input: .city.jsonl)."""
    doc = _document(scene)
    return CITYJSONSEQ_FILE if doc.seq else CITYJSON_FILE


def _document(scene):
    model = getattr(scene, "source_model", None)
    doc = getattr(model, "document", None)
    if model is None or getattr(model, "format", "") not in ("CityJSON", "CityJSONSeq") or doc is None:
        raise OutputError("CityJSON output needs a CityJSON or CityJSONSeq input model (the buildings of this "
                          "scene are not one); choose other --formats")
    return doc


def write_cityjson(result: BakeResult, folder: Path, page_names: list[str] | None = None) -> str:
    """Write the textured CityJSON (module docstring) into ``folder``; returns its file name.

    page_names : the atlas pages' file names relative to ``folder`` (default atlas_<k>.png)."""
    name = cityjson_file_name(result.scene)
    text = cityjson_text(result, page_names)
    (Path(folder) / name).write_text(text, encoding="utf-8")
    return name


def cityjson_text(result: BakeResult, page_names: list[str] | None = None) -> str:
    """The textured CityJSON document (CityJSONSeq: its lines) as text."""
    doc = _document(result.scene)
    theme = str(getattr(result.settings, "theme", "fxtex") or "fxtex")
    n_pages = len(result.layout.page_sizes)
    names = page_names or [f"atlas_{k}.png" for k in range(n_pages)]
    header = copy.deepcopy(doc.header)
    features = [header] if not doc.seq else copy.deepcopy(doc.features)
    changes = upgrade(header, features, doc.seq)
    for c in changes:
        log.info("CityJSON %s -> %s: %s", doc.version, OUTPUT_VERSION, c)
    tx = SurfaceTexcoords(result)
    index = {b.object_id: bi for bi, b in enumerate(result.scene.buildings) if b.object_id is not None}
    for fi, feat in enumerate(features):
        _texture_feature(doc, fi, feat, tx, index, theme, names)
    if doc.texts and all(c.startswith("version ") for c in changes):
        # the input's text with only the changed values spliced in (every other byte kept)
        if not doc.seq:
            return _splice(doc.texts[0], doc.header, header, doc, 0, theme)
        out = [_splice(doc.texts[0], doc.header, header, doc, -1, theme)]
        out += [_splice(t, doc.features[fi], features[fi], doc, fi, theme) for fi, t in enumerate(doc.texts[1:])]
        return "\n".join(s.rstrip("\n") for s in out) + "\n"
    if not doc.seq:
        return json.dumps(header, separators=(",", ":"), ensure_ascii=False, allow_nan=False) + "\n"
    lines = [json.dumps(header, separators=(",", ":"), ensure_ascii=False, allow_nan=False)]
    lines += [json.dumps(f, separators=(",", ":"), ensure_ascii=False, allow_nan=False) for f in features]
    return "\n".join(lines) + "\n"


def _texture_feature(doc, fi: int, feat: dict, tx: SurfaceTexcoords, index: dict, theme: str,
                     names: list[str]) -> None:
    """Add the theme's textures to one document (the file, or a CityJSONFeature) in place."""
    V = None
    uv_parts: list[np.ndarray] = []
    n_uv = 0
    appearance = feat.get("appearance") or {}
    base_tex = len(appearance.get("textures") or [])
    base_vt = len(appearance.get("vertices-texture") or [])
    mine = [(oid, g, index[oid]) for (f, oid), g in doc.chosen.items() if f == fi and oid in index]
    # the pages this document's polygons lie on, in page order: texture base + k is the k-th
    pages = sorted({tx.facade_page(int(fid)) for _, _, bi in mine for fid in tx.surface_facades(bi).tolist()} - {-1})
    slot = {p: k for k, p in enumerate(pages)}
    touched = False
    for oid, g, bi in mine:
        geom = feat["CityObjects"][oid]["geometry"][g]
        if V is None:
            V = doc.world_vertices(fi)
        depth = SURFACE_DEPTH[geom["type"]]
        surface = [0]

        def rec(node, level):
            nonlocal n_uv
            if level < depth:
                return [rec(child, level + 1) for child in node]
            s = surface[0]
            surface[0] += 1
            if tx.facade_page(int(tx.surface_facades(bi)[s])) < 0:
                return [[None]]                   # not textured (all rings of a polygon share one facade)
            rings = []
            for ring in node:
                page, uv = tx.ring(bi, s, V[np.asarray(ring, np.int64)])
                rings.append([base_tex + slot[page]] + list(range(base_vt + n_uv, base_vt + n_uv + len(uv))))
                uv_parts.append(uv)
                n_uv += len(uv)
            return rings

        values = rec(geom["boundaries"], 0)
        geom.setdefault("texture", {})[theme] = {"values": values}
        touched = True
    if not touched:
        return
    textures = list(appearance.get("textures") or [])
    textures += [{"type": "JPG" if names[p].endswith(".jpg") else "PNG", "image": names[p],     # texture_format
                  "textureType": "specific"} for p in pages]
    uv = np.concatenate(uv_parts) if uv_parts else np.zeros((0, 2))
    uv = np.round(uv, UV_DECIMALS) + 0.0           # + 0.0: no "-0.0" in the file
    vt = list(appearance.get("vertices-texture") or []) + uv.tolist()
    appearance = dict(appearance)
    appearance["textures"] = textures
    appearance["vertices-texture"] = vt
    appearance.setdefault("default-theme-texture", theme)
    feat["appearance"] = appearance


_WS = re.compile(r"[ \t\n\r]*")
_DECODER = json.JSONDecoder()


def _dumps(value) -> str:
    return json.dumps(value, separators=(",", ":"), ensure_ascii=False, allow_nan=False)


def _object_spans(text: str, i: int, deeper=None):
    """The JSON object at ``text[i]`` ("{"): ({key: (value start, value end, deeper's result)},
    index of its closing brace). deeper(key) gives a parser for that member's value
    ((text, start) -> (result, end)) or None to skip it with the C decoder (no Python per value)."""
    members = {}
    i = _WS.match(text, i + 1).end()
    if text[i] == "}":
        return members, i
    while True:
        key, j = _DECODER.raw_decode(text, i)
        j = _WS.match(text, j).end() + 1                  # the colon
        j = _WS.match(text, j).end()
        parse = deeper(key) if deeper else None
        if parse is None:
            sub, end = None, _DECODER.raw_decode(text, j)[1]
        else:
            sub, end = parse(text, j)
        members[key] = (j, end, sub)
        k = _WS.match(text, end).end()
        if text[k] == "}":
            return members, k
        i = _WS.match(text, k + 1).end()                  # past the comma


def _geometry_list(text: str, i: int):
    """The spans of a "geometry" array's objects: [(members, closing brace)], and its end."""
    out = []
    i = _WS.match(text, i + 1).end()
    if text[i] == "]":
        return out, i + 1
    while True:
        members, close = _object_spans(text, i, lambda k: _appearance if k == "texture" else None)
        out.append((members, close))
        k = _WS.match(text, close + 1).end()
        if text[k] == "]":
            return out, k + 1
        i = _WS.match(text, k + 1).end()


def _city_object(text: str, i: int):
    members, close = _object_spans(text, i, lambda k: _geometry_list if k == "geometry" else None)
    return members, close + 1


def _appearance(text: str, i: int):
    """An object's members and closing brace (appearance, a geometry's texture), and its end."""
    members, close = _object_spans(text, i)
    return (members, close), close + 1


def _city_objects(text: str, i: int):
    members, close = _object_spans(text, i, lambda k: _city_object)
    return members, close + 1


def _splice(text: str, old: dict, new: dict, doc, fi: int, theme: str) -> str:
    """``text`` (a document as read) with the values the writer changed replaced or added:
    "version", each textured geometry's "texture", "appearance". Everything else, formatting
    and number spelling included, stays the input's bytes."""
    start = _WS.match(text).end()
    root, close = _object_spans(text, start, lambda k: {"CityObjects": _city_objects,
                                                        "appearance": _appearance}.get(k))
    edits = []                                            # (position, end, replacement)

    def put(members: dict, close_at: int, key: str, value) -> None:
        if key in members:
            a, b, _ = members[key]
            edits.append((a, b, _dumps(value)))
        else:
            at = max((m[1] for m in members.values()), default=close_at)
            edits.append((at, at, ("," if members else "") + _dumps(key) + ":" + _dumps(value)))

    if new.get("version") != old.get("version"):
        put(root, close, "version", new["version"])
    if new.get("appearance") != old.get("appearance"):
        if "appearance" in root:          # the members that changed (textures, vertices-texture, default theme)
            app_members, app_close = root["appearance"][2]
            for key, value in new["appearance"].items():
                if value != (old.get("appearance") or {}).get(key):
                    put(app_members, app_close, key, value)
        else:
            put(root, close, "appearance", new["appearance"])
    objects = root.get("CityObjects", (0, 0, {}))[2] or {}
    for (f, oid), g in doc.chosen.items():
        if f != fi or oid not in objects:
            continue
        geom_new = new["CityObjects"][oid]["geometry"][g]
        if geom_new.get("texture") == old["CityObjects"][oid]["geometry"][g].get("texture"):
            continue
        members, gclose = objects[oid][2]["geometry"][2][g]
        if "texture" in members:          # the theme beside the input's own
            tex_members, tex_close = members["texture"][2]
            put(tex_members, tex_close, theme, geom_new["texture"][theme])
        else:
            put(members, gclose, "texture", geom_new["texture"])
    pieces, at = [], 0
    for a, b, s in sorted(edits):
        pieces += [text[at:a], s]
        at = b
    return "".join(pieces) + text[at:]


def upgrade(header: dict, features: list[dict], seq: bool) -> list[str]:
    """Upgrade a CityJSON 1.0 / 1.1 document (header, and its features for CityJSONSeq; a plain
    file's features are [header]) to 2.0 in place, as cjio does (module docstring); returns
    what changed, in words (empty for a 2.0 input)."""
    version = str(header.get("version", ""))
    changes: list[str] = []
    if version.startswith("1.0"):
        md = header.get("metadata")
        if isinstance(md, dict):
            rs = md.get("referenceSystem")
            if isinstance(rs, str) and rs.strip():
                code = epsg_from_reference(rs, "metadata.referenceSystem").split(":")[1]
                md["referenceSystem"] = f"https://www.opengis.net/def/crs/EPSG/0/{code}"
                changes.append("metadata.referenceSystem as an OGC URL")
            extra = {k: v for k, v in md.items() if k not in METADATA_KEYS}
            if extra:
                header["metadata"] = {k: v for k, v in md.items() if k in METADATA_KEYS}
                header["+metadata-extended"] = extra
                changes.append(f"metadata {', '.join(sorted(extra))} moved to +metadata-extended")
        n_lod = 0
        for feat in features:
            for obj in feat.get("CityObjects", {}).values():
                if obj.get("type") == "CityObjectGroup" and "members" in obj:
                    obj["children"] = obj.pop("members")
                for geom in obj.get("geometry") or []:
                    if "lod" in geom and not isinstance(geom["lod"], str):
                        geom["lod"] = normalise_lod(geom["lod"])
                        n_lod += 1
        for tpl in (header.get("geometry-templates") or {}).get("templates", []):
            if "lod" in tpl and not isinstance(tpl["lod"], str):
                tpl["lod"] = normalise_lod(tpl["lod"])
        if n_lod:
            changes.append(f"{n_lod} numeric lod values as strings")
        if "transform" not in header:
            _quantise(header, features)
            changes.append(f"no transform: vertices quantised to {DEFAULT_SCALE} m (the geometry moves by up to "
                           f"{DEFAULT_SCALE / 2} m)")
    if not version.startswith("2.0"):
        n_generic = 0
        for feat in features:
            for obj in feat.get("CityObjects", {}).values():
                if obj.get("type") == "+GenericCityObject":
                    obj["type"] = "GenericCityObject"
                    n_generic += 1
        ext = header.get("extensions")
        if isinstance(ext, dict) and "Generic" in ext and n_generic:
            del ext["Generic"]
            if not ext:
                del header["extensions"]
        if n_generic:
            changes.append(f"{n_generic} +GenericCityObject as GenericCityObject")
        header["version"] = OUTPUT_VERSION
        changes.insert(0, f"version {version} -> {OUTPUT_VERSION}")
    return changes


def _quantise(header: dict, features: list[dict]) -> None:
    """Give a 1.0 document without transform one (millimetres), its vertices as integers."""
    allv = [np.asarray(f.get("vertices") or np.zeros((0, 3)), np.float64).reshape(-1, 3) for f in features]
    stacked = np.concatenate(allv) if allv else np.zeros((0, 3))
    translate = stacked.min(axis=0) if len(stacked) else np.zeros(3)
    header["transform"] = {"scale": [DEFAULT_SCALE] * 3, "translate": [float(x) for x in translate]}
    for f, v in zip(features, allv):
        if "vertices" in f:
            f["vertices"] = np.round((v - translate) / DEFAULT_SCALE).astype(np.int64).tolist()
