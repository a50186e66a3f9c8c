"""The CityGML vocabulary that the reader (citygml.py) and the writer (fxtex.output.citygml) share:
namespaces and tags of CityGML 1.0 / 2.0 / 3.0 and GML 3.1 / 3.2, the ``CityGMLDocument`` record a
read leaves for the writer, the input stream (gzip or not), srsName -> EPSG, and a building's
attributes as JSON types.
"""
from __future__ import annotations

import gzip
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...errors import SceneError

GML_NAMESPACES = ("http://www.opengis.net/gml", "http://www.opengis.net/gml/3.2")
XLINK_HREF = "{http://www.w3.org/1999/xlink}href"
VERSIONS = ("1.0", "2.0", "3.0")
CORE_NS = {v: f"http://www.opengis.net/citygml/{v}" for v in VERSIONS}
BLDG_NS = {v: f"http://www.opengis.net/citygml/building/{v}" for v in VERSIONS}
APP_NS = {v: f"http://www.opengis.net/citygml/appearance/{v}" for v in VERSIONS}
CITYGML_NS = re.compile(r"^http://www\.opengis\.net/citygml/(?:[a-zA-Z]+/)?([123]\.0)$")

OBJECT_TAGS = tuple(f"{{{BLDG_NS[v]}}}{name}" for v in VERSIONS for name in ("Building", "BuildingPart"))
POLYGON_TAGS = tuple(f"{{{ns}}}{name}" for ns in GML_NAMESPACES for name in ("Polygon", "Triangle"))
RING_TAGS = tuple(f"{{{ns}}}LinearRing" for ns in GML_NAMESPACES)
GML_ID = tuple(f"{{{ns}}}id" for ns in GML_NAMESPACES)
#: the CityModel's members, cleared once read (with the buildings: bounded memory)
MEMBER_TAGS = tuple([f"{{{CORE_NS[v]}}}cityObjectMember" for v in VERSIONS] + [f"{{{CORE_NS['3.0']}}}appearanceMember"]
                    + [f"{{{APP_NS[v]}}}appearanceMember" for v in VERSIONS[:2]]
                    + [f"{{{ns}}}featureMember" for ns in GML_NAMESPACES])
ENVELOPE_TAGS = tuple(f"{{{ns}}}Envelope" for ns in GML_NAMESPACES)

SEMANTIC_TYPES = ("WallSurface", "RoofSurface", "GroundSurface", "ClosureSurface", "OuterCeilingSurface",
                  "OuterFloorSurface", "Window", "Door")
LOD_PROPERTY = re.compile(r"^lod([0-4])(Solid|MultiSurface|Geometry)$")
#: what the geometry walk stops at: polygons, the properties that may refer to a surface by
#: xlink:href, and surfaces it does not read (every shell of a solid is read, as for CityJSON)
WALK_TAGS = POLYGON_TAGS + tuple(f"{{{ns}}}{name}" for ns in GML_NAMESPACES
                                  for name in ("surfaceMember", "baseSurface", "solidMember", "Surface", "PolygonPatch"))
UNSUPPORTED_TAGS = tuple(f"{{{ns}}}{name}" for ns in GML_NAMESPACES for name in ("Surface", "PolygonPatch"))
_INT_ATTRIBUTES = {"yearOfConstruction", "yearOfDemolition", "storeysAboveGround", "storeysBelowGround"}
_FLOAT_ATTRIBUTES = {"measuredHeight"}
_TEXT_ATTRIBUTES = {"class", "function", "usage", "roofType", "storeyHeightsAboveGround",
                    "storeyHeightsBelowGround", "name", "description", "creationDate", "terminationDate"}
_GENERIC = {"stringAttribute": str, "intAttribute": int, "doubleAttribute": float, "dateAttribute": str,
            "uriAttribute": str, "measureAttribute": float, "StringAttribute": str, "IntAttribute": int,
            "DoubleAttribute": float, "DateAttribute": str, "UriAttribute": str, "MeasureAttribute": float,
            "CodeAttribute": str}


