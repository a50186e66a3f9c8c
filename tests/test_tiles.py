"""3D Tiles 1.1 output (fxtex.output.tiles; `fxtex bake --tiles`, `fxtex tiles OUT`; issue 13.3).

Checked without trusting the writer: the tiles' vertices, taken back through the tileset's
transform and pyproj, land on model.obj's vertices; every vertex's feature id names the building it
belongs to; the chunk tiles hold the buildings report.json gives each chunk; the tiles' textures
show the atlas's texels. Then, on the demo's tiles and on those of the real Zurich sample, the Khronos
glTF validator (npm gltf-validator, tests/viewer) on every tile's GLB and our own 3D Tiles 1.1 checks
(tests/tiles_checks.py: tileset.json, GLB layout, EXT_mesh_features, EXT_structural_metadata; a test
feeds them one defect at a time), and CesiumJS in headless Chromium: a screenshot of the tiles shows
textured buildings. The npm registry the tests install from has no official 3D Tiles validator. The
node tools are installed by .ci/run (npm ci in tests/viewer); those tests skip only where Chromium or
tests/viewer/node_modules are absent.
"""
from __future__ import annotations

import functools
import http.server
import json
import os
import re
import shutil
import struct
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from tiles_checks import check_tileset

from fxtex.cli.main import main
from fxtex.errors import SceneError

ROOT = Path(__file__).resolve().parent.parent
DEMO = ROOT / "scenes" / "demo"
VIEWER = ROOT / "tests" / "viewer"
NODE_MODULES = VIEWER / "node_modules"
GLTF_VALIDATOR = NODE_MODULES / "gltf-validator" / "index.js"
CESIUM_BUILD = NODE_MODULES / "cesium" / "Build" / "Cesium"
CHROMIUM = Path(os.environ.get("CHROMIUM", "/usr/bin/chromium"))
ZURICH = ROOT.parent / "shared" / "data" / "citymodels" / "zurich_lod2.city.json"
#: where the screenshots are kept for a person to look at (ignored by git)
SHOTS = ROOT / "test-output" / "tiles"


def node_tools():
    if shutil.which("node") is None or not GLTF_VALIDATOR.is_file() or not CESIUM_BUILD.is_dir():
        pytest.skip(f"{NODE_MODULES} is not installed (cd tests/viewer && npm ci; .ci/run does it)")


# --------------------------------------------------------------------------- reading what was written


def read_glb(path: Path) -> tuple[dict, bytes]:
    data = path.read_bytes()
    magic, version, length = struct.unpack("<III", data[:12])
    assert magic == 0x46546C67 and version == 2 and length == len(data)
    n_json, kind = struct.unpack("<II", data[12:20])
    assert kind == 0x4E4F534A
    doc = json.loads(data[20:20 + n_json])
    n_bin, kind = struct.unpack("<II", data[20 + n_json:28 + n_json])
    assert kind == 0x004E4942
    return doc, data[28 + n_json:28 + n_json + n_bin]


def view_bytes(doc: dict, binary: bytes, view: int) -> bytes:
    v = doc["bufferViews"][view]
    return binary[v.get("byteOffset", 0):v.get("byteOffset", 0) + v["byteLength"]]


def accessor(doc: dict, binary: bytes, index: int) -> np.ndarray:
    acc = doc["accessors"][index]
    dtype = {5126: "<f4", 5125: "<u4", 5123: "<u2", 5121: "u1"}[acc["componentType"]]
    width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3}[acc["type"]]
    a = np.frombuffer(view_bytes(doc, binary, acc["bufferView"]), dtype, count=acc["count"] * width)
    return a.reshape(acc["count"], width) if width > 1 else a


def write_glb(path: Path, doc: dict, binary: bytes) -> None:
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 8)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(binary), 0x004E4942) + binary
    path.write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


def string_column(doc: dict, binary: bytes, column: dict) -> list[str]:
    values = view_bytes(doc, binary, column["values"])
    offsets = np.frombuffer(view_bytes(doc, binary, column["stringOffsets"]), "<u4")
    return [values[a:b].decode("utf-8") for a, b in zip(offsets[:-1].tolist(), offsets[1:].tolist())]


def read_obj(path: Path):
    """model.obj read plainly (line by line): vertices, vt, per building name its vertex indices,
    and the textured triangles (v indices, vt indices, page)."""
    v, vt, names, owner, tris = [], [], [], [], []
    page = -1
    for line in path.read_text().splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "o":
            names.append(line[2:].strip())
        elif parts[0] == "v":
            v.append([float(x) for x in parts[1:4]])
            owner.append(len(names) - 1)
        elif parts[0] == "vt":
            vt.append([float(x) for x in parts[1:3]])
        elif parts[0] == "usemtl":
            page = int(parts[1].split("_")[1]) if parts[1].startswith("atlas_") else -1
        elif parts[0] == "f" and "/" in parts[1]:
            corners = [p.split("/") for p in parts[1:4]]
            tris.append(([int(a) - 1 for a, _ in corners], [int(b) - 1 for _, b in corners], page))
    return np.array(v), np.array(vt), names, np.array(owner), tris


