"""Atlas page encoding (issue 14.5): --texture-format png|jpeg|webp, pages encoded once and in
threads, the fast PNG level, the farm's uncompressed chunk intermediates."""
import io
import json
import shutil
import subprocess
import zipfile
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from gltf_rays import ray_hits, texels_hit
from PIL import Image

from fxtex.cli.main import main
from fxtex.errors import SceneError
from fxtex.output import encode, export
from fxtex.pipeline import bake
from fxtex.scene.load import load_scene
from fxtex.settings import BakeSettings
from fxtex.stages.mosaic import NO_PHOTO
from fxtex.synth import SynthSpec, write_synthetic_scene

ROOT = Path(__file__).resolve().parent.parent
DEMO = ROOT / "scenes" / "demo"
VIEWER = ROOT / "tests" / "viewer"
#: the files a chunked and a single run must write byte for byte (report.json holds timings)
MODEL_FILES = ("model.obj", "model.mtl", "model.glb")


def gltf_validate(glbs):
    """The Khronos glTF validator (tests/viewer/validate_glb.mjs, as tests/test_tiles.py runs it)."""
    if shutil.which("node") is None or not (VIEWER / "node_modules" / "gltf-validator").is_dir():
        pytest.skip("node or npm gltf-validator not installed (npm ci in tests/viewer)")
    done = subprocess.run(["node", str(VIEWER / "validate_glb.mjs"), *map(str, glbs)], capture_output=True,
                          text=True, timeout=120, cwd=VIEWER, check=False)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def glb_json(path: Path) -> dict:
    data = path.read_bytes()
    n = int.from_bytes(data[12:16], "little")
    return json.loads(data[20:20 + n])


@pytest.fixture(scope="module")
def demo_bakes(gl, tmp_path_factory):
    """The demo scene baked through the API into one folder per texture format."""
    scene = load_scene(DEMO)
    settings = replace(scene.settings, register=False)
    root = tmp_path_factory.mktemp("encoding")
    out = {}
    for fmt in ("png", "jpeg", "webp"):
        result = bake(scene, replace(settings, texture_format=fmt), gl=gl, out=root / fmt)
        out[fmt] = (result, root / fmt)
    return out


def test_each_format_writes_its_page_files_and_names_them_everywhere(demo_bakes):
    for fmt, ext in (("png", ".png"), ("jpeg", ".jpg"), ("webp", ".webp")):
        result, folder = demo_bakes[fmt]
        n = len(result.layout.page_sizes)
        names = [f"atlas_{k}{ext}" for k in range(n)]
        assert all((folder / name).is_file() for name in names)
        others = [p.name for p in folder.glob("atlas_*") if not p.name.endswith("_quality.png")]
        assert sorted(others) == sorted(names)
        report = json.loads((folder / "report.json").read_text())
        assert [a["file"] for a in report["files"]["atlas"]] == names
        assert report["settings"]["texture_format"] == fmt
        mtl = (folder / "model.mtl").read_text()
        assert all(f"map_Kd {name}" in mtl for name in names)
        # the GLB embeds the page files' very bytes (encoded once)
        doc = glb_json(folder / "model.glb")
        data = (folder / "model.glb").read_bytes()
        bin_start = 12 + 8 + int.from_bytes(data[12:16], "little") + 8
        for k, image in enumerate(doc["images"]):
            view = doc["bufferViews"][image["bufferView"]]
            blob = data[bin_start + view["byteOffset"]: bin_start + view["byteOffset"] + view["byteLength"]]
            assert blob == (folder / names[k]).read_bytes()
            assert image["mimeType"] == {"png": "image/png", "jpeg": "image/jpeg", "webp": "image/webp"}[fmt]
        assert Image.open(folder / names[0]).format == {"png": "PNG", "jpeg": "JPEG", "webp": "WEBP"}[fmt]


def test_jpeg_and_webp_glbs_pass_the_gltf_validator(demo_bakes):
    reports = gltf_validate([demo_bakes[f][1] / "model.glb" for f in ("png", "jpeg", "webp")])
    for r in reports:
        assert r["numErrors"] == 0 and r["numWarnings"] == 0, r["messages"][:5]
    doc = glb_json(demo_bakes["webp"][1] / "model.glb")
    assert doc["extensionsRequired"] == ["EXT_texture_webp"] == doc["extensionsUsed"]
    assert all("source" not in t and "EXT_texture_webp" in t["extensions"] for t in doc["textures"])
    assert "extensionsUsed" not in glb_json(demo_bakes["jpeg"][1] / "model.glb")


