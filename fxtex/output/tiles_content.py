"""The glTF tiles of fxtex.output.tiles: model.obj read back in bulk, a chunk's charts repacked into its
own texture pages, and one GLB per tile with EXT_mesh_features / EXT_structural_metadata.

Units: positions in metres of the tileset's east-north-up frame (fxtex.output.tiles.Frame); texel
positions (X, Y) in atlas texels, row 0 at the top (export.py's UV convention).
"""
from __future__ import annotations

import io
import json
import math
import re
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from ..errors import OutputError
from ..stages.atlas import GUTTER_TEXELS, pack_charts
from .export import UNTEXTURED_RGB, GlbBuffer
from .report import fxtex_version

#: JPEG quality of opaque tile textures (90: no visible blocking on facade photos, ~1/5 of the PNG).
JPEG_QUALITY = 90
#: Largest texture page edge of a tile, texels (4096: what nearly every WebGL device takes; WebGL 2 guarantees 2048).
MAX_TILE_PAGE = 4096
#: Bytes of decoded atlas pages kept in memory while the tiles are cut from them.
PAGE_CACHE_BYTES = 1 << 30

# glTF 2.0
_UINT32, _FLOAT = 5125, 5126
_ARRAY_BUFFER, _ELEMENT_ARRAY_BUFFER = 34962, 34963
_LINEAR, _LINEAR_MIPMAP_LINEAR, _CLAMP_TO_EDGE = 9729, 9987, 33071
_GLB_MAGIC, _CHUNK_JSON, _CHUNK_BIN = 0x46546C67, 0x4E4F534A, 0x004E4942
#: EXT_structural_metadata noData of a FLOAT64 attribute a building lacks (JSON has no NaN).
NO_DATA_NUMBER = -1.7976931348623157e308
_IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


# --------------------------------------------------------------------------- model.obj


@dataclass
class ObjModel:
    """model.obj as fxtex writes it (export.obj_text), as arrays.

    vertices : (n, 3) float64. texel : (m, 2) float64 atlas texel position (X, Y) of each vt, on the
    page of the faces that use it. Textured triangles: tri_v, tri_vt (k, 3) int64 0-based, tri_page
    (k,), tri_building (k,). Untextured: flat_v (j, 3), flat_building (j,). names : per building."""

    vertices: np.ndarray
    uv: np.ndarray
    tri_v: np.ndarray
    tri_vt: np.ndarray
    tri_page: np.ndarray
    tri_building: np.ndarray
    flat_v: np.ndarray
    flat_building: np.ndarray
    names: list[str]


