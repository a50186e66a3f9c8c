"""CityJSON in and out (issue 13): polygons with holes, format sniffing, the reader on the real
samples and on 1.0 / CityJSONSeq / bad input, semantic facade kinds, the writer (schema-valid
CityJSON 2.0, input kept, texture coordinates the OBJ's), fxtex info, synth's CityJSON city."""
from __future__ import annotations

import copy
import gzip
import json
import shutil
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from fxtex.errors import SceneError
from fxtex.scene.building import Building, SourceSurface
from fxtex.scene.facades import extract_facades
from fxtex.scene.formats.cityjson import read_cityjson
from fxtex.scene.formats.citymodel import epsg_from_reference
from fxtex.scene.formats.mesh import read_model, sniff_format
from fxtex.scene.formats.polygons import non_planarity, triangulate_polygons
from fxtex.settings import BakeSettings
from fxtex.stages.atlas import pack_charts

DATA = Path(__file__).resolve().parent.parent.parent / "shared" / "data" / "citymodels"
ZURICH = DATA / "zurich_lod2.city.json"
ROTTERDAM = DATA / "rotterdam_textured.city.json"
DENHAAG = DATA / "denhaag_solids.city.json"
SCHEMAS = DATA / "schemas-2.0"
SAMPLES = [ZURICH, ROTTERDAM, DENHAAG]

needs_data = pytest.mark.skipif(not ZURICH.is_file(), reason="shared/data/citymodels not present")


def _tri_area(V, tri):
    a = V[tri[:, 0]]
    return 0.5 * np.linalg.norm(np.cross(V[tri[:, 1]] - a, V[tri[:, 2]] - a), axis=1)


# ------------------------------------------------------------------------------------------ polygons

def test_polygon_with_hole_triangulated_around_it_and_wound_like_its_exterior():
    # a 10 x 10 m wall (vertical, at large coordinates) with a 2 x 3 m window hole, and a concave L
    o = np.array([2.6e6, 1.2e6, 400.0])
    wall = np.array([[0, 0, 0], [10, 0, 0], [10, 0, 10], [0, 0, 10],
                     [2, 0, 2], [2, 0, 5], [4, 0, 5], [4, 0, 2]], float) + o
    L = np.array([[0, 0, 0], [6, 0, 0], [6, 3, 0], [3, 3, 0], [3, 6, 0], [0, 6, 0]], float) + o + [20, 0, 0]
    V = np.vstack([wall, L])
    corners = np.r_[np.arange(8), 8 + np.arange(6)]
    tri, poly, degenerate = triangulate_polygons(V, corners, [4, 4, 6], [2, 1])
    area = _tri_area(V, tri)
    assert not degenerate.any()
    assert np.isclose(area[poly == 0].sum(), 100.0 - 6.0) and np.isclose(area[poly == 1].sum(), 27.0)
    # no triangle inside the hole: the hole's centre is in none of them
    c = V[tri[poly == 0]].mean(axis=1)
    assert not ((c[:, 0] - o[0] > 2) & (c[:, 0] - o[0] < 4) & (c[:, 2] - o[2] > 2) & (c[:, 2] - o[2] < 5)).any()
    # every triangle wound like its exterior ring (normal -y for the wall, +z for the L)
    n = np.cross(V[tri[:, 1]] - V[tri[:, 0]], V[tri[:, 2]] - V[tri[:, 0]])
    assert (n[poly == 0, 1] < 0).all() and (n[poly == 1, 2] > 0).all()
    assert set(np.unique(tri[poly == 0])) == set(range(8))        # the hole's corners are used


def test_rings_of_fewer_than_three_points_and_bad_indices_are_errors():
    V = np.eye(3)
    with pytest.raises(SceneError, match="obj 7: interior ring 1 has 2 points"):
        triangulate_polygons(V, [0, 1, 2, 0, 1], [3, 2], [2], describe=lambda p: "obj 7")
    with pytest.raises(SceneError, match="vertex index 5 out of range"):
        triangulate_polygons(V, [0, 1, 5], [3], [1])


