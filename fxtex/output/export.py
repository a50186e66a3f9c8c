"""The output folder (shared/scene-format.md, "Output folder"): ``write_output(result, out)``.

    model.obj, model.mtl   vertices exactly as read (repr floats), outward faces, UV per facade corner
    atlas_<k>.png          atlas pages, RGBA 8-bit, alpha 0 = no photo supplied the texel (atlas.build_pages);
                           .jpg (RGB, no alpha) or .webp (lossy RGB, lossless alpha) under texture_format
    model.glb              glTF 2.0 binary: positions relative to the scene's local origin (float32),
                           one primitive per atlas page (+ one untextured), a root node turning Z-up to Y-up
    facades/<id>.png       each baked facade's own texture (only with write_facade_pngs)
    report.json            settings, per facade, per photo, totals, timings, local origin, version

Everything is written into ``.<OUT>.tmp-<host>-<pid>`` beside OUT and renamed to OUT at the end; any
failure removes the temporary folder, so nothing half-written ever carries OUT's name (a killed
process's one is removed by the next write of OUT, outdir.clean_leftovers).

UV convention: the facade's chart lies at (layout.x, layout.y) of its page, row 0 at the top;
a point's atlas texel position is (X, Y) = chart position + ``Facade.world_to_texel`` (col, row).
OBJ: u = X / W, v = 1 - Y / H (v up). glTF: u = X / W, v = Y / H (v down). W, H: the page's size.
"""
from __future__ import annotations

import dataclasses
import json
import logging
import math
import os
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Iterable

import numpy as np

from ..errors import OutputError, SceneError, create_error, write_error
from ..scene.facades import Facade
from ..scene.topology import orient_faces, triangle_vector_areas
from ..stages.atlas import build_pages
from ..stages.holes import REASON_SEEN
from . import outdir, qa, texcoords
from .alpha import ALPHA_CUTOFF, mask_file, write_alpha_masks
from .cityjson import cityjson_file_name, write_cityjson
from .encode import TEXTURE_EXTENSIONS, TEXTURE_MIME, encode_pages, png_bytes
from .outdir import remove_path  # noqa: F401  (re-exported: the farm and others import it from here)
from .quality import report_files as quality_report_files
from .quality import texture_quality, write_quality_pages
from .report import facade_report, fxtex_version, registration_report

if TYPE_CHECKING:
    from .result import BakeResult

log = logging.getLogger(__name__)

OBJ_FILE = "model.obj"
MTL_FILE = "model.mtl"
GLB_FILE = "model.glb"
CITYGML_FILE = "model.gml"
REPORT_FILE = "report.json"
FACADE_FOLDER = "facades"
UNTEXTURED = "untextured"
#: Diffuse colour of faces without a texture (floors, facades not baked), linear RGB in [0, 1].
UNTEXTURED_RGB = (0.7, 0.7, 0.7)
#: Decimal places of OBJ texture coordinates (1e-9 of a 16384-texel page is 2e-5 texel).
UV_DECIMALS = 9
# glTF 2.0 constants
_FLOAT, _UINT32 = 5126, 5125
_ARRAY_BUFFER, _ELEMENT_ARRAY_BUFFER = 34962, 34963
_LINEAR, _LINEAR_MIPMAP_LINEAR, _CLAMP_TO_EDGE = 9729, 9987, 33071
_TRIANGLES = 4
_GLB_MAGIC, _GLB_VERSION = 0x46546C67, 2
_CHUNK_JSON, _CHUNK_BIN = 0x4E4F534A, 0x004E4942
#: Rotation of the root node, quaternion (x, y, z, w): -90 degrees about X maps Z-up (E, N, H)
#: to glTF's Y-up ((x, y, z) -> (x, z, -y)).
Z_UP_TO_Y_UP = (-math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))


