"""CityGML 1.0, 2.0 and 3.0 buildings: ``read_citygml(path, lod=None)``.

One ``Building`` per bldg:Building and per bldg:BuildingPart that has geometry at the chosen LOD
(a part is its own building; its parent keeps only its own polygons). Geometry: lod<k>Solid
(all its shells, as for CityJSON), lod<k>MultiSurface and the boundedBy (3.0: boundary) thematic surfaces' lod<k>
MultiSurface (WallSurface, RoofSurface, GroundSurface, ClosureSurface, OuterCeilingSurface,
OuterFloorSurface; openings' Window/Door), through gml:MultiSurface, CompositeSurface, Shell,
OrientableSurface, Polygon and Triangle, gml:posList / gml:pos / gml:coordinates with srsDimension 3.
A polygon reached twice (a solid's xlink:href to a boundedBy polygon, or two copies of the same
rings) is one surface, its semantic the thematic surface's. Installations, rooms and furniture
are not read. LOD: ``lod`` ("2", or CityJSON-style "2.2", read as CityGML LOD 2) or by default
LOD 2 where an object has it, else its highest LOD.

Streamed (lxml iterparse, each top-level building cleared once read): memory grows with the
buildings' geometry (numpy arrays), not with the XML. Hardened: no network, no DTD loading,
entities never expanded (a DTD declaring entities is refused), libxml2's limits kept (no
huge_tree: a text node <= 10 MB, nesting <= 256). An xlink:href to a polygon outside its building
is resolved by a second pass over the file for those ids only. gzip input is read as is.

Every triangle keeps its polygon (``Building.surfaces``: SourceSurface(id = the polygon's gml:id,
semantic, the thematic surface's gml:id)); a polygon without gml:id gets "<object id>_poly<k>"
(k-th polygon without id of that object, document order), a ring without gml:id
"<polygon id>_ring<j>" (j = 0 exterior, then the interiors): ``CityGMLDocument`` keeps them so that
fxtex.output.citygml writes them into the textured copy. Errors: SceneError "path:line: message".
"""
from __future__ import annotations

import gzip
import re
from pathlib import Path
from typing import Any

import numpy as np
from lxml import etree

from ...errors import SceneError
from ..building import Building, SourceSurface
from .citygml_model import (
    CITYGML_NS,
    ENVELOPE_TAGS,
    GML_ID,
    LOD_PROPERTY,
    MEMBER_TAGS,
    OBJECT_TAGS,
    POLYGON_TAGS,
    RING_TAGS,
    SEMANTIC_TYPES,
    UNSUPPORTED_TAGS,
    WALK_TAGS,
    XLINK_HREF,
    CityGMLDocument,
    PolygonRings,
    gml_id,
    inherited,
    known_crs,
    local_name,
    object_attributes,
    open_source,
    parse_crs,
    ring_id,
)
from .citymodel import CityModel, CityObjectInfo, make_buildings

#: Largest |coordinate| of a vertex, metres (as mesh.MAX_COORDINATE_M, the OBJ reader's)
MAX_COORDINATE_M = 1e9

#: polygons handed to make_buildings at once (bounded memory, vectorised triangulation)
BATCH_POLYGONS = 50_000


def read_citygml(path: str | Path, lod: str | int | None = None) -> CityModel:
    """Read the buildings of a CityGML file (module docstring): a CityModel (citymodel.py) with
    format "CityGML", the file's version, crs "EPSG:xxxx" (None where no srsName is given), the
    buildings in document order (vertices float64 world metres as written), ``document`` the
    CityGMLDocument the writer streams from, and the stats of ``fxtex info``. SceneError
    "path:line: message" for malformed XML, a ring of fewer than 3 points, an xlink:href to
    nothing, an unknown srsName, non-numeric or non-3D coordinates."""
    path = Path(path)
    want = _parse_lod(path, lod)
    try:
        st = path.stat()
    except OSError as e:
        raise SceneError(f"{path}: cannot read: {e.strerror or e}") from e
    reader = _Reader(path, want)
    reader.run()
    if not reader.version:
        raise SceneError(f"{path}: no CityGML bldg:Building or bldg:BuildingPart found")
    reader.resolve_pending()
    reader.compact()
    if not reader.buildings:
        found = ", ".join(sorted(reader.lods_found)) or "none"
        raise SceneError(f"{path}: no building has LOD {want} geometry (LODs found: {found})" if want is not None
                         else f"{path}: no building has surface geometry")
    doc = CityGMLDocument(path, reader.version, reader.gzip, st.st_size, st.st_mtime_ns, reader.rings,
                          reader.gen_poly)
    stats = dict(reader.stats)
    stats.update({
        "city_objects": sum(reader.by_type.values()),
        "objects_by_type": dict(sorted(reader.by_type.items())),
        "textured_objects": len(reader.buildings),
        "vertices": int(sum(len(b.vertices) for b in reader.buildings)),
        "lods_found": dict(sorted(reader.lods_found.items())),
        "lods_used": dict(sorted(reader.lods_used.items())),
        "objects_without_lod2": reader.without_lod2,
        "gzip": reader.gzip,
    })
    return CityModel(format="CityGML", version=reader.version, path=path, crs=reader.crs, buildings=reader.buildings,
                     document=doc, lod=None if want is None else str(want), stats=stats)