def test_non_planarity_is_the_largest_distance_to_the_least_squares_plane():
    # a square with one corner lifted by d: the plane through the mean tilts, distances d/4
    d = 0.08
    V = np.array([[0, 0, 0], [10, 0, 0], [10, 10, d], [0, 10, 0]], float) + [4e5, 5e6, 30]
    got = non_planarity(V, [0, 1, 2, 3], [4], [1])
    assert np.isclose(got[0], d / 4, rtol=1e-3)
    assert non_planarity(V[[0, 1, 3]], [0, 1, 2], [3], [1])[0] < 1e-9


# ------------------------------------------------------------------------------------------ sniffing

def test_the_reader_is_chosen_by_content_not_only_by_extension(tmp_path):
    doc = {"type": "CityJSON", "version": "2.0", "transform": {"scale": [1, 1, 1], "translate": [0, 0, 0]},
           "CityObjects": {}, "vertices": []}
    (tmp_path / "model.json").write_text(json.dumps(doc))
    (tmp_path / "model.txt").write_text(json.dumps(doc))
    (tmp_path / "m.gz").write_bytes(gzip.compress(json.dumps(doc).encode()))
    seq = json.dumps(doc) + "\n" + json.dumps({"type": "CityJSONFeature", "id": "a", "CityObjects": {}, "vertices": []})
    (tmp_path / "seq.json").write_text(seq)
    (tmp_path / "a.xml").write_text('<?xml version="1.0"?><core:CityModel xmlns:core="http://www.opengis.net/citygml/2.0"/>')
    (tmp_path / "b.gml").write_text('<?xml version="1.0"?><root xmlns="urn:other"/>')
    (tmp_path / "c.obj").write_text("v 0 0 0\n")
    assert sniff_format(tmp_path / "model.json") == "cityjson"
    assert sniff_format(tmp_path / "model.txt") == "cityjson"
    assert sniff_format(tmp_path / "m.gz") == "cityjson"
    assert sniff_format(tmp_path / "seq.json") == "cityjsonseq"
    assert sniff_format(tmp_path / "a.xml") == "citygml"
    assert sniff_format(tmp_path / "c.obj") == "obj"
    with pytest.raises(SceneError, match="without a CityGML namespace"):
        sniff_format(tmp_path / "b.gml")


def test_epsg_from_the_references_city_models_write():
    assert epsg_from_reference("https://www.opengis.net/def/crs/EPSG/0/7415", "x") == "EPSG:7415"
    assert epsg_from_reference("urn:ogc:def:crs:EPSG::2056", "x") == "EPSG:2056"
    assert epsg_from_reference("urn:ogc:def:crs,crs:EPSG::28992,crs:EPSG::5109", "x") == "EPSG:28992"
    assert epsg_from_reference(None, "x") is None
    with pytest.raises(SceneError, match="f.json:1: metadata.referenceSystem: unknown CRS"):
        epsg_from_reference("my own datum", "f.json:1: metadata.referenceSystem")


# ------------------------------------------------------------------------------------------ reader

