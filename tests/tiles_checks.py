"""fxtex's own checks of a 3D Tiles 1.1 tileset with GLB content (tests/test_tiles.py uses them).

Written for these tests from the 3D Tiles 1.1 specification and the EXT_mesh_features and
EXT_structural_metadata extension texts; they are not the official 3D Tiles validator (the npm
registry the tests install from has none) and check only what is listed here:

- tileset.json: asset.version "1.1"; geometricError a finite number >= 0 (tileset and every tile), a
  child's <= its parent's; refine ADD or REPLACE (the root must have one); transform 16 finite
  numbers, column-major affine (last row 0 0 0 1), invertible; every bounding volume well formed
  (box: 12 numbers with independent half-axes; region: 6, radians and metres; sphere: 4, r >= 0),
  each child's inside its parent's and each content's inside its tile's (sampled points: a box's
  corners, a region's corners and edge midpoints, a sphere's axis points; tolerance TOLERANCE_M);
  content uri a file relative to tileset.json; extensionsUsed/extensionsRequired.
- each GLB: the binary layout (magic, version 2, total length, 4-byte aligned chunks, JSON chunk
  first and padded with spaces, BIN chunk second and at least as long as buffer 0); buffer views
  inside their buffer; every vertex (node transforms, glTF y-up -> 3D Tiles z-up, the tiles'
  transforms) inside its tile's and content's bounding volumes; extensionsUsed lists every extension
  the document uses and only those, extensionsRequired only used ones.
- EXT_mesh_features: every feature id set's attribute (_FEATURE_ID_n), texture or implicit ids
  exist, hold whole numbers >= 0, and featureCount equals their distinct ids (nullFeatureId aside);
  propertyTable a valid index whose count exceeds every id; and (stricter than the extension, which
  only asks ids < count) a table's count equals the number of distinct features that point at it.
- EXT_structural_metadata: schema ids, class and property ids; property types and component types;
  each property table's class, count and required properties; each column's buffer views exist,
  start 8-byte aligned in the buffer, and have exactly the byte length that the type, component
  type, count and array count give; string and array offsets non-decreasing and ending at the
  values' length; strings UTF-8. Property textures and attributes are reported as not checked.

Every function returns a list of error strings "WHERE: what is wrong" ([] = passed).
"""
from __future__ import annotations

import io
import json
import math
import re
import struct
from pathlib import Path
from urllib.parse import unquote, urlparse

import numpy as np

#: how far (metres) a vertex or a child volume's sample point may stick out of its volume: the tiles'
#: float32 positions relative to their centre are good to ~1e-5 of the tile's size
TOLERANCE_M = 1e-3

GLB_MAGIC, CHUNK_JSON, CHUNK_BIN = 0x46546C67, 0x4E4F534A, 0x004E4942
IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
COMPONENT_BYTES = {"INT8": 1, "UINT8": 1, "INT16": 2, "UINT16": 2, "INT32": 4, "UINT32": 4, "INT64": 8, "UINT64": 8,
                   "FLOAT32": 4, "FLOAT64": 8}
INTEGER_COMPONENTS = {k for k in COMPONENT_BYTES if "INT" in k}
TYPE_COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
METADATA_TYPES = set(TYPE_COMPONENTS) | {"STRING", "BOOLEAN", "ENUM"}
OFFSET_TYPES = {"UINT8": "<u1", "UINT16": "<u2", "UINT32": "<u4", "UINT64": "<u8"}
GLTF_COMPONENTS = {5120: "<i1", 5121: "<u1", 5122: "<i2", 5123: "<u2", 5125: "<u4", 5126: "<f4"}
GLTF_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
#: 3D Tiles: glTF content is y-up; its positions are turned z-up (x, y, z) -> (x, -z, y) before the tile's transform
Y_UP_TO_Z_UP = np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]], np.float64)


def _finite_numbers(value, n: int) -> bool:
    return (isinstance(value, list) and len(value) == n
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value))


def _extension_names(node) -> set[str]:
    """Every key of every "extensions" object anywhere in a JSON document."""
    found: set[str] = set()
    stack = [node]
    while stack:
        x = stack.pop()
        if isinstance(x, dict):
            ext = x.get("extensions")
            if isinstance(ext, dict):
                found |= set(ext)
            stack.extend(x.values())
        elif isinstance(x, list):
            stack.extend(x)
    return found