def _parse_lod(path: Path, lod) -> int | None:
    if lod is None:
        return None
    m = re.fullmatch(r"\s*([0-4])(?:\.[0-3])?\s*", str(lod))
    if not m or m.group(1) == "0":
        raise SceneError(f"{path}: lod {lod!r}: expected a CityGML LOD 1 to 4 (\"2\", or \"2.2\" read as 2)")
    return int(m.group(1))


class _Ids:
    """gml:id -> element of one top-level building: its polygons first, every element only when
    an id is not among them (an xlink:href to a surface or solid, a generated id's check)."""

    __slots__ = ("full", "map", "top")

    def __init__(self, top):
        self.top, self.map, self.full = top, {}, False

    def get(self, key: str):
        v = self.map.get(key)
        if v is None and not self.full:
            for e in self.top.iter():
                if isinstance(e.tag, str):
                    gid = e.get(GML_ID[0]) or e.get(GML_ID[1])
                    if gid is not None:
                        self.map.setdefault(gid, e)
            self.full = True
            v = self.map.get(key)
        return v


class _Poly:
    """One polygon as read: id, semantic, line, and per ring (id or None, tokens)."""

    __slots__ = ("id", "line", "rings", "semantic", "semantic_id")

    def __init__(self, pid, semantic, semantic_id, line, rings):
        self.id, self.semantic, self.semantic_id, self.line, self.rings = pid, semantic, semantic_id, line, rings


class _Pending:
    """An xlink:href to a polygon outside its building: resolved by the second pass."""

    __slots__ = ("line", "ref", "semantic", "semantic_id")

    def __init__(self, ref, semantic, semantic_id, line):
        self.ref, self.semantic, self.semantic_id, self.line = ref, semantic, semantic_id, line