@needs_data
def test_real_samples_read_with_ids_attributes_semantics_and_crs():
    bz, mz = read_model(ZURICH)
    assert mz.format == "CityJSON" and mz.version == "1.1" and mz.crs == "EPSG:2056"
    doc = json.loads(ZURICH.read_text())
    parts = [k for k, o in doc["CityObjects"].items() if o.get("geometry")]
    assert [b.object_id for b in bz] == parts and len(bz) == 161
    s = mz.summary()
    assert s["objects_by_type"] == {"Building": 49, "BuildingPart": 161}
    assert s["surfaces_by_semantic"] == {"GroundSurface": 55, "RoofSurface": 644, "WallSurface": 1340}
    assert s["holes"] == 4 and 0 < s["non_planarity_max_m"] < 0.01 and s["lods_found"] == {"2": 161}
    b = bz[0]
    assert b.attributes == doc["CityObjects"][b.object_id]["attributes"]
    assert b.surfaces[0] == SourceSurface("0/0", "WallSurface") and len(b.face_surface) == len(b.faces)
    # world coordinates: vertex * scale + translate, float64
    t = doc["transform"]
    i = int(doc["CityObjects"][b.object_id]["geometry"][0]["boundaries"][0][0][0])
    expect = np.array(doc["vertices"][i], np.float64) * np.array(t["scale"]) + np.array(t["translate"])
    assert (b.vertices == expect).all(axis=1).any()
    bd, md = read_model(DENHAAG)                                      # Solids: shell paths
    assert bd[0].surfaces[0].id == "0/0/0" and md.crs is None
    assert {s.semantic for b in bd for s in b.surfaces} == {"WallSurface", "RoofSurface", "GroundSurface"}


@needs_data
def test_semantic_types_decide_the_facade_kind_and_regions_never_cross_them():
    buildings, _ = read_model(ROTTERDAM)
    facades = extract_facades(buildings, 0.2)
    kind_of = {"WallSurface": "wall", "RoofSurface": "roof", "GroundSurface": "floor"}
    for f in facades:
        b = buildings[f.building]
        sems = {b.surfaces[s].semantic for s in b.face_surface[f.triangles].tolist()}
        assert len(sems) == 1 and kind_of[sems.pop()] == f.kind
    # every source polygon lies in one facade (its texture coordinates are one chart's)
    for bi, b in enumerate(buildings):
        owner = np.full(len(b.faces), -1)
        for f in facades:
            if f.building == bi:
                owner[f.triangles] = f.id
        for s in np.unique(b.face_surface):
            assert len(np.unique(owner[b.face_surface == s])) == 1
    # two coplanar, adjacent polygons: one facade as plain mesh, two when their types differ
    V = np.array([[0, 0, 0], [5, 0, 0], [10, 0, 0], [10, 0, 4], [5, 0, 4], [0, 0, 4]], float)
    F = np.array([[0, 1, 4], [0, 4, 5], [1, 2, 3], [1, 3, 4]])
    plain = Building("b", V, F)
    typed = Building("b", V, F, surfaces=(SourceSurface("0/0", "WallSurface"), SourceSurface("0/1", "RoofSurface")),
                     face_surface=np.array([0, 0, 1, 1]))
    assert len(extract_facades([plain], 0.5)) == 1
    kinds = sorted(f.kind for f in extract_facades([typed], 0.5))
    assert kinds == ["roof", "wall"]                # the type decides, whatever the normal says


def _v10_doc():
    """A small CityJSON 1.0 file: no transform, numeric lod, URN CRS, extra metadata, a hole."""
    V = [[0.5, 0.25, 0.0], [10.5, 0.25, 0.0], [10.5, 0.25, 8.0], [0.5, 0.25, 8.0],
         [2.5, 0.25, 2.0], [2.5, 0.25, 4.0], [4.5, 0.25, 4.0], [4.5, 0.25, 2.0], [10.5, 8.25, 0.0], [10.5, 8.25, 8.0]]
    V = [[x + 84000.0, y + 446000.0, z] for x, y, z in V]
    return {"type": "CityJSON", "version": "1.0",
            "metadata": {"referenceSystem": "urn:ogc:def:crs:EPSG::7415", "datasetTitle": "tiny"},
            "CityObjects": {"b1": {"type": "Building", "attributes": {"name": "one"},
                                   "geometry": [{"type": "MultiSurface", "lod": 1, "boundaries": [[[0, 1, 2, 3]]]},
                                                {"type": "MultiSurface", "lod": 2,
                                                 "boundaries": [[[0, 1, 2, 3], [4, 5, 6, 7]], [[1, 8, 9, 2]]],
                                                 "semantics": {"surfaces": [{"type": "WallSurface"}],
                                                               "values": [0, 0]}}]}},
            "vertices": V}


