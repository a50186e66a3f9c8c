"""CityGML in and out (issue 13): fxtex.scene.formats.citygml (reader), fxtex.output.citygml
(writer), fxtex.synth.citygml_files (the synthetic city as CityGML 2.0).

Test documents: tests/citygml_docs.py (1.0, 2.0, 3.0; holes, xlink:href shared polygons, polygons
and rings without gml:id, a BuildingPart). The round trip is checked against an independent reader
written here with plain lxml XPath.
"""
from __future__ import annotations

import gzip
import os
import re
import types
from pathlib import Path

import numpy as np
import pytest
from citygml_docs import B1, B1_HOLE, GEOMETRY, document
from lxml import etree

from fxtex.errors import OutputError, SceneError
from fxtex.output.citygml import polygon_texcoords, write_citygml
from fxtex.scene.facades import extract_facades
from fxtex.scene.formats.citygml import parse_crs, read_citygml
from fxtex.settings import BakeSettings
from fxtex.stages.atlas import pack_charts

VERSIONS = ("1.0", "2.0", "3.0")
GML = {"1.0": "http://www.opengis.net/gml", "2.0": "http://www.opengis.net/gml", "3.0": "http://www.opengis.net/gml/3.2"}


def _write(tmp_path: Path, text: str, name: str = "city.gml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


@pytest.fixture(params=VERSIONS)
def version(request):
    return request.param


# --------------------------------------------------------------------------- reader

def test_reads_buildings_parts_semantics_holes_and_attributes(tmp_path, version):
    model = read_citygml(_write(tmp_path, document(version)))
    assert (model.format, model.version, model.crs) == ("CityGML", version, "EPSG:25832")
    by_id = {b.object_id: b for b in model.buildings}
    assert list(by_id) == ["b1", "b2", "b2p1", "b3"]           # document order, the part after its building
    b1 = by_id["b1"]
    # the solid's xlink:hrefs and the boundedBy polygons are the same six surfaces, with semantics
    assert [(s.id, s.semantic) for s in b1.surfaces] == [(k, v[0]) for k, v in GEOMETRY.items()]
    assert b1.surfaces[0].semantic_id == "b1_gs"
    # vertices exactly as written (float64), the hole's corners included
    want = np.unique(np.array([p for r in (*B1.values(), B1_HOLE) for p in r]), axis=0)
    assert np.array_equal(np.unique(b1.vertices, axis=0), want)
    # the wall with the window: its triangles cover the wall less the hole (10 x 6 - 3.5 x 2.5 m²)
    south = b1.surfaces.index(next(s for s in b1.surfaces if s.id == "b1_south"))
    tri = b1.vertices[b1.faces[b1.face_surface == south]]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1).sum()
    assert area == pytest.approx(60.0 - 8.75, abs=1e-9)
    assert model.stats["holes"] == 1
    assert model.stats["objects_by_type"] == {"Building": 3, "BuildingPart": 1}
    assert b1.attributes["street"] == "Musterweg 1" and b1.attributes["storeys"] == 2
    assert b1.attributes["area"] == 80.5 and b1.attributes["function"] == "31001_1000"
    if version != "3.0":
        assert b1.attributes["measuredHeight"] == 6.0
    # b2: polygons without gml:id get "<building>_poly<k>"; its party wall is b1's east wall
    b2 = by_id["b2"]
    assert [s.id for s in b2.surfaces] == ["b2_poly0", "b2_poly1", "b2_poly2", "b2_poly3", "b2_poly4", "b1_east"]
    assert b2.surfaces[-1].semantic_id == "b2_party"
    assert [s.semantic for s in by_id["b2p1"].surfaces] == [None] * 6
    # every triangle keeps its polygon and the polygon's line
    assert b2.face_surface.shape == (len(b2.faces),) and set(b2.face_surface.tolist()) == set(range(6))
    assert (b1.face_lines > 0).all()