def read_model_obj(path: Path) -> ObjModel:
    """Parse an fxtex model.obj in bulk (numpy over the file's bytes: no Python step per line).
    OutputError when it is not laid out as fxtex writes it."""
    data = path.read_bytes()
    if not data.endswith(b"\n"):
        data += b"\n"
    buf = np.frombuffer(data, np.uint8)
    ends = np.flatnonzero(buf == 10)
    starts = np.concatenate([[0], ends[:-1] + 1])
    first = buf[starts]
    second = buf[np.minimum(starts + 1, len(buf) - 1)]
    kind = np.zeros(len(starts), np.int8)      # 1 v, 2 vt, 3 f, 4 o, 5 usemtl
    kind[(first == ord("v")) & (second == ord(" "))] = 1
    kind[(first == ord("v")) & (second == ord("t"))] = 2
    kind[(first == ord("f")) & (second == ord(" "))] = 3
    kind[(first == ord("o")) & (second == ord(" "))] = 4
    kind[(first == ord("u")) & (second == ord("s"))] = 5
    lengths = ends - starts + 1                 # with the newline
    slashes = np.add.reduceat(buf == ord("/"), starts, dtype=np.int64)

    def lines_bytes(mask: np.ndarray) -> bytes:      # a byte mask, not a line index per byte: 1 byte per byte
        return buf[np.repeat(mask, lengths)].tobytes()

    def numbers(mask: np.ndarray, per_line: int, dtype) -> np.ndarray:
        tokens = lines_bytes(mask).replace(b"/", b" ").split()
        if len(tokens) != per_line * int(mask.sum()):
            raise OutputError(f"{path}: not laid out as fxtex writes model.obj (rewritten by another tool?); "
                              "bake again")
        return np.array(tokens, dtype=object).reshape(-1, per_line)[:, 1:].astype(dtype)

    try:
        vertices = numbers(kind == 1, 4, np.float64)
        uv = numbers(kind == 2, 3, np.float64)
        textured = (kind == 3) & (slashes == 3)
        flat = (kind == 3) & (slashes == 0)
        if int((kind == 3).sum()) != int(textured.sum() + flat.sum()):
            raise OutputError(f"{path}: faces not laid out as fxtex writes them; bake again")
        tv = numbers(textured, 7, np.int64) - 1
        fv = numbers(flat, 4, np.int64) - 1
    except ValueError as exc:
        raise OutputError(f"{path}: cannot read it as fxtex's model.obj ({exc}); bake again") from None
    o_lines = np.flatnonzero(kind == 4)
    names = [data[starts[i] + 2:ends[i]].decode("utf-8", "replace").strip() for i in o_lines.tolist()]
    mtl_lines = np.flatnonzero(kind == 5)
    mtl_page = []
    for i in mtl_lines.tolist():        # one per building and page: few
        name = data[starts[i]:ends[i]].decode("utf-8", "replace").split()[-1]
        m = re.fullmatch(r"atlas_(\d+)", name)
        mtl_page.append(int(m.group(1)) if m else -1)
    mtl_page = np.array(mtl_page + [-1], np.int64)

    def owner(marks: np.ndarray, lines: np.ndarray) -> np.ndarray:
        return np.searchsorted(marks, lines, side="right") - 1

    t_lines, f_lines = np.flatnonzero(textured), np.flatnonzero(flat)
    tri_page = mtl_page[owner(mtl_lines, t_lines)]
    tri_building = owner(o_lines, t_lines)
    flat_building = owner(o_lines, f_lines)
    if len(o_lines) == 0 or (len(t_lines) and (tri_page.min() < 0 or tri_building.min() < 0)) or \
            (len(f_lines) and flat_building.min() < 0):
        raise OutputError(f"{path}: faces outside an 'o' building or an atlas material; not fxtex's model.obj")
    tri_v, tri_vt = tv[:, 0::2], tv[:, 1::2]
    for arr, n, what in ((tri_v, len(vertices), "vertex"), (fv, len(vertices), "vertex"), (tri_vt, len(uv), "vt")):
        if arr.size and (arr.min() < 0 or arr.max() >= n):
            raise OutputError(f"{path}: a face names a {what} that does not exist; bake again")
    return ObjModel(vertices, uv, tri_v, tri_vt, tri_page, tri_building, fv, flat_building, names)


# --------------------------------------------------------------------------- glTF writing


def _glb(doc: dict, binary: bytes) -> bytes:
    js = json.dumps(doc, separators=(",", ":"), allow_nan=False).encode("utf-8")
    js += b" " * ((-len(js)) % 8)
    chunks = struct.pack("<II", len(js), _CHUNK_JSON) + js + struct.pack("<II", len(binary), _CHUNK_BIN) + binary
    return struct.pack("<III", _GLB_MAGIC, 2, 12 + len(chunks)) + chunks


def glb_materials(path: Path) -> list[dict]:
    """The materials of a GLB's JSON chunk ([] when it has none or cannot be read)."""
    try:
        with open(path, "rb") as f:
            head = f.read(20)
            if len(head) < 20 or struct.unpack("<I", head[:4])[0] != _GLB_MAGIC:
                return []
            length, kind = struct.unpack("<II", head[12:20])
            if kind != _CHUNK_JSON:
                return []
            doc = json.loads(f.read(length))
    except (OSError, ValueError):
        return []
    return [m for m in doc.get("materials", []) if isinstance(m, dict)]


