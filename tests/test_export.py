"""The output folder: OBJ/MTL round trip, atlas UVs, GLB structure, report.json, atomic writes.

A BakeResult is built by hand (no GL): real facades of two buildings at a large projected origin,
one solid colour per chart, texels supplied by three photos with a few holes."""
import dataclasses
import json
import os
import socket
import struct

import numpy as np
import pytest
from buildings import box, flip_some, gable_house
from PIL import Image

from fxtex.camera import Calibration, ExteriorOrientation
from fxtex.errors import OutputError
from fxtex.output import encode, export
from fxtex.output.export import write_output
from fxtex.pipeline import BakeResult, PhotoReport, texel_mask
from fxtex.scene.facades import extract_facades, orient_faces
from fxtex.scene.formats.mesh import read_buildings
from fxtex.scene.load import Photo, Scene, Sensor, local_origin
from fxtex.settings import BakeSettings
from fxtex.stages.atlas import pack_charts
from fxtex.stages.mosaic import NO_PHOTO, FacadeSample, FacadeTexture

ORIGIN = (500000.123456789, 4400000.987654321, 31.7)
TEXEL = 0.5
CAL = Calibration(width=4, height=4, f=10.0)
#: per-photo (mean incidence deg, mean GSD m) for every facade
MEANS = {0: (30.0, 0.10), 1: (60.0, 0.20), 2: (45.0, 0.15)}
RANKING = [1, 0, 2]


def chart_colour(i: int) -> tuple[int, int, int]:
    return ((37 * i + 50) % 256, (91 * i + 20) % 256, (53 * i + 200) % 256)