@dataclass
class PolygonRings:
    """The rings of one building's polygons as written, for the writer (fxtex.output.citygml).

    corners (K,) int64 index into Building.vertices of every ring point (-1: a point in no
    triangle, only on degenerate polygons; rings open: a ring's closing point, equal to its
    first, is not repeated); ring_sizes (R,) points per ring; poly_rings (P,)
    rings per polygon (exterior first), P = len(Building.surfaces); ring_ids (R,) each ring's
    gml:id, None where the file has none (its id is then ``ring_id(polygon id, j)``); ring_closed (R,) bool: the file repeats the first
    point at the end (the texture coordinates then repeat it too)."""

    corners: np.ndarray
    ring_sizes: np.ndarray
    poly_rings: np.ndarray
    ring_ids: list[str | None]
    ring_closed: np.ndarray


@dataclass
class CityGMLDocument:
    """The CityGML file as read (``CityModel.document``): what the writer needs to stream it
    again, never the XML tree. rings[i] belongs to CityModel.buildings[i].

    generated_polygon_ids : {(object ordinal, k): id} for the k-th polygon without gml:id of the
        object (Building/BuildingPart start tags counted in document order from 0) that was read;
    (a ring without gml:id is ``ring_id(polygon id, j)``, made where needed: not stored)."""

    path: Path
    version: str
    gzip: bool
    size: int
    mtime_ns: int
    rings: list[PolygonRings] = field(default_factory=list)
    generated_polygon_ids: dict[tuple[int, int], str] = field(default_factory=dict)

    def polygons(self, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(corners, ring_sizes, poly_rings) of building i (fxtex.scene.formats.polygons layout)."""
        r = self.rings[i]
        return r.corners, r.ring_sizes, r.poly_rings


def ring_id(polygon_id: str, j: int) -> str:
    """The id of ring j (0 exterior, then the interiors) of a polygon, where the file gives none."""
    return f"{polygon_id}_ring{j}"


def open_source(path: Path):
    """A binary stream of the file, decompressed when it is gzip (by its magic number)."""
    f = open(path, "rb")  # noqa: SIM115 (handed to the caller, who closes it)
    if f.read(2) == b"\x1f\x8b":
        f.seek(0)
        return gzip.GzipFile(fileobj=f, mode="rb"), True
    f.seek(0)
    return f, False


#: horizontal CRS of the AdV's srsNames (German state surveys' LoD2 deliveries) -> EPSG code
ADV_CRS = {"ETRS89_UTM32": 25832, "ETRS89_UTM33": 25833, "DE_DHDN_3GK2": 31466, "DE_DHDN_3GK3": 31467,
           "DE_DHDN_3GK4": 31468, "DE_DHDN_3GK5": 31469}


def parse_crs(name: str) -> str | None:
    """"EPSG:xxxx" of an srsName in the EPSG:, urn:ogc:def:crs, opengis.net/def/crs and
    opengis.net/gml/srs/epsg.xml# forms; of a compound one (urn:ogc:def:crs,crs:EPSG::h,crs:EPSG::v
    or def/crs-compound?1=...&2=...) the first, horizontal code, as citymodel.epsg_from_reference
    gives it for CityJSON; the German surveys' AdV names (urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH,
    DE_DHDN_3GK3*...: ADV_CRS, the horizontal part); None for a form not known."""
    s = name.strip()
    m = re.fullmatch(r"(?i)epsg:(\d+)", s) or re.fullmatch(r"(?i)urn:(?:x-)?ogc:def:crs:epsg:[\d.]*:(\d+)", s) \
        or re.fullmatch(r"(?i)https?://www\.opengis\.net/def/crs/epsg/[\d.]+/(\d+)", s) \
        or re.fullmatch(r"(?i)https?://www\.opengis\.net/gml/srs/epsg\.xml#(\d+)", s)
    if m:
        return f"EPSG:{m.group(1)}"
    m = re.fullmatch(r"(?i)urn:(?:x-)?ogc:def:crs,crs:epsg:[\d.]*:(\d+),crs:epsg:[\d.]*:(\d+)", s)
    if m:
        return f"EPSG:{m.group(1)}"
    m = re.fullmatch(r"(?i)https?://www\.opengis\.net/def/crs-compound\?1=https?://www\.opengis\.net/def/crs/epsg/"
                     r"[\d.]+/(\d+)&(?:amp;)?2=https?://www\.opengis\.net/def/crs/epsg/[\d.]+/(\d+)", s)
    if m:
        return f"EPSG:{m.group(1)}"
    m = re.fullmatch(r"(?i)urn:adv:crs:([A-Z0-9_]+)(?:\*[A-Z0-9_]+)?", s)
    if m and m.group(1).upper() in ADV_CRS:
        return f"EPSG:{ADV_CRS[m.group(1).upper()]}"
    return None


_LOCAL: dict = {}


def local_name(tag) -> str:
    """An element's local name ("" for comments and processing instructions)."""
    name = _LOCAL.get(tag)
    if name is None:
        name = _LOCAL[tag] = tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""
    return name