def tile_vertices_world(tileset: dict, tile_doc: dict, binary: bytes, crs: str):
    """Per primitive: (world (n, 3) float64 in ``crs``, its accessors' feature ids, the primitive)."""
    import pyproj

    m = np.array(tileset["root"]["transform"], np.float64).reshape(4, 4).T        # column-major
    node = tile_doc["nodes"][tile_doc["scenes"][0]["nodes"][0]]
    t = np.array(node.get("translation", [0, 0, 0]), np.float64)
    back = pyproj.Transformer.from_crs("EPSG:4978", crs, always_xy=True)
    out = []
    for prim in tile_doc["meshes"][node["mesh"]]["primitives"]:
        p = accessor(tile_doc, binary, prim["attributes"]["POSITION"]).astype(np.float64) + t    # glTF Y-up
        z_up = np.column_stack([p[:, 0], -p[:, 2], p[:, 1]])           # 3D Tiles: glTF y-up -> z-up
        ecef = z_up @ m[:3, :3].T + m[:3, 3]
        x, y, z = back.transform(ecef[:, 0], ecef[:, 1], ecef[:, 2])
        out.append((np.column_stack([x, y, z]), accessor(tile_doc, binary, prim["attributes"]["_FEATURE_ID_0"]), prim))
    return out


def leaves(tile: dict) -> list[dict]:
    kids = tile.get("children", [])
    return ([tile] if "content" in tile else []) + [t for k in kids for t in leaves(k)]


# --------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def demo_out(tmp_path_factory):
    """The demo baked in 3 chunks with --tiles."""
    out = tmp_path_factory.mktemp("tiles") / "demo"
    assert main(["bake", str(DEMO), "-o", str(out), "--chunks", "3", "--tiles"]) == 0
    return out


def zurich_block(path: Path, radius_m: float = 150.0) -> Path:
    """The Zurich sample cut to its densest block (the Buildings, with their BuildingParts, whose
    centres lie within ``radius_m`` of one another's; the file's buildings are scattered over 9 x 10
    km, each cluster photographed apart, and a bake of all of them takes minutes). Everything else
    of the file (transform, vertices, metadata) is kept as it is."""
    doc = json.loads(ZURICH.read_text())
    objects = doc["CityObjects"]
    scale, shift = np.array(doc["transform"]["scale"]), np.array(doc["transform"]["translate"])
    vertices = np.array(doc["vertices"], np.float64) * scale + shift

    def indices(x):
        return [i for y in x for i in indices(y)] if isinstance(x, list) else [x]

    centres = {}
    for key, obj in objects.items():
        if obj["type"] == "Building":
            ids = [i for o in [obj] + [objects[c] for c in obj.get("children", [])]
                   for g in o.get("geometry", []) for i in indices(g["boundaries"])]
            if ids:
                centres[key] = vertices[ids, :2].mean(axis=0)
    keys = sorted(centres)
    xy = np.array([centres[k] for k in keys])
    near = np.linalg.norm(xy[:, None] - xy[None], axis=2) < radius_m
    best = int(np.argmax(near.sum(axis=1)))
    keep = [k for k, ok in zip(keys, near[best]) if ok]
    keep += [c for k in keep for c in objects[k].get("children", [])]
    doc["CityObjects"] = {k: objects[k] for k in objects if k in set(keep)}
    path.write_text(json.dumps(doc))
    return path


@pytest.fixture(scope="module")
def zurich_out(tmp_path_factory):
    """The real Zurich LOD2 sample (CityJSON, EPSG:2056), photographed by fxtex.synth, baked, tiled."""
    if not ZURICH.is_file():
        pytest.skip(f"{ZURICH} is missing")
    from fxtex.synth import SynthSpec
    from fxtex.synth.citymodel_files import photograph_city_model

    base = tmp_path_factory.mktemp("zurich")
    spec = SynthSpec(width=640, height=480, photos_per_direction=1, truth_texel_m=0.05, supersample=1)
    photograph_city_model(zurich_block(base / "zurich_block.city.json"), base / "scene", spec)
    out = base / "out"
    status = main(["bake", str(base / "scene"), "-o", str(out), "--texel-size", "0.25", "--chunks", "2", "--tiles"])
    assert status in (0, 3)         # 3: buildings no photo shows well are warned about
    return out


# --------------------------------------------------------------------------- the tiles themselves