class _Reader:
    def __init__(self, path: Path, want: int | None):
        self.path, self.want = path, want
        self.version: str | None = None
        self.crs: str | None = None
        self.crs_line = 0
        self.gzip = False
        self.ordinal = 0                     # Building/BuildingPart elements seen, document order
        self.objects: list[tuple] = []       # (oid, line, attributes, [ _Poly | _Pending ], ordinal)
        self.buildings: list[Building] = []
        self.rings: list[PolygonRings] = []
        self.gen_poly: dict[tuple[int, int], str] = {}
        self.lods_found: dict[str, int] = {}
        self.lods_used: dict[str, int] = {}
        self.batch: list[tuple] = []
        self.batch_polygons = 0
        self.stats: dict = {}
        self.by_type: dict[str, int] = {}
        self.without_lod2 = 0

    # ------------------------------------------------------------------ the streamed pass
    def run(self) -> None:
        f, self.gzip = open_source(self.path)
        tags = OBJECT_TAGS + MEMBER_TAGS + ENVELOPE_TAGS
        try:
            with f:
                ctx = etree.iterparse(f, events=("end",), tag=tags, resolve_entities=False, no_network=True,
                                      load_dtd=False, huge_tree=False, remove_comments=True)
                checked = False
                for _, el in ctx:
                    if not checked:
                        self._check_dtd(el)
                        checked = True
                    tag = el.tag
                    if tag in ENVELOPE_TAGS:
                        if el.get("srsName") and el.getparent() is not None and \
                                el.getparent().getparent() is not None and el.getparent().getparent().getparent() is None:
                            self._srs(el.get("srsName"), el.sourceline)   # the CityModel's envelope
                        continue
                    if tag in OBJECT_TAGS:
                        if next(el.iterancestors(*OBJECT_TAGS), None) is not None:
                            continue                 # a part: read with its building
                        self._top_object(el)
                    _release(el)
        except etree.XMLSyntaxError as e:
            line = e.lineno or (e.position[0] if e.position else 0)
            raise SceneError(f"{self.path}:{line}: malformed XML: {e.msg}") from None
        except (OSError, EOFError, gzip.BadGzipFile) as e:
            raise SceneError(f"{self.path}: cannot read: {getattr(e, 'strerror', None) or e}") from None

    def _check_dtd(self, el) -> None:
        dtd = el.getroottree().docinfo.internalDTD
        if dtd is not None and any(True for _ in dtd.iterentities()):
            raise SceneError(f"{self.path}:1: the document type declares entities: refused (entities are never expanded)")

    def _srs(self, name: str, line: int) -> None:
        crs = parse_crs(name)
        if crs is None:
            raise SceneError(f"{self.path}:{line}: unknown srsName {name[:80]!r} (expected EPSG:code, "
                             "urn:ogc:def:crs:EPSG::code or http://www.opengis.net/def/crs/EPSG/0/code)")
        if self.crs is None:
            known_crs(self.path, line, name, crs)
            self.crs, self.crs_line = crs, line
        elif crs != self.crs:
            raise SceneError(f"{self.path}:{line}: srsName {name[:80]!r} ({crs}) differs from {self.crs} "
                             f"(line {self.crs_line}): one file, one coordinate reference system")

    def _top_object(self, top) -> None:
        version = CITYGML_NS.match(top.tag[1:].split("}", 1)[0]).group(1)
        if self.version is None:
            self.version = version
        elif version != self.version:
            raise SceneError(f"{self.path}:{top.sourceline}: CityGML {version} building in a CityGML {self.version} file")
        ids = _Ids(top)
        idless = []
        for p in top.iter(*POLYGON_TAGS):
            gid = gml_id(p)
            if gid is None:
                idless.append(p)
            else:
                ids.map.setdefault(gid, p)
        objects = [top] + list(top.iterdescendants(*OBJECT_TAGS))
        ordinal = {o: self.ordinal + k for k, o in enumerate(objects)}
        self.ordinal += len(objects)
        oids = {}
        for o in objects:
            oids[o] = gml_id(o) or f"fxtex_object{ordinal[o]}"
        # generated polygon ids: k-th polygon without gml:id of its innermost object
        gen: dict[Any, str] = {}
        counts: dict[Any, int] = {}
        for p in idless:                               # document order
            o = next(p.iterancestors(*OBJECT_TAGS))
            k = counts.get(o, 0)
            counts[o] = k + 1
            pid = f"{oids[o]}_poly{k}"
            while ids.get(pid) is not None:            # never an id the building already uses
                pid += "_"
            gen[p] = pid
            ids.map[pid] = p
            self.gen_poly[(ordinal[o], k)] = pid
        for o in objects:
            self._object(o, oids[o], ids, gen)

    def _object(self, obj, oid: str, ids: dict, gen: dict) -> None:
        props = [c for c in obj if isinstance(c.tag, str)]
        found: dict[int, list] = {}
        for c in props:
            name = local_name(c.tag)
            m = LOD_PROPERTY.match(name)
            if m:
                found.setdefault(int(m.group(1)), []).append((c, None, None))
            elif name in ("boundedBy", "boundary") and not c.tag.startswith("{http://www.opengis.net/gml"):
                for ts in c:
                    self._thematic(ts, found)
            elif name == "boundedBy":                   # gml:boundedBy: the object's envelope
                for env in c:
                    if env.get("srsName"):
                        self._srs(env.get("srsName"), env.sourceline)
        lods = sorted(k for k in found if k > 0)
        for k in lods:
            self.lods_found[str(k)] = self.lods_found.get(str(k), 0) + 1
        self.by_type[local_name(obj.tag)] = self.by_type.get(local_name(obj.tag), 0) + 1
        if not lods:
            return
        if 2 not in lods:
            self.without_lod2 += 1
        k = self.want if self.want is not None else (2 if 2 in lods else max(lods))
        if k not in found:
            return
        self.lods_used[str(k)] = self.lods_used.get(str(k), 0) + 1
        polys: list = []
        seen: dict[str, int] = {}
        for prop, sem, sem_id in found[k]:
            for child in prop:
                if isinstance(child.tag, str):
                    self._surfaces(child, sem, sem_id, ids, gen, polys, seen)
            if prop.get(XLINK_HREF):
                self._surfaces(prop, sem, sem_id, ids, gen, polys, seen)
        attributes = object_attributes(props)
        self.objects.append((oid, local_name(obj.tag), obj.sourceline, attributes, polys))
        self.buildings.append(None)          # placeholder: finished now or after the second pass
        self.rings.append(None)
        if not any(isinstance(p, _Pending) for p in polys):
            self._finish(len(self.objects) - 1)

    def _thematic(self, ts, found) -> None:
        name = local_name(ts.tag)
        if name not in SEMANTIC_TYPES:
            return
        sid = gml_id(ts)
        for p in ts:
            pname = local_name(p.tag)
            m = LOD_PROPERTY.match(pname)
            if m:
                found.setdefault(int(m.group(1)), []).append((p, name, sid))
            elif pname == "opening":
                for op in p:
                    self._thematic(op, found)

    def _surfaces(self, el, sem, sem_id, ids, gen, polys, seen, depth=0) -> None:
        """Append the polygons under geometry element ``el`` (or that its xlink:hrefs name) to
        ``polys`` in document order, each once (``seen``: id -> index)."""
        if depth > 64:
            raise SceneError(f"{self.path}:{el.sourceline}: geometry nested over 64 levels (an xlink:href cycle?)")
        if el.get("srsName"):
            self._srs(el.get("srsName"), el.sourceline)
        walk = el.iter(*WALK_TAGS)
        if el.get(XLINK_HREF) is not None and len(el) == 0:
            walk = (el,)
        for e in walk:
            tag = e.tag
            if tag not in POLYGON_TAGS:
                if tag in UNSUPPORTED_TAGS:
                    raise SceneError(f"{self.path}:{e.sourceline}: gml:{local_name(tag)} is not supported (use gml:Polygon)")
                ref = e.get(XLINK_HREF)
                if ref is None or len(e):
                    continue
                pid = ref.removeprefix("#")
                target = ids.get(pid)
                if target is None:
                    if pid not in seen:
                        seen[pid] = len(polys)
                        polys.append(_Pending(pid, sem, sem_id, e.sourceline))
                    continue
                if target.tag not in POLYGON_TAGS:
                    self._surfaces(target, sem, sem_id, ids, gen, polys, seen, depth + 1)
                    continue
                e = target
            pid = gml_id(e) or gen[e]
            if pid in seen:
                prev = polys[seen[pid]]
                if prev.semantic is None and sem is not None:
                    prev.semantic, prev.semantic_id = sem, sem_id
                continue
            seen[pid] = len(polys)
            polys.append(_Poly(pid, sem, sem_id, e.sourceline, self._rings(e, pid)))
            if e.get("srsName"):
                self._srs(e.get("srsName"), e.sourceline)

    def _rings(self, poly, pid: str) -> list:
        rings = []
        for b in poly:
            bname = local_name(b.tag)
            if bname not in ("exterior", "interior", "outerBoundaryIs", "innerBoundaryIs"):
                continue
            for r in b:
                if r.tag not in RING_TAGS:
                    if isinstance(r.tag, str):
                        raise SceneError(f"{self.path}:{r.sourceline}: polygon {pid}: a gml:{local_name(r.tag)} boundary "
                                         "is not supported (expected gml:LinearRing)")
                    continue
                rid = gml_id(r)                        # None: ring_id(pid, j), made when needed
                first = next((c for c in r if isinstance(c.tag, str)), r)     # the coordinates' line
                rings.append((rid, first.sourceline, self._positions(r, pid)))
        if not rings:
            raise SceneError(f"{self.path}:{poly.sourceline}: polygon {pid} has no gml:exterior ring")
        return rings

    def _positions(self, ring, pid: str) -> list[str]:
        tokens: list[str] = []
        for c in ring:
            name = local_name(c.tag)
            if name == "posList":
                t = (c.text or "").split()
                dim = c.get("srsDimension") or inherited(c, "srsDimension") or "3"
            elif name == "pos":
                t = (c.text or "").split()
                dim = str(len(t))
            elif name == "coordinates":
                cs, ts = c.get("cs", ","), c.get("ts", " ")
                t = [v for p in (c.text or "").strip().split(ts) if p.strip() for v in p.strip().split(cs)]
                dim = "3"
            elif isinstance(c.tag, str) and name not in ("name", "description"):
                raise SceneError(f"{self.path}:{c.sourceline}: polygon {pid}: gml:{name} in a LinearRing is not supported")
            else:
                continue
            if dim != "3":
                raise SceneError(f"{self.path}:{c.sourceline}: polygon {pid}: {dim}-dimensional coordinates "
                                 "(LOD2 buildings need x y z: srsDimension 3)")
            if len(t) % 3:
                raise SceneError(f"{self.path}:{c.sourceline}: polygon {pid}: {len(t)} numbers, not a multiple of 3")
            tokens += t
        return tokens

    # ------------------------------------------------------------------ second pass and building
    def resolve_pending(self) -> None:
        wanted = {p.ref for o in self.objects if o is not None for p in o[4] if isinstance(p, _Pending)}
        if not wanted:
            return
        found: dict[str, tuple] = {}
        f, _ = open_source(self.path)
        with f:
            for _, el in etree.iterparse(f, events=("end",), tag=POLYGON_TAGS, resolve_entities=False,
                                         no_network=True, load_dtd=False, huge_tree=False):
                gid = gml_id(el)
                if gid in wanted and gid not in found:
                    found[gid] = (el.sourceline, self._rings(el, gid))
                if next(el.iterancestors(*POLYGON_TAGS), None) is None:
                    _release(el)
        for i, o in enumerate(self.objects):
            if o is None or not any(isinstance(p, _Pending) for p in o[4]):
                continue
            oid, polys = o[0], o[4]
            for j, p in enumerate(polys):
                if isinstance(p, _Pending):
                    if p.ref not in found:
                        raise SceneError(f"{self.path}:{p.line}: building {oid}: xlink:href \"#{p.ref}\" points to "
                                         "no polygon in the file")
                    pline, rings = found[p.ref]
                    polys[j] = _Poly(p.ref, p.semantic, p.semantic_id, pline, rings)
            self._finish(i)

    def compact(self) -> None:
        """Leave out the objects whose polygons gave no triangle (all degenerate)."""
        self.flush()
        keep = [i for i, b in enumerate(self.buildings) if b is not False]
        self.buildings = [self.buildings[i] for i in keep]
        self.rings = [self.rings[i] for i in keep]

    def _finish(self, i: int) -> None:
        """Queue object i's polygons for ``flush`` (numbers parsed and buildings made in batches)."""
        oid, otype, line, attributes, polys = self.objects[i]
        self.objects[i] = (oid, otype, line, attributes, ())     # the polygons move to the batch
        self.batch.append((i, polys))
        self.batch_polygons += len(polys)
        if self.batch_polygons >= BATCH_POLYGONS:
            self.flush()

    def flush(self) -> None:
        """Buildings of the queued objects, all at once: coordinates parsed (float64, exactly as
        written), rings checked and opened, one vertex per distinct point of an object, polygons
        given twice dropped, then make_buildings (triangulation, non-planarity); each ring's
        points mapped to its building's vertices for the writer."""
        batch, self.batch, self.batch_polygons = self.batch, [], 0
        if not batch:
            return
        path = self.path
        tokens: list[str] = []
        sizes, ring_ids, ring_lines, poly_rings, poly_lines, surfaces, poly_obj = [], [], [], [], [], [], []
        for k, (_, polys) in enumerate(batch):
            for p in polys:
                poly_rings.append(len(p.rings))
                poly_lines.append(p.line)
                poly_obj.append(k)
                surfaces.append(SourceSurface(p.id, p.semantic, p.semantic_id))
                for j, (rid, rline, t) in enumerate(p.rings):
                    tokens += t
                    sizes.append(len(t) // 3)
                    ring_ids.append(rid)
                    ring_lines.append((rline, p.id, j))
        try:
            P = np.array(tokens, dtype=np.float64).reshape(-1, 3)
        except ValueError:
            for p in (p for _, polys in batch for p in polys):
                for j, (rid, rline, t) in enumerate(p.rings):
                    try:
                        np.array(t, dtype=np.float64)
                    except ValueError:
                        raise SceneError(f"{path}:{rline}: ring {rid or ring_id(p.id, j)}: not a number in its "
                                         "coordinates") from None
            raise
        del tokens
        sizes = np.array(sizes, np.int64)
        poly_rings = np.array(poly_rings, np.int64)
        poly_obj = np.array(poly_obj, np.int64)
        ring_obj = np.repeat(poly_obj, poly_rings)
        if not np.isfinite(P).all() or (len(P) and np.abs(P).max() > MAX_COORDINATE_M):
            bad = int(np.flatnonzero(~(np.abs(P) <= MAX_COORDINATE_M).all(axis=1))[0])
            r = int(np.searchsorted(np.cumsum(sizes), bad, side="right"))
            raise SceneError(f"{path}:{ring_lines[r][0]}: ring {ring_ids[r] or ring_id(*ring_lines[r][1:])}: "
                             "coordinate not finite or beyond "
                             f"+-{MAX_COORDINATE_M:g} m")
        start = np.r_[0, np.cumsum(sizes)[:-1]].astype(np.int64)
        last = start + sizes - 1
        ok = sizes > 1
        closed = np.zeros(len(sizes), bool)
        closed[ok] = (P[start[ok]] == P[last[ok]]).all(axis=1)
        open_sizes = sizes - closed
        short = np.flatnonzero(open_sizes < 3)
        if len(short):
            r = int(short[0])
            oid = self.objects[batch[int(ring_obj[r])][0]][0]
            raise SceneError(f"{path}:{ring_lines[r][0]}: ring {ring_ids[r] or ring_id(*ring_lines[r][1:])} of building "
                             f"{oid} has {int(open_sizes[r])} "
                             "distinct points (need at least 3)")
        keep = np.ones(len(P), bool)
        keep[last[closed]] = False
        P = P[keep]
        # one vertex per distinct point of an object, in order of first appearance (objects in order)
        point_obj = np.repeat(ring_obj, open_sizes)
        key = np.column_stack([point_obj.astype(np.float64), P + 0.0])      # + 0.0: -0.0 is 0.0
        _, first, inv = np.unique(np.ascontiguousarray(key).view(np.dtype((np.void, 32))).ravel(),
                                  return_index=True, return_inverse=True)
        order = np.argsort(first, kind="stable")
        rank = np.empty(len(order), np.int64)
        rank[order] = np.arange(len(order))
        V = P[first[order]]
        corners = rank[inv.reshape(-1)]
        # the same rings twice (an object's solid beside its boundedBy copies): one surface, the semantic one
        mixed = [k for k, (_, polys) in enumerate(batch) if _mixed(polys)]
        if mixed:
            drop = _duplicates(np.isin(poly_obj, mixed), corners, open_sizes, poly_rings, surfaces)
            if drop.any():
                ring_keep = np.repeat(~drop, poly_rings)
                corners = corners[np.repeat(ring_keep, open_sizes)]
                open_sizes, closed = open_sizes[ring_keep], closed[ring_keep]
                ring_ids = [r for r, k in zip(ring_ids, ring_keep) if k]
                poly_rings, poly_obj = poly_rings[~drop], poly_obj[~drop]
                poly_lines = [x for x, k in zip(poly_lines, ~drop) if k]
                surfaces = [x for x, k in zip(surfaces, ~drop) if k]
        objs = [self.objects[i] for i, _ in batch]
        infos = [CityObjectInfo(oid, otype, attributes, f"{path.name}:{line}: {otype} {oid}")
                 for oid, otype, line, attributes, _ in objs]
        plines = np.array(poly_lines, np.int64)

        def describe(q: int) -> str:
            o = infos[poly_obj[q]]
            return f"{path}:{plines[q]}: {o.type} {o.object_id}: polygon {surfaces[q].id}"

        buildings, stats = make_buildings(path, V, corners, open_sizes, poly_rings, poly_obj, surfaces, infos, plines,
                                          describe)
        self._add_stats(stats)
        # per object: its polygons, rings and corners
        pstart = np.searchsorted(poly_obj, np.arange(len(batch) + 1))
        rstart = np.r_[0, np.cumsum(poly_rings)][pstart]
        cstart = np.r_[0, np.cumsum(open_sizes)][rstart]
        j = 0
        for k, (i, _) in enumerate(batch):
            if j < len(buildings) and buildings[j].object_id == infos[k].object_id:
                b = buildings[j]
                j += 1
                r0, r1, c0, c1 = int(rstart[k]), int(rstart[k + 1]), int(cstart[k]), int(cstart[k + 1])
                self.buildings[i] = b
                self.rings[i] = PolygonRings(_vertex_index(b.vertices, V, corners[c0:c1]), open_sizes[r0:r1],
                                             poly_rings[pstart[k]:pstart[k + 1]], ring_ids[r0:r1], closed[r0:r1])
            else:
                self.buildings[i] = False                  # every polygon degenerate: no triangles
            self.objects[i] = None                         # done: its id and attributes are in the building

    def _add_stats(self, stats: dict) -> None:
        t = self.stats
        for key in ("polygons", "holes", "degenerate_polygons"):
            t[key] = t.get(key, 0) + stats[key]
        by = t.setdefault("surfaces_by_semantic", {})
        for key, n in stats["surfaces_by_semantic"].items():
            by[key] = by.get(key, 0) + n
        if stats["non_planarity_worst"] is not None and stats["non_planarity_max_m"] >= t.get("non_planarity_max_m", -1.0):
            t["non_planarity_max_m"] = stats["non_planarity_max_m"]
            t["non_planarity_worst"] = stats["non_planarity_worst"]


def _mixed(polys) -> bool:
    """Whether an object's polygons came both with and without a semantic type (a solid written out
    beside its thematic surfaces could then hold the same rings twice)."""
    sem = {p.semantic is None for p in polys}
    return len(sem) == 2


def _duplicates(check: np.ndarray, corners: np.ndarray, sizes: np.ndarray, poly_rings: np.ndarray,
                surfaces: list) -> np.ndarray:
    """(P,) bool: polygons (among ``check``) whose rings use the same vertices as an earlier one
    of the same object (vertex ids are per object), the one without a semantic type dropped."""
    ring_start = np.r_[0, np.cumsum(sizes)[:-1]]
    first_ring = np.r_[0, np.cumsum(poly_rings)[:-1]]
    drop = np.zeros(len(poly_rings), bool)
    keys: dict[tuple, int] = {}
    for k in np.flatnonzero(check).tolist():
        r0, nr = int(first_ring[k]), int(poly_rings[k])
        c0, c1 = int(ring_start[r0]), int(ring_start[r0 + nr - 1] + sizes[r0 + nr - 1])
        key = (nr, tuple(sorted(corners[c0:c1].tolist())))
        if key in keys:
            other = keys[key]
            if surfaces[other].semantic is None and surfaces[k].semantic is not None:
                drop[other] = True
                keys[key] = k
            else:
                drop[k] = True
        else:
            keys[key] = k
    return drop


def _vertex_index(building_vertices: np.ndarray, vertices: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """(K,) int64 index into ``building_vertices`` of each corner's point ``vertices[corners]``
    (make_buildings keeps the vertices its triangles use, in order), -1 where a point is in no
    triangle (only on a degenerate polygon, never textured)."""
    bv = np.ascontiguousarray(building_vertices, np.float64).view(np.dtype((np.void, 24))).ravel()
    cv = np.ascontiguousarray(vertices[corners], np.float64).view(np.dtype((np.void, 24))).ravel()
    order = np.argsort(bv)
    pos = np.minimum(np.searchsorted(bv[order], cv), max(len(bv) - 1, 0))
    if len(bv) == 0:
        return np.full(len(corners), -1, np.int64)
    idx = order[pos]
    return np.where(bv[idx] == cv, idx, -1).astype(np.int64)


def _release(el) -> None:
    """Free a read element and its already read previous siblings (lxml keeps them otherwise)."""
    el.clear(keep_tail=True)
    node = el
    while node is not None:
        parent = node.getparent()
        if parent is None:
            break
        while node.getprevious() is not None:
            del parent[0]
        node = parent


