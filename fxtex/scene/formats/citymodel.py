"""What the city-model readers (CityJSON, CityGML) share: the ``CityModel`` they return and
``make_buildings``, which turns their polygons (flat arrays, polygons.py's layout) into Buildings.

A reader collects, for every city object it textures (Building, BuildingPart, ...), the polygons
of the geometry it chose (``lod``), with, per polygon, its SourceSurface (id, semantic type,
semantic id) and input line; ``make_buildings`` triangulates all polygons of the file at once,
measures their non-planarity and returns one Building per object that has triangles, each with
only the vertices it uses (in input order, float64 exactly as computed by the reader),
``surfaces`` = its polygons in input order (degenerate ones included, with no triangles) and
``face_surface`` = the polygon of each triangle.

``read_buildings`` (mesh.py) returns ``CityModel.buildings``; ``load_scene`` puts the CityModel in
``Scene.source_model`` and its ``crs`` in ``Scene.crs``; ``fxtex info`` prints ``summary()``;
the writers (fxtex.output.cityjson / citygml) give it back textured.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from ...errors import SceneError
from ..building import Building, SourceSurface
from .polygons import non_planarity, triangulate_polygons


@dataclass
class CityObjectInfo:
    """One city object a reader textures: its id (CityJSON key / gml:id), type (Building, ...),
    attributes (JSON types) and where it is, for messages ("file.city.json: CityObject 'b1'")."""

    object_id: str
    type: str
    attributes: Mapping[str, Any] = field(default_factory=dict)
    source: str = ""


@dataclass
class CityModel:
    """A city model as read.

    format : "CityJSON" or "CityGML"; version : the file's ("1.1", "2.0", ...).
    path : the file. crs : "EPSG:<code>" or None where the file gives none.
    buildings : one Building per textured city object (make_buildings).
    document : the reader's parsed file (CityJSON: the dict; CityGML: the reader's own), for the
    writer that gives it back textured.
    stats : counts for ``summary()`` (make_buildings and the reader fill it).
    lod : the LOD asked for (None: the highest LOD2 per object)."""

    format: str
    version: str
    path: Path
    crs: str | None
    buildings: list[Building]
    document: Any = None
    lod: str | None = None
    stats: dict = field(default_factory=dict)

    def summary(self) -> dict:
        """Plain-JSON summary for ``fxtex info``: format, version, crs, objects by type, surfaces by
        semantic type, polygons, interior rings (holes), degenerate polygons, worst non-planarity
        (metres, and the object and surface), LODs found and used."""
        out = {"format": self.format, "version": self.version, "crs": self.crs,
               "lod_asked": self.lod or "highest LOD2 per object"}
        out.update(self.stats)
        return out


def summary_lines(summary: dict) -> list[str]:
    """``fxtex info``'s lines for a CityModel.summary()."""
    s = summary
    lods = ", ".join(f"{k} ({v})" for k, v in (s.get("lods_found") or {}).items()) or "none"
    used = ", ".join(f"{k} ({v})" for k, v in (s.get("lods_used") or {}).items()) or "none"
    objs = ", ".join(f"{k} {v}" for k, v in (s.get("objects_by_type") or {}).items())
    sem = ", ".join(f"{k} {v}" for k, v in (s.get("surfaces_by_semantic") or {}).items())
    out = [f"city model: {s.get('format')} {s.get('version')}, CRS {s.get('crs') or 'none given'}",
           f"  LODs found: {lods}; used: {used} ({s.get('lod_asked')})",
           f"  objects: {s.get('city_objects', 0)} ({objs}); {s.get('textured_objects', 0)} with surfaces",
           f"  surfaces: {s.get('polygons', 0)} polygons ({sem}), {s.get('holes', 0)} interior rings (holes), "
           f"{s.get('degenerate_polygons', 0)} degenerate (not textured)",
           f"  worst non-planarity: {s.get('non_planarity_max_m', 0.0):.4f} m"
           + (f" ({s['non_planarity_worst']})" if s.get("non_planarity_worst") else "")]
    if s.get("objects_without_lod2"):
        out.append(f"  {s['objects_without_lod2']} objects without LOD2 geometry: their highest LOD is used")
    if s.get("appearance_themes"):
        out.append(f"  appearance themes: {', '.join(s['appearance_themes'])}")
    return out


def semantic_counts(semantics: Sequence[str | None]) -> dict[str, int]:
    """{semantic type: number of polygons} ("none" for polygons without one), sorted by type."""
    names, counts = np.unique(np.array(["none" if s is None else s for s in semantics], dtype=object).astype(str),
                              return_counts=True)
    return {str(n): int(c) for n, c in zip(names, counts)}