def test_demo_tiles_put_every_vertex_back_on_the_model(demo_out):
    import pyproj
    from scipy.spatial import cKDTree

    report = json.loads((demo_out / "report.json").read_text())
    tileset = json.loads((demo_out / "tiles" / "tileset.json").read_text())
    assert tileset["asset"]["version"] == "1.1"
    assert report["crs"] == "EPSG:25831"
    # the root transform: the local origin's ECEF position, up = the ellipsoid normal there
    m = np.array(tileset["root"]["transform"]).reshape(4, 4).T
    to_ecef = pyproj.Transformer.from_crs("EPSG:25831", "EPSG:4978", always_xy=True)
    assert np.allclose(m[:3, 3], to_ecef.transform(*report["local_origin"]), atol=1e-6)
    lon, lat, _ = pyproj.Transformer.from_crs("EPSG:25831", "EPSG:4979", always_xy=True).transform(*report["local_origin"])
    lam, phi = np.radians(lon), np.radians(lat)
    assert np.allclose(m[:3, 2], [np.cos(phi) * np.cos(lam), np.cos(phi) * np.sin(lam), np.sin(phi)], atol=1e-9)
    assert np.allclose(m[:3, :3].T @ m[:3, :3], np.eye(3), atol=1e-12)

    v, _, names, owner, _ = read_obj(demo_out / "model.obj")
    tree = cKDTree(v)
    chunk_buildings = report["chunks"]["buildings"]
    tiles = leaves(tileset["root"])
    assert len(tiles) == report["chunks"]["n"] == 3
    seen = set()
    for k, tile in enumerate(tiles):
        doc, binary = read_glb(demo_out / "tiles" / tile["content"]["uri"])
        assert {"EXT_mesh_features", "EXT_structural_metadata"} <= set(doc["extensionsUsed"])
        table = doc["extensions"]["EXT_structural_metadata"]["propertyTables"][0]
        tile_names = string_column(doc, binary, table["properties"]["name"])
        assert tile_names == [report["buildings"][b]["name"] for b in chunk_buildings[k]]
        box = np.array(tile["boundingVolume"]["box"])
        for world, fid, prim in tile_vertices_world(tileset, doc, binary, "EPSG:25831"):
            dist, nearest = tree.query(world)
            assert dist.max() < 0.005, f"tile {k}: a vertex {dist.max():.4f} m off the model"
            # each vertex's feature id names the building whose vertex it is
            assert [tile_names[int(i)] for i in fid] == [names[owner[j]] for j in nearest]
            assert prim["extensions"]["EXT_mesh_features"]["featureIds"][0]["attribute"] == 0
        seen |= set(tile_names)
        # the box holds the tile (in the root's ENU frame)
        pos_enu = [_enu(tileset, doc, binary, p) for p in range(len(doc["meshes"][0]["primitives"]))]
        pos_enu = np.concatenate(pos_enu)
        assert np.all(np.abs(pos_enu - box[:3]) <= box[[3, 7, 11]] + 1e-3)
    assert seen == set(names)


def _enu(tileset, doc, binary, p):
    prim = doc["meshes"][0]["primitives"][p]
    pos = accessor(doc, binary, prim["attributes"]["POSITION"]).astype(np.float64) + doc["nodes"][0]["translation"]
    return np.column_stack([pos[:, 0], -pos[:, 2], pos[:, 1]])


def test_demo_tiles_textures_show_the_atlas(demo_out):
    """At every textured triangle's centroid the tile's texture has the atlas's colour (JPEG)."""
    from scipy.spatial import cKDTree

    tileset = json.loads((demo_out / "tiles" / "tileset.json").read_text())
    v, vt, _, _, tris = read_obj(demo_out / "model.obj")
    report = json.loads((demo_out / "report.json").read_text())
    atlas = [np.asarray(Image.open(demo_out / a["file"]).convert("RGB"), np.float64) for a in report["files"]["atlas"]]
    cent = np.array([v[t[0]].mean(axis=0) for t in tris])
    tree = cKDTree(cent)
    diffs = []
    for tile in leaves(tileset["root"]):
        doc, binary = read_glb(demo_out / "tiles" / tile["content"]["uri"])
        assert all(img["mimeType"] == "image/jpeg" for img in doc["images"])     # opaque materials
        for world, _, prim in tile_vertices_world(tileset, doc, binary, "EPSG:25831"):
            if "TEXCOORD_0" not in prim["attributes"]:
                continue
            tex_index = doc["materials"][prim["material"]]["pbrMetallicRoughness"]["baseColorTexture"]["index"]
            img = doc["images"][doc["textures"][tex_index]["source"]]
            import io
            page = np.asarray(Image.open(io.BytesIO(view_bytes(doc, binary, img["bufferView"]))).convert("RGB"), np.float64)
            uv = accessor(doc, binary, prim["attributes"]["TEXCOORD_0"]).astype(np.float64)
            idx = accessor(doc, binary, prim["indices"]).reshape(-1, 3)
            c_world = world[idx].mean(axis=1)
            c_uv = uv[idx].mean(axis=1)
            dist, j = tree.query(c_world)
            assert dist.max() < 0.005
            for (u, w), jj in zip(c_uv.tolist(), j.tolist()):
                vt_i, pg = tris[jj][1], tris[jj][2]
                a = atlas[pg]
                au, av = vt[vt_i].mean(axis=0)
                ax, ay = int(au * a.shape[1]), int((1 - av) * a.shape[0])
                tx, ty = int(u * page.shape[1]), int(w * page.shape[0])
                diffs.append(np.abs(page[ty - 1:ty + 2, tx - 1:tx + 2].mean((0, 1)) - a[ay - 1:ay + 2, ax - 1:ax + 2].mean((0, 1))).max())
    assert len(diffs) > 50
    assert np.median(diffs) < 6 and np.max(diffs) < 40, (np.median(diffs), np.max(diffs))


def test_demo_property_table_has_the_buildings_figures(demo_out):
    report = json.loads((demo_out / "report.json").read_text())
    tileset = json.loads((demo_out / "tiles" / "tileset.json").read_text())
    got = {}
    for tile in leaves(tileset["root"]):
        doc, binary = read_glb(demo_out / "tiles" / tile["content"]["uri"])
        meta = doc["extensions"]["EXT_structural_metadata"]
        props = meta["schema"]["classes"]["building"]["properties"]
        assert {"id", "name", "walls", "roofs", "facades_baked", "coverage"} <= set(props)
        cols = meta["propertyTables"][0]["properties"]
        names = string_column(doc, binary, cols["name"])
        cov = np.frombuffer(view_bytes(doc, binary, cols["coverage"]["values"]), "<f8")
        walls = np.frombuffer(view_bytes(doc, binary, cols["walls"]["values"]), "<u4")
        for n, c, w in zip(names, cov.tolist(), walls.tolist()):
            got[n] = (c, w)
    for b, info in enumerate(report["buildings"]):
        fs = [f for f in report["facades"] if f["building_index"] == b]
        baked = [f for f in fs if f["baked"]]
        cov = sum(f["covered_texels"] for f in baked) / sum(f["polygon_texels"] for f in baked)
        assert got[info["name"]] == (pytest.approx(cov), sum(f["kind"] == "wall" for f in fs))