def test_gzip_input_reads_the_same(tmp_path):
    plain = read_citygml(_write(tmp_path, document("2.0")))
    gz = tmp_path / "city.gml.gz"
    gz.write_bytes(gzip.compress(document("2.0").encode()))
    packed = read_citygml(gz)
    assert packed.document.gzip
    for a, b in zip(plain.buildings, packed.buildings):
        assert a.object_id == b.object_id and a.surfaces == b.surfaces
        assert np.array_equal(a.vertices, b.vertices) and np.array_equal(a.faces, b.faces)


def _with_lod1(text: str) -> str:
    """b3 also gets an lod1Solid (a plain box) before its LOD2 surfaces (2.0)."""
    box = "".join("<gml:surfaceMember><gml:Polygon><gml:exterior><gml:LinearRing><gml:posList>"
                  + " ".join(repr(c + 30.0 * (i == 0)) for p in ring + ring[:1] for i, c in enumerate(p))
                  + "</gml:posList></gml:LinearRing></gml:exterior></gml:Polygon></gml:surfaceMember>"
                  for ring in B1.values())
    solid = f"<bldg:lod1Solid><gml:Solid><gml:exterior><gml:CompositeSurface>{box}</gml:CompositeSurface></gml:exterior></gml:Solid></bldg:lod1Solid>"
    return text.replace('<bldg:measuredHeight uom="m">7.0</bldg:measuredHeight>',
                        '<bldg:measuredHeight uom="m">7.0</bldg:measuredHeight>' + solid)


def test_lod_choice(tmp_path):
    path = _write(tmp_path, _with_lod1(document("2.0")))
    default = read_citygml(path)
    b3 = next(b for b in default.buildings if b.object_id == "b3")
    assert len(b3.surfaces) == 7                                    # LOD2 by default
    assert default.stats["lods_found"] == {"1": 1, "2": 4}
    one = read_citygml(path, lod="1")
    assert [b.object_id for b in one.buildings] == ["b3"] and len(one.buildings[0].surfaces) == 6
    assert [s.id for s in one.buildings[0].surfaces] == [f"b3_poly{k}" for k in range(6)]
    assert len(read_citygml(path, lod="2.2").buildings) == 4     # CityJSON-style 2.x is CityGML LOD 2
    with pytest.raises(SceneError, match=r"no building has LOD 3 geometry \(LODs found: 1, 2\)"):
        read_citygml(path, lod="3")
    with pytest.raises(SceneError, match="expected a CityGML LOD"):
        read_citygml(path, lod="x")


def test_srs_names():
    assert parse_crs("urn:ogc:def:crs:EPSG::25832") == "EPSG:25832"
    assert parse_crs("EPSG:2056") == "EPSG:2056"
    assert parse_crs("http://www.opengis.net/def/crs/EPSG/0/6697") == "EPSG:6697"
    assert parse_crs("urn:ogc:def:crs,crs:EPSG::25832,crs:EPSG::7837") == "EPSG:25832"
    assert parse_crs("urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH") == "EPSG:25832"     # German state surveys
    assert parse_crs("urn:adv:crs:DE_DHDN_3GK3*DE_DHHN92_NH") == "EPSG:31467"
    assert parse_crs("urn:adv:crs:SOMETHING_ELSE") is None
    assert parse_crs("EPSG 25832") is None


def _line_of(text: str, needle: str) -> int:
    return text[:text.index(needle)].count("\n") + 1


@pytest.mark.parametrize("case", ["broken", "short_ring", "dangling_href", "unknown_crs", "unknown_epsg", "geographic",
                                  "two_d", "not_a_number", "entities"])