def check_extension_lists(doc: dict, where: str) -> list[str]:
    errors = []
    used_found = _extension_names(doc)
    declared = doc.get("extensionsUsed", [])
    required = doc.get("extensionsRequired", [])
    if not isinstance(declared, list) or not isinstance(required, list):
        return [f"{where}: extensionsUsed / extensionsRequired must be arrays"]
    for name in sorted(used_found - set(declared)):
        errors.append(f"{where}: extension {name} is used but not listed in extensionsUsed")
    for name in sorted(set(declared) - used_found):
        errors.append(f"{where}: extensionsUsed lists {name}, which nothing uses")
    for name in sorted(set(required) - set(declared)):
        errors.append(f"{where}: extensionsRequired lists {name}, which extensionsUsed lacks")
    for name in sorted((set(required) & set(declared)) - used_found):
        errors.append(f"{where}: extensionsRequired lists {name}, which nothing uses")
    return errors


# --------------------------------------------------------------------------- bounding volumes


class Volume:
    """A bounding volume in Earth-centred (world) coordinates, metres: kind "box" (centre (3,),
    axes (3, 3): columns the half-axes), "sphere" (centre, radius) or "region" (the 6 numbers)."""

    def __init__(self, kind: str, centre=None, axes=None, radius=None, region=None):
        self.kind, self.centre, self.axes, self.radius, self.region = kind, centre, axes, radius, region

    def samples(self) -> np.ndarray:
        """Points (n, 3) whose being inside another volume stands for this one's being inside."""
        if self.kind == "box":
            signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], np.float64)
            return self.centre + signs @ self.axes.T
        if self.kind == "sphere":
            d = np.vstack([np.eye(3), -np.eye(3)])
            return self.centre + self.radius * d
        w, s, e, n, h0, h1 = self.region
        if e < w:
            e += 2 * math.pi
        lon, lat, h = np.meshgrid([w, 0.5 * (w + e), e], [s, 0.5 * (s + n), n], [h0, h1], indexing="ij")
        return _geodetic_to_ecef(lon.ravel(), lat.ravel(), h.ravel())

    def excess(self, points: np.ndarray) -> np.ndarray:
        """Per point, how far (metres, about) it lies outside this volume (<= 0: inside)."""
        if self.kind == "box":
            u = np.linalg.solve(self.axes, (points - self.centre).T).T         # box units: inside |u| <= 1
            return ((np.abs(u) - 1.0) * np.linalg.norm(self.axes, axis=0)).max(axis=1)
        if self.kind == "sphere":
            return np.linalg.norm(points - self.centre, axis=1) - self.radius
        w, s, e, n, h0, h1 = self.region
        lon, lat, h = _ecef_to_geodetic(points)
        if e < w:                      # crosses the antimeridian
            lon = np.where(lon < w, lon + 2 * math.pi, lon)
            e += 2 * math.pi
        r = 6.378e6
        out = np.maximum.reduce([(w - lon) * r * np.cos(lat), (lon - e) * r * np.cos(lat), (s - lat) * r, (lat - n) * r,
                                 h0 - h, h - h1])
        return out


def _geodetic_to_ecef(lon, lat, h) -> np.ndarray:
    import pyproj

    t = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)
    x, y, z = t.transform(np.degrees(lon), np.degrees(lat), h)
    return np.column_stack([x, y, z])


def _ecef_to_geodetic(points):
    import pyproj

    t = pyproj.Transformer.from_crs("EPSG:4978", "EPSG:4979", always_xy=True)
    lon, lat, h = t.transform(points[:, 0], points[:, 1], points[:, 2])
    return np.radians(lon), np.radians(lat), np.asarray(h)