def make_buildings(path: Path, vertices: np.ndarray, corners: np.ndarray, ring_sizes: np.ndarray,
                   poly_rings: np.ndarray, poly_object: np.ndarray, surfaces: Sequence[SourceSurface],
                   objects: Sequence[CityObjectInfo], poly_line: np.ndarray | None = None,
                   describe: Callable[[int], str] | None = None) -> tuple[list[Building], dict]:
    """Buildings from the polygons of a city model (module docstring).

    vertices : (n, 3) float64 world metres; corners / ring_sizes / poly_rings : polygons.py's
    layout, indices into ``vertices``; poly_object (P,) int64 : index into ``objects`` per polygon
    (each object's polygons contiguous and in order); surfaces : (P,) SourceSurface per polygon;
    poly_line (P,) int64 : input line per polygon (0 where unknown); describe(p) names polygon p
    in messages (default "<path>: <object source>: surface <id>").
    Returns (buildings, stats): stats holds "polygons", "holes" (interior rings), "degenerate_polygons"
    (area below DEGENERATE_AREA_M2: kept in ``surfaces``, no triangles), "non_planarity_max_m" and
    "non_planarity_worst" ("object id surface id"), "surfaces_by_semantic"."""
    V = np.asarray(vertices, np.float64)
    P = len(poly_rings)
    poly_object = np.asarray(poly_object, np.int64)
    if len(surfaces) != P or len(poly_object) != P:
        raise ValueError("surfaces and poly_object need one entry per polygon")
    if P and (np.diff(poly_object) < 0).any():
        raise ValueError("each object's polygons must be contiguous and in object order")
    lines = np.zeros(P, np.int64) if poly_line is None else np.asarray(poly_line, np.int64)
    if describe is None:
        def describe(p: int) -> str:
            o = objects[int(poly_object[p])]
            where = o.source or f"{path}: object {o.object_id!r}"
            line = f":{int(lines[p])}" if lines[p] else ""
            return f"{where}{line}: surface {surfaces[p].id}"
    tri, tri_poly, degenerate = triangulate_polygons(V, corners, ring_sizes, poly_rings, describe)
    npl = non_planarity(V, corners, ring_sizes, poly_rings)
    stats: dict = {"polygons": int(P), "holes": int(np.sum(np.asarray(poly_rings) - 1)),
                   "degenerate_polygons": int(degenerate.sum()),
                   "surfaces_by_semantic": semantic_counts([s.semantic for s in surfaces]),
                   "non_planarity_max_m": 0.0, "non_planarity_worst": None}
    if P:
        w = int(np.argmax(npl))
        stats["non_planarity_max_m"] = float(npl[w])
        stats["non_planarity_worst"] = f"{objects[int(poly_object[w])].object_id} surface {surfaces[w].id}"
    # per object: its polygons [p0, p1) and triangles [t0, t1)
    n_obj = len(objects)
    pstart = np.searchsorted(poly_object, np.arange(n_obj + 1))
    tri_obj = poly_object[tri_poly]
    tstart = np.searchsorted(tri_obj, np.arange(n_obj + 1))
    # used vertices per object, reindexed in input order, for all objects at once
    nv = max(len(V), 1)
    key = (tri_obj[:, None] * nv + tri).ravel()
    ukey, inverse = np.unique(key, return_inverse=True)
    ub = ukey // nv
    vstart = np.searchsorted(ub, np.arange(n_obj + 1))
    local = (inverse.ravel() - vstart[np.repeat(tri_obj, 3)]).reshape(-1, 3)
    used = ukey % nv
    buildings = []
    for o, info in enumerate(objects):
        t0, t1 = int(tstart[o]), int(tstart[o + 1])
        if t1 == t0:
            continue
        p0, p1 = int(pstart[o]), int(pstart[o + 1])
        buildings.append(Building(
            name=info.object_id, vertices=V[used[vstart[o]:vstart[o + 1]]], faces=local[t0:t1].copy(),
            source=info.source or f"{path.name}: object {info.object_id}",
            face_lines=lines[tri_poly[t0:t1]].copy(), object_id=info.object_id,
            attributes=info.attributes, surfaces=tuple(surfaces[p0:p1]),
            face_surface=(tri_poly[t0:t1] - p0).astype(np.int64)))
    return buildings, stats


def epsg_from_reference(text: str | None, where: str) -> str | None:
    """"EPSG:<code>" from a CRS reference as city models write it (CityJSON 1.1/2.0
    "https://www.opengis.net/def/crs/EPSG/0/7415", CityJSON 1.0 / CityGML "urn:ogc:def:crs:EPSG::7415"
    or "urn:ogc:def:crs,crs:EPSG::28992,crs:EPSG::5109" (compound: the first code), "EPSG:2056");
    None for None/"". SceneError "<where>: unknown CRS ..." for anything else."""
    if text is None or not str(text).strip():
        return None
    s = str(text).strip()
    m = (re.search(r"/def/crs/EPSG/[^/]+/(\d+)\s*$", s, re.I)
         or re.search(r"^urn:(?:x-)?ogc:def:crs(?:,crs)?:EPSG:[^:]*:(\d+)", s, re.I)
         or re.search(r"^EPSG:+(\d+)$", s, re.I))
    if not m:
        raise SceneError(f"{where}: unknown CRS {s!r} (expected an EPSG reference such as "
                         "'https://www.opengis.net/def/crs/EPSG/0/7415' or 'urn:ogc:def:crs:EPSG::7415')")
    return f"EPSG:{int(m.group(1))}"