def write_output(result: BakeResult, out: Path, *, overwrite: bool = False, write_facade_pngs: bool = False) -> None:
    """Write the output folder ``out`` of a bake (see the module docstring for its files).

    result : what ``pipeline.bake`` returned. out : the folder to create; its parent is created if
    missing. An OUT that is, contains or lies inside one of the scene's inputs is refused
    (outdir.check_out). An existing non-empty ``out`` raises OutputError unless ``overwrite`` and it
    is an fxtex output holding only fxtex's files (fxtex never deletes what it did not write); then
    the old folder is renamed aside, the new one moved in and the old one's files deleted. On any
    error the temporary folder is removed and ``out`` is left as it was; OS errors are raised as
    OutputError (errors.WriteError, exit 1, for a full disk and the like)."""
    out = Path(out)
    if out.is_symlink():        # write where it points: replacing the link would leave the target stale
        out = Path(os.path.realpath(out))
    outdir.check_out(out, result.scene)
    replace = _check_replace(out, overwrite)
    outdir.prepare_parent(out)
    tmp = out.parent / f".{out.name}.tmp-{outdir.owner_tag()}"
    try:
        try:
            tmp.mkdir()
        except OSError as exc:
            raise create_error(out, exc) from exc
        charts = _write_all(result, tmp, write_facade_pngs)
        qa.write_qa_report(tmp, charts)
        _commit(tmp, out, replace)
    except BaseException as exc:
        remove_path(tmp, missing_ok=True)
        if isinstance(exc, OSError) and not isinstance(exc, OutputError):
            raise write_error(out, exc, "cannot write the output folder") from exc
        raise
    log.info("wrote %s", out)


def _check_replace(out: Path, overwrite: bool) -> bool:
    """Whether ``out`` exists and is to be replaced; OutputError when it may not be: it exists and
    not ``overwrite``, or it holds files fxtex did not write, or it is not a folder."""
    if not (out.exists() or out.is_symlink()):
        return False
    if out.is_dir() and not os.listdir(out):
        return True
    if not overwrite:
        raise OutputError(f"{out}: output folder exists; pass overwrite=True (--overwrite) to replace it")
    if not out.is_dir():
        raise OutputError(f"{out}: exists and is not a folder; fxtex never deletes files it did not write")
    foreign = outdir.foreign_entries(out)
    if foreign or not outdir.is_fxtex_output(out):
        why = f"holds files fxtex did not write ({outdir.describe(foreign)})" if foreign else "is not an fxtex output"
        raise OutputError(f"{out}: output folder {why}; fxtex never deletes files it did not write, even with "
                          "--overwrite: move them away or choose another output folder")
    return True


def _write_all(result: BakeResult, folder: Path, write_facade_pngs: bool) -> qa.ChartTexels | None:
    """Every file but the QA page into ``folder``; returns the charts' texels as the (lossless)
    pages hold them for the QA page's thumbnails (qa.write_qa_report), None for lossy pages."""
    pages = build_pages(result.layout, [result.textures[fid].rgba for fid in result.atlas_facades])
    # the encoding starts now, in threads, while the main thread writes model.obj (each page is
    # encoded once: the page file and model.glb hold the same bytes)
    encoded = encode_pages(pages, texture_format(result.settings))
    charts = None
    if texture_format(result.settings) == "png":
        lay, chart_of = result.layout, {fid: c for c, fid in enumerate(result.atlas_facades)}

        def charts(fid: int) -> tuple[np.ndarray, np.ndarray]:
            c = chart_of[fid]
            y, x, h, w = int(lay.y[c]), int(lay.x[c]), int(lay.h[c]), int(lay.w[c])
            seen = (texture_quality(result.textures[fid])[..., 3] & 255) == REASON_SEEN
            return pages[int(lay.page[c])][y:y + h, x:x + w], seen
    else:
        del pages
    # the quality layer meanwhile (its zlib releases the GIL too), then the model files
    write_quality_pages(folder, result.layout, lambda c: texture_quality(result.textures[result.atlas_facades[c]]))
    write_model_files(result, folder, encoded)
    if write_facade_pngs:
        (folder / FACADE_FOLDER).mkdir()
        for fid in result.atlas_facades:
            (folder / FACADE_FOLDER / f"{fid}.png").write_bytes(png_bytes(result.textures[fid].rgba))
    write_report(folder, report(result))
    return charts