def test_bad_input_names_file_and_line(tmp_path, case):
    text = document("2.0").replace("<core:cityObjectMember>", "\n<core:cityObjectMember>")
    if case == "broken":
        text = text.replace("<bldg:function>31001_1010</bldg:function>", "\n<bldg:function>31001_1010</bldg:functio>")
        needle, want = "</bldg:functio>", "malformed XML"
    elif case == "short_ring":
        text = text.replace("<gml:Polygon gml:id=\"b3_ground\">", "\n<gml:Polygon gml:id=\"b3_ground\">")
        i = text.index('<gml:Polygon gml:id="b3_ground">')
        j = text.index("</gml:posList>", i)
        k = text.index("<gml:posList", i)
        text = text[:k] + "<gml:posList>1 2 3 4 5 6 1 2 3" + text[j:]
        needle, want = '<gml:Polygon gml:id="b3_ground">', "ring b3_ground_ring0 of building b3 has 2 distinct points"
    elif case == "dangling_href":
        text = text.replace('xlink:href="#b1_east"/>', '\n xlink:href="#nowhere"/>')
        needle, want = 'xlink:href="#nowhere"', 'xlink:href "#nowhere" points to no polygon'
    elif case in ("unknown_crs", "unknown_epsg", "geographic"):
        srs = {"unknown_crs": "urn:x-local:crs:my_grid", "unknown_epsg": "EPSG:999999",
               "geographic": "http://www.opengis.net/def/crs/EPSG/0/6697"}[case]
        text = text.replace('srsName="urn:ogc:def:crs:EPSG::25832"', f'\nsrsName="{srs}"')
        needle = f'srsName="{srs}"'
        want = {"unknown_crs": "unknown srsName", "unknown_epsg": "not a known coordinate",
                "geographic": "is geographic (degrees)"}[case]
    elif case == "two_d":
        text = text.replace('<gml:Polygon gml:id="b3_ground"><gml:exterior><gml:LinearRing><gml:posList srsDimension="3">',
                            '<gml:Polygon gml:id="b3_ground"><gml:exterior><gml:LinearRing>\n<gml:posList srsDimension="2">')
        needle, want = '<gml:posList srsDimension="2">', "2-dimensional coordinates"
    elif case == "not_a_number":
        text = text.replace('<gml:Polygon gml:id="b3_ground"><gml:exterior><gml:LinearRing><gml:posList srsDimension="3">500030.0',
                            '<gml:Polygon gml:id="b3_ground"><gml:exterior><gml:LinearRing>\n<gml:posList srsDimension="3">5OOO30.0')
        needle, want = "5OOO30.0", "not a number"
    else:
        text = text.replace("<!-- fxtex", '<!DOCTYPE core:CityModel [<!ENTITY x "500000.0">]>\n<!-- fxtex', 1)
        needle, want = "<?xml", "declares entities"
    path = _write(tmp_path, text)
    with pytest.raises(SceneError) as e:
        read_citygml(path)
    assert str(e.value).startswith(f"{path}:{_line_of(text, needle)}: "), str(e.value)
    assert want in str(e.value)


def test_not_citygml_and_no_buildings(tmp_path):
    with pytest.raises(SceneError, match="no CityGML bldg:Building"):
        read_citygml(_write(tmp_path, '<?xml version="1.0"?><a xmlns="http://www.opengis.net/citygml/2.0"/>'))


# --------------------------------------------------------------------------- writer and round trip

def _fake_bake(model, page_size: int = 256):
    """What the writer needs of a bake (scene, settings, facades, layout, atlas_facades): every
    wall and roof facade packed into atlas pages, no photos."""
    scene = types.SimpleNamespace(buildings=model.buildings, source_model=model)
    facades = extract_facades(model.buildings, 0.25)
    baked = [f.id for f in facades if f.kind != "floor"]
    layout = pack_charts(np.array([facades[i].size for i in baked]), page_size=page_size)
    return types.SimpleNamespace(scene=scene, facades=facades, layout=layout, atlas_facades=baked,
                                 settings=BakeSettings(theme="facades"))