def volume_of(bv, world: np.ndarray, where: str) -> tuple[Volume | None, list[str]]:
    """A tile's or content's boundingVolume checked and taken to world coordinates by ``world``
    (4x4; a region is in EPSG:4979 already and no transform applies to it)."""
    if not isinstance(bv, dict):
        return None, [f"{where}: boundingVolume missing or not an object"]
    if "box" in bv:
        b = bv["box"]
        if not _finite_numbers(b, 12):
            return None, [f"{where}.box: must be 12 finite numbers"]
        axes = np.array(b[3:], np.float64).reshape(3, 3).T
        norms = np.linalg.norm(axes, axis=0)
        if norms.min() <= 0 or abs(np.linalg.det(axes)) <= 1e-9 * np.prod(norms):
            return None, [f"{where}.box: half-axes degenerate (lengths {norms.round(6).tolist()}, not independent)"]
        return Volume("box", world[:3, :3] @ b[:3] + world[:3, 3], world[:3, :3] @ axes), []
    if "region" in bv:
        r = bv["region"]
        if not _finite_numbers(r, 6):
            return None, [f"{where}.region: must be 6 finite numbers"]
        w, s, e, n, h0, h1 = r
        if not (-math.pi <= w <= math.pi and -math.pi <= e <= math.pi and -math.pi / 2 <= s <= n <= math.pi / 2
                and h0 <= h1):
            return None, [(f"{where}.region: must be [west, south, east, north] radians (south <= north), "
                           "then min height <= max height")]
        return Volume("region", region=[float(v) for v in r]), []
    if "sphere" in bv:
        sp = bv["sphere"]
        if not _finite_numbers(sp, 4) or sp[3] < 0:
            return None, [f"{where}.sphere: must be 4 finite numbers, the radius >= 0"]
        scale = np.linalg.norm(world[:3, :3], axis=0).max()
        return Volume("sphere", world[:3, :3] @ sp[:3] + world[:3, 3], radius=sp[3] * scale), []
    return None, [f"{where}: boundingVolume has none of box, region, sphere"]


def _outside(inner: np.ndarray, outer: Volume, what: str, where: str, tol: float = TOLERANCE_M) -> list[str]:
    ex = outer.excess(inner)
    if ex.max() > tol:
        return [f"{where}: {int((ex > tol).sum())} of {len(ex)} {what} outside by up to {ex.max():.4g} m"]
    return []


# --------------------------------------------------------------------------- tileset.json


def check_tileset(path: str | Path) -> list[str]:
    """All the checks of this module on a tileset.json and the GLBs it names."""
    path = Path(path)
    where = path.name
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        return [f"{where}: cannot read ({exc})"]
    errors = []
    version = doc.get("asset", {}).get("version") if isinstance(doc.get("asset"), dict) else None
    if version != "1.1":
        errors.append(f"{where}: asset.version is {version!r}, not \"1.1\"")
    ge = doc.get("geometricError")
    if not _finite_numbers([ge], 1) or ge < 0:
        errors.append(f"{where}: geometricError {ge!r} must be a finite number >= 0")
    errors += check_extension_lists(doc, where)
    root = doc.get("root")
    if not isinstance(root, dict):
        return errors + [f"{where}: root missing"]
    if "refine" not in root:
        errors.append(f"{where}: root.refine missing (required for the root tile)")
    errors += _check_tile(root, np.eye(4), None, None, path.parent, f"{where}: root")
    return errors


def check_transform(m, where: str) -> tuple[np.ndarray | None, list[str]]:
    """A tile's transform (column-major 4x4 list) as a matrix, or the errors."""
    if not _finite_numbers(m, 16):
        return None, [f"{where}.transform: must be 16 finite numbers"]
    mat = np.array(m, np.float64).reshape(4, 4).T         # column-major
    if not np.allclose(mat[3], [0, 0, 0, 1]):
        return None, [(f"{where}.transform: elements 3, 7, 11, 15 are {mat[3].tolist()}, not 0 0 0 1 "
                       "(not a column-major affine matrix: row-major with the translation in 3, 7, 11?)")]
    lin = mat[:3, :3]
    if abs(np.linalg.det(lin)) <= 1e-12 * max(np.abs(lin).max(), 1e-300) ** 3:
        return None, [f"{where}.transform: not invertible (its 3x3 part is singular)"]
    return mat, []