def model_formats(settings, scene) -> list[str]:
    """The model formats a bake writes: ``settings.formats`` ("obj,glb,cityjson,citygml"), or by
    default obj, glb and the input city model's own format (cityjson for CityJSON / CityJSONSeq,
    citygml for CityGML; none for a mesh input). OutputError for a city-model format asked of a
    scene whose buildings are not in that format (SceneError: fxtex gives a model back in its own format)."""
    source = getattr(getattr(scene, "source_model", None), "format", None)
    own = {"CityJSON": "cityjson", "CityJSONSeq": "cityjson", "CityGML": "citygml"}.get(source)
    asked = [f for f in str(getattr(settings, "formats", "") or "").split(",") if f]
    if not asked:
        asked = ["obj", "glb"] + ([own] if own else [])
        _check_texture_format(settings, asked)
        return asked
    _check_texture_format(settings, asked)
    for f in asked:
        if f in ("cityjson", "citygml") and f != own:
            raise SceneError(f"bake setting formats: {f} output needs a {'CityJSON' if f == 'cityjson' else 'CityGML'} "
                             f"input model (the buildings were read from {source or 'a mesh file'})")
    return asked


def _check_texture_format(settings, formats: list[str]) -> None:
    """SceneError for a texture_format a model format cannot name: CityJSON textures are PNG or JPG
    only (CityJSON 2.0 "type"), so webp pages with CityJSON output are refused."""
    if texture_format(settings) == "webp" and "cityjson" in formats:
        raise SceneError("bake setting texture_format: CityJSON textures are PNG or JPG only; "
                         "use texture_format png or jpeg, or leave cityjson out of formats")


def texture_format(settings) -> str:
    """The atlas pages' image format of ``settings`` ("png" for settings without the field)."""
    return str(getattr(settings, "texture_format", "png") or "png")


def page_file(page: int, fmt: str = "png") -> str:
    """File name of atlas page ``page`` in texture format ``fmt``: atlas_<k>.png / .jpg / .webp."""
    return f"atlas_{page}{TEXTURE_EXTENSIONS[fmt]}"


def page_files(settings, n_pages: int) -> list[str]:
    """The atlas pages' file names of a bake with ``settings``."""
    fmt = texture_format(settings)
    return [page_file(k, fmt) for k in range(n_pages)]


def model_file_names(settings, scene) -> list[str]:
    """The model files ``write_model_files`` writes for a bake of ``scene`` with ``settings``
    (atlas pages not included)."""
    names = []
    for f in model_formats(settings, scene):
        if f == "obj":
            names += [OBJ_FILE, MTL_FILE]
        elif f == "glb":
            names.append(GLB_FILE)
        elif f == "cityjson":
            names.append(cityjson_file_name(scene))
        elif f == "citygml":
            names.append(CITYGML_FILE)
    return names