def _xpath_read(path: Path, version: str) -> tuple[dict, dict]:
    """The independent reader: ([(polygon id, [(ring id, (n, 3) float64 as written)])] in document
    order, {polygon id: (image, [(ring id, (n, 2) float64)])} of the theme's textures), plain lxml
    XPath."""
    ns = {"gml": GML[version], "app": f"http://www.opengis.net/citygml/appearance/{version}",
          "core": f"http://www.opengis.net/citygml/{version}"}
    gid = f"{{{GML[version]}}}id"
    tree = etree.parse(str(path))
    polygons = []
    for poly in tree.xpath("//gml:Polygon", namespaces=ns):
        rings = []
        for ring in poly.xpath("gml:exterior/gml:LinearRing | gml:interior/gml:LinearRing", namespaces=ns):
            text = " ".join(ring.xpath("gml:posList/text() | gml:pos/text()", namespaces=ns))
            rings.append((ring.get(gid), np.array(text.split(), float).reshape(-1, 3)))
        polygons.append((poly.get(gid), rings))
    textures = {}
    for tex in tree.xpath("//app:Appearance[app:theme='facades']//app:ParameterizedTexture", namespaces=ns):
        image = tex.xpath("string(app:imageURI)", namespaces=ns)
        if version == "3.0":
            for assoc in tex.xpath("app:textureParameterization/app:TextureAssociation", namespaces=ns):
                target = assoc.xpath("string(app:target)", namespaces=ns)
                lists = assoc.xpath(".//app:TexCoordList", namespaces=ns)[0]
                coords = lists.xpath("app:textureCoordinates/text()", namespaces=ns)
                rings = lists.xpath("app:ring/text()", namespaces=ns)
                textures[target[1:]] = (image, [(r[1:], np.array(c.split(), float).reshape(-1, 2))
                                                for r, c in zip(rings, coords)])
        else:
            for target in tex.xpath("app:target", namespaces=ns):
                textures[target.get("uri")[1:]] = (image, [
                    (tc.get("ring")[1:], np.array(tc.text.split(), float).reshape(-1, 2))
                    for tc in target.xpath("app:TexCoordList/app:textureCoordinates", namespaces=ns)])
    return polygons, textures