def make_result(page_size: int = 64, keep_samples: bool = False) -> BakeResult:
    b1 = box(origin=ORIGIN, size=(10.0, 6.0, 8.0))
    b2 = gable_house(origin=(ORIGIN[0] + 17.3, ORIGIN[1] - 4.1, ORIGIN[2] + 0.25))
    buildings = [b1.building(faces=flip_some(b1.faces, 0.3, seed=2), name="block  one"),
                 b2.building(name="gable")]
    photos = [Photo(f"IMG_{k}", 0, ExteriorOrientation(np.zeros(3), np.eye(3)), np.zeros((4, 4, 3), np.uint8), CAL)
              for k in range(3)]
    scene = Scene(buildings, [Sensor("cam", CAL)], photos, local_origin(buildings), BakeSettings(texel_size=TEXEL))
    facades = extract_facades(buildings, TEXEL)
    targets = [f for f in facades if f.kind != "floor"]
    layout = pack_charts(np.array([f.size for f in targets]), page_size=page_size)
    oriented = [orient_faces(b) for b in buildings]
    textures, samples = {}, {}
    for i, f in enumerate(targets):
        mask = texel_mask(f, buildings[f.building].vertices, oriented[f.building])
        h, w = mask.shape
        source = np.full((h, w), NO_PHOTO, np.int32)
        cols = np.arange(w)[None, :].repeat(h, 0)
        source[cols < w // 3] = 0
        source[(cols >= w // 3) & (cols < 2 * w // 3)] = 1
        source[cols >= 2 * w // 3] = 2 if i else NO_PHOTO   # facade 0: photo 2 supplies nothing
        source[h // 2, :: 3] = NO_PHOTO                     # a few holes
        source[~mask] = NO_PHOTO
        rgba = np.zeros((h, w, 4), np.uint8)
        rgba[..., :3] = chart_colour(i)
        rgba[..., 3] = np.where(source != NO_PHOTO, 255, 0)
        textures[f.id] = FacadeTexture(rgba, source, mask, list(RANKING), [0.9, 0.5, 0.1])
        samples[f.id] = [FacadeSample(p, rgba, 0.5, *MEANS[p]) for p in range(3)]
    reports = [PhotoReport(f"IMG_{k}", facades_served=len(targets), facades_visible=len(targets), seconds=0.25 * k)
               for k in range(3)]
    return BakeResult(scene, scene.settings, facades, textures, layout, [f.id for f in targets], reports,
                      {"facades": 0.01, "mosaic": 0.02, "total": 0.5}, samples if keep_samples else None,
                      {fid: dict(MEANS) for fid in textures})


@pytest.fixture(scope="module")
def baked(tmp_path_factory):
    result = make_result()
    out = tmp_path_factory.mktemp("export") / "OUT"
    write_output(result, out, write_facade_pngs=True)
    return result, out


# --------------------------------------------------------------------------- OBJ


def parse_obj(path):
    """(vertices, vt, faces) with faces as (material, [v...], [vt... or None]) (0-based)."""
    v, vt, faces, mtl = [], [], [], None
    for line in path.read_text().splitlines():
        p = line.split()
        if not p:
            continue
        if p[0] == "v":
            v.append([float(x) for x in p[1:4]])
        elif p[0] == "vt":
            vt.append([float(x) for x in p[1:3]])
        elif p[0] == "usemtl":
            mtl = p[1]
        elif p[0] == "f":
            corners = [c.split("/") for c in p[1:]]
            faces.append((mtl, [int(c[0]) - 1 for c in corners],
                          [int(c[1]) - 1 for c in corners] if len(corners[0]) > 1 else None))
    return np.array(v), np.array(vt), faces


def test_obj_reads_back_with_bit_identical_vertices_at_a_large_origin(baked):
    result, out = baked
    back = read_buildings(out / "model.obj")
    assert [b.name for b in back] == ["block one", "gable"]     # whitespace runs collapse in OBJ names
    for a, b in zip(result.scene.buildings, back):
        assert a.vertices.dtype == b.vertices.dtype == np.float64
        np.testing.assert_array_equal(a.vertices.view(np.uint64), b.vertices.view(np.uint64))
        assert len(b.faces) == len(a.faces)


def test_obj_faces_are_outward_even_where_the_input_was_not(baked):
    result, out = baked
    for b, case_volume in zip(read_buildings(out / "model.obj"), (10.0 * 6.0 * 8.0, 12 * 8 * 6 + 12 * 8 * 3 / 2)):
        local = b.vertices - b.vertices.min(axis=0)
        a, c, d = (local[b.faces[:, k]] for k in range(3))
        volume = np.einsum("ij,ij->i", a, np.cross(c, d)).sum() / 6.0
        assert volume == pytest.approx(case_volume, rel=1e-9)


def test_every_face_uv_lands_inside_its_chart_on_its_page(baked):
    result, out = baked
    lay = result.layout
    targets = {f.id: f for f in result.facades}
    v, vt, faces = parse_obj(out / "model.obj")
    pages = [np.asarray(Image.open(out / f"atlas_{k}.png")) for k in range(len(lay.page_sizes))]
    n_floor = sum(len(f.triangles) for f in result.facades if f.kind == "floor")
    textured = [f for f in faces if f[2] is not None]
    assert len(textured) == sum(len(f.triangles) for f in result.facades) - n_floor
    assert sum(1 for f in faces if f[2] is None and f[0] == "untextured") == n_floor
    for mtl, vi, ti in textured:
        page = int(mtl.split("_")[1])
        W, H = lay.page_sizes[page]
        XY = np.column_stack([vt[ti, 0] * W, (1.0 - vt[ti, 1]) * H])
        inside = [c for c in range(len(lay.page)) if lay.page[c] == page
                  and (XY[:, 0] >= lay.x[c] - 1e-6).all() and (XY[:, 0] <= lay.x[c] + lay.w[c] + 1e-6).all()
                  and (XY[:, 1] >= lay.y[c] - 1e-6).all() and (XY[:, 1] <= lay.y[c] + lay.h[c] + 1e-6).all()]
        assert len(inside) >= 1, f"face {vi} on {mtl} is in no chart: {XY}"
        # the chart whose facade contains the triangle: its texel frame maps the corners to these UVs
        world = v[vi]
        match = [c for c in inside
                 if np.allclose(XY - [lay.x[c], lay.y[c]], targets[result.atlas_facades[c]].world_to_texel(world),
                                atol=1e-5)]
        assert len(match) == 1
        c = match[0]
        col, row = np.floor(XY.mean(axis=0)).astype(int)
        assert tuple(pages[page][row, col, :3]) == chart_colour(c)


def test_mtl_names_each_page_and_untextured(baked):
    result, out = baked
    text = (out / "model.mtl").read_text()
    for k in range(len(result.layout.page_sizes)):
        assert f"newmtl atlas_{k}\n" in text and f"map_Kd atlas_{k}.png\n" in text
        assert (out / f"atlas_{k}.png").is_file()
    assert "newmtl untextured" in text and "map_d" not in text
    assert (out / "model.obj").read_text().splitlines()[1] == "mtllib model.mtl"


def test_atlas_pages_are_rgba_with_alpha_where_photos_supplied(baked):
    result, out = baked
    lay = result.layout
    assert len(lay.page_sizes) > 1                   # the small page size forces several pages
    for k, (w, h) in enumerate(lay.page_sizes):
        im = Image.open(out / f"atlas_{k}.png")
        assert im.mode == "RGBA" and im.size == (w, h)
    pages = [np.asarray(Image.open(out / f"atlas_{k}.png")) for k in range(len(lay.page_sizes))]
    for c, fid in enumerate(result.atlas_facades):
        tex = result.textures[fid]
        r = pages[lay.page[c]][lay.y[c]:lay.y[c] + lay.h[c], lay.x[c]:lay.x[c] + lay.w[c]]
        np.testing.assert_array_equal(r[..., 3], tex.rgba[..., 3])


def test_facade_pngs_hold_each_facades_texture(baked):
    result, out = baked
    for fid in result.atlas_facades:
        np.testing.assert_array_equal(np.asarray(Image.open(out / "facades" / f"{fid}.png")), result.textures[fid].rgba)


# --------------------------------------------------------------------------- GLB


def read_glb(path):
    data = path.read_bytes()
    magic, version, length = struct.unpack_from("<III", data, 0)
    assert magic == 0x46546C67 and version == 2 and length == len(data)
    chunks, off = [], 12
    while off < len(data):
        n, kind = struct.unpack_from("<II", data, off)
        assert n % 4 == 0 and off % 4 == 0
        chunks.append((kind, data[off + 8:off + 8 + n]))
        off += 8 + n
    assert off == len(data)
    assert chunks[0][0] == 0x4E4F534A and chunks[1][0] == 0x004E4942
    return json.loads(chunks[0][1]), chunks[1][1]


_COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3}
_DTYPES = {5126: np.float32, 5125: np.uint32}


def accessor_data(doc, binary, i):
    acc = doc["accessors"][i]
    view = doc["bufferViews"][acc["bufferView"]]
    dtype = np.dtype(_DTYPES[acc["componentType"]]).newbyteorder("<")
    n = _COMPONENTS[acc["type"]]
    assert view["byteLength"] == acc["count"] * n * dtype.itemsize
    a = np.frombuffer(binary, dtype, acc["count"] * n, view["byteOffset"] + acc.get("byteOffset", 0))
    return a.reshape(acc["count"], n) if n > 1 else a


def test_glb_json_structure_is_valid(baked):
    result, out = baked
    doc, binary = read_glb(out / "model.glb")
    assert doc["asset"]["version"] == "2.0"
    assert doc["buffers"] == [{"byteLength": len(binary)}]
    for view in doc["bufferViews"]:
        assert view["byteOffset"] % 4 == 0 and view["byteOffset"] + view["byteLength"] <= len(binary)
    n_pages = len(result.layout.page_sizes)
    prims = doc["meshes"][0]["primitives"]
    assert len(prims) == n_pages + 1                       # one per page + the untextured floors
    total = 0
    for prim in prims:
        pos = accessor_data(doc, binary, prim["attributes"]["POSITION"])
        acc = doc["accessors"][prim["attributes"]["POSITION"]]
        assert acc["min"] == pos.min(axis=0).tolist() and acc["max"] == pos.max(axis=0).tolist()
        nrm = accessor_data(doc, binary, prim["attributes"]["NORMAL"])
        np.testing.assert_allclose(np.linalg.norm(nrm, axis=1), 1.0, atol=1e-6)
        idx = accessor_data(doc, binary, prim["indices"])
        assert idx.dtype == np.uint32 and len(idx) % 3 == 0 and idx.max() < len(pos)
        mat = doc["materials"][prim["material"]]
        if "TEXCOORD_0" in prim["attributes"]:
            uv = accessor_data(doc, binary, prim["attributes"]["TEXCOORD_0"])
            assert len(uv) == len(pos) and (uv >= 0).all() and (uv <= 1).all()
            tex = doc["textures"][mat["pbrMetallicRoughness"]["baseColorTexture"]["index"]]
            image = doc["images"][tex["source"]]
            view = doc["bufferViews"][image["bufferView"]]
            assert image["mimeType"] == "image/png"
            png = binary[view["byteOffset"]:view["byteOffset"] + view["byteLength"]]
            assert png == (out / f"{image['name']}.png").read_bytes()
            assert doc["samplers"][tex["sampler"]]["minFilter"] == 9987
            assert doc["samplers"][tex["sampler"]]["magFilter"] == 9729
        else:
            assert mat["name"] == "untextured" and "baseColorTexture" not in mat["pbrMetallicRoughness"]
        total += len(idx) // 3
    assert total == sum(len(b.faces) for b in result.scene.buildings)
    root = doc["nodes"][doc["scenes"][doc["scene"]]["nodes"][0]]
    np.testing.assert_allclose(root["rotation"], [-np.sqrt(0.5), 0, 0, np.sqrt(0.5)])
    assert doc["nodes"][root["children"][0]]["mesh"] == 0
    for extras in (doc["asset"]["extras"], doc["scenes"][0]["extras"]):
        assert extras["fxtex_local_origin"] == result.scene.origin.tolist()
        assert "Z up" in extras["crs"]


def test_glb_uvs_match_the_obj_uvs_with_v_flipped(baked):
    result, out = baked
    doc, binary = read_glb(out / "model.glb")
    origin = result.scene.origin
    v, vt, faces = parse_obj(out / "model.obj")
    obj = {}
    for mtl, vi, ti in faces:
        if ti is not None:
            for a, t in zip(vi, ti):
                obj.setdefault(mtl, set()).add((*np.round(v[a] - origin, 3).tolist(), *np.round(vt[t], 5).tolist()))
    for k, prim in enumerate(doc["meshes"][0]["primitives"][:-1]):
        pos = accessor_data(doc, binary, prim["attributes"]["POSITION"]).astype(np.float64)
        uv = accessor_data(doc, binary, prim["attributes"]["TEXCOORD_0"]).astype(np.float64)
        glb = {(*np.round(p, 3).tolist(), round(a, 5), round(1.0 - b, 5)) for p, (a, b) in zip(pos, uv)}
        assert glb == obj[f"atlas_{doc['materials'][prim['material']]['name'].split('_')[1]}"]


def test_glb_loads_with_trimesh_with_positions_at_the_recorded_origin(baked):
    trimesh = pytest.importorskip("trimesh")
    result, out = baked
    scene = trimesh.load(out / "model.glb")
    assert isinstance(scene, trimesh.Scene)
    doc, _ = read_glb(out / "model.glb")
    origin = np.array(doc["asset"]["extras"]["fxtex_local_origin"])
    pieces = export.facade_pieces(result)
    expected = np.concatenate([result.scene.buildings[p.building].vertices[p.vertices] for p in pieces])
    got = np.concatenate([g.vertices for g in scene.geometry.values()])
    assert len(got) == len(expected)           # one vertex per facade corner
    # the geometry is stored local (E, N, H - origin); its node turns Z-up into Y-up
    world = np.concatenate([g.vertices for g in scene.geometry.values()]) + origin
    np.testing.assert_allclose(np.sort(world, axis=0), np.sort(expected, axis=0), atol=1e-3)
    dumped = np.concatenate([m.vertices for m in scene.dump()])
    np.testing.assert_allclose(np.sort(dumped[:, [0, 2, 1]] * [1, -1, 1], axis=0) + origin,
                               np.sort(expected, axis=0), atol=1e-3)
    images = [g.visual.material.baseColorTexture for g in scene.geometry.values()
              if getattr(g.visual, "material", None) is not None
              and getattr(g.visual.material, "baseColorTexture", None) is not None]
    assert len(images) == len(result.layout.page_sizes)
    assert sorted(im.size for im in images) == sorted(result.layout.page_sizes)


# --------------------------------------------------------------------------- report.json


def test_report_has_settings_facades_photos_totals_timings_origin_version(baked):
    result, out = baked
    rep = json.loads((out / "report.json").read_text())
    assert {"settings", "facades", "photos", "totals", "timings", "local_origin", "fxtex_version"} <= set(rep)
    assert rep["settings"] == dataclasses.asdict(result.settings)
    assert rep["settings"]["texel_size"] == TEXEL
    assert rep["local_origin"] == result.scene.origin.tolist()
    assert rep["timings"] == result.timings
    assert rep["fxtex_version"] and rep["fxtex_version"] != "unknown"
    keys = {"id", "building", "kind", "area_m2", "texel_size_m", "size_texels", "coverage", "master_photo",
            "photos_used", "mean_incidence_deg", "mean_gsd_m"}
    by_id = {e["id"]: e for e in rep["facades"]}
    assert sorted(by_id) == [f.id for f in result.facades]
    for f in result.facades:
        e = by_id[f.id]
        assert keys <= set(e)
        assert e["building"] == result.scene.buildings[f.building].name and e["kind"] == f.kind
        assert e["area_m2"] == pytest.approx(f.area) and e["texel_size_m"] == TEXEL
        assert e["size_texels"] == list(f.size)
        if f.kind == "floor":
            assert not e["baked"] and e["master_photo"] is None and e["photos_used"] == []
            continue
        tex = result.textures[f.id]
        assert e["coverage"] == pytest.approx(tex.coverage) and 0 < e["coverage"] < 1
        assert e["master_photo"] == "IMG_1"
        src = tex.source[tex.mask]
        counts = {p: int((src == p).sum()) for p in range(3)}
        used = [p for p in RANKING if counts[p]]
        assert e["photos_used"] == [f"IMG_{p}" for p in used]
        n = sum(counts[p] for p in used)
        assert e["mean_incidence_deg"] == pytest.approx(sum(counts[p] * MEANS[p][0] for p in used) / n)
        assert e["mean_gsd_m"] == pytest.approx(sum(counts[p] * MEANS[p][1] for p in used) / n)
    first = by_id[result.atlas_facades[0]]
    assert first["photos_used"] == ["IMG_1", "IMG_0"]       # IMG_2 ranked but supplied nothing
    for p, r in zip(rep["photos"], result.photos):
        assert {"id", "facades_visible", "facades_served", "seconds"} <= set(p)
        assert (p["id"], p["facades_visible"], p["facades_served"], p["seconds"]) == (
            r.id, r.facades_visible, r.facades_served, r.seconds)
    t = rep["totals"]
    assert {"facades", "texels", "covered_texels", "coverage", "photos"} <= set(t)
    texels = sum(int(result.textures[i].mask.sum()) for i in result.atlas_facades)
    covered = sum(int((result.textures[i].source[result.textures[i].mask] != NO_PHOTO).sum())
                  for i in result.atlas_facades)
    assert (t["facades"], t["texels"], t["covered_texels"], t["photos"]) == (
        len(result.atlas_facades), texels, covered, 3)
    assert t["coverage"] == pytest.approx(covered / texels)
    assert sum(p["texels_supplied"] for p in rep["photos"]) == covered


def test_report_uses_kept_samples_when_present(tmp_path):
    result = make_result(keep_samples=True)
    for s in result.samples.values():
        for x in s:
            x.mean_incidence_deg = 10.0
    result.photo_means.clear()
    write_output(result, tmp_path / "OUT")
    rep = json.loads((tmp_path / "OUT" / "report.json").read_text())
    baked_entries = [e for e in rep["facades"] if e["baked"]]
    assert all(e["mean_incidence_deg"] == pytest.approx(10.0) for e in baked_entries)


def test_report_records_null_means_when_none_are_known(tmp_path):
    result = make_result()
    result.photo_means.clear()
    write_output(result, tmp_path / "OUT")
    rep = json.loads((tmp_path / "OUT" / "report.json").read_text())
    assert all(e["mean_incidence_deg"] is None and e["mean_gsd_m"] is None for e in rep["facades"])


# --------------------------------------------------------------------------- atomic output


def test_an_existing_output_is_refused_without_overwrite_and_replaced_with_it(tmp_path):
    result = make_result()
    out = tmp_path / "OUT"
    out.mkdir()
    (out / "old.txt").write_text("old")
    with pytest.raises(OutputError, match="exists"):
        write_output(result, out)
    with pytest.raises(OutputError, match="did not write"):    # fxtex never deletes what it did not write
        write_output(result, out, overwrite=True)
    assert (out / "old.txt").read_text() == "old"
    (out / "old.txt").unlink()
    write_output(result, out, overwrite=True)
    write_output(result, out, overwrite=True)                   # an fxtex output is replaced
    assert (out / "model.glb").is_file()
    assert sorted(os.listdir(tmp_path)) == ["OUT"]          # no temporary or set-aside folder left


def test_a_failure_midway_leaves_neither_output_nor_temporary_folder(tmp_path, monkeypatch):
    result = make_result()
    calls = []

    def failing_png(rgba):
        calls.append(1)
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(encode, "png_bytes", failing_png)
    with pytest.raises(RuntimeError, match="disk on fire"):
        write_output(result, tmp_path / "OUT")
    assert calls and os.listdir(tmp_path) == []
    # with overwrite, a failure keeps the old output as it was
    (tmp_path / "OUT").mkdir()
    (tmp_path / "OUT" / "report.json").write_text('{"fxtex_version": "0"}')     # an earlier fxtex output
    with pytest.raises(RuntimeError):
        write_output(result, tmp_path / "OUT", overwrite=True)
    assert sorted(os.listdir(tmp_path)) == ["OUT"] and os.listdir(tmp_path / "OUT") == ["report.json"]


def test_the_temporary_folder_sits_beside_out_with_the_pid_in_its_name(tmp_path, monkeypatch):
    result = make_result()
    seen = []
    real = encode.png_bytes

    def spy(rgba):
        seen.append(sorted(os.listdir(tmp_path)))
        return real(rgba)

    monkeypatch.setattr(encode, "png_bytes", spy)
    write_output(result, tmp_path / "OUT")
    assert seen[0] == [f".OUT.tmp-{socket.gethostname()}-{os.getpid()}"]
    assert sorted(os.listdir(tmp_path)) == ["OUT"]


def test_os_errors_become_output_errors(tmp_path, monkeypatch):
    result = make_result()

    def denied(rgba):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(encode, "png_bytes", denied)
    with pytest.raises(OutputError, match="Permission denied"):
        write_output(result, tmp_path / "OUT")
    assert os.listdir(tmp_path) == []