def _check_tile(tile: dict, parent_world: np.ndarray, parent_volume: Volume | None, parent_error, base: Path,
                where: str) -> list[str]:
    errors = []
    world = parent_world
    if "transform" in tile:
        mat, errs = check_transform(tile["transform"], where)
        errors += errs
        if mat is not None:
            world = parent_world @ mat
    ge = tile.get("geometricError")
    if not _finite_numbers([ge], 1) or ge < 0:
        errors.append(f"{where}.geometricError {ge!r} must be a finite number >= 0")
        ge = None
    elif parent_error is not None and ge > parent_error:
        errors.append(f"{where}.geometricError {ge} exceeds its parent's {parent_error}")
    if "refine" in tile and tile["refine"] not in ("ADD", "REPLACE"):
        errors.append(f"{where}.refine {tile['refine']!r} is neither ADD nor REPLACE")
    volume, errs = volume_of(tile.get("boundingVolume"), world, f"{where}.boundingVolume")
    errors += errs
    if volume is not None and parent_volume is not None:
        errors += _outside(volume.samples(), parent_volume, "sample points of the volume", f"{where}.boundingVolume "
                           f"(not inside its parent's)")
    contents = ([tile["content"]] if "content" in tile else []) + list(tile.get("contents", []))
    for k, content in enumerate(contents):
        errors += _check_content(content, world, volume, base, f"{where}.content" + (f"[{k}]" if k or "contents" in tile else ""))
    for k, child in enumerate(tile.get("children", [])):
        if not isinstance(child, dict):
            errors.append(f"{where}.children[{k}]: not an object")
            continue
        errors += _check_tile(child, world, volume, ge if ge is not None else parent_error, base,
                              f"{where}.children[{k}]")
    return errors


def _check_content(content, world: np.ndarray, tile_volume: Volume | None, base: Path, where: str) -> list[str]:
    if not isinstance(content, dict) or not isinstance(content.get("uri"), str):
        return [f"{where}: uri missing"]
    uri = content["uri"]
    parsed = urlparse(uri)
    if parsed.scheme or parsed.netloc or uri.startswith("/"):
        return [f"{where}.uri {uri!r}: not a path relative to the tileset"]
    file = base / unquote(parsed.path)
    if not file.is_file():
        return [f"{where}.uri {uri!r}: no such file beside the tileset"]
    errors = []
    volumes = [v for v in [tile_volume] if v is not None]
    if "boundingVolume" in content:
        cv, errs = volume_of(content["boundingVolume"], world, f"{where}.boundingVolume")
        errors += errs
        if cv is not None:
            if tile_volume is not None:
                errors += _outside(cv.samples(), tile_volume, "sample points of the content's volume",
                                   f"{where}.boundingVolume (not inside its tile's)")
            volumes.append(cv)
    data = file.read_bytes()
    if data[:4] != b"glTF" and file.suffix.lower() != ".glb":
        return errors + [f"{where}.uri {uri!r}: not GLB content (these checks read only GLB)"]
    errs, doc, binary = check_glb(data, f"{uri}")
    errors += errs
    if doc is not None:
        errors += check_glb_document(doc, binary, f"{uri}")
        try:
            points = glb_world_positions(doc, binary, world)
        except (KeyError, IndexError, TypeError, ValueError) as exc:
            return errors + [f"{uri}: cannot read the vertex positions ({exc})"]
        for v in volumes:
            errors += _outside(points, v, "vertices", f"{uri}: vertices not inside the tile's {v.kind} volume")
    return errors


# --------------------------------------------------------------------------- GLB


def check_glb(data: bytes, where: str) -> tuple[list[str], dict | None, bytes]:
    """The GLB container: (errors, the JSON document or None, the BIN chunk's bytes)."""
    if len(data) < 12:
        return [f"{where}: {len(data)} bytes, shorter than a GLB header"], None, b""
    magic, version, length = struct.unpack_from("<III", data)
    errors = []
    if magic != GLB_MAGIC:
        return [f"{where}: magic is {data[:4]!r}, not b'glTF'"], None, b""
    if version != 2:
        errors.append(f"{where}: GLB version {version}, not 2")
    if length != len(data):
        errors.append(f"{where}: header length {length} but the file has {len(data)} bytes")
    if length % 4:
        errors.append(f"{where}: length {length} not a multiple of 4")
    chunks = []
    pos = 12
    while pos < min(length, len(data)):
        if pos + 8 > len(data):
            errors.append(f"{where}: a chunk header at byte {pos} runs past the end")
            break
        n, kind = struct.unpack_from("<II", data, pos)
        if n % 4:
            errors.append(f"{where}: chunk at byte {pos} has length {n}, not a multiple of 4")
        if pos + 8 + n > len(data):
            errors.append(f"{where}: chunk at byte {pos} ({n} bytes) runs past the end of the file")
            break
        chunks.append((kind, data[pos + 8:pos + 8 + n]))
        pos += 8 + n
    if not chunks or chunks[0][0] != CHUNK_JSON:
        return errors + [f"{where}: the first chunk is not JSON"], None, b""
    if any(kind == CHUNK_JSON for kind, _ in chunks[1:]):
        errors.append(f"{where}: more than one JSON chunk")
    if any(kind == CHUNK_BIN for kind, _ in chunks[2:]):
        errors.append(f"{where}: a BIN chunk that is not the second chunk")
    text = chunks[0][1]
    try:
        decoded = text.decode("utf-8")
        doc, end = json.JSONDecoder().raw_decode(decoded)
    except ValueError as exc:
        return errors + [f"{where}: the JSON chunk does not parse ({exc})"], None, b""
    if decoded[end:].strip(" "):
        errors.append(f"{where}: the JSON chunk is padded with something other than spaces")
    binary = chunks[1][1] if len(chunks) > 1 and chunks[1][0] == CHUNK_BIN else b""
    buffers = doc.get("buffers", [])
    if buffers and "uri" not in buffers[0]:
        bl = buffers[0].get("byteLength")
        if not binary:
            errors.append(f"{where}: buffers[0] has no uri but there is no BIN chunk")
        elif not isinstance(bl, int) or bl > len(binary) or len(binary) - bl > 3:
            errors.append(f"{where}: buffers[0].byteLength {bl} does not fit the BIN chunk's {len(binary)} bytes")
    return errors, doc, binary