def write_model_files(result: BakeResult, folder: Path, page_pngs: Iterable[bytes]) -> None:
    """The model files (``model_formats``: model.obj + model.mtl, model.glb, model.city.json,
    model.gml) and the atlas pages (``page_files``: atlas_<k>.png, .jpg or .webp) into the existing
    ``folder``.

    Needs of ``result`` only the scene, settings, facades, layout and atlas_facades (not the
    textures), so the render farm's merge (fxtex.farm) writes a city's model through it.
    page_pngs : the encoded file (settings.texture_format; ``encode_pages``) of each atlas page in
    page order, written as it comes; model.glb embeds these same bytes."""
    formats = model_formats(result.settings, result.scene)
    fmt = texture_format(result.settings)
    pieces = facade_pieces(result) if ("obj" in formats or "glb" in formats) else []
    n_pages = len(result.layout.page_sizes)
    names = page_files(result.settings, n_pages)
    if "obj" in formats:
        (folder / OBJ_FILE).write_text(obj_text(result, pieces), encoding="utf-8")
    pngs = []
    for k, data in enumerate(page_pngs):
        if k >= n_pages:
            raise ValueError(f"page_pngs: more than the layout's {n_pages} pages")
        (folder / names[k]).write_bytes(data)
        pngs.append(data)
    if len(pngs) != n_pages:
        raise ValueError(f"page_pngs: expected {n_pages} pages, got {len(pngs)}")
    masked = write_alpha_masks(result, folder, pngs)     # holes = mask: the pages with holes (issue 15)
    if "obj" in formats:
        (folder / MTL_FILE).write_text(mtl_text(n_pages, any(p.chart < 0 for p in pieces), masked, names),
                                       encoding="utf-8")
    if "glb" in formats:
        (folder / GLB_FILE).write_bytes(glb_bytes(result, pieces, pngs, masked, fmt))
    if "cityjson" in formats:
        write_cityjson(result, folder, names)
    if "citygml" in formats:
        try:
            from .citygml import write_citygml  # on use: expat and the CityGML writer for CityGML scenes only
        except ImportError as e:
            raise OutputError(f"CityGML output is not supported by this fxtex yet ({e})") from e
        write_citygml(result, folder, names)  # writes CITYGML_FILE


def write_report(folder: Path, content: dict) -> None:
    """report.json (``report(result)``, or what the farm's merge assembled) into ``folder``."""
    text = json.dumps(content, indent=1, allow_nan=False)
    (folder / REPORT_FILE).write_text(text + "\n", encoding="utf-8")


def _commit(tmp: Path, out: Path, replace: bool) -> None:
    """Move the finished ``tmp`` to ``out`` (replacing an old ``out`` only when ``replace``: its
    fxtex files are deleted, anything else in it is kept aside and named in a warning)."""
    if not (out.exists() or out.is_symlink()):
        os.rename(tmp, out)
        return
    if not replace:     # appeared while we were writing
        raise OutputError(f"{out}: output folder exists; pass overwrite=True (--overwrite) to replace it")
    aside = out.parent / f".{out.name}.old-{outdir.owner_tag()}"
    if aside.exists() or aside.is_symlink():
        remove_path(aside)
    os.rename(out, aside)
    try:
        os.rename(tmp, out)
    except BaseException:
        os.rename(aside, out)   # put the old output back
        raise
    try:
        outdir.remove_fxtex_entries(aside)
    except OSError as exc:
        log.warning("%s: could not delete the replaced output: %s", aside, exc)


# --------------------------------------------------------------------------- geometry


@dataclass(frozen=True)
class FacadePiece:
    """The triangles of one facade (or one stray triangle) as they are written.

    building : index into Scene.buildings. facade : facade id, -1 for a triangle in no facade.
    chart : chart index in the layout, -1 when untextured. vertices : (n,) int64 indices into the
    building's vertices. faces : (k, 3) int64 indices into ``vertices``, outward winding.
    normal : (3,) float64 outward unit normal. texel : (n, 2) float64 atlas texel position (X, Y)
    of each vertex on the chart's page (None when untextured)."""

    building: int
    facade: int
    chart: int
    page: int
    vertices: np.ndarray
    faces: np.ndarray
    normal: np.ndarray
    texel: np.ndarray | None