def test_city_model_attributes_become_properties(tmp_path):
    """Building.attributes: numbers FLOAT64 (noData where one lacks it), booleans, strings, the rest JSON text."""
    from fxtex.output.export import GlbBuffer
    from fxtex.output.tiles_content import property_schema_and_table

    rows = [{"id": "b1", "name": "one", "walls": 4, "roofs": 1, "facades_baked": 5, "coverage": 0.5,
             "attributes": {"yearOfConstruction": 1931, "roof type": "gable", "listed": True, "tags": ["a"]}},
            {"id": "b2", "name": "two", "walls": 5, "roofs": 2, "facades_baked": 7, "coverage": 1.0,
             "attributes": {"roof type": "flat", "listed": False}}]
    buf = GlbBuffer(align=8)
    schema, table = property_schema_and_table(rows, buf)
    props = schema["classes"]["building"]["properties"]
    assert props["yearOfConstruction"]["componentType"] == "FLOAT64" and "noData" in props["yearOfConstruction"]
    assert props["roof_type"] == {"name": "roof type", "type": "STRING"}
    assert props["listed"]["type"] == "BOOLEAN"
    assert props["tags"]["type"] == "STRING"
    doc = {"bufferViews": buf.views}
    binary = buf.bytes()
    assert string_column(doc, binary, table["properties"]["tags"]) == ['["a"]', ""]
    assert np.frombuffer(view_bytes(doc, binary, table["properties"]["listed"]["values"]), "u1")[0] & 3 == 1
    assert all(v["byteOffset"] % 8 == 0 for v in buf.views)


# --------------------------------------------------------------------------- the CRS


def _demo_copy(tmp_path: Path, crs_block: str | None) -> Path:
    scene = tmp_path / "scene"
    shutil.copytree(DEMO, scene, ignore=shutil.ignore_patterns("truth"))
    text = (scene / "scene.toml").read_text()
    start = text.index("\n[crs]\n") + 1
    end = text.index("\n[buildings]\n") + 1
    (scene / "scene.toml").write_text(text[:start] + (crs_block or "") + text[end:])
    return scene