def check_glb_document(doc: dict, binary: bytes, where: str) -> list[str]:
    """glTF JSON checks of this module: asset, buffer views' ranges, extension lists, the two metadata extensions."""
    errors = []
    if not isinstance(doc.get("asset"), dict) or doc["asset"].get("version") != "2.0":
        errors.append(f"{where}: asset.version is not \"2.0\"")
    buffers = doc.get("buffers", [])
    for k, v in enumerate(doc.get("bufferViews", [])):
        b = v.get("buffer")
        if not isinstance(b, int) or not 0 <= b < len(buffers):
            errors.append(f"{where}: bufferViews[{k}].buffer {b!r} names no buffer")
            continue
        end = v.get("byteOffset", 0) + v.get("byteLength", 0)
        if end > buffers[b].get("byteLength", 0):
            errors.append(f"{where}: bufferViews[{k}] ends at byte {end}, past buffer {b}'s {buffers[b].get('byteLength')}")
    errors += check_extension_lists(doc, where)
    errors += check_structural_metadata(doc, binary, where)
    errors += check_mesh_features(doc, binary, where)
    return errors


def view_bytes(doc: dict, binary: bytes, index) -> bytes:
    """A bufferView's bytes (buffer 0 = the BIN chunk); KeyError/IndexError when it does not exist."""
    if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < len(doc.get("bufferViews", [])):
        raise IndexError(f"bufferView {index!r} does not exist")
    v = doc["bufferViews"][index]
    if v.get("buffer", 0) != 0:
        raise IndexError(f"bufferView {index} is not in the GLB's own buffer")
    start = v.get("byteOffset", 0)
    if start + v["byteLength"] > len(binary):
        raise IndexError(f"bufferView {index} runs past the BIN chunk")
    return binary[start:start + v["byteLength"]]


def read_accessor(doc: dict, binary: bytes, index) -> np.ndarray:
    """An accessor's values, float64 (count, width)."""
    acc = doc["accessors"][index]
    if "sparse" in acc or "bufferView" not in acc:
        raise ValueError(f"accessor {index}: sparse or without bufferView (not read by these checks)")
    dtype = np.dtype(GLTF_COMPONENTS[acc["componentType"]])
    width = GLTF_WIDTH[acc["type"]]
    view = doc["bufferViews"][acc["bufferView"]]
    raw = view_bytes(doc, binary, acc["bufferView"])
    stride = view.get("byteStride") or dtype.itemsize * width
    start, n = acc.get("byteOffset", 0), acc["count"]
    if n and start + (n - 1) * stride + dtype.itemsize * width > len(raw):
        raise ValueError(f"accessor {index} runs past its bufferView")
    out = np.ndarray((n, width), dtype, buffer=raw, offset=start, strides=(stride, dtype.itemsize))
    return out.astype(np.float64)


def _node_matrix(node: dict) -> np.ndarray:
    if "matrix" in node:
        return np.array(node["matrix"], np.float64).reshape(4, 4).T
    x, y, z, w = node.get("rotation", [0, 0, 0, 1])
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3] = r * np.array(node.get("scale", [1, 1, 1]), np.float64)
    m[:3, 3] = node.get("translation", [0, 0, 0])
    return m