def property_schema_and_table(rows: list[dict], buf: GlbBuffer) -> tuple[dict, dict]:
    """EXT_structural_metadata's class "building" and its property table of ``rows`` (one dict per
    feature: fxtex's fields, then "attributes": the building's own). Attribute types: all booleans
    -> BOOLEAN, all numbers -> FLOAT64 (noData NO_DATA_NUMBER where one lacks it), else STRING (JSON
    text for lists, objects and mixed types; "" where one lacks it)."""
    n = len(rows)
    props: dict[str, dict] = {}
    table: dict[str, dict] = {}

    def string_column(values: list[str]) -> dict:
        encoded = [v.encode("utf-8") for v in values]
        offsets = np.concatenate([[0], np.cumsum([len(e) for e in encoded])]).astype("<u4")
        return {"values": buf.add(b"".join(encoded)), "stringOffsets": buf.add(offsets.tobytes()),
                "stringOffsetType": "UINT32"}

    def add(pid: str, definition: dict, column: dict) -> None:
        props[pid] = definition
        table[pid] = column

    add("id", {"name": "building id", "type": "STRING", "required": True},
        string_column([r["id"] for r in rows]))
    add("name", {"name": "name", "type": "STRING", "required": True}, string_column([r["name"] for r in rows]))
    for key, what in (("walls", "walls"), ("roofs", "roofs"), ("facades_baked", "facades baked")):
        add(key, {"name": what, "type": "SCALAR", "componentType": "UINT32", "required": True},
            {"values": buf.add(np.array([r[key] for r in rows], "<u4").tobytes())})
    add("coverage", {"name": "coverage", "description": "share of the baked facades' texels a photo supplied (0-1)",
                     "type": "SCALAR", "componentType": "FLOAT64", "required": True},
        {"values": buf.add(np.array([r["coverage"] for r in rows], "<f8").tobytes())})
    keys: list[str] = []
    for r in rows:
        for k in r["attributes"]:
            if k not in keys:
                keys.append(k)
    for key in keys:
        pid = re.sub(r"[^A-Za-z0-9_]", "_", key)
        if not _IDENTIFIER.match(pid):
            pid = "_" + pid
        while pid in props:
            pid += "_"
        values = [r["attributes"].get(key) for r in rows]
        present = [v for v in values if v is not None]
        missing = len(present) < n
        if present and not missing and all(isinstance(v, bool) for v in present):
            bits = np.packbits(np.array(values, bool), bitorder="little")
            add(pid, {"name": key, "type": "BOOLEAN"}, {"values": buf.add(bits.tobytes())})
        elif present and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                             for v in present):
            col = np.array([NO_DATA_NUMBER if v is None else float(v) for v in values], "<f8")
            d = {"name": key, "type": "SCALAR", "componentType": "FLOAT64"}
            if missing:
                d["noData"] = NO_DATA_NUMBER
            add(pid, d, {"values": buf.add(col.tobytes())})
        else:
            text = ["" if v is None else v if isinstance(v, str) else json.dumps(v, ensure_ascii=False)
                    for v in values]
            d = {"name": key, "type": "STRING"}
            if missing:
                d["noData"] = ""
            add(pid, d, string_column(text))
    schema = {"id": "fxtex", "classes": {"building": {"name": "building", "properties": props}}}
    return schema, {"name": "buildings", "class": "building", "count": n, "properties": table}


@dataclass
class Charts:
    """The charts of report.json's facades, sorted by (building, page): row j is facade fid[j]
    on page page[j] at x, y (w, h texels)."""

    building: np.ndarray
    page: np.ndarray
    x: np.ndarray
    y: np.ndarray
    w: np.ndarray
    h: np.ndarray


def charts_of(report: dict) -> Charts:
    rows = [(int(f["building_index"]), int(f["chart"]["page"]), int(f["chart"]["x"]), int(f["chart"]["y"]),
             int(f["chart"]["w"]), int(f["chart"]["h"])) for f in report.get("facades", []) if f.get("chart")]
    a = np.array(sorted(rows), np.int64).reshape(-1, 6)
    return Charts(*(a[:, i].copy() for i in range(6)))