def gml_id(el) -> str | None:
    return el.get(GML_ID[0]) or el.get(GML_ID[1])


def known_crs(path: Path, line: int, name: str, crs: str) -> None:
    """SceneError unless pyproj knows the EPSG code of ``crs`` and it is not geographic (fxtex
    works in metres: a model in degrees, as PLATEAU's EPSG:6697, must be reprojected first)."""
    import pyproj  # function-local: ~0.1 s to import, only for files that name a CRS

    try:
        c = pyproj.CRS.from_user_input(crs)
    except pyproj.exceptions.CRSError:
        raise SceneError(f"{path}:{line}: srsName {name[:80]!r}: {crs} is not a known coordinate reference system") from None
    if c.is_geographic:
        raise SceneError(f"{path}:{line}: srsName {name[:80]!r}: {crs} ({c.name}) is geographic (degrees); fxtex needs "
                         "projected coordinates in metres: reproject the model first (e.g. to the local UTM zone)")


def inherited(el, attr: str) -> str | None:
    for a in el.iterancestors():
        v = a.get(attr)
        if v is not None:
            return v
    return None


def object_attributes(props) -> dict:
    """The object's attributes (JSON types): bldg properties by local name, generic attributes by
    their name (a generic attribute set as a nested object); a repeated name becomes a list."""
    out: dict[str, Any] = {}

    def put(key, value):
        if key in out:
            out[key] = out[key] + [value] if isinstance(out[key], list) else [out[key], value]
        else:
            out[key] = value

    def generic(el, into):
        name = local_name(el.tag)
        if name == "genericAttribute":                    # CityGML 3.0 wrapper
            for c in el:
                if isinstance(c.tag, str):
                    generic(c, into)
            return
        kind = _GENERIC.get(name)
        key = el.get("name")
        if key is None:
            key = next((c.text for c in el if local_name(c.tag) == "name"), None)
        if name in ("genericAttributeSet", "GenericAttributeSet"):
            sub: dict = {}
            for c in el:
                if isinstance(c.tag, str) and local_name(c.tag) not in ("name", "codeSpace"):
                    generic(c, sub)
            into[key or name] = sub
            return
        if kind is None or key is None:
            return
        text = next((c.text for c in el if local_name(c.tag) == "value"), None)
        into_key = key.strip()
        try:
            value = kind(text.strip()) if text is not None else None
        except ValueError:
            value = text.strip()
        if into is out:
            put(into_key, value)
        else:
            into[into_key] = value

    for c in props:
        name = local_name(c.tag)
        if name in _GENERIC or name in ("genericAttributeSet", "genericAttribute"):
            generic(c, out)
        elif name in _INT_ATTRIBUTES or name in _FLOAT_ATTRIBUTES or name in _TEXT_ATTRIBUTES:
            text = (c.text or "").strip()
            if not text:
                continue
            try:
                value = int(text) if name in _INT_ATTRIBUTES else float(text) if name in _FLOAT_ATTRIBUTES else text
            except ValueError:
                value = text
            put(name, value)
    return out