def test_cityjson_1_0_without_transform_and_lod_choice(tmp_path):
    p = tmp_path / "v10.json"
    p.write_text(json.dumps(_v10_doc()))
    m = read_cityjson(p)
    assert m.crs == "EPSG:7415" and m.stats["lods_used"] == {"2": 1} and m.stats["holes"] == 1
    (b,) = m.buildings
    assert [s.id for s in b.surfaces] == ["1/0", "1/1"] and b.vertices[0].tolist() == [84000.5, 446000.25, 0.0]
    m1 = read_cityjson(p, lod="1")
    assert [s.id for s in m1.buildings[0].surfaces] == ["0/0"]
    with pytest.raises(SceneError, match="no geometry of LOD 2.2 .*LODs found: 1, 2"):
        read_cityjson(p, lod="2.2")


@needs_data
def test_cityjsonseq_reads_as_the_same_buildings(tmp_path):
    doc = json.loads(DENHAAG.read_text())
    seq = _to_seq(doc)
    p = tmp_path / "dh.city.jsonl"
    p.write_text(seq)
    assert sniff_format(p) == "cityjsonseq"
    a, _ = read_model(DENHAAG)
    b, mb = read_model(p)
    assert mb.format == "CityJSONSeq"
    assert sorted(x.object_id for x in a) == sorted(x.object_id for x in b)
    by_id = {x.object_id: x for x in b}
    for x in a:
        y = by_id[x.object_id]
        assert np.array_equal(x.vertices, y.vertices) and np.array_equal(x.faces, y.faces)
        assert x.surfaces == y.surfaces


def _to_seq(doc: dict) -> str:
    """A CityJSONSeq of a CityJSON document: one feature per top-level object and its children."""
    head = {k: v for k, v in doc.items() if k not in ("CityObjects", "vertices", "appearance")}
    head["CityObjects"], head["vertices"] = {}, []
    lines = [json.dumps(head)]
    for oid, obj in doc["CityObjects"].items():
        if obj.get("parents"):
            continue
        ids = [oid] + list(obj.get("children", []))
        objs = copy.deepcopy({i: doc["CityObjects"][i] for i in ids})
        used = sorted({v for o in objs.values() for g in o.get("geometry", []) for v in _flat(g["boundaries"])})
        remap = {v: k for k, v in enumerate(used)}
        for o in objs.values():
            for g in o.get("geometry", []):
                g["boundaries"] = _remap(g["boundaries"], remap)
                g.pop("material", None)
        lines.append(json.dumps({"type": "CityJSONFeature", "id": oid, "CityObjects": objs,
                                 "vertices": [doc["vertices"][v] for v in used]}))
    return "\n".join(lines) + "\n"


def _flat(x):
    if isinstance(x, list):
        for y in x:
            yield from _flat(y)
    else:
        yield x


def _remap(x, m):
    return [_remap(y, m) for y in x] if isinstance(x, list) else m[x]


@pytest.mark.parametrize("edit, message", [
    (lambda t: t.replace('"CityObjects"', '"CityObjects" ,,', 1), r"t\.json:\d+: broken JSON"),
    (lambda t: t.replace("[[[0, 1, 2, 3], [4, 5, 6, 7]]", "[[[0, 1, 2, 3], [4, 5]]", 1),
     r"CityObject 'b1' geometry 1 surface 1/0: interior ring 1 has 2 points"),
    (lambda t: t.replace("[[1, 8, 9, 2]]", "[[1, 8, 99, 2]]", 1),
     r"CityObject 'b1' geometry 1 surface 1/1: vertex index 99 out of range \(10 vertices\)"),
    (lambda t: t.replace("[[1, 8, 9, 2]]", "[[1, 8, 9.5, 2]]", 1),
     r"CityObject 'b1' geometry 1 surface 1/1: vertex index 9.5 is not a whole number"),
    (lambda t: t.replace('"type": "MultiSurface", "lod": 2', '"type": "MultiBlob", "lod": 2', 1),
     r"CityObject 'b1' geometry 1: unknown geometry type 'MultiBlob'"),
    (lambda t: t.replace('"values": [0, 0]', '"values": [0, 3]', 1),
     r"CityObject 'b1' geometry 1 surface 1/1: semantics value 3 out of range"),
    (lambda t: t.replace('"version": "1.0"', '"version": "3.1"', 1), r"t\.json:1: CityJSON version '3.1'"),
])
def test_bad_cityjson_names_the_file_and_the_object_at_fault(tmp_path, edit, message):
    p = tmp_path / "t.json"
    p.write_text(edit(json.dumps(_v10_doc())))
    with pytest.raises(SceneError, match=message):
        read_model(p)


