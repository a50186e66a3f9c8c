"""The textured CityGML: ``write_citygml(result, folder)`` writes ``folder/model.gml``.

The input file (Scene.source_model: the CityModel of fxtex.scene.formats.citygml; gzip input is
written uncompressed) is copied byte for byte -- geometry coordinates, other LODs, attributes,
other appearances, comments and layout untouched -- with two kinds of insertions:

- a ``gml:id`` on each polygon of the buildings read and on each ring of a textured polygon that
  has none (the ids the reader gave them: "<object id>_poly<k>", "<polygon id>_ring<j>"), so that
  the appearance can point at them and the file read again gives every polygon the same id;
- one appearance member of the CityModel, before its end tag (before gml:featureMembers /
  core:adeOfCityModel where the file has them, as the schemas order them): ``app:Appearance``
  with ``app:theme`` (settings.theme, default "fxtex") and one ``app:ParameterizedTexture`` per
  atlas page (``app:imageURI`` the page's file name, relative to model.gml), holding per textured
  polygon a target "#<polygon id>" with an ``app:TexCoordList`` of one ``app:textureCoordinates``
  per ring "#<ring id>" (CityGML 1.0/2.0: ``app:target uri=`` / ``textureCoordinates ring=``;
  3.0: ``app:textureParameterization/app:TextureAssociation`` with ``app:target`` and
  ``app:ring`` elements). Texture coordinates: fxtex.output.texcoords (u right, v up, 0..1 of the
  page), one pair per ring point as written (a closed ring repeats its first pair at the end).

The copy is streamed: the file is parsed again by expat (its byte offsets tell where a start tag's
name ends and where the CityModel's end tag begins), with no DTD, entity or network access; memory
is that of the texture coordinates, not of the file. The file must be the one that was read
(size and modification time are checked). A polygon two buildings share (an xlink:href party
wall) is textured once, by the first building that baked it.
"""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING
from xml.parsers import expat

import numpy as np

from ..errors import OutputError
from ..scene.formats.citygml_model import (
    APP_NS,
    BLDG_NS,
    CORE_NS,
    GML_NAMESPACES,
    open_source,
    ring_id,
)
from .texcoords import SurfaceTexcoords

if TYPE_CHECKING:
    from .result import BakeResult

CITYGML_FILE = "model.gml"
#: bytes read at a time from the input
CHUNK_BYTES = 1 << 20
#: decimal places of texture coordinates (as the OBJ's: 1e-9 of a 16384-texel page is 2e-5 texel)
UV_DECIMALS = 9
_OBJECT_NAMES = ("Building", "BuildingPart")
_POLYGON_NAMES = ("Polygon", "Triangle")


def write_citygml(result: BakeResult, folder: Path, page_names: list[str] | None = None) -> str:
    """Write ``folder/model.gml`` (module docstring) for a bake of a CityGML scene; returns the
    file name. page_names : the atlas pages' file names (default atlas_<k>.png). OutputError when
    the scene was not read from CityGML or its file changed since."""
    model = getattr(result.scene, "source_model", None)
    doc = getattr(model, "document", None)
    if getattr(model, "format", None) != "CityGML" or doc is None:
        raise OutputError("CityGML output needs a scene whose buildings were read from CityGML")
    theme = str(getattr(result.settings, "theme", "fxtex") or "fxtex")
    n_pages = len(result.layout.page_sizes)
    names = page_names or [f"atlas_{k}.png" for k in range(n_pages)]
    try:
        st = Path(doc.path).stat()
    except OSError as e:
        raise OutputError(f"{doc.path}: cannot read the CityGML input again: {e.strerror or e}") from e
    if (st.st_size, st.st_mtime_ns) != (doc.size, doc.mtime_ns):
        raise OutputError(f"{doc.path}: the CityGML input changed since it was read; bake again")
    textures = polygon_texcoords(result)
    appearance = appearance_text(doc.version, theme, names, textures)
    out = Path(folder) / CITYGML_FILE
    with out.open("wb") as dst:
        _Copier(doc, textures, appearance, dst).run()
    return CITYGML_FILE