def test_round_trip_keeps_surfaces_ids_geometry_and_texture_coordinates(tmp_path, version):
    src = _write(tmp_path, document(version))
    model = read_citygml(src)
    result = _fake_bake(model)
    out = tmp_path / "out"
    out.mkdir()
    assert write_citygml(result, out) == "model.gml"
    written = out / "model.gml"

    # 1. our reader: the same buildings, surfaces (ids, semantics) and geometry, bit for bit
    again = read_citygml(written)
    assert [b.object_id for b in again.buildings] == [b.object_id for b in model.buildings]
    for a, b in zip(model.buildings, again.buildings):
        assert a.surfaces == b.surfaces and a.attributes == b.attributes
        assert np.array_equal(a.vertices, b.vertices) and np.array_equal(a.faces, b.faces)

    # 2. the independent reader: every surface is a gml:Polygon with its id (those without one in the
    #    input got the reader's id), its rings' coordinates as in the input
    polys_in, _ = _xpath_read(src, version)
    polys_out, textures = _xpath_read(written, version)
    rings_of = dict(polys_out)
    ids = {s.id for b in model.buildings for s in b.surfaces}
    assert ids <= {pid for pid, _ in polys_out}
    assert None not in [pid for pid, _ in polys_out]           # every polygon of the buildings has an id now
    assert len(polys_out) == len(polys_in)
    for (pid_in, rings_in), (pid_out, rings_out) in zip(polys_in, polys_out):
        assert pid_in in (None, pid_out)
        assert [np.array_equal(a[1], b[1]) for a, b in zip(rings_in, rings_out)] == [True] * len(rings_in)

    # 3. texture coordinates: one target per textured polygon, one list per ring (its id), one pair per
    #    ring point as written; values = the facade's frame at the ring's points (computed here)
    tx = polygon_texcoords(_fake_bake(again))
    assert set(textures) == set(tx)
    chart = {fid: c for c, fid in enumerate(result.atlas_facades)}
    facade_of = {}                                    # (building, triangle) -> facade
    for f in result.facades:
        for t in f.triangles.tolist():
            facade_of[(f.building, t)] = f
    seen = set()
    for bi, b in enumerate(again.buildings):
        for p, s in enumerate(b.surfaces):
            if s.id not in textures or s.id in seen:     # a party wall: textured by its first building
                continue
            seen.add(s.id)
            image, rings = textures[s.id]
            f = facade_of[(bi, int(np.flatnonzero(b.face_surface == p)[0]))]
            c = chart[f.id]
            page = int(result.layout.page[c])
            assert image == f"atlas_{page}.png"
            w, h = result.layout.page_sizes[page]
            assert [rid for rid, _ in rings] == [rid for rid, _ in rings_of[s.id]]
            for (rid, uv), (_, xyz) in zip(rings, rings_of[s.id]):
                assert uv.shape == (len(xyz), 2)
                texel = f.world_to_texel(xyz) + [result.layout.x[c], result.layout.y[c]]
                assert np.allclose(uv, np.column_stack([texel[:, 0] / w, 1 - texel[:, 1] / h]), atol=1e-9, rtol=0)
            np.testing.assert_allclose(np.vstack([uv for _, uv in rings]),
                                       np.vstack([uv for _, uv in tx[s.id][1]]), atol=1e-9, rtol=0)
    assert "b1_south" in textures and [r for r, _ in textures["b1_south"][1]] == ["b1_south_r", "b1_window"]
    assert "b2_poly1" in textures and textures["b2_poly1"][1][0][0] == "b2_poly1_ring0"

    # 4. every other byte as in the input: take out the inserted ids and the appearance member
    text = written.read_text(encoding="utf-8")
    member = "core:appearanceMember" if version == "3.0" else "app:appearanceMember"
    text, n = re.subn(rf"<{member} .*?</{member}>\n", "", text, flags=re.DOTALL)
    assert n == 1
    inserted = set(model.document.generated_polygon_ids.values()) | {
        f"{s.id}_ring{j}" for b in model.buildings for s in b.surfaces for j in range(4)}
    text = re.sub(r' gml:id="([^"]*)"', lambda m: "" if m.group(1) in inserted else m.group(0), text)
    assert text == src.read_text(encoding="utf-8")


def test_writer_refuses_a_changed_input_and_a_mesh_scene(tmp_path):
    src = _write(tmp_path, document("2.0"))
    model = read_citygml(src)
    result = _fake_bake(model)
    os.utime(src, ns=(model.document.mtime_ns + 10**9, model.document.mtime_ns + 10**9))
    with pytest.raises(OutputError, match="changed since it was read"):
        write_citygml(result, tmp_path)
    result.scene.source_model = None
    with pytest.raises(OutputError, match="read from CityGML"):
        write_citygml(result, tmp_path)


SCHEMAS = os.environ.get("FXTEX_CITYGML_SCHEMAS")


@pytest.mark.skipif(not SCHEMAS, reason="FXTEX_CITYGML_SCHEMAS (a folder with citygml/<version>/*.xsd, gml/, "
                                        "xlink/, xAL, as citygml4j ships them) not set: the OGC schemas are not "
                                        "shipped with fxtex")
def test_output_is_schema_valid(tmp_path, version):
    mods = {"building": f"http://www.opengis.net/citygml/building/{version}",
            "appearance": f"http://www.opengis.net/citygml/appearance/{version}",
            "generics": f"http://www.opengis.net/citygml/generics/{version}"}
    if version == "3.0":
        mods["construction"] = "http://www.opengis.net/citygml/construction/3.0"
    base = Path(SCHEMAS) / "citygml" / version
    imports = "".join(f'<xs:import namespace="{ns}" schemaLocation="{(base / f"{m}.xsd").as_uri()}"/>'
                      for m, ns in mods.items())
    wrapper = (f'<xs:schema xmlns:xs="http://www.w3.org/2001/XMLSchema" targetNamespace="urn:fxtex:test">'
               f"{imports}</xs:schema>")
    schema = etree.XMLSchema(etree.fromstring(wrapper.encode(), base_url=base.as_uri() + "/"))
    src = _write(tmp_path, document(version))
    assert schema.validate(etree.parse(str(src))), schema.error_log
    out = tmp_path / "out"
    out.mkdir()
    write_citygml(_fake_bake(read_citygml(src)), out)
    assert schema.validate(etree.parse(str(out / "model.gml"))), schema.error_log