def test_bad_cityjson_exits_2_and_writes_nothing(tmp_path, capsys):
    from fxtex.cli import main

    p = tmp_path / "t.city.json"
    p.write_text(json.dumps(_v10_doc()).replace("[[1, 8, 9, 2]]", "[[1, 8]]", 1))
    assert main(["info", str(p)]) == 2
    err = capsys.readouterr().err
    assert "t.city.json" in err and "CityObject 'b1'" in err and "2 points" in err
    assert sorted(x.name for x in tmp_path.iterdir()) == ["t.city.json"]


# ------------------------------------------------------------------------------------------ writer

def _fake_result(model, texel: float = 0.5, **settings):
    """What write_cityjson needs of a BakeResult: scene (buildings, source model), settings,
    facades, layout and the baked facades (walls and roofs), no photos."""
    scene = SimpleNamespace(buildings=model.buildings, source_model=model, crs=model.crs)
    facades = extract_facades(model.buildings, texel)
    targets = [f for f in facades if f.kind != "floor"]
    layout = pack_charts(np.array([f.size for f in targets]), page_size=512)
    return SimpleNamespace(scene=scene, settings=BakeSettings(texel_size=texel, **settings), facades=facades,
                           layout=layout, atlas_facades=[f.id for f in targets])


def schema_errors(doc: dict) -> list[str]:
    """Errors of a CityJSON 2.0 document against shared/data's 2.0 schemas (jsonschema): the
    document with its CityObjects against cityjson.schema.json, each CityObject against the
    cityobjects.schema.json definition its "type" names (what the root's oneOf picks: checking
    that oneOf over 30 types for every object takes jsonschema minutes on Zurich)."""
    jsonschema = pytest.importorskip("jsonschema")
    from referencing import Registry, Resource
    from referencing.jsonschema import DRAFT7

    resources = []
    for f in SCHEMAS.glob("*.json"):
        s = json.loads(f.read_text())
        r = Resource.from_contents(s, default_specification=DRAFT7)
        resources += [(s["$id"], r), (f.name, r)]
    registry = Registry().with_resources(resources)
    main = json.loads((SCHEMAS / "cityjson.schema.json").read_text())
    base = main["$id"].rsplit("/", 1)[0]
    errors = [f"root {list(e.path)[:4]}: {e.message[:150]}" for e in
              jsonschema.Draft7Validator(main, registry=registry).iter_errors(dict(doc, CityObjects={}))]
    if not isinstance(doc.get("CityObjects"), dict):
        return errors + ["no CityObjects"]
    known = {r["$ref"].rsplit("/", 1)[1] for r in main["properties"]["CityObjects"]["additionalProperties"]["oneOf"]}
    validators: dict = {}
    for oid, o in doc["CityObjects"].items():
        kind = o.get("type", "") if isinstance(o, dict) else ""
        kind = "ExtensionObject" if kind.startswith("+") else kind
        if kind not in known:
            errors.append(f"{oid}: unknown CityObject type {kind!r}")
            continue
        v = validators.get(kind) or validators.setdefault(kind, jsonschema.Draft7Validator(
            {"$ref": f"{base}/cityobjects.schema.json#/{kind}"}, registry=registry))
        errors += [f"{oid} {list(e.path)[:6]}: {e.message[:150]}" for e in v.iter_errors(o)]
    return errors


