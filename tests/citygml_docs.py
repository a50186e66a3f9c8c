"""Small CityGML test documents (1.0, 2.0, 3.0), written after the examples of the standard:
three LOD2 buildings in EPSG:25832 with

- b1: a box whose lod2Solid refers by xlink:href to the polygons of its boundedBy thematic
  surfaces; the south wall has a window hole (an interior ring); the roof is written with gml:pos;
  some rings have a gml:id, some not; generic attributes and measuredHeight;
- b2: a box east of b1 whose west wall is b1's east wall (an xlink:href to a polygon of another
  building: a party wall), its other polygons and rings without gml:id, in lod2MultiSurface of its
  thematic surfaces; a BuildingPart b2p1 with an inline lod2Solid (CompositeSurface, no semantics);
- b3: a gabled house (pentagonal gable walls, two roof planes) in lod2MultiSurface only.

``document(version)`` returns the text; GEOMETRY has the expected rings per polygon id.
"""
from __future__ import annotations

X0, Y0, Z0 = 500000.0, 5400000.0, 100.0


def _box(x0, y0, z0, dx, dy, dz):
    """Outward rings (counter-clockwise seen from outside) of a box: ground, roof, S, E, N, W."""
    x1, y1, z1 = x0 + dx, y0 + dy, z0 + dz
    return {
        "ground": [(x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0)],
        "roof": [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)],
        "south": [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)],
        "east": [(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)],
        "north": [(x1, y1, z0), (x0, y1, z0), (x0, y1, z1), (x1, y1, z1)],
        "west": [(x0, y1, z0), (x0, y0, z0), (x0, y0, z1), (x0, y1, z1)],
    }


B1 = _box(X0, Y0, Z0, 10.0, 8.0, 6.0)
B1_HOLE = [(X0 + 3, Y0, Z0 + 2), (X0 + 3, Y0, Z0 + 4.5), (X0 + 6.5, Y0, Z0 + 4.5), (X0 + 6.5, Y0, Z0 + 2)]
B2 = _box(X0 + 10.0, Y0, Z0, 6.0, 8.0, 6.0)
B2P1 = _box(X0 + 16.0, Y0, Z0, 4.0, 4.0, 3.0)
_G = (X0 + 30.0, Y0, Z0)          # gabled house: 8 m (x) by 6 m (y), eaves 4 m, ridge 7 m (along x)


def _gable():
    x0, y0, z0 = _G
    x1, y1, ye, ze, zr = x0 + 8.0, y0 + 6.0, y0 + 3.0, z0 + 4.0, z0 + 7.0
    return {
        "ground": [(x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0)],
        "south": [(x0, y0, z0), (x1, y0, z0), (x1, y0, ze), (x0, y0, ze)],
        "north": [(x1, y1, z0), (x0, y1, z0), (x0, y1, ze), (x1, y1, ze)],
        "east": [(x1, y0, z0), (x1, y1, z0), (x1, y1, ze), (x1, ye, zr), (x1, y0, ze)],
        "west": [(x0, y1, z0), (x0, y0, z0), (x0, y0, ze), (x0, ye, zr), (x0, y1, ze)],
        "roof_s": [(x0, y0, ze), (x1, y0, ze), (x1, ye, zr), (x0, ye, zr)],
        "roof_n": [(x1, y1, ze), (x0, y1, ze), (x0, ye, zr), (x1, ye, zr)],
    }


B3 = _gable()


def _num(v: float) -> str:
    return repr(float(v))


def _poslist(points, closed=True, dim=True) -> str:
    pts = list(points) + ([points[0]] if closed else [])
    attr = ' srsDimension="3"' if dim else ""
    return f"<gml:posList{attr}>" + " ".join(_num(c) for p in pts for c in p) + "</gml:posList>"


def _pos(points) -> str:
    pts = list(points) + [points[0]]
    return "".join("<gml:pos>" + " ".join(_num(c) for c in p) + "</gml:pos>" for p in pts)