def glb_world_positions(doc: dict, binary: bytes, tile_world: np.ndarray) -> np.ndarray:
    """Every vertex of the default scene's meshes in world coordinates (n, 3) float64."""
    scenes = doc.get("scenes", [])
    scene = scenes[doc.get("scene", 0)] if scenes else {"nodes": list(range(len(doc.get("nodes", []))))}
    world = tile_world @ Y_UP_TO_Z_UP
    out = []
    stack = [(n, world) for n in scene.get("nodes", [])]
    while stack:
        k, m = stack.pop()
        node = doc["nodes"][k]
        m = m @ _node_matrix(node)
        if "mesh" in node:
            for prim in doc["meshes"][node["mesh"]]["primitives"]:
                p = read_accessor(doc, binary, prim["attributes"]["POSITION"])
                out.append(p @ m[:3, :3].T + m[:3, 3])
        stack.extend((c, m) for c in node.get("children", []))
    return np.concatenate(out) if out else np.zeros((0, 3))


# --------------------------------------------------------------------------- EXT_mesh_features


def _feature_ids(doc: dict, binary: bytes, prim: dict, fid: dict, where: str) -> tuple[np.ndarray | None, list[str]]:
    """The feature ids a featureIds entry gives (int64), or the errors."""
    if "attribute" in fid:
        n = fid["attribute"]
        name = f"_FEATURE_ID_{n}"
        if not isinstance(n, int) or n < 0 or name not in prim.get("attributes", {}):
            return None, [f"{where}.attribute {n!r}: the primitive has no attribute {name}"]
        acc = doc["accessors"][prim["attributes"][name]]
        if acc.get("type") != "SCALAR" or acc.get("componentType") not in (5121, 5123, 5126) or acc.get("normalized"):
            return None, [f"{where}: {name} must be a SCALAR, not normalized, of unsigned byte, unsigned short or float"]
        values = read_accessor(doc, binary, prim["attributes"][name])[:, 0]
    elif "texture" in fid:
        info = fid["texture"]
        t = info.get("index")
        if not isinstance(t, int) or not 0 <= t < len(doc.get("textures", [])):
            return None, [f"{where}.texture.index {t!r} names no texture"]
        if f"TEXCOORD_{info.get('texCoord', 0)}" not in prim.get("attributes", {}):
            return None, [f"{where}.texture: the primitive has no TEXCOORD_{info.get('texCoord', 0)}"]
        from PIL import Image

        img = doc["images"][doc["textures"][t]["source"]]
        px = np.asarray(Image.open(io.BytesIO(view_bytes(doc, binary, img["bufferView"]))).convert("RGBA"), np.int64)
        channels = info.get("channels", [0])
        values = sum(px[..., c] << (8 * i) for i, c in enumerate(channels)).ravel().astype(np.float64)
    else:                                   # implicit: the vertex index
        values = np.arange(int(doc["accessors"][prim["attributes"]["POSITION"]]["count"]), dtype=np.float64)
    if len(values) and (values.min() < 0 or np.any(values != np.round(values))):
        return None, [f"{where}: feature ids must be whole numbers >= 0"]
    return values.astype(np.int64), []