def chart_of_triangles(model: ObjModel, charts: Charts, page_sizes: list[tuple[int, int]]) -> np.ndarray:
    """(k,) int64: the row of ``charts`` holding each textured triangle (its centroid's texel inside
    the chart's rectangle, on its page, of its building); -1 where none does."""
    k = len(model.tri_v)
    sizes = np.array(page_sizes, np.float64).reshape(-1, 2)
    page = model.tri_page
    # atlas texel position of each corner: OBJ u = X / W, v = 1 - Y / H (export's convention)
    uv = model.uv[model.tri_vt]                                         # (k, 3, 2)
    wh = sizes[page][:, None, :]
    centre = np.column_stack([uv[..., 0].mean(1), 1.0 - uv[..., 1].mean(1)]) * wh[:, 0, :]
    key = charts.building * (len(sizes) + 1) + charts.page
    tkey = model.tri_building * (len(sizes) + 1) + page
    lo = np.searchsorted(key, tkey, side="left")
    hi = np.searchsorted(key, tkey, side="right")
    found = np.full(k, -1, np.int64)
    most = int((hi - lo).max()) if k else 0
    for j in range(most):        # one pass per candidate rank: as many as a building has charts on a page
        c = lo + j
        ok = (c < hi) & (found < 0)
        cc = np.where(ok, c, 0)
        inside = ok & (centre[:, 0] >= charts.x[cc]) & (centre[:, 0] <= charts.x[cc] + charts.w[cc]) & \
            (centre[:, 1] >= charts.y[cc]) & (centre[:, 1] <= charts.y[cc] + charts.h[cc])
        found[inside] = c[inside]
    return found


class AtlasPages:
    """The atlas pages of OUT, decoded on demand, the most recently used kept within a byte budget."""

    def __init__(self, out: Path, atlas: list[dict], budget: int = PAGE_CACHE_BYTES):
        self.out, self.budget = out, budget
        self.files = [str(a["file"]) for a in atlas]
        #: (width, height) of each page, as report.json records them
        self.sizes = [(int(a["width"]), int(a["height"])) for a in atlas]
        self.cache: dict[int, np.ndarray] = {}

    def __getitem__(self, k: int) -> np.ndarray:
        if k in self.cache:
            self.cache[k] = self.cache.pop(k)
            return self.cache[k]
        path = self.out / self.files[k]
        try:
            with Image.open(path) as im:
                arr = np.asarray(im.convert("RGBA"))
        except OSError as exc:
            raise OutputError(f"{path}: cannot read the atlas page ({exc}); bake again") from None
        while self.cache and sum(a.nbytes for a in self.cache.values()) + arr.nbytes > self.budget:
            self.cache.pop(next(iter(self.cache)))
        self.cache[k] = arr
        return arr


def _image_bytes(rgba: np.ndarray, alpha: bool) -> tuple[bytes, str]:
    bio = io.BytesIO()
    if alpha:
        Image.fromarray(rgba, "RGBA").save(bio, format="PNG", compress_level=6)
        return bio.getvalue(), "image/png"
    Image.fromarray(np.ascontiguousarray(rgba[..., :3]), "RGB").save(bio, format="JPEG", quality=JPEG_QUALITY)
    return bio.getvalue(), "image/jpeg"


def _tile_textures(charts: Charts, used: np.ndarray, pages: AtlasPages, alpha: bool):
    """Pack the charts ``used`` (rows of ``charts``) into the tile's own pages. Returns (layout of the
    used charts, encoded images, their mime types)."""
    g = GUTTER_TEXELS
    sizes = np.column_stack([charts.w[used], charts.h[used]])
    area = float(((sizes + 2 * g).prod(axis=1)).sum())
    widest = int((sizes[:, 0] + 2 * g).max())
    edge = 1 << max(0, math.ceil(math.sqrt(area * 1.2)) - 1).bit_length()
    edge = max(min(edge, MAX_TILE_PAGE), min(1 << max(0, widest - 1).bit_length(), MAX_TILE_PAGE), 64)
    layout = pack_charts(sizes, page_size=edge, gutter=g)
    images = [np.zeros((h, w, 4), np.uint8) for w, h in layout.page_sizes]
    order = np.argsort(charts.page[used], kind="stable")        # a source page at a time
    for i in order.tolist():
        c = int(used[i])
        src = pages[int(charts.page[c])]
        dst = images[int(layout.page[i])]
        w, h = int(charts.w[c]), int(charts.h[c])
        sy, sx = int(charts.y[c]) - g, int(charts.x[c]) - g
        dy, dx = int(layout.y[i]) - g, int(layout.x[i]) - g
        # the chart and its gutter, clipped to both pages
        y0 = max(0, -sy, -dy)
        x0 = max(0, -sx, -dx)
        y1 = min(h + 2 * g, src.shape[0] - sy, dst.shape[0] - dy)
        x1 = min(w + 2 * g, src.shape[1] - sx, dst.shape[1] - dx)
        if y1 > y0 and x1 > x0:
            dst[dy + y0:dy + y1, dx + x0:dx + x1] = src[sy + y0:sy + y1, sx + x0:sx + x1]
    encoded = [_image_bytes(img, alpha) for img in images]
    return layout, [e[0] for e in encoded], [e[1] for e in encoded]