def _polygon(pid, ext, holes=(), ext_id=None, hole_ids=(), use_pos=False, dim=True) -> str:
    a = f' gml:id="{pid}"' if pid else ""
    ring = (lambda i: f' gml:id="{i}"' if i else "")
    body = _pos(ext) if use_pos else _poslist(ext, dim=dim)
    s = f"<gml:Polygon{a}><gml:exterior><gml:LinearRing{ring(ext_id)}>{body}</gml:LinearRing></gml:exterior>"
    for k, h in enumerate(holes):
        hid = hole_ids[k] if k < len(hole_ids) else None
        s += f"<gml:interior><gml:LinearRing{ring(hid)}>{_poslist(h, dim=dim)}</gml:LinearRing></gml:interior>"
    return s + "</gml:Polygon>"


#: polygon id -> (semantic, [rings]) as the reader should give them (rings open)
GEOMETRY = {
    "b1_ground": ("GroundSurface", [B1["ground"]]),
    "b1_roof": ("RoofSurface", [B1["roof"]]),
    "b1_south": ("WallSurface", [B1["south"], B1_HOLE]),
    "b1_east": ("WallSurface", [B1["east"]]),
    "b1_north": ("WallSurface", [B1["north"]]),
    "b1_west": ("WallSurface", [B1["west"]]),
}