def _rendered_colours(glb: Path, origins, directions):
    """(n, 3) colour a glTF viewer shows for each ray (trimesh's load of model.glb, nearest front
    face, nearest texel of its base colour texture; NaN: nothing textured hit) and the RGB images of
    the textures trimesh loaded."""
    import trimesh
    scene = trimesh.load(glb, force="scene")
    best = np.full(len(origins), np.inf)
    colour = np.full((len(origins), 3), np.nan)
    images = []
    for mesh in scene.dump(concatenate=False):
        tex = getattr(getattr(mesh.visual, "material", None), "baseColorTexture", None)
        if tex is None:
            continue
        img = np.asarray(tex.convert("RGB"))
        images.append(img)
        ray, tri, dist, bary = ray_hits(origins, directions, mesh.triangles)
        front = np.einsum("ij,ij->i", mesh.face_normals[tri], directions[ray]) < 0
        ray, tri, dist, bary = ray[front], tri[front], dist[front], bary[front]
        seen = texels_hit(mesh, tri, bary, img)
        nearer = dist < best[ray]
        best[ray[nearer]] = dist[nearer]
        colour[ray[nearer]] = seen[nearer]
    return colour, images


@pytest.mark.parametrize("fmt", ["jpeg", "webp"])
def test_a_viewer_shows_the_baked_texels_through_a_lossy_page(demo_bakes, fmt):
    """Rays cast at texels a photo supplied, on the demo's largest facade: trimesh's model (JPEG /
    WebP texture) shows the baked colours, within the lossy coding's error."""
    from scipy.ndimage import binary_erosion
    result, folder = demo_bakes[fmt]
    fid = max(result.atlas_facades, key=lambda f: int(result.textures[f].mask.sum()))
    tex = result.textures[fid]
    facade = next(f for f in result.facades if f.id == fid)
    seen = binary_erosion(tex.source != NO_PHOTO, iterations=3)
    rows, cols = np.nonzero(seen)
    k = np.random.default_rng(3).choice(len(rows), min(300, len(rows)), replace=False)
    rows, cols = rows[k], cols[k]
    pts = facade.texel_centres(result.scene.origin)[rows, cols]
    n = np.asarray(facade.normal, np.float64)
    to_file = np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])                # Z up -> the file's Y up
    colour, images = _rendered_colours(folder / "model.glb", (pts + 2.0 * n) @ to_file.T,
                                       np.broadcast_to(-n @ to_file.T, pts.shape).copy())
    # trimesh textured the model with the page file's image (glb_json: its mimeType is the format's)
    page = np.asarray(Image.open(folder / export.page_file(0, fmt)).convert("RGB"))
    assert images and all(np.array_equal(img, page) for img in images)
    hit = ~np.isnan(colour[:, 0])
    assert hit.mean() > 0.97
    want = tex.rgba[rows, cols, :3].astype(np.float64)
    err = np.abs(colour[hit] - want[hit])
    assert err.mean() < 6.0, err.mean()            # JPEG / WebP at quality 90 on facade texels
    assert np.std(colour[hit], axis=0).max() > 5.0   # textured: not one flat colour


def test_jpeg_drops_alpha_and_webp_keeps_it_exactly(demo_bakes):
    png = np.asarray(Image.open(demo_bakes["png"][1] / "atlas_0.png"))
    webp = np.asarray(Image.open(demo_bakes["webp"][1] / "atlas_0.webp").convert("RGBA"))
    jpeg = Image.open(demo_bakes["jpeg"][1] / "atlas_0.jpg")
    assert jpeg.mode == "RGB"
    assert (png[..., 3] == 0).any() and np.array_equal(webp[..., 3], png[..., 3])
    # exact: the RGB under alpha 0 (the opaque material shows the filled holes) is kept, not zeroed
    clear = png[..., 3] == 0
    assert np.abs(webp[clear, :3].astype(int) - png[clear, :3]).mean() < 8.0
    # the fast PNG level changes the file, not a texel: it decodes to the bake's page
    assert np.array_equal(png, np.asarray(Image.open(io.BytesIO(encode.image_bytes(png, "png")))))


