"""The synthetic city as CityGML 2.0 (issue 13): ``write_citygml_city(root, spec, city, written)``.

Writes ``buildings.gml`` into a scene folder and points scene.toml's ``[buildings] path`` at it
(``fxtex synth --model-format citygml``). One bldg:Building per synthetic building (gml:id = its
name; gen:stringAttribute shape, bldg:roofType, bldg:measuredHeight), its polygons in
buildings.obj's order and winding (a quad buildings.obj splits in two is one quad here) as
bldg:boundedBy WallSurface / RoofSurface / GroundSurface lod2MultiSurface polygons with gml:id
"<name>_p<k>" and rings without gml:id (as most real files have them), and a bldg:lod2Solid whose
shell refers to them by xlink:href. Coordinates are written repr-exact (float64 bit for bit),
srsName EPSG:25832 (the synthetic city's UTM-like coordinates).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .city import _City
from .spec import SynthSpec

CITYGML_FILE = "buildings.gml"
SEMANTIC = {"wall": "WallSurface", "roof": "RoofSurface", "floor": "GroundSurface"}
SRS_NAME = "urn:ogc:def:crs:EPSG::25832"
_HEAD = """<?xml version="1.0" encoding="UTF-8"?>
<core:CityModel xmlns:core="http://www.opengis.net/citygml/2.0" xmlns:bldg="http://www.opengis.net/citygml/building/2.0"
 xmlns:gen="http://www.opengis.net/citygml/generics/2.0" xmlns:gml="http://www.opengis.net/gml"
 xmlns:xlink="http://www.w3.org/1999/xlink">
 <gml:name>fxtex synthetic city (seed {seed})</gml:name>
 <gml:boundedBy><gml:Envelope srsName="{srs}" srsDimension="3"><gml:lowerCorner>{lo}</gml:lowerCorner><gml:upperCorner>{hi}</gml:upperCorner></gml:Envelope></gml:boundedBy>
"""


def _r(x) -> str:
    return repr(float(x))


def citygml_text(spec: SynthSpec, city: _City, written: dict) -> str:
    """buildings.gml's text (module docstring); ``written`` {(building, polygon): (flipped,
    triangulated)} as buildings.obj was written (scene_files._written_polys)."""
    lo = np.min([b.vertices.min(axis=0) for b in city.buildings], axis=0)
    hi = np.max([b.vertices.max(axis=0) for b in city.buildings], axis=0)
    out = [_HEAD.format(seed=spec.seed, srs=SRS_NAME, lo=" ".join(map(_r, lo)), hi=" ".join(map(_r, hi)))]
    for bi, b in enumerate(city.buildings):
        surfaces, refs = [], []
        for pi, p in enumerate(b.polys):
            flipped, _ = written[(bi, pi)]
            vs = list(p.verts)
            if flipped:                          # as buildings.obj writes it (same triangles)
                vs = [vs[0]] + vs[1:][::-1]
            if p.concave:
                vs = vs[1:] + vs[:1]
            pts = b.vertices[vs + vs[:1]]
            pid = f"{b.name}_p{pi}"
            refs.append(f'<gml:surfaceMember xlink:href="#{pid}"/>')
            kind = SEMANTIC[p.kind]
            surfaces.append(
                f'  <bldg:boundedBy><bldg:{kind}><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember>'
                f'<gml:Polygon gml:id="{pid}"><gml:exterior><gml:LinearRing><gml:posList srsDimension="3">'
                + " ".join(_r(c) for c in pts.ravel().tolist())
                + f"</gml:posList></gml:LinearRing></gml:exterior></gml:Polygon></gml:surfaceMember></gml:MultiSurface>"
                  f"</bldg:lod2MultiSurface></bldg:{kind}></bldg:boundedBy>\n")
        out.append(
            f' <core:cityObjectMember><bldg:Building gml:id="{b.name}">\n'
            f'  <gen:stringAttribute name="shape"><gen:value>{b.shape}</gen:value></gen:stringAttribute>\n'
            f"  <bldg:roofType>{b.shape}</bldg:roofType>\n"
            f'  <bldg:measuredHeight uom="m">{round(float(b.top_z - b.ground_z), 3)!r}</bldg:measuredHeight>\n'
            f'  <bldg:lod2Solid><gml:Solid><gml:exterior><gml:CompositeSurface>{"".join(refs)}'
            "</gml:CompositeSurface></gml:exterior></gml:Solid></bldg:lod2Solid>\n"
            + "".join(surfaces) + " </bldg:Building></core:cityObjectMember>\n")
    out.append("</core:CityModel>\n")
    return "".join(out)


def write_citygml_city(root: Path, spec: SynthSpec, city: _City, written: dict) -> None:
    """buildings.gml into the scene folder ``root`` and scene.toml pointed at it."""
    root = Path(root)
    (root / CITYGML_FILE).write_text(citygml_text(spec, city, written), encoding="utf-8")
    toml = root / "scene.toml"
    text = toml.read_text()
    toml.write_text(text.replace('path = "buildings.obj"', f'path = "{CITYGML_FILE}"', 1))