@needs_data
@pytest.mark.parametrize("sample", SAMPLES, ids=lambda p: p.stem)
def test_written_cityjson_is_valid_2_0_with_the_input_kept(tmp_path, sample):
    from fxtex.output.cityjson import write_cityjson

    model = read_cityjson(sample)
    result = _fake_result(model)
    name = write_cityjson(result, tmp_path)
    assert name == "model.city.json"
    out = json.loads((tmp_path / name).read_text())
    assert schema_errors(out) == []
    src = json.loads(sample.read_text())
    assert out["version"] == "2.0" and out["vertices"] == src["vertices"] and out["transform"] == src["transform"]
    assert out.get("metadata") == src.get("metadata")
    assert list(out["CityObjects"]) == list(src["CityObjects"])
    for oid, o in src["CityObjects"].items():
        w = out["CityObjects"][oid]
        assert {k: v for k, v in w.items() if k != "geometry"} == {k: v for k, v in o.items() if k != "geometry"}
        for g, h in zip(o.get("geometry", []), w.get("geometry", [])):
            assert {k: v for k, v in h.items() if k != "texture"} == {k: v for k, v in g.items() if k != "texture"}
            for theme, t in (g.get("texture") or {}).items():
                assert h["texture"][theme] == t                       # the input's themes as they were
    app, src_app = out["appearance"], src.get("appearance", {})
    n_src = len(src_app.get("textures", []))
    assert app["textures"][:n_src] == src_app.get("textures", [])
    assert app["textures"][n_src:] == [{"type": "PNG", "image": f"atlas_{k}.png", "textureType": "specific"}
                                       for k in range(len(result.layout.page_sizes))]
    assert app["vertices-texture"][:len(src_app.get("vertices-texture", []))] == src_app.get("vertices-texture", [])
    assert app.get("materials") == src_app.get("materials")
    textured = [g for o in out["CityObjects"].values() for g in o.get("geometry", []) if "fxtex" in g.get("texture", {})]
    assert len(textured) == len(model.buildings)
    if sample == ROTTERDAM:
        assert all("rgbTexture" in g["texture"] for g in textured)     # the existing theme beside ours


@needs_data
def test_texture_coordinates_are_the_objs(tmp_path):
    """Every textured ring corner's (u, v) equals the OBJ export's for that vertex of the facade."""
    from fxtex.output.cityjson import write_cityjson
    from fxtex.output.export import facade_pieces
    from fxtex.output.texcoords import SurfaceTexcoords, bottom_up_uv

    model = read_cityjson(ROTTERDAM)
    result = _fake_result(model, theme="mine")
    write_cityjson(result, tmp_path)
    out = json.loads((tmp_path / "model.city.json").read_text())
    vt = np.array(out["appearance"]["vertices-texture"])
    n_src = len(json.loads(ROTTERDAM.read_text())["appearance"]["textures"])
    obj_uv = {}
    for p in facade_pieces(result):
        if p.texel is not None:
            uv = bottom_up_uv(p.texel, result.layout.page_sizes[p.page])
            V = result.scene.buildings[p.building].vertices
            for v, t in zip(p.vertices.tolist(), uv):
                obj_uv[(p.facade, tuple(V[v]))] = (p.page, t)
    doc = model.document
    tx = SurfaceTexcoords(result)
    V = doc.world_vertices(0)
    checked = 0
    for bi, b in enumerate(model.buildings):
        geom = out["CityObjects"][b.object_id]["geometry"][doc.chosen[(0, b.object_id)]]
        for s, (surface, values) in enumerate(zip(geom["boundaries"], geom["texture"]["mine"]["values"])):
            fid = int(tx.surface_facades(bi)[s])
            for ring, val in zip(surface, values):
                if val == [None]:
                    assert tx.facade_page(fid) < 0
                    continue
                for corner, k in zip(ring, val[1:]):
                    page, t = obj_uv[(fid, tuple(V[corner]))]
                    assert val[0] == n_src + page and np.allclose(vt[k], t, atol=1e-9)
                    checked += 1
    assert checked > 500