def facade_pieces(result: BakeResult) -> list[FacadePiece]:
    """Every triangle of every building, grouped by facade, in building then facade id order.

    Faces are the outward ones (``orient_faces``); baked facades carry their atlas texel positions.
    Triangles that no facade lists (none, for ``extract_facades`` output) come last per building,
    one untextured piece each."""
    layout = result.layout
    chart_of = {fid: i for i, fid in enumerate(result.atlas_facades)}
    by_building: dict[int, list[Facade]] = {}
    for f in result.facades:
        by_building.setdefault(f.building, []).append(f)
    pieces = []
    for bi, building in enumerate(result.scene.buildings):
        if len(building.faces) == 0:
            continue
        verts = np.asarray(building.vertices, np.float64)
        oriented = orient_faces(building)
        covered = np.zeros(len(oriented), bool)
        for f in sorted(by_building.get(bi, []), key=lambda f: f.id):
            covered[f.triangles] = True
            uniq, inverse = np.unique(oriented[f.triangles], return_inverse=True)
            c = chart_of.get(f.id, -1)
            texel = page = None
            if c >= 0:
                texel = texcoords.atlas_texels(layout, c, f, verts[uniq])
                page = int(layout.page[c])
            pieces.append(FacadePiece(bi, f.id, c, -1 if page is None else page, uniq,
                                      inverse.reshape(-1, 3).astype(np.int64), np.asarray(f.normal, np.float64), texel))
        for t in np.flatnonzero(~covered).tolist():
            tri = oriented[t]
            vec = triangle_vector_areas(verts - verts.min(axis=0), tri[None])[0]
            pieces.append(FacadePiece(bi, -1, -1, -1, tri.astype(np.int64), np.array([[0, 1, 2]], np.int64),
                                      vec / np.linalg.norm(vec), None))
    return pieces


def _obj_name(name: str, index: int) -> str:
    """A building name as one OBJ token run (no newlines; whitespace runs become one space)."""
    return " ".join(str(name).split()) or f"building_{index + 1}"


def obj_text(result: BakeResult, pieces: list[FacadePiece]) -> str:
    """model.obj: ``o`` per building, all its vertices as ``v`` with repr floats (reading them back
    gives bit-identical float64), ``vt`` per facade vertex, faces ``f v/vt`` under ``usemtl
    atlas_<page>`` and untextured faces ``f v`` under ``usemtl untextured``."""
    sizes = result.layout.page_sizes
    lines = ["# fxtex " + fxtex_version(), f"mtllib {MTL_FILE}"]
    base_v = 0       # 1-based OBJ index of the building's first vertex, minus one
    base_vt = 0
    by_building: dict[int, list[FacadePiece]] = {}
    for p in pieces:
        by_building.setdefault(p.building, []).append(p)
    for bi, building in enumerate(result.scene.buildings):
        verts = np.asarray(building.vertices, np.float64)
        lines.append(f"o {_obj_name(building.name, bi)}")
        lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in verts.tolist()]
        groups: dict[int, list[str]] = {}
        for p in by_building.get(bi, []):
            v = p.vertices[p.faces] + base_v + 1                        # (k, 3) OBJ vertex indices
            if p.texel is None:
                groups.setdefault(-1, []).extend(f"f {a} {b} {c}" for a, b, c in v.tolist())
                continue
            uv = texcoords.bottom_up_uv(p.texel, sizes[p.page])
            lines += [f"vt {u:.{UV_DECIMALS}f} {t:.{UV_DECIMALS}f}" for u, t in uv.tolist()]
            vt = p.faces + base_vt + 1
            base_vt += len(uv)
            groups.setdefault(p.page, []).extend(
                f"f {a}/{ta} {b}/{tb} {c}/{tc}" for (a, b, c), (ta, tb, tc) in zip(v.tolist(), vt.tolist()))
        for page in sorted(k for k in groups if k >= 0):
            lines.append(f"usemtl atlas_{page}")
            lines += groups[page]
        if -1 in groups:
            lines.append(f"usemtl {UNTEXTURED}")
            lines += groups[-1]
        base_v += len(verts)
    return "\n".join(lines) + "\n"