def check_mesh_features(doc: dict, binary: bytes, where: str) -> list[str]:
    errors = []
    tables = doc.get("extensions", {}).get("EXT_structural_metadata", {}).get("propertyTables", [])
    table_ids: dict[int, set] = {}
    for m, mesh in enumerate(doc.get("meshes", [])):
        for p, prim in enumerate(mesh.get("primitives", [])):
            ext = prim.get("extensions", {}).get("EXT_mesh_features")
            if ext is None:
                continue
            here = f"{where}: meshes[{m}].primitives[{p}].EXT_mesh_features"
            fids = ext.get("featureIds")
            if not isinstance(fids, list) or not fids:
                errors.append(f"{here}.featureIds must be a non-empty array")
                continue
            for k, fid in enumerate(fids):
                at = f"{here}.featureIds[{k}]"
                count = fid.get("featureCount")
                if not isinstance(count, int) or isinstance(count, bool) or count < 1:
                    errors.append(f"{at}.featureCount {count!r} must be an integer >= 1")
                try:
                    ids, errs = _feature_ids(doc, binary, prim, fid, at)
                except (KeyError, IndexError, TypeError, ValueError) as exc:
                    ids, errs = None, [f"{at}: cannot read the feature ids ({exc})"]
                errors += errs
                if ids is None:
                    continue
                null = fid.get("nullFeatureId")
                distinct = np.unique(ids[ids != null] if null is not None else ids)
                if isinstance(count, int) and len(distinct) != count:
                    errors.append(f"{at}.featureCount is {count} but the ids hold {len(distinct)} distinct features")
                if "propertyTable" in fid:
                    t = fid["propertyTable"]
                    if not isinstance(t, int) or isinstance(t, bool) or not 0 <= t < len(tables):
                        errors.append(f"{at}.propertyTable {t!r} names no EXT_structural_metadata property table "
                                      f"(the document has {len(tables)})")
                        continue
                    n = tables[t].get("count", 0)
                    if len(distinct) and distinct.max() >= n:
                        errors.append(f"{at}: feature id {int(distinct.max())} is not a row of property table {t} "
                                      f"({n} rows)")
                    table_ids.setdefault(t, set()).update(distinct.tolist())
    for t, ids in sorted(table_ids.items()):
        if len(ids) != tables[t].get("count"):
            errors.append(f"{where}: property table {t} has count {tables[t].get('count')} but {len(ids)} distinct "
                          f"features point at it")
    return errors


# --------------------------------------------------------------------------- EXT_structural_metadata


def check_schema(schema: dict, where: str) -> list[str]:
    errors = []
    if "id" in schema and not (isinstance(schema["id"], str) and IDENTIFIER.match(schema["id"])):
        errors.append(f"{where}.id {schema['id']!r} is not an identifier")
    enums = schema.get("enums", {})
    for eid, enum in enums.items():
        if not IDENTIFIER.match(eid):
            errors.append(f"{where}.enums: id {eid!r} is not an identifier")
        if enum.get("valueType", "UINT16") not in INTEGER_COMPONENTS:
            errors.append(f"{where}.enums.{eid}.valueType {enum.get('valueType')!r} is not an integer type")
        if not enum.get("values"):
            errors.append(f"{where}.enums.{eid}.values must be a non-empty array")
    classes = schema.get("classes", {})
    if not isinstance(classes, dict):
        return errors + [f"{where}.classes must be an object"]
    for cid, cls in classes.items():
        if not IDENTIFIER.match(cid):
            errors.append(f"{where}.classes: id {cid!r} is not an identifier")
        for pid, prop in cls.get("properties", {}).items():
            at = f"{where}.classes.{cid}.properties.{pid}"
            if not IDENTIFIER.match(pid):
                errors.append(f"{at}: id is not an identifier")
            kind = prop.get("type")
            comp = prop.get("componentType")
            if kind not in METADATA_TYPES:
                errors.append(f"{at}.type {kind!r} is not one of {sorted(METADATA_TYPES)}")
            elif kind in TYPE_COMPONENTS and comp not in COMPONENT_BYTES:
                errors.append(f"{at}.componentType {comp!r} is required for {kind} and must be one of "
                              f"{sorted(COMPONENT_BYTES)}")
            elif kind not in TYPE_COMPONENTS and comp is not None:
                errors.append(f"{at}.componentType is not allowed for {kind}")
            if kind == "ENUM" and prop.get("enumType") not in enums:
                errors.append(f"{at}.enumType {prop.get('enumType')!r} names no enum of the schema")
            if prop.get("normalized") and comp not in INTEGER_COMPONENTS:
                errors.append(f"{at}.normalized needs an integer componentType")
            if "count" in prop and (not prop.get("array") or not isinstance(prop["count"], int) or prop["count"] < 2):
                errors.append(f"{at}.count needs array: true and must be an integer >= 2")
    return errors


def _offsets(doc, binary, view, kind, n: int, at: str, name: str) -> tuple[np.ndarray | None, list[str]]:
    if kind not in OFFSET_TYPES:
        return None, [f"{at}.{name}Type {kind!r} is not one of {sorted(OFFSET_TYPES)}"]
    raw = view_bytes(doc, binary, view)
    size = np.dtype(OFFSET_TYPES[kind]).itemsize
    if len(raw) != (n + 1) * size:
        return None, [f"{at}.{name}s: bufferView {view} has {len(raw)} bytes, {n + 1} {kind} offsets need {(n + 1) * size}"]
    off = np.frombuffer(raw, OFFSET_TYPES[kind]).astype(np.int64)
    if np.any(np.diff(off) < 0):
        return None, [f"{at}.{name}s are not non-decreasing"]
    return off, []