def test_cityjson_1_0_upgraded_to_2_0(tmp_path):
    from fxtex.output.cityjson import write_cityjson

    p = tmp_path / "v10.json"
    p.write_text(json.dumps(_v10_doc()))
    model = read_cityjson(p)
    write_cityjson(_fake_result(model), tmp_path)
    out = json.loads((tmp_path / "model.city.json").read_text())
    if SCHEMAS.is_dir():
        assert schema_errors(out) == []
    assert out["version"] == "2.0" and out["transform"]["scale"] == [0.001] * 3
    assert out["metadata"] == {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/7415"}
    assert out["+metadata-extended"] == {"datasetTitle": "tiny"}
    assert [g["lod"] for g in out["CityObjects"]["b1"]["geometry"]] == ["1", "2"]
    # the quantised vertices are the input's to the millimetre
    V = np.array(out["vertices"]) * 0.001 + np.array(out["transform"]["translate"])
    assert np.abs(V - np.array(_v10_doc()["vertices"])).max() <= 0.0005 + 1e-9
    values = out["CityObjects"]["b1"]["geometry"][1]["texture"]["fxtex"]["values"]
    assert len(values) == 2 and len(values[0]) == 2 and len(values[0][1]) == 5     # the hole's ring: 4 corners


@needs_data
def test_cityjsonseq_written_back_as_a_sequence(tmp_path):
    from fxtex.output.cityjson import write_cityjson

    p = tmp_path / "dh.city.jsonl"
    p.write_text(_to_seq(json.loads(DENHAAG.read_text())))
    model = read_model(p)[1]
    (tmp_path / "o").mkdir()
    assert write_cityjson(_fake_result(model), tmp_path / "o") == "model.city.jsonl"
    lines = (tmp_path / "o" / "model.city.jsonl").read_text().splitlines()
    src = p.read_text().splitlines()
    head = json.loads(lines[0])
    assert head["version"] == "2.0" and len(lines) == len(src)
    for a, b in zip(src[1:], lines[1:]):
        fa, fb = json.loads(a), json.loads(b)
        assert fb["vertices"] == fa["vertices"] and fb["type"] == "CityJSONFeature"
        assert fb["appearance"]["textures"][0]["image"].startswith("atlas_")
        n = len(fb["appearance"]["vertices-texture"])
        idx = [k for o in fb["CityObjects"].values() for g in o.get("geometry", [])
               for k in _flat(g.get("texture", {}).get("fxtex", {}).get("values", [])) if k is not None]
        assert idx and max(idx) < n


# ------------------------------------------------------------------------------------------ bake

def test_synthetic_city_as_obj_and_as_cityjson_bakes_to_the_same_atlas(tmp_path, gl):
    from fxtex.pipeline import bake
    from fxtex.scene.load import load_scene
    from fxtex.stages.atlas import build_pages
    from fxtex.synth import SynthSpec, write_synthetic_scene

    root = tmp_path / "s"
    write_synthetic_scene(root, SynthSpec(n_buildings=3, width=480, height=360, photos_per_direction=1, seed=5,
                                          supersample=1), model_format="cityjson")
    assert 'path = "buildings.city.json"' in (root / "scene.toml").read_text()
    (root / "obj.toml").write_text((root / "scene.toml").read_text().replace("buildings.city.json", "buildings.obj"))
    pages = []
    for toml in ("scene.toml", "obj.toml"):
        scene = load_scene(root / toml)
        r = bake(scene, BakeSettings(texel_size=scene.settings.texel_size, register=False), gl=gl)
        pages.append(build_pages(r.layout, [r.textures[f].rgba for f in r.atlas_facades]))
    assert load_scene(root / "scene.toml").source_model.format == "CityJSON"
    assert len(pages[0]) == len(pages[1]) and all(np.array_equal(a, b) for a, b in zip(*pages))


@needs_data
def test_den_haag_bakes_from_synthetic_photos_into_valid_textured_cityjson(tmp_path):
    """Done-when (issue 13): a real sample photographed by the synthetic photographer, baked by
    `fxtex bake` into OUT/model.city.json: schema-valid 2.0, ids/attributes/semantics kept,
    vertices as read, textured."""
    from fxtex.cli import main
    from fxtex.synth.citymodel_files import photograph_city_model

    info = photograph_city_model(DENHAAG, tmp_path / "scene")
    assert info["photos"] >= 4
    assert main(["bake", str(tmp_path / "scene"), "-o", str(tmp_path / "out")]) in (0, 3)
    out = json.loads((tmp_path / "out" / "model.city.json").read_text())
    assert schema_errors(out) == []
    src = json.loads(DENHAAG.read_text())
    assert out["vertices"] == src["vertices"] and list(out["CityObjects"]) == list(src["CityObjects"])
    for oid, o in src["CityObjects"].items():
        assert out["CityObjects"][oid].get("attributes") == o.get("attributes")
        for g, h in zip(o.get("geometry", []), out["CityObjects"][oid].get("geometry", [])):
            assert g["boundaries"] == h["boundaries"] and g.get("semantics") == h.get("semantics")
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["files"]["cityjson"] == "model.city.json" and report["totals"]["coverage"] > 0.5
    shutil.rmtree(tmp_path / "scene" / "images")


def test_scene_toml_lod_and_the_scene_crs_and_source_model(tmp_path):
    from scenefiles import write_scene

    from fxtex.scene.load import load_scene

    root = write_scene(tmp_path / "s")
    (root / "model.city.json").write_text(json.dumps(_v10_doc()))
    toml = (root / "scene.toml").read_text()
    (root / "scene.toml").write_text(toml.replace('path = "buildings.obj"', 'path = "model.city.json"\nlod = "1"'))
    scene = load_scene(root)
    assert scene.crs == "EPSG:7415" and scene.source_model.format == "CityJSON"
    assert [s.id for s in scene.buildings[0].surfaces] == ["0/0"]
    (root / "scene.toml").write_text(toml.replace('path = "buildings.obj"', 'path = "model.city.json"\nlod = "3"'))
    with pytest.raises(SceneError, match="model.city.json: no geometry of LOD 3"):
        load_scene(root)
    (root / "scene.toml").write_text(toml.replace('path = "buildings.obj"', 'path = "buildings.obj"\nlod = "2"'))
    with pytest.raises(SceneError, match="lod = '2' is for city models"):
        load_scene(root)
    (root / "scene.toml").write_text(toml)
    assert load_scene(root).source_model is None and load_scene(root).crs is None


@needs_data
def test_written_cityjson_keeps_the_input_bytes_it_did_not_change(tmp_path):
    """The writer splices its values into the input's text: formatting, number spelling
    ("3.030000") and the vertices' text stay the input's bytes."""
    from fxtex.output.cityjson import cityjson_text

    for sample in SAMPLES:
        src = sample.read_text()
        out = cityjson_text(_fake_result(read_cityjson(sample)))
        assert json.loads(out)["version"] == "2.0"
        a = src.index('"vertices"')
        end = json.JSONDecoder().raw_decode(src, src.index("[", a))[1]
        assert src[a:end] in out                                    # the vertices as written
        kept = set(out.splitlines())
        lines = [x for x in src.splitlines() if '"version"' not in x]
        assert sum(x in kept for x in lines) >= 0.98 * len(lines), sample.name
    out = cityjson_text(_fake_result(read_cityjson(ROTTERDAM)))
    assert '"TerrainHeight":3.030000' in out and '"rgbTexture":{"values":[[[0,0,1,2,3,4]]' in out