def polygon_texcoords(result: BakeResult) -> dict[str, tuple[int, list[tuple[str, np.ndarray]]]]:
    """{polygon id: (atlas page, [(ring id, (n, 2) float64 (u, v) per ring point as written)])}
    of every textured polygon of the scene's CityGML buildings, in building and polygon order."""
    doc = result.scene.source_model.document
    tx = SurfaceTexcoords(result)
    out: dict[str, tuple[int, list]] = {}
    for bi, b in enumerate(result.scene.buildings):
        rings = doc.rings[bi] if bi < len(doc.rings) else None
        if rings is None or not b.surfaces:
            continue
        facades = tx.surface_facades(bi)
        ring_start = np.r_[0, np.cumsum(rings.ring_sizes)[:-1]]
        first_ring = np.r_[0, np.cumsum(rings.poly_rings)[:-1]]
        for p in np.flatnonzero(facades >= 0).tolist():
            sid = b.surfaces[p].id
            if sid in out or tx.facade_page(int(facades[p])) < 0:
                continue
            r0, nr = int(first_ring[p]), int(rings.poly_rings[p])
            c0 = int(ring_start[r0])
            c1 = int(ring_start[r0 + nr - 1] + rings.ring_sizes[r0 + nr - 1])
            corners = rings.corners[c0:c1]
            if (corners < 0).any():
                continue
            got = tx.ring(bi, p, b.vertices[corners])
            if got is None:
                continue
            page, uv = got
            parts = []
            k = 0
            for j, r in enumerate(range(r0, r0 + nr)):
                n = int(rings.ring_sizes[r])
                ring_uv = uv[k:k + n]
                if rings.ring_closed[r]:
                    ring_uv = np.vstack([ring_uv, ring_uv[:1]])
                parts.append((rings.ring_ids[r] or ring_id(sid, j), ring_uv))
                k += n
            out[sid] = (page, parts)
    return out


def _esc(text: str) -> str:
    """XML attribute/text escape, non-ASCII as character references (any ASCII-based encoding)."""
    s = str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")
    return s.encode("ascii", "xmlcharrefreplace").decode("ascii")


def _numbers(uv: np.ndarray) -> str:
    return " ".join(f"{x:.{UV_DECIMALS}f}" for x in np.asarray(uv, np.float64).ravel().tolist())


def _mime(name: str) -> str:
    """The mime type of an atlas page file (export.page_file: .png, .jpg or .webp)."""
    return {".jpg": "image/jpeg", ".webp": "image/webp"}.get(name[name.rfind("."):], "image/png")


def appearance_text(version: str, theme: str, page_names: list[str], textures: dict) -> str:
    """The appearance member inserted into the CityModel (module docstring), with its own
    namespace declarations (whatever prefixes the file uses)."""
    app = APP_NS[version]
    by_page: dict[int, list[str]] = {}
    v3 = version == "3.0"
    for pid, (page, rings) in textures.items():
        if v3:
            coords = "".join(f"<app:textureCoordinates>{_numbers(uv)}</app:textureCoordinates>" for _, uv in rings)
            refs = "".join(f"<app:ring>#{_esc(rid)}</app:ring>" for rid, _ in rings)
            by_page.setdefault(page, []).append(
                f"\n    <app:textureParameterization><app:TextureAssociation><app:target>#{_esc(pid)}</app:target>"
                f"<app:textureParameterization><app:TexCoordList>{coords}{refs}</app:TexCoordList>"
                "</app:textureParameterization></app:TextureAssociation></app:textureParameterization>")
        else:
            coords = "".join(f'<app:textureCoordinates ring="#{_esc(rid)}">{_numbers(uv)}</app:textureCoordinates>'
                             for rid, uv in rings)
            by_page.setdefault(page, []).append(
                f'\n    <app:target uri="#{_esc(pid)}"><app:TexCoordList>{coords}</app:TexCoordList></app:target>')
    member = "surfaceData" if v3 else "surfaceDataMember"
    textures_xml = "".join(
        f"\n   <app:{member}><app:ParameterizedTexture>\n    <app:imageURI>{_esc(page_names[page])}</app:imageURI>"
        f"\n    <app:mimeType>{_mime(page_names[page])}</app:mimeType>{''.join(items)}"
        f"\n   </app:ParameterizedTexture></app:{member}>"
        for page, items in sorted(by_page.items()))
    body = f"<app:Appearance>\n   <app:theme>{_esc(theme)}</app:theme>{textures_xml}\n  </app:Appearance>"
    if v3:
        core = CORE_NS[version]
        return (f'<core:appearanceMember xmlns:core="{core}" xmlns:app="{app}">\n  {body}\n'
                "  </core:appearanceMember>\n")
    return f'<app:appearanceMember xmlns:app="{app}">\n  {body}\n  </app:appearanceMember>\n'