def mtl_text(n_pages: int, untextured: bool, masked: Iterable[int] = (), page_names: list[str] | None = None) -> str:
    """model.mtl: ``atlas_<k>`` per page (map_Kd the page's file, ``page_names`` [default
    atlas_<k>.png], white, opaque; a ``masked`` page also map_d atlas_<k>_mask.png, output/alpha.py)
    and, when used, ``untextured`` (grey, opaque)."""
    lines = ["# fxtex " + fxtex_version()]
    masked = set(masked)
    for k in range(n_pages):
        lines += ["", f"newmtl atlas_{k}", "Ka 1 1 1", "Kd 1 1 1", "Ks 0 0 0", "d 1", "illum 1",
                  f"map_Kd {page_names[k] if page_names else page_file(k)}"] + (
                      [f"map_d {mask_file(k)}"] if k in masked else [])
    if untextured:
        r, g, b = UNTEXTURED_RGB
        lines += ["", f"newmtl {UNTEXTURED}", f"Ka {r} {g} {b}", f"Kd {r} {g} {b}", "Ks 0 0 0", "d 1", "illum 1"]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- glTF binary


class GlbBuffer:
    """A GLB binary chunk and its bufferViews, every view starting ``align``-byte aligned (4 for
    glTF accessors; the 3D Tiles' EXT_structural_metadata wants 8 for FLOAT64 and 64-bit offsets)."""

    def __init__(self, align: int = 4):
        self.align = int(align)
        self.parts: list[bytes] = []
        self.length = 0
        self.views: list[dict] = []

    def add(self, data: bytes, target: int | None = None) -> int:
        pad = (-self.length) % self.align
        if pad:
            self.parts.append(b"\0" * pad)
            self.length += pad
        view = {"buffer": 0, "byteOffset": self.length, "byteLength": len(data)}
        if target is not None:
            view["target"] = target
        self.parts.append(data)
        self.length += len(data)
        self.views.append(view)
        return len(self.views) - 1

    def bytes(self) -> bytes:
        data = b"".join(self.parts)
        return data + b"\0" * ((-len(data)) % self.align)