# --------------------------------------------------------------------------- the synthetic city as CityGML

def test_synthetic_city_as_citygml_bakes_the_same_textures_as_obj(tmp_path, gl):
    """Done-when (issue 13): the same synthetic city as OBJ and as CityGML 2.0 gives the same
    textures, texel for texel; the CityGML bake writes model.gml, textured."""
    from fxtex.pipeline import bake
    from fxtex.scene.load import load_scene
    from fxtex.synth import SynthSpec, write_synthetic_scene
    from fxtex.synth.citygml_files import CITYGML_FILE

    spec = SynthSpec(n_buildings=4, width=320, height=240, gsd_m=0.25, truth_texel_m=0.05, photos_per_direction=1, seed=5)
    root = tmp_path / "scene"
    write_synthetic_scene(root, spec, model_format="citygml")      # fxtex synth --model-format citygml
    toml = (root / "scene.toml").read_text()
    assert f'path = "{CITYGML_FILE}"' in toml
    obj_scene = root / "scene_obj.toml"                             # the same city, as buildings.obj
    obj_scene.write_text(toml.replace(f'path = "{CITYGML_FILE}"', 'path = "buildings.obj"'))
    gml_scene = root
    a, b = load_scene(obj_scene), load_scene(gml_scene)
    assert b.source_model.format == "CityGML" and b.crs == "EPSG:25832"
    assert [x.name for x in a.buildings] == [x.object_id for x in b.buildings]
    ra = bake(a, gl=gl)
    rb = bake(b, out=tmp_path / "out", gl=gl)
    assert ra.atlas_facades == rb.atlas_facades and len(ra.atlas_facades) > 20
    for fid in ra.atlas_facades:
        assert np.array_equal(ra.textures[fid].rgba, rb.textures[fid].rgba), fid

    # the CityGML written: same buildings read back, every wall and roof polygon textured
    out = read_citygml(tmp_path / "out" / "model.gml")
    assert [s for x in out.buildings for s in x.surfaces] == [s for x in b.buildings for s in x.surfaces]
    ns = {"app": "http://www.opengis.net/citygml/appearance/2.0"}
    tree = etree.parse(str(tmp_path / "out" / "model.gml"))
    targets = tree.xpath("//app:Appearance[app:theme='fxtex']//app:target/@uri", namespaces=ns)
    walls_roofs = [s.id for x in b.buildings for s in x.surfaces if s.semantic in ("WallSurface", "RoofSurface")]
    assert sorted(t[1:] for t in targets) == sorted(walls_roofs)


def test_writer_uses_the_files_prefixes_and_reads_gzip(tmp_path):
    """A file whose GML prefix is "g" (and gzip compressed) gets g:id attributes; model.gml is plain."""
    text = document("2.0").replace("gml:", "g:").replace("xmlns:gml=", "xmlns:g=")
    src = tmp_path / "city.gml.gz"
    src.write_bytes(gzip.compress(text.encode()))
    model = read_citygml(src)
    out = tmp_path / "out"
    out.mkdir()
    write_citygml(_fake_bake(model), out)
    written = (out / "model.gml").read_text(encoding="utf-8")
    assert '<g:Polygon g:id="b2_poly1"><g:exterior><g:LinearRing g:id="b2_poly1_ring0">' in written
    assert "<app:theme>facades</app:theme>" in written
    again = read_citygml(out / "model.gml")
    assert [s for b in again.buildings for s in b.surfaces] == [s for b in model.buildings for s in b.surfaces]