def _check_column(doc, binary, prop: dict, col: dict, count: int, enums: dict, at: str) -> list[str]:
    errors = []
    views = [col.get(k) for k in ("values", "arrayOffsets", "stringOffsets") if k in col]
    if "values" not in col:
        return [f"{at}.values missing"]
    for v in views:
        if not isinstance(v, int) or isinstance(v, bool) or not 0 <= v < len(doc.get("bufferViews", [])):
            return [f"{at}: bufferView {v!r} does not exist"]
        if doc["bufferViews"][v].get("byteOffset", 0) % 8:
            errors.append(f"{at}: bufferView {v} starts at byte {doc['bufferViews'][v].get('byteOffset', 0)} of its "
                          f"buffer, not a multiple of 8")
    kind = prop.get("type")
    values = view_bytes(doc, binary, col["values"])
    # elements per row: fixed arrays hold `count`, variable ones take theirs from arrayOffsets (element indices)
    if prop.get("array") and "count" not in prop:
        off, errs = _offsets(doc, binary, col.get("arrayOffsets"), col.get("arrayOffsetType", "UINT32"), count, at,
                             "arrayOffset")
        if off is None:
            return errors + errs
        elements = int(off[-1])
    else:
        elements = count * (prop.get("count", 1) if prop.get("array") else 1)
    if kind == "STRING":
        off, errs = _offsets(doc, binary, col.get("stringOffsets"), col.get("stringOffsetType", "UINT32"), elements,
                             at, "stringOffset")
        if off is None:
            return errors + errs
        if off[-1] != len(values):
            errors.append(f"{at}: the last string offset is {int(off[-1])} but the values have {len(values)} bytes")
        else:
            try:
                values.decode("utf-8")
            except UnicodeDecodeError:
                errors.append(f"{at}: the string values are not UTF-8")
        return errors
    if kind == "BOOLEAN":
        need = (elements + 7) // 8
    elif kind == "ENUM":
        need = elements * COMPONENT_BYTES[enums[prop["enumType"]].get("valueType", "UINT16")]
    else:
        need = elements * TYPE_COMPONENTS[kind] * COMPONENT_BYTES[prop["componentType"]]
    if len(values) != need:
        errors.append(f"{at}.values: bufferView {col['values']} has {len(values)} bytes; {elements} {kind} "
                      f"{prop.get('componentType', '')} values need {need}")
    return errors


def check_structural_metadata(doc: dict, binary: bytes, where: str) -> list[str]:
    ext = doc.get("extensions", {}).get("EXT_structural_metadata")
    if ext is None:
        return []
    here = f"{where}: EXT_structural_metadata"
    schema = ext.get("schema")
    if not isinstance(schema, dict):
        return [f"{here}.schema missing (schemaUri is not read by these checks)"]
    errors = check_schema(schema, f"{here}.schema")
    if errors:
        return errors
    classes, enums = schema.get("classes", {}), schema.get("enums", {})
    for name in ("propertyTextures", "propertyAttributes"):
        if ext.get(name):
            errors.append(f"{here}.{name}: present, not checked by these checks")
    for t, table in enumerate(ext.get("propertyTables", [])):
        at = f"{here}.propertyTables[{t}]"
        cls = classes.get(table.get("class"))
        if cls is None:
            errors.append(f"{at}.class {table.get('class')!r} names no class of the schema")
            continue
        count = table.get("count")
        if not isinstance(count, int) or isinstance(count, bool) or count < 1:
            errors.append(f"{at}.count {count!r} must be an integer >= 1")
            continue
        props = cls.get("properties", {})
        for pid, col in table.get("properties", {}).items():
            if pid not in props:
                errors.append(f"{at}.properties.{pid}: not a property of class {table['class']}")
                continue
            try:
                errors += _check_column(doc, binary, props[pid], col, count, enums, f"{at}.properties.{pid}")
            except (KeyError, IndexError, TypeError, ValueError) as exc:
                errors.append(f"{at}.properties.{pid}: cannot be read ({exc})")
        for pid, prop in props.items():
            if prop.get("required") and pid not in table.get("properties", {}):
                errors.append(f"{at}: required property {pid} of class {table['class']} missing")
    return errors