def glb_bytes(result: BakeResult, pieces: list[FacadePiece], pngs: list[bytes], masked: Iterable[int] = (),
              fmt: str = "png") -> bytes:
    """model.glb: one mesh, one primitive per atlas page (material with the page's image, ``pngs``
    in texture format ``fmt``, as baseColorTexture; webp through EXT_texture_webp, required, no
    fallback image) plus one untextured primitive; POSITION float32 = vertex - scene.origin
    (E, N, H metres), NORMAL the facade's (flat), TEXCOORD_0 (u = X / W, v = Y / H), uint32
    indices; the root node rotates Z-up to Y-up. The local origin is in asset.extras and the
    scene's extras as ``fxtex_local_origin``."""
    origin = np.asarray(result.scene.origin, np.float64)
    sizes = result.layout.page_sizes
    buf = GlbBuffer()
    accessors: list[dict] = []

    def accessor(array: np.ndarray, kind: str, target: int, bounds: bool = False) -> int:
        comp = _UINT32 if array.dtype == np.uint32 else _FLOAT
        acc = {"bufferView": buf.add(np.ascontiguousarray(array).astype("<" + array.dtype.str[1:]).tobytes(), target),
               "componentType": comp, "count": int(len(array)), "type": kind}
        if bounds:
            acc["min"] = [float(x) for x in array.min(axis=0)]
            acc["max"] = [float(x) for x in array.max(axis=0)]
        accessors.append(acc)
        return len(accessors) - 1

    groups: dict[int, list[FacadePiece]] = {}
    for p in pieces:
        groups.setdefault(p.page, []).append(p)
    materials = [{"name": f"atlas_{k}", "pbrMetallicRoughness": {"baseColorTexture": {"index": k},
                                                                  "metallicFactor": 0.0, "roughnessFactor": 1.0}}
                 for k in range(len(sizes))]
    for k in masked:        # holes = mask: the viewer cuts out the unseen texels (output/alpha.py)
        materials[k].update(alphaMode="MASK", alphaCutoff=ALPHA_CUTOFF)
    primitives = []
    for page in sorted(k for k in groups if k >= 0) + ([-1] if -1 in groups else []):
        group = groups[page]
        verts = {bi: np.asarray(result.scene.buildings[bi].vertices, np.float64) for bi in {p.building for p in group}}
        pos = np.concatenate([verts[p.building][p.vertices] - origin for p in group]).astype(np.float32)
        nrm = np.concatenate([np.repeat(p.normal[None], len(p.vertices), 0) for p in group]).astype(np.float32)
        offsets = np.cumsum([0] + [len(p.vertices) for p in group])
        idx = np.concatenate([p.faces + o for p, o in zip(group, offsets)]).astype(np.uint32).ravel()
        attributes = {"POSITION": accessor(pos, "VEC3", _ARRAY_BUFFER, bounds=True),
                      "NORMAL": accessor(nrm, "VEC3", _ARRAY_BUFFER)}
        if page >= 0:
            w, h = sizes[page]
            uv = np.concatenate([p.texel / np.array([w, h], np.float64) for p in group]).astype(np.float32)
            attributes["TEXCOORD_0"] = accessor(uv, "VEC2", _ARRAY_BUFFER)
            material = page
        else:
            materials.append({"name": UNTEXTURED, "pbrMetallicRoughness": {
                "baseColorFactor": [*UNTEXTURED_RGB, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}})
            material = len(materials) - 1
        primitives.append({"attributes": attributes, "indices": accessor(idx, "SCALAR", _ELEMENT_ARRAY_BUFFER),
                           "material": material, "mode": _TRIANGLES})
    images = [{"name": f"atlas_{k}", "bufferView": buf.add(data), "mimeType": TEXTURE_MIME[fmt]}
              for k, data in enumerate(pngs)]

    extras = {"fxtex_local_origin": [float(x) for x in origin],
              "crs": "projected metres, Z up; node applies Z-up -> Y-up"}
    root = {"name": "fxtex_z_up", "rotation": list(Z_UP_TO_Y_UP)}
    nodes = [root]
    if primitives:
        root["children"] = [1]
        nodes.append({"name": "buildings", "mesh": 0})
    binary = buf.bytes()
    doc = {
        "asset": {"version": "2.0", "generator": f"fxtex {fxtex_version()}", "extras": extras},
        "scene": 0,
        "scenes": [{"name": "fxtex", "nodes": [0], "extras": extras}],
        "nodes": nodes,
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": buf.views,
        "accessors": accessors,
    }
    if primitives:
        doc["meshes"] = [{"name": "buildings", "primitives": primitives}]
        doc["materials"] = materials
    if images:
        doc["samplers"] = [{"magFilter": _LINEAR, "minFilter": _LINEAR_MIPMAP_LINEAR,
                            "wrapS": _CLAMP_TO_EDGE, "wrapT": _CLAMP_TO_EDGE}]
        doc["images"] = images
        if fmt == "webp":       # EXT_texture_webp without a PNG/JPEG fallback: the extension is required
            doc["textures"] = [{"sampler": 0, "extensions": {"EXT_texture_webp": {"source": k}}}
                               for k in range(len(images))]
            doc["extensionsUsed"] = doc["extensionsRequired"] = ["EXT_texture_webp"]
        else:
            doc["textures"] = [{"sampler": 0, "source": k} for k in range(len(images))]
    if not buf.views:
        del doc["buffers"], doc["bufferViews"], doc["accessors"]
    js = json.dumps(doc, separators=(",", ":"), allow_nan=False).encode("utf-8")
    js += b" " * ((-len(js)) % 4)
    chunks = struct.pack("<II", len(js), _CHUNK_JSON) + js
    if buf.views:
        chunks += struct.pack("<II", len(binary), _CHUNK_BIN) + binary
    return struct.pack("<III", _GLB_MAGIC, _GLB_VERSION, 12 + len(chunks)) + chunks


# --------------------------------------------------------------------------- report


def report(result: BakeResult) -> dict:
    """report.json's content (plain JSON types; None for values that are unknown or not finite)."""
    chart_of = {fid: i for i, fid in enumerate(result.atlas_facades)}
    facades = [facade_report(result, f, chart_of.get(f.id, -1)) for f in sorted(result.facades, key=lambda f: f.id)]
    return report_from_entries(result, facades, result.photos, result.skipped_photos)


def report_from_entries(result: BakeResult, facades: list[dict], photo_reports: list,
                        skipped: list[dict] = ()) -> dict:
    """report.json from per-facade entries (``facade_report``, in facade id order), per-photo
    ``PhotoReport``s and the photos skipped as unreadable ({"photo", "file", "reason"}); of
    ``result`` only the settings, scene origin, layout and timings are read (the farm's merge
    assembles a city's report from its chunks' entries through it)."""
    supplied: dict[str, int] = {}
    used_by: dict[str, int] = {}
    for e in facades:
        for pid, n in e["texels_by_photo"].items():
            supplied[pid] = supplied.get(pid, 0) + n
            used_by[pid] = used_by.get(pid, 0) + 1
    registration, per_photo = registration_report(result.scene)
    photos = [{"id": p.id, "facades_visible": int(p.facades_visible), "facades_served": int(p.facades_served),
               "facades_used": used_by.get(p.id, 0), "texels_supplied": supplied.get(p.id, 0),
               "seconds": float(p.seconds), "registration": per_photo.get(p.id)} for p in photo_reports]
    baked = [e for e in facades if e["baked"]]
    texels = sum(e["polygon_texels"] for e in baked)
    covered = sum(e["covered_texels"] for e in baked)
    lay = result.layout
    files = {"obj": OBJ_FILE, "mtl": MTL_FILE, "glb": GLB_FILE,
             "atlas": [{"file": page_file(k, texture_format(result.settings)), "width": int(w), "height": int(h)}
                       for k, (w, h) in enumerate(lay.page_sizes)]}
    if getattr(result.scene, "source_model", None) is not None or getattr(result.settings, "formats", ""):
        names = model_file_names(result.settings, result.scene)
        for key, name in (("obj", OBJ_FILE), ("mtl", MTL_FILE), ("glb", GLB_FILE)):
            if name not in names:
                del files[key]
        files.update({("cityjson" if n.endswith((".json", ".jsonl")) else "citygml"): n
                      for n in names if n not in (OBJ_FILE, MTL_FILE, GLB_FILE)})
    # per-texel quality layer (output/quality.py): R = index into quality_photos + 1 (issue 15)
    files.update(quality=quality_report_files(lay), quality_photos=[p.id for p in result.scene.photos])
    return {
        "fxtex_version": fxtex_version(),
        "settings": dataclasses.asdict(result.settings),
        "local_origin": [float(x) for x in np.asarray(result.scene.origin, np.float64)],
        # the CRS and each building's identity: what `fxtex tiles OUT` needs of the scene (fxtex.output.tiles)
        "crs": result.scene.crs,
        "buildings": [{"name": b.name, "id": b.object_id, "attributes": dict(b.attributes)}
                      for b in result.scene.buildings],
        "files": files,
        "holes": {"policy": result.settings.holes,      # what the model shows where no photo saw (issue 15)
                  "colour": [int(c) for c in result.settings.hole_colour.split(",")]
                  if result.settings.holes == "colour" and result.settings.hole_colour else None},
        "totals": {"facades": len(baked), "facades_in_scene": len(facades), "texels": int(texels),
                   "covered_texels": int(covered), "coverage": covered / texels if texels else 0.0,
                   "photos": len(photo_reports), "atlas_pages": len(lay.page_sizes)},
        "timings": {k: float(v) for k, v in result.timings.items()},
        "registration": registration,
        "facades": facades,
        "photos": photos,
        "skipped": [dict(s) for s in skipped],
    }