class _Copier:
    """Streams the input to ``dst`` through expat, inserting the ids and the appearance."""

    def __init__(self, doc, textures: dict, appearance: str, dst):
        self.doc, self.textures, self.appearance, self.dst = doc, textures, appearance.encode("ascii"), dst
        self.buf = bytearray()
        self.buf_start = 0          # input offset of buf[0]
        self.written = 0            # input bytes copied so far
        self.last = 0               # input offset of the latest event: nothing is inserted before it
        self.scopes: list[dict] = [{}]
        self.depth = 0
        self.objects: list[list] = []     # [ordinal, id-less polygons so far, depth]
        self.ordinal = 0
        self.polygon: list | None = None  # [id, rings so far, depth]
        self.done = False
        self.bldg = set(BLDG_NS.values())
        self.core = set(CORE_NS.values())

    def run(self) -> None:
        p = expat.ParserCreate()
        p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
        p.StartElementHandler = self.start
        p.EndElementHandler = self.end
        p.EntityDeclHandler = self.entity
        self.parser = p
        src, _ = open_source(Path(self.doc.path))
        try:
            with src:
                while True:
                    chunk = src.read(CHUNK_BYTES)
                    self.buf += chunk
                    p.Parse(chunk, not chunk)
                    self.emit(self.last if chunk else self.buf_start + len(self.buf))
                    del self.buf[:self.written - self.buf_start]
                    self.buf_start = self.written
                    if not chunk:
                        break
        except expat.ExpatError as e:
            raise OutputError(f"{self.doc.path}:{e.lineno}: cannot copy the CityGML input: {expat.errors.messages[e.code]}") from None
        except OSError as e:
            raise OutputError(f"{self.doc.path}: cannot read the CityGML input again: {e.strerror or e}") from None
        if not self.done:
            raise OutputError(f"{self.doc.path}: no CityModel end tag: the textured copy needs a CityModel to hold its appearance")

    def entity(self, *args) -> None:
        raise OutputError(f"{self.doc.path}: the document type declares entities: refused")

    def emit(self, upto: int) -> None:
        if upto > self.written:
            self.dst.write(self.buf[self.written - self.buf_start:upto - self.buf_start])
            self.written = upto

    def _gml_id(self, attrs: dict, scope: dict) -> str | None:
        for k, v in attrs.items():
            if k.endswith(":id") and scope.get(k[:-3]) in GML_NAMESPACES:
                return v
        return None

    def _insert_id(self, at: int, name: str, value: str, scope: dict, uri: str) -> None:
        raw = name.encode("utf-8")
        pos = at + 1 + len(raw)
        if bytes(self.buf[at - self.buf_start:pos - self.buf_start]) != b"<" + raw:
            raise OutputError(f"{self.doc.path}:{self.parser.CurrentLineNumber}: cannot place a gml:id in <{name}> "
                              "(the file's encoding is not ASCII-compatible?)")
        prefix = next((k for k, v in scope.items() if k and v == uri), None)
        text = f' {prefix}:id="{_esc(value)}"' if prefix else f' xmlns:fxgml="{uri}" fxgml:id="{_esc(value)}"'
        self.emit(pos)
        self.dst.write(text.encode("ascii"))

    def start(self, name: str, attrs: dict) -> None:
        at = self.parser.CurrentByteIndex
        self.last = at
        scope = self.scopes[-1]
        decl = {k[6:]: v for k, v in attrs.items() if k.startswith("xmlns:")}
        if "xmlns" in attrs:
            decl[""] = attrs["xmlns"]
        if decl:
            scope = {**scope, **decl}
        self.scopes.append(scope)
        self.depth += 1
        prefix, _, local = name.rpartition(":")
        uri = scope.get(prefix)
        if self.depth == 1:
            if local != "CityModel" or uri not in self.core:
                raise OutputError(f"{self.doc.path}: the root element is <{name}>, not a CityGML CityModel: the "
                                  "textured copy needs a CityModel to hold its appearance")
        elif self.depth == 2 and not self.done and (
                (local == "featureMembers" and uri in GML_NAMESPACES) or local == "adeOfCityModel"):
            self.emit(at)                 # the schemas put these after the members
            self.dst.write(self.appearance)
            self.done = True
        if local in _OBJECT_NAMES and uri in self.bldg:
            self.objects.append([self.ordinal, 0, self.depth])
            self.ordinal += 1
        elif uri in GML_NAMESPACES and local in _POLYGON_NAMES:
            pid = self._gml_id(attrs, scope)
            if pid is None and self.objects:
                obj = self.objects[-1]
                pid = self.doc.generated_polygon_ids.get((obj[0], obj[1]))
                obj[1] += 1
                if pid is not None:       # every polygon the reader named: its ids stay those on reading back
                    self._insert_id(at, name, pid, scope, uri)
            self.polygon = [pid, 0, self.depth]
        elif uri in GML_NAMESPACES and local == "LinearRing" and self.polygon is not None:
            pid, j = self.polygon[0], self.polygon[1]
            self.polygon[1] += 1
            rings = self.textures.get(pid)
            if rings is not None and j < len(rings[1]) and self._gml_id(attrs, scope) is None:
                self._insert_id(at, name, rings[1][j][0], scope, uri)        # the reader's ring_id(pid, j)

    def end(self, name: str) -> None:
        at = self.parser.CurrentByteIndex
        self.last = at
        if self.objects and self.objects[-1][2] == self.depth:
            self.objects.pop()
        if self.polygon is not None and self.polygon[2] == self.depth:
            self.polygon = None
        if self.depth == 1 and not self.done:
            self.emit(at)
            self.dst.write(self.appearance)
            self.done = True
        self.scopes.pop()
        self.depth -= 1