def test_no_crs_is_one_line_and_exit_2_before_anything_is_baked(tmp_path, capsys):
    scene = _demo_copy(tmp_path, None)
    out = tmp_path / "out"
    assert main(["bake", str(scene), "-o", str(out), "--tiles"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "coordinate reference system" in err and "[crs]" in err
    assert not out.exists() and not list(tmp_path.glob(".out*"))


def test_fxtex_tiles_of_an_output_without_crs(demo_out, tmp_path, capsys):
    out = tmp_path / "out"
    shutil.copytree(demo_out, out, ignore=shutil.ignore_patterns("tiles"))
    report = json.loads((out / "report.json").read_text())
    report["crs"] = None
    (out / "report.json").write_text(json.dumps(report))
    assert main(["tiles", str(out)]) == 2
    assert "coordinate reference system" in capsys.readouterr().err
    assert not (out / "tiles").exists() and not list(out.glob(".tiles*"))
    assert main(["tiles", str(out), "--crs", "EPSG:25831"]) == 0
    assert (out / "tiles" / "tileset.json").is_file()
    # the same tiles as the bake wrote, again (replacing the folder)
    for f in (demo_out / "tiles").iterdir():
        assert (out / "tiles" / f.name).read_bytes() == f.read_bytes()
    assert main(["tiles", str(out), "--crs", "EPSG:25831"]) == 0
    assert sorted(p.name for p in out.glob(".tiles*")) == []


def test_alpha_materials_get_png_textures_with_alpha(demo_out, tmp_path):
    """model.glb's materials with alphaMode MASK (--holes mask): the tiles' pages are PNG with the
    atlas's alpha and the same alphaMode; opaque ones (the default) get JPEG (the other tests)."""
    import io

    out = tmp_path / "out"
    shutil.copytree(demo_out, out, ignore=shutil.ignore_patterns("tiles"))
    doc, binary = read_glb(out / "model.glb")
    for m in doc["materials"]:
        if "baseColorTexture" in m["pbrMetallicRoughness"]:
            m.update(alphaMode="MASK", alphaCutoff=0.5)
    write_glb(out / "model.glb", doc, binary)
    assert main(["tiles", str(out)]) == 0
    tileset = json.loads((out / "tiles" / "tileset.json").read_text())
    for tile in leaves(tileset["root"]):
        doc, binary = read_glb(out / "tiles" / tile["content"]["uri"])
        assert [i["mimeType"] for i in doc["images"]] == ["image/png"] * len(doc["images"])
        textured = [m for m in doc["materials"] if "baseColorTexture" in m["pbrMetallicRoughness"]]
        assert textured and all(m["alphaMode"] == "MASK" and m["alphaCutoff"] == 0.5 for m in textured)
        alpha = np.asarray(Image.open(io.BytesIO(view_bytes(doc, binary, doc["images"][0]["bufferView"]))))[..., 3]
        assert alpha.max() == 255 and alpha.min() == 0


@pytest.mark.parametrize("block, message", [
    ("[crs]\nepsg = 999999\n\n", "unknown coordinate reference system"),
    ("[crs]\nepsg = 4326\n\n", "geographic"),
    ('[crs]\nepsg = 25831\ndefinition = "EPSG:25831"\n\n', "not both"),
    ('[crs]\nepgs = 25831\n\n', "unknown key 'epgs'"),
])
def test_bad_crs_in_scene_toml_names_the_line(tmp_path, block, message):
    from fxtex.scene.load import load_scene

    scene = _demo_copy(tmp_path, block)
    with pytest.raises(SceneError, match=message) as err:
        load_scene(scene)
    assert "scene.toml:" in str(err.value)


def test_crs_definition_in_scene_toml(tmp_path):
    from fxtex.scene.load import load_scene

    scene = _demo_copy(tmp_path, '[crs]\ndefinition = "EPSG:25831"\n\n')
    assert load_scene(scene).crs == "EPSG:25831"
    assert load_scene(_demo_copy(tmp_path / "b", None)).crs is None


def test_overwrite_replaces_an_output_with_tiles(demo_out, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(demo_out, out)
    assert main(["bake", str(DEMO), "-o", str(out), "--overwrite", "--chunks", "3"]) == 0
    assert not (out / "tiles").exists()


def test_a_merge_that_changes_the_model_removes_stale_tiles(demo_out, tmp_path):
    """An OUT merged anew (its chunks changed since: here the manifest's record of the last merge)
    loses the tiles of the old model; one merged as it was keeps them."""
    out = tmp_path / "out"
    shutil.copytree(demo_out, out)
    assert main(["merge", str(out)]) == 0
    assert (out / "tiles" / "tileset.json").is_file()          # up to date: nothing rewritten
    manifest = json.loads((out / "manifest.json").read_text())
    manifest["merged"] = "an older merge"
    (out / "manifest.json").write_text(json.dumps(manifest))
    assert main(["merge", str(out)]) == 0
    assert not (out / "tiles").exists()


# --------------------------------------------------------------------------- validator and CesiumJS


def gltf_validate(glbs: list[Path]) -> list[dict]:
    """The Khronos glTF validator (tests/viewer/validate_glb.mjs) on ``glbs``: one report each."""
    done = subprocess.run(["node", str(VIEWER / "validate_glb.mjs"), *map(str, glbs)],
                          capture_output=True, text=True, timeout=300, cwd=VIEWER, check=False)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def _metadata_views(doc: dict) -> set[int]:
    """The buffer views EXT_structural_metadata's property tables name (the glTF validator does
    not know the extension, so it calls them unused: tiles_checks reads them instead)."""
    views = set()
    for table in doc.get("extensions", {}).get("EXT_structural_metadata", {}).get("propertyTables", []):
        for col in table["properties"].values():
            views |= {col[k] for k in ("values", "arrayOffsets", "stringOffsets") if k in col}
    return views


def gltf_validator_verdict(tiles: Path) -> tuple[list[str], list[str]]:
    """The glTF validator on every tile of ``tiles``: (the issues that fail a tile, the accepted
    infos). Accepted: infos UNSUPPORTED_EXTENSION (EXT_mesh_features, EXT_structural_metadata: the
    validator has no code for them; tiles_checks checks them) and UNUSED_OBJECT of a buffer view
    that EXT_structural_metadata names. Everything else (errors, warnings, other infos, hints) fails."""
    tileset = json.loads((tiles / "tileset.json").read_text())
    glbs = [tiles / t["content"]["uri"] for t in leaves(tileset["root"])]
    bad, accepted = [], []
    for glb, report in zip(glbs, gltf_validate(glbs)):
        views = _metadata_views(read_glb(glb)[0])
        for m in report["messages"]:
            line = f"{glb.name} {m['code']} (severity {m['severity']}) {m['pointer']}: {m['message']}"
            ok = m["severity"] == 2 and (
                m["code"] == "UNSUPPORTED_EXTENSION"
                or (m["code"] == "UNUSED_OBJECT" and m["pointer"].startswith("/bufferViews/")
                    and int(m["pointer"].split("/")[2]) in views))
            (accepted if ok else bad).append(line)
        assert report["numErrors"] + report["numWarnings"] + report["numInfos"] + report["numHints"] == len(report["messages"])
    return bad, accepted


def _summary(lines: list[str]) -> str:
    import collections

    counts = collections.Counter(" ".join(x.split(" ")[1:2]) + " " + (x.split(": ", 1)[1] if "UNSUPPORTED" in x else "(metadata bufferView)")
                                 for x in lines)
    return "; ".join(f"{n} x {what}" for what, n in sorted(counts.items()))


def test_gltf_validator_passes_the_demo_tiles_and_catches_a_broken_one(demo_out, tmp_path):
    node_tools()
    bad, accepted = gltf_validator_verdict(demo_out / "tiles")
    print(f"gltf-validator on the demo tiles, accepted infos: {_summary(accepted)}")
    assert not bad, f"glTF validator: {bad}; accepted infos: {_summary(accepted)}"
    assert any("EXT_mesh_features" in a for a in accepted)        # it did read the documents
    # control: an accessor running past its buffer view is an error to it
    broken = tmp_path / "broken"
    shutil.copytree(demo_out / "tiles", broken)
    glb = broken / leaves(json.loads((broken / "tileset.json").read_text())["root"])[0]["content"]["uri"]
    doc, binary = read_glb(glb)
    doc["accessors"][0]["count"] *= 1000
    write_glb(glb, doc, binary)
    bad, _ = gltf_validator_verdict(broken)
    assert any("(severity 0)" in b for b in bad), bad


def test_tileset_checks_pass_the_demo_tiles(demo_out):
    assert check_tileset(demo_out / "tiles" / "tileset.json") == []


def test_zurich_tiles_pass_the_gltf_validator_and_the_tileset_checks(zurich_out):
    tileset = json.loads((zurich_out / "tiles" / "tileset.json").read_text())
    assert tileset["asset"]["extras"]["fxtex"]["crs"] == "EPSG:2056"
    assert check_tileset(zurich_out / "tiles" / "tileset.json") == []
    # the CityJSON ids are the features' ids
    ids = set()
    for tile in leaves(tileset["root"]):
        doc, binary = read_glb(zurich_out / "tiles" / tile["content"]["uri"])
        ids |= set(string_column(doc, binary, doc["extensions"]["EXT_structural_metadata"]["propertyTables"][0]
                                 ["properties"]["id"]))
    cityjson = json.loads(ZURICH.read_text())
    assert len(ids) >= 3 and ids <= set(cityjson["CityObjects"])
    node_tools()
    bad, accepted = gltf_validator_verdict(zurich_out / "tiles")
    print(f"gltf-validator on the Zurich tiles, accepted infos: {_summary(accepted)}")
    assert not bad, f"glTF validator: {bad}; accepted infos: {_summary(accepted)}"


# --------------------------------------------------------------------------- each check, fed one defect


def _edit_glb(tiles: Path, edit) -> None:
    """``edit(doc, binary)`` on the first tile's GLB: its JSON in place, new BIN bytes if it returns them."""
    glb = tiles / leaves(json.loads((tiles / "tileset.json").read_text())["root"])[0]["content"]["uri"]
    doc, binary = read_glb(glb)
    new = edit(doc, binary)
    write_glb(glb, doc, new if isinstance(new, bytes) else binary)


def _edit_glb_bytes(tiles: Path, edit) -> None:
    glb = tiles / leaves(json.loads((tiles / "tileset.json").read_text())["root"])[0]["content"]["uri"]
    glb.write_bytes(edit(bytearray(glb.read_bytes())))


def _meta(doc):
    return doc["extensions"]["EXT_structural_metadata"]


def _fid(doc):
    return doc["meshes"][0]["primitives"][0]["extensions"]["EXT_mesh_features"]["featureIds"][0]


def _string_offsets_backwards(doc, binary):
    view = doc["bufferViews"][_meta(doc)["propertyTables"][0]["properties"]["name"]["stringOffsets"]]
    b = bytearray(binary)
    struct.pack_into("<I", b, view["byteOffset"] + 4, 10 ** 6)        # the second offset past the third
    return bytes(b)


def _unpadded_json_chunk(b: bytearray) -> bytearray:
    n = struct.unpack_from("<I", b, 12)[0]
    js = bytes(b[20:20 + n]).rstrip(b" ") + b" "                       # 4k + 1 bytes, then the BIN chunk
    js += b" " * ((1 - len(js)) % 4)
    rest = b[20 + n:]
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + rest
    return bytearray(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


def _root(ts):
    return ts["root"]


def _child(ts):
    return ts["root"]["children"][0]


DEFECTS = {
    # tileset.json
    "asset version": (lambda ts, d: ts["asset"].update(version="1.0"), r"asset\.version is '1\.0'"),
    "negative geometric error": (lambda ts, d: _child(ts).update(geometricError=-1.0), r"children\[0\]\.geometricError -1"),
    "child error above parent's": (lambda ts, d: _child(ts).update(geometricError=_root(ts)["geometricError"] + 1),
                                   r"exceeds its parent's"),
    "box of 11 numbers": (lambda ts, d: _child(ts)["boundingVolume"].update(box=_child(ts)["boundingVolume"]["box"][:11]),
                          r"box: must be 12 finite numbers"),
    "degenerate box": (lambda ts, d: _child(ts)["boundingVolume"]["box"].__setitem__(slice(6, 9), _child(ts)["boundingVolume"]["box"][3:6]),
                       r"half-axes degenerate"),
    "child box outside its parent": (lambda ts, d: _child(ts)["boundingVolume"]["box"].__setitem__(0, 1000.0),
                                     r"children\[0\]\.boundingVolume \(not inside its parent's\)"),
    "bad region": (lambda ts, d: _child(ts).update(boundingVolume={"region": [0.1, 0.8, 0.0, 0.7, 0, 10]}), r"region: must be"),
    "refine lower case": (lambda ts, d: _child(ts).update(refine="add"), r"refine 'add' is neither"),
    "root without refine": (lambda ts, d: _root(ts).pop("refine"), r"root\.refine missing"),
    "transform of 15 numbers": (lambda ts, d: _root(ts).update(transform=_root(ts)["transform"][:15]), r"must be 16 finite"),
    "transform row-major": (lambda ts, d: _root(ts).update(
        transform=np.array(_root(ts)["transform"]).reshape(4, 4).T.ravel().tolist()), r"not a column-major affine"),
    "transform singular": (lambda ts, d: _root(ts)["transform"].__setitem__(slice(0, 3), [0.0, 0.0, 0.0]), r"not invertible"),
    "content uri to nothing": (lambda ts, d: _child(ts)["content"].update(uri="nowhere.glb"), r"no such file"),
    "vertices outside the box": (lambda ts, d: _child(ts)["boundingVolume"]["box"].__setitem__(
        slice(3, 12), (np.array(_child(ts)["boundingVolume"]["box"][3:]) * 0.5).tolist()), r"vertices not inside"),
    "tileset extension not declared": (lambda ts, d: _child(ts).update(extensions={"3DTILES_bounding_volume_S2": {}}),
                                       r"3DTILES_bounding_volume_S2 is used but not listed"),
    # the GLB container
    "GLB magic": (lambda ts, d: _edit_glb_bytes(d, lambda b: b.__setitem__(slice(0, 4), b"gltf") or b), r"magic is b'gltf'"),
    "GLB version 1": (lambda ts, d: _edit_glb_bytes(d, lambda b: struct.pack_into("<I", b, 4, 1) or b), r"GLB version 1"),
    "GLB length": (lambda ts, d: _edit_glb_bytes(d, lambda b: b + b"\0\0\0\0"), r"header length \d+ but the file has"),
    "GLB chunk not 4-byte aligned": (lambda ts, d: _edit_glb_bytes(d, _unpadded_json_chunk), r"not a multiple of 4"),
    # EXT_mesh_features
    "feature id attribute missing": (lambda ts, d: _edit_glb(d, lambda doc, b: _fid(doc).update(attribute=1)),
                                     r"no attribute _FEATURE_ID_1"),
    "featureCount wrong": (lambda ts, d: _edit_glb(d, lambda doc, b: _fid(doc).update(featureCount=_fid(doc)["featureCount"] + 1)),
                           r"featureCount is \d+ but the ids hold"),
    "propertyTable index": (lambda ts, d: _edit_glb(d, lambda doc, b: _fid(doc).update(propertyTable=7)),
                            r"propertyTable 7 names no"),
    # EXT_structural_metadata
    "property type unknown": (lambda ts, d: _edit_glb(d, lambda doc, b: _meta(doc)["schema"]["classes"]["building"]["properties"]
                                                      ["walls"].update(type="INTEGER")), r"walls\.type 'INTEGER' is not one of"),
    "componentType missing": (lambda ts, d: _edit_glb(d, lambda doc, b: _meta(doc)["schema"]["classes"]["building"]["properties"]
                                                      ["coverage"].pop("componentType")), r"coverage\.componentType None is required"),
    "table count not the features'": (lambda ts, d: _edit_glb(d, lambda doc, b: _meta(doc)["propertyTables"][0].update(
        count=_meta(doc)["propertyTables"][0]["count"] + 1)), r"property table 0 has count \d+ but \d+ distinct features"),
    "values byte length": (lambda ts, d: _edit_glb(d, lambda doc, b: doc["bufferViews"][
        _meta(doc)["propertyTables"][0]["properties"]["coverage"]["values"]].update(
        byteLength=doc["bufferViews"][_meta(doc)["propertyTables"][0]["properties"]["coverage"]["values"]]["byteLength"] - 8)),
        r"coverage\.values: bufferView \d+ has \d+ bytes; \d+ SCALAR FLOAT64 values need"),
    "values bufferView missing": (lambda ts, d: _edit_glb(d, lambda doc, b: _meta(doc)["propertyTables"][0]["properties"]
                                                          ["walls"].update(values=999)), r"bufferView 999 does not exist"),
    "string offsets backwards": (lambda ts, d: _edit_glb(d, _string_offsets_backwards), r"name\.stringOffsets are not non-decreasing"),
    "bufferView not 8-byte aligned": (lambda ts, d: _edit_glb(d, lambda doc, b: doc["bufferViews"][
        _meta(doc)["propertyTables"][0]["properties"]["walls"]["values"]].update(
        byteOffset=doc["bufferViews"][_meta(doc)["propertyTables"][0]["properties"]["walls"]["values"]]["byteOffset"] + 4)),
        r"walls: bufferView \d+ starts at byte \d+ of its buffer, not a multiple of 8"),
    # extension lists
    "extensionsUsed lacks one": (lambda ts, d: _edit_glb(d, lambda doc, b: doc["extensionsUsed"].remove("EXT_mesh_features")),
                                 r"EXT_mesh_features is used but not listed in extensionsUsed"),
    "extensionsRequired unused": (lambda ts, d: _edit_glb(d, lambda doc, b: doc.update(
        extensionsUsed=doc["extensionsUsed"] + ["KHR_draco_mesh_compression"], extensionsRequired=["KHR_draco_mesh_compression"])),
        r"extensionsRequired lists KHR_draco_mesh_compression, which nothing uses"),
}


@pytest.mark.parametrize("defect", list(DEFECTS))
def test_tileset_checks_catch_each_defect(demo_out, tmp_path, defect):
    """The demo's tiles with one defect: the check meant for it fires (and the copy unbroken passes)."""
    tiles = tmp_path / "tiles"
    shutil.copytree(demo_out / "tiles", tiles)
    assert check_tileset(tiles / "tileset.json") == []
    tileset = json.loads((tiles / "tileset.json").read_text())
    edit, expected = DEFECTS[defect]
    edit(tileset, tiles)
    (tiles / "tileset.json").write_text(json.dumps(tileset))
    errors = check_tileset(tiles / "tileset.json")
    assert any(re.search(expected, e) for e in errors), errors


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def cesium_screenshot(tiles: Path, tmp_path: Path, name: str) -> tuple[dict, np.ndarray]:
    """CesiumJS in headless Chromium on ``tiles``, served from 127.0.0.1: (the page's result, RGB screenshot)."""
    node_tools()
    if not CHROMIUM.exists():
        pytest.skip(f"{CHROMIUM} is missing (apt-get install chromium)")
    site = tmp_path / "site"
    site.mkdir()
    shutil.copy(VIEWER / "view.html", site / "view.html")
    (site / "cesium").symlink_to(CESIUM_BUILD)
    (site / "tiles").symlink_to(tiles)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Quiet, directory=str(site)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        shot = tmp_path / f"{name}.png"
        done = subprocess.run(["node", str(VIEWER / "screenshot.mjs"), f"http://127.0.0.1:{server.server_port}/view.html",
                               str(shot)], capture_output=True, text=True, timeout=240, cwd=VIEWER,
                              env={**os.environ, "CHROMIUM": str(CHROMIUM)}, check=False)
    finally:
        server.shutdown()
        server.server_close()
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    result = json.loads(done.stdout.strip().splitlines()[-1])
    SHOTS.mkdir(parents=True, exist_ok=True)
    shutil.copy(shot, SHOTS / shot.name)
    return result, np.asarray(Image.open(shot).convert("RGB"), np.float64)


def _check_textured(img: np.ndarray, atlas_rgb: np.ndarray, min_share: float = 0.03, blobs: int = 1) -> None:
    """The buildings are there (not blank: ``min_share`` of the pixels at least, in ``blobs``
    separate groups of 50 pixels or more), textured (colour varies inside them; not the untextured
    grey), with the atlas's colours (mean chromaticity)."""
    from scipy import ndimage

    mask = img.max(axis=2) > 10
    assert mask.mean() > min_share, f"screenshot nearly blank ({mask.mean():.3%} non-black)"
    labels, _ = ndimage.label(mask)
    sizes = np.bincount(labels.ravel())[1:]
    assert (sizes >= 50).sum() >= blobs, f"{(sizes >= 50).sum()} buildings seen, expected {blobs}"
    px = img[mask]
    lum = px @ [0.299, 0.587, 0.114]
    assert lum.std() > 15, f"no texture detail inside the buildings (luminance std {lum.std():.1f})"
    grey = np.abs(px - np.array([0.7, 0.7, 0.7]) * 255).max(axis=1) < 12
    assert grey.mean() < 0.5, f"{grey.mean():.0%} of the building pixels are the untextured grey"
    chroma = lambda rgb: rgb.mean(axis=0) / rgb.mean(axis=0).sum()
    assert np.abs(chroma(px) - chroma(atlas_rgb)).max() < 0.03, (chroma(px), chroma(atlas_rgb))


def test_the_screenshot_check_refuses_blank_and_untextured_grey():
    atlas = np.random.default_rng(1).uniform(0, 255, (1000, 3)) * [1.0, 0.8, 0.7]
    blank = np.zeros((600, 800, 3))
    with pytest.raises(AssertionError, match="blank"):
        _check_textured(blank, atlas)
    grey = blank.copy()
    grey[100:400, 200:300] = 0.7 * 255          # two faces of an unlit grey box
    grey[100:400, 300:420] = 0.7 * 255 * 0.8
    with pytest.raises(AssertionError):
        _check_textured(grey, atlas)


def test_cesium_renders_the_demo_tiles_textured(demo_out, tmp_path):
    result, img = cesium_screenshot(demo_out / "tiles", tmp_path, "demo")
    assert result.get("error") is None, result
    assert result["tiles"] == 3
    report = json.loads((demo_out / "report.json").read_text())
    if result.get("picked") is not None:        # the view's centre is on a building: its properties
        assert result["picked"]["name"] in {b["name"] for b in report["buildings"]}
        assert {"id", "coverage", "walls"} <= set(result["picked"])
    atlas = np.asarray(Image.open(demo_out / "atlas_0.png"), np.float64)
    _check_textured(img, atlas[atlas[..., 3] > 0][:, :3])


def test_cesium_renders_the_zurich_tiles_textured(zurich_out, tmp_path):
    tileset = json.loads((zurich_out / "tiles" / "tileset.json").read_text())
    result, img = cesium_screenshot(zurich_out / "tiles", tmp_path, "zurich")
    assert result.get("error") is None, result
    assert result["tiles"] >= 1
    report = json.loads((zurich_out / "report.json").read_text())
    atlas = np.concatenate([np.asarray(Image.open(zurich_out / a["file"]), np.float64).reshape(-1, 4)
                            for a in report["files"]["atlas"]])
    # the block's houses are about 10 m wide and 130 m apart: each is a small blob of the view
    _check_textured(img, atlas[atlas[:, 3] > 0][:, :3], min_share=0.002,
                    blobs=len(zurich_block_objects(zurich_out)))
    assert len(leaves(tileset["root"])) == 2


def zurich_block_objects(out: Path) -> list[dict]:
    """The Building objects of the bake's Zurich block (its scene's copy of the file)."""
    doc = json.loads((out.parent / "scene" / "zurich_block.city.json").read_text())
    return [o for o in doc["CityObjects"].values() if o["type"] == "Building"]