def test_jpeg_with_the_mask_hole_policy_is_refused(tmp_path, capsys):
    with pytest.raises(SceneError, match="JPEG has no alpha"):
        BakeSettings(texture_format="jpeg", holes="mask")
    assert main(["bake", str(DEMO), "-o", str(tmp_path / "out"), "--texture-format", "jpeg", "--holes", "mask"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--texture-format" in err[0] and "holes = 'mask'" in err[0]
    assert main(["bake", str(DEMO), "-o", str(tmp_path / "out"), "--texture-format", "jpg"]) == 2
    assert "did you mean 'jpeg'" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_encode_pages_keeps_the_order_and_raises_a_failed_page():
    rng = np.random.default_rng(0)
    pages = [rng.integers(0, 256, (64 + 8 * k, 96, 4), dtype=np.uint8) for k in range(7)]
    for fmt in ("png", "jpeg", "webp"):
        got = list(encode.encode_pages(pages, fmt, threads=3))
        assert got == [encode.image_bytes(p, fmt) for p in pages]       # deterministic, in order

    def failing(rgba):
        if rgba.shape[0] == 64 + 8 * 4:
            raise RuntimeError("page 4 failed")
        return b"x"

    it = encode.encode_pages(pages, "png", threads=2, encode=failing)
    assert [next(it) for _ in range(4)] == [b"x"] * 4
    with pytest.raises(RuntimeError, match="page 4 failed"):
        next(it)


# --------------------------------------------------------------------------- render farm


@pytest.fixture(scope="module")
def city(tmp_path_factory):
    root = tmp_path_factory.mktemp("encoding-city") / "city"
    write_synthetic_scene(root, SynthSpec(n_buildings=4, width=400, height=300, photos_per_direction=2,
                                          supersample=1, gain_jitter=0.08, seed=5))
    return root


@pytest.mark.parametrize("fmt", ["jpeg", "webp"])
def test_chunked_and_single_runs_write_the_same_bytes(city, tmp_path, fmt):
    ext = {"jpeg": ".jpg", "webp": ".webp"}[fmt]
    outs = []
    for n in (1, 2):
        out = tmp_path / f"n{n}"
        assert main(["bake", str(city), "-o", str(out), "--chunks", str(n), "--no-register",
                     "--texture-format", fmt]) == 0
        outs.append(out)
    pages = sorted(p.name for p in outs[0].glob(f"atlas_*{ext}"))
    assert pages and pages == sorted(p.name for p in outs[1].glob(f"atlas_*{ext}"))
    for name in (*MODEL_FILES, *pages):
        assert (outs[0] / name).read_bytes() == (outs[1] / name).read_bytes(), f"{name} differs"
    # the chunk intermediates are stored, not deflated (fast to write and read)
    with zipfile.ZipFile(next((outs[1] / "chunks").glob("*-of-2")) / "textures.npz") as z:
        assert {i.compress_type for i in z.infolist()} == {zipfile.ZIP_STORED}


def test_a_merge_in_another_format_leaves_no_page_of_the_old_one(city, tmp_path):
    out = tmp_path / "out"
    assert main(["bake", str(city), "-o", str(out), "--chunks", "2", "--no-register", "--no-balance"]) == 0
    assert list(out.glob("atlas_*[0-9].png"))
    assert main(["bake", str(city), "-o", str(out), "--chunks", "2", "--no-register", "--no-balance",
                 "--texture-format", "jpeg", "--overwrite"]) == 0
    assert not list(out.glob("atlas_*[0-9].png")) and list(out.glob("atlas_*.jpg"))
    report = json.loads((out / "report.json").read_text())
    assert all((out / a["file"]).is_file() and a["file"].endswith(".jpg") for a in report["files"]["atlas"])


def test_webp_with_cityjson_output_is_refused():
    """CityJSON 2.0 textures are PNG or JPG: webp pages cannot be named there."""
    from types import SimpleNamespace
    scene = SimpleNamespace(source_model=SimpleNamespace(format="CityJSON"))
    assert export.model_formats(BakeSettings(texture_format="jpeg"), scene) == ["obj", "glb", "cityjson"]
    with pytest.raises(SceneError, match="CityJSON textures are PNG or JPG"):
        export.model_formats(BakeSettings(texture_format="webp"), scene)
    assert export.model_formats(BakeSettings(texture_format="webp", formats="obj,glb"), scene) == ["obj", "glb"]


@pytest.mark.parametrize("model_format", ["cityjson", "citygml"])
def test_city_models_name_the_jpeg_pages(gl, tmp_path, model_format):
    """model.city.json's textures say JPG and model.gml's mimeType image/jpeg, for atlas_<k>.jpg."""
    root = tmp_path / "s"
    write_synthetic_scene(root, SynthSpec(n_buildings=2, width=320, height=240, gsd_m=0.25, truth_texel_m=0.05,
                                          photos_per_direction=1, seed=5, supersample=1), model_format=model_format)
    scene = load_scene(root)
    out = tmp_path / "out"
    bake(scene, BakeSettings(texel_size=scene.settings.texel_size, register=False, texture_format="jpeg"), gl=gl,
         out=out)
    assert list(out.glob("atlas_*.jpg")) and not list(out.glob("atlas_*[0-9].png"))
    if model_format == "cityjson":
        doc = json.loads(next(out.glob("model.city.json*")).read_text())
        textures = doc["appearance"]["textures"]
        assert textures and all(t["type"] == "JPG" and t["image"].endswith(".jpg") for t in textures)
    else:
        gml = (out / "model.gml").read_text()
        assert "<app:mimeType>image/jpeg</app:mimeType>" in gml and "image/png" not in gml
        assert "<app:imageURI>atlas_0.jpg</app:imageURI>" in gml