def document(version: str = "2.0") -> str:
    """The test city as CityGML ``version`` ("1.0", "2.0" or "3.0")."""
    v3 = version == "3.0"
    gml = "http://www.opengis.net/gml/3.2" if v3 else "http://www.opengis.net/gml"
    core = f"http://www.opengis.net/citygml/{version}"
    bldg = f"http://www.opengis.net/citygml/building/{version}"
    gen = f"http://www.opengis.net/citygml/generics/{version}"
    con = "http://www.opengis.net/citygml/construction/3.0"
    ts_ns = "con" if v3 else "bldg"
    geom_ns = "core" if v3 else "bldg"
    boundary = "core:boundary" if v3 else "bldg:boundedBy"
    part = "bldg:buildingPart" if v3 else "bldg:consistsOfBuildingPart"
    shell_open, shell_close = ("<gml:Shell>", "</gml:Shell>") if v3 else ("<gml:CompositeSurface>", "</gml:CompositeSurface>")

    def attr(kind, name, value):
        if v3:
            k = {"string": "StringAttribute", "int": "IntAttribute", "double": "DoubleAttribute"}[kind]
            return (f"<core:genericAttribute><gen:{k}><gen:name>{name}</gen:name><gen:value>{value}</gen:value>"
                    f"</gen:{k}></core:genericAttribute>")
        return f'<gen:{kind}Attribute name="{name}"><gen:value>{value}</gen:value></gen:{kind}Attribute>'

    def surface(kind, sid, polys):
        a = f' gml:id="{sid}"' if sid else ""
        ms = "".join(f"<gml:surfaceMember>{p}</gml:surfaceMember>" for p in polys)
        return (f"<{boundary}><{ts_ns}:{kind}{a}><{geom_ns}:lod2MultiSurface><gml:MultiSurface>{ms}</gml:MultiSurface>"
                f"</{geom_ns}:lod2MultiSurface></{ts_ns}:{kind}></{boundary}>")

    def solid(refs=(), inline=()):
        members = "".join(f'<gml:surfaceMember xlink:href="#{r}"/>' for r in refs)
        members += "".join(f"<gml:surfaceMember>{p}</gml:surfaceMember>" for p in inline)
        return (f'<{geom_ns}:lod2Solid><gml:Solid srsDimension="3"><gml:exterior>{shell_open}{members}{shell_close}'
                f"</gml:exterior></gml:Solid></{geom_ns}:lod2Solid>")

    def func(value, early):
        # 1.0/2.0: bldg:function before the geometry; 3.0: after it (AbstractBuilding after AbstractSpace)
        return f"<bldg:function>{value}</bldg:function>" if early != v3 else ""

    height = "" if v3 else '<bldg:measuredHeight uom="m">6.0</bldg:measuredHeight>'
    height2 = "" if v3 else '<bldg:measuredHeight uom="m">7.0</bldg:measuredHeight>'
    con_decl = f' xmlns:con="{con}"' if v3 else ""
    b1 = ('<bldg:Building gml:id="b1"><gml:name>Haus 1</gml:name>'
          + attr("string", "street", "Musterweg 1") + attr("int", "storeys", "2") + attr("double", "area", "80.5")
          + func("31001_1000", True) + height
          + ("" if v3 else solid(refs=list(GEOMETRY)))
          + surface("GroundSurface", "b1_gs", [_polygon("b1_ground", B1["ground"], ext_id="b1_ground_r")])
          + surface("RoofSurface", "b1_rs", [_polygon("b1_roof", B1["roof"], use_pos=True)])
          + surface("WallSurface", "b1_ws_s", [_polygon("b1_south", B1["south"], [B1_HOLE], ext_id="b1_south_r",
                                                         hole_ids=("b1_window",))])
          + surface("WallSurface", "b1_ws_e", [_polygon("b1_east", B1["east"])])
          + surface("WallSurface", None, [_polygon("b1_north", B1["north"]), _polygon("b1_west", B1["west"], dim=False)])
          + (solid(refs=list(GEOMETRY)) if v3 else "")      # 3.0: core:boundary before core:lod2Solid
          + func("31001_1000", False) + "</bldg:Building>")
    b2p1 = ('<bldg:BuildingPart gml:id="b2p1">'
            + solid(inline=[_polygon(None, B2P1[k]) for k in ("ground", "roof", "south", "east", "north", "west")])
            + "</bldg:BuildingPart>")
    b2 = ('<bldg:Building gml:id="b2">' + attr("string", "street", "Musterweg 3") + func("31001_2000", True)
          + surface("GroundSurface", None, [_polygon(None, B2["ground"])])
          + surface("RoofSurface", None, [_polygon(None, B2["roof"])])
          + surface("WallSurface", None, [_polygon(None, B2[k]) for k in ("south", "east", "north")])
          + f'<{boundary}><{ts_ns}:WallSurface gml:id="b2_party"><{geom_ns}:lod2MultiSurface><gml:MultiSurface>'
            f'<gml:surfaceMember xlink:href="#b1_east"/></gml:MultiSurface></{geom_ns}:lod2MultiSurface>'
            f"</{ts_ns}:WallSurface></{boundary}>"
          + func("31001_2000", False) + f"<{part}>{b2p1}</{part}>"
          + "</bldg:Building>")
    b3 = ('<bldg:Building gml:id="b3">' + func("31001_1010", True) + height2
          + surface("GroundSurface", None, [_polygon("b3_ground", B3["ground"])])
          + surface("WallSurface", None, [_polygon(f"b3_{k}", B3[k]) for k in ("south", "north", "east", "west")])
          + surface("RoofSurface", None, [_polygon(f"b3_{k}", B3[k]) for k in ("roof_s", "roof_n")])
          + func("31001_1010", False) + "</bldg:Building>")
    envelope = ('<gml:boundedBy><gml:Envelope srsName="urn:ogc:def:crs:EPSG::25832" srsDimension="3">'
                f"<gml:lowerCorner>{X0} {Y0} {Z0}</gml:lowerCorner>"
                f"<gml:upperCorner>{X0 + 38} {Y0 + 8} {Z0 + 7}</gml:upperCorner></gml:Envelope></gml:boundedBy>")
    members = "".join(f"\n  <core:cityObjectMember>{b}</core:cityObjectMember>" for b in (b1, b2, b3))
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<!-- fxtex test city, CityGML {version} -->\n'
            f'<core:CityModel xmlns:core="{core}" xmlns:bldg="{bldg}" xmlns:gen="{gen}" xmlns:gml="{gml}"{con_decl}\n'
            f'    xmlns:xlink="http://www.w3.org/1999/xlink">\n'
            f"  <gml:name>fxtex test city</gml:name>\n  {envelope}{members}\n</core:CityModel>\n")