def _normals(pos: np.ndarray, tris: np.ndarray) -> np.ndarray:
    """(n, 3) unit vertex normals: the area-weighted sum of the triangles' normals at each vertex."""
    cross = np.cross(pos[tris[:, 1]] - pos[tris[:, 0]], pos[tris[:, 2]] - pos[tris[:, 0]])
    acc = np.zeros_like(pos)
    for corner in range(3):
        np.add.at(acc, tris[:, corner], cross)
    length = np.linalg.norm(acc, axis=1, keepdims=True)
    return np.where(length > 0, acc / np.where(length > 0, length, 1.0), np.array([0.0, 0.0, 1.0]))


def _y_up(enu: np.ndarray) -> np.ndarray:
    """ENU (E, N, U) -> glTF's Y-up (E, U, -N); 3D Tiles turns glTF content Y-up -> Z-up."""
    return np.column_stack([enu[:, 0], enu[:, 2], -enu[:, 1]])


def tile_glb(model: ObjModel, enu: np.ndarray, buildings: list[int], rows: list[dict], tri_chart: np.ndarray,
             charts: Charts, pages: AtlasPages, materials: list[dict]) -> tuple[bytes, np.ndarray, np.ndarray]:
    """One tile: the GLB of ``buildings`` (indices into report.json's buildings; ``rows`` their
    property rows, in that order) and its ENU bounding box (lo, hi) (3,) float64 each."""
    feature = np.full(len(model.names) + 1, -1, np.int64)
    feature[np.asarray(buildings, np.int64)] = np.arange(len(buildings))
    tsel = np.flatnonzero(feature[model.tri_building] >= 0)
    fsel = np.flatnonzero(feature[model.flat_building] >= 0)
    verts = np.concatenate([model.tri_v[tsel].ravel(), model.flat_v[fsel].ravel()])
    if len(verts) == 0:
        return b"", None, None
    lo, hi = enu[verts].min(axis=0), enu[verts].max(axis=0)
    centre = 0.5 * (lo + hi)
    alpha_mode = next((m.get("alphaMode") for m in materials
                       if m.get("alphaMode") in ("MASK", "BLEND") and "baseColorTexture" in m.get("pbrMetallicRoughness", {})),
                      None)
    cutoff = next((m.get("alphaCutoff") for m in materials if m.get("alphaMode") == "MASK"), None)

    buf = GlbBuffer(align=8)
    accessors: list[dict] = []

    def accessor(array: np.ndarray, kind: str, comp: int, target: int | None, bounds: bool = False) -> int:
        acc = {"bufferView": buf.add(np.ascontiguousarray(array).tobytes(), target), "componentType": comp,
               "count": len(array), "type": kind}
        if bounds:
            acc["min"] = [float(v) for v in array.min(axis=0)]
            acc["max"] = [float(v) for v in array.max(axis=0)]
        accessors.append(acc)
        return len(accessors) - 1

    primitives = []
    mats: list[dict] = []
    textures = []
    images = []

    def primitive(pos_enu, nrm_enu, uv, fid, tris, material):
        ids = np.unique(fid)
        attrs = {"POSITION": accessor(_y_up(pos_enu - centre).astype("<f4"), "VEC3", _FLOAT, _ARRAY_BUFFER, True),
                 "NORMAL": accessor(_y_up(nrm_enu).astype("<f4"), "VEC3", _FLOAT, _ARRAY_BUFFER)}
        if uv is not None:
            attrs["TEXCOORD_0"] = accessor(uv.astype("<f4"), "VEC2", _FLOAT, _ARRAY_BUFFER)
        # float32 (exact to 2^24 buildings a tile): glTF wants vertex attributes 4-byte aligned
        attrs["_FEATURE_ID_0"] = accessor(fid.astype("<f4"), "SCALAR", _FLOAT, _ARRAY_BUFFER)
        primitives.append({"attributes": attrs, "mode": 4, "material": material,
                           "indices": accessor(tris.astype("<u4").ravel(), "SCALAR", _UINT32, _ELEMENT_ARRAY_BUFFER),
                           "extensions": {"EXT_mesh_features": {"featureIds": [
                               {"featureCount": len(ids), "attribute": 0, "propertyTable": 0}]}}})

    if len(tsel):
        tri_c = tri_chart[tsel]
        used, local_chart = np.unique(tri_c, return_inverse=True)
        layout, blobs, mimes = _tile_textures(charts, used, pages, alpha_mode is not None)
        sampler = 0
        for k, (blob, mime) in enumerate(zip(blobs, mimes)):
            images.append({"bufferView": buf.add(blob), "mimeType": mime})
            textures.append({"sampler": sampler, "source": len(images) - 1})
            mat = {"name": f"tile_page_{k}", "pbrMetallicRoughness": {"baseColorTexture": {"index": len(textures) - 1},
                                                                     "metallicFactor": 0.0, "roughnessFactor": 1.0},
                   "extensions": {"KHR_materials_unlit": {}}}
            if alpha_mode:
                mat["alphaMode"] = alpha_mode
                if alpha_mode == "MASK" and cutoff is not None:
                    mat["alphaCutoff"] = cutoff
            mats.append(mat)
        new_page = layout.page[local_chart]
        for k in range(len(layout.page_sizes)):
            sel = tsel[new_page == k]
            if len(sel) == 0:
                continue
            lc = local_chart[new_page == k]
            vt, inverse = np.unique(model.tri_vt[sel], return_inverse=True)
            tris = inverse.reshape(-1, 3)
            vt_chart = np.zeros(len(vt), np.int64)
            vt_chart[tris.ravel()] = np.repeat(lc, 3)
            vt_v = np.zeros(len(vt), np.int64)
            vt_v[tris.ravel()] = model.tri_v[sel].ravel()
            vt_b = np.zeros(len(vt), np.int64)
            vt_b[tris.ravel()] = np.repeat(model.tri_building[sel], 3)
            # texel position on the source page -> on the tile's page
            c = used[vt_chart]
            src_wh = np.array(pages.sizes, np.float64).reshape(-1, 2)[charts.page[c]]
            X = model.uv[vt, 0] * src_wh[:, 0]
            Y = (1.0 - model.uv[vt, 1]) * src_wh[:, 1]
            X = X - charts.x[c] + layout.x[vt_chart]
            Y = Y - charts.y[c] + layout.y[vt_chart]
            pw, ph = layout.page_sizes[k]
            uv = np.column_stack([X / pw, Y / ph])
            pos = enu[vt_v]
            primitive(pos, _normals(pos, tris), uv, feature[vt_b], tris, k)
    if len(fsel):
        corners = model.flat_v[fsel].ravel()
        pos = enu[corners]
        tris = np.arange(len(corners), dtype=np.int64).reshape(-1, 3)
        mats.append({"name": "untextured", "pbrMetallicRoughness": {"baseColorFactor": [*UNTEXTURED_RGB, 1.0],
                                                                    "metallicFactor": 0.0, "roughnessFactor": 1.0}})
        primitive(pos, _normals(pos, tris), None, feature[np.repeat(model.flat_building[fsel], 3)], tris, len(mats) - 1)

    schema, table = property_schema_and_table(rows, buf)
    used_ext = ["EXT_mesh_features", "EXT_structural_metadata"] + (["KHR_materials_unlit"] if textures else [])
    binary = buf.bytes()
    doc = {"asset": {"version": "2.0", "generator": f"fxtex {fxtex_version()}"},
           "extensionsUsed": used_ext,
           "extensions": {"EXT_structural_metadata": {"schema": schema, "propertyTables": [table]}},
           "scene": 0, "scenes": [{"nodes": [0]}],
           "nodes": [{"name": "tile", "mesh": 0, "translation": [float(v) for v in _y_up(centre[None])[0]]}],
           "meshes": [{"primitives": primitives}], "materials": mats,
           "accessors": accessors, "bufferViews": buf.views, "buffers": [{"byteLength": len(binary)}]}
    if textures:
        doc["samplers"] = [{"magFilter": _LINEAR, "minFilter": _LINEAR_MIPMAP_LINEAR,
                            "wrapS": _CLAMP_TO_EDGE, "wrapT": _CLAMP_TO_EDGE}]
        doc["textures"] = textures
        doc["images"] = images
    return _glb(doc, binary), lo, hi
