"""Hole policies and the per-texel quality layer (issue 15): what the delivered model shows where no
photo saw, and a quality layer that gives back what the bake knows per texel."""
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from gltf_rays import ray_hits, texels_hit
from PIL import Image

import fxtex
from fxtex.camera import incidence_angle
from fxtex.errors import SceneError
from fxtex.output import quality
from fxtex.scene.load import load_scene
from fxtex.settings import BakeSettings
from fxtex.stages import holes
from fxtex.stages.atlas import fill_chart
from fxtex.stages.mosaic import NO_PHOTO

ROOT = Path(__file__).resolve().parent.parent
DEMO = ROOT / "scenes" / "demo"


# --------------------------------------------------------------------------- settings


def test_holes_setting_is_checked_like_every_setting():
    assert BakeSettings().holes == "fill" and BakeSettings().hole_colour == ""
    assert BakeSettings(holes="complete").holes == "complete"
    assert BakeSettings(hole_colour=[200, 190, 180]).hole_colour == "200,190,180"
    assert BakeSettings(hole_colour=" 1, 2 ,3").hole_colour == "1,2,3"
    with pytest.raises(SceneError, match="not one of fill, colour, mask, complete; did you mean 'mask'"):
        BakeSettings(holes="maks")
    for bad in ("1,2", "1,2,256", "a,b,c", [1.5, 2, 3], 7):
        with pytest.raises(SceneError, match="hole_colour"):
            BakeSettings(hole_colour=bad)


def test_scene_toml_bake_table_takes_the_policy(tmp_path):
    from scenefiles import write_scene
    write_scene(tmp_path, 1, bake={"holes": "colour"})
    text = (tmp_path / "scene.toml").read_text()
    (tmp_path / "scene.toml").write_text(text + "hole_colour = [200, 190, 180]\n")
    scene = load_scene(tmp_path)
    assert (scene.settings.holes, scene.settings.hole_colour) == ("colour", "200,190,180")
    write_scene(tmp_path, 1, bake={"holes": "inpaint"})
    with pytest.raises(SceneError) as info:
        load_scene(tmp_path)
    assert str(info.value).startswith(f"{tmp_path / 'scene.toml'}:") and "holes = 'inpaint' is not one of" in str(info.value)


def test_cli_refuses_a_bad_policy_before_reading_the_scene(tmp_path, capsys):
    from fxtex.cli.main import main
    assert main(["bake", str(tmp_path / "missing"), "-o", str(tmp_path / "o"), "--holes", "smear"]) == 2
    assert "--holes: bake setting holes = 'smear' is not one of" in capsys.readouterr().err


# --------------------------------------------------------------------------- policies on arrays


def facade_texture(h=96, w=120, py=16, px=20, seed=0):
    """A facade of storeys (py) and window columns (px): wall noise, dark windows; (h, w, 4) uint8."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:h, 0:w]
    wall = np.array([196.0, 170, 130]) + rng.normal(0, 4, (h, w, 1))
    window = ((y % py) >= 4) & ((y % py) < 12) & ((x % px) >= 6) & ((x % px) < 14)
    rgb = np.where(window[..., None], np.array([50.0, 60, 80]), wall)
    rgba = np.zeros((h, w, 4), np.uint8)
    rgba[..., :3] = np.clip(np.rint(rgb), 0, 255)
    rgba[..., 3] = 255
    return rgba


def test_fill_is_the_atlas_pull_push_untouched():
    truth = facade_texture()
    tex = truth.copy()
    tex[30:60, 40:90, 3] = 0
    mask = np.ones(tex.shape[:2], bool)
    out = holes.apply_policy(tex, mask, "fill")
    assert out.rgba is tex and out.holes == out.filled == 30 * 50 and out.completed == 0
    assert (out.content[30:60, 40:90] == holes.CONTENT_FILL).all()


def test_colour_and_mask_deliver_what_they_say():
    tex = facade_texture()
    tex[30:60, 40:90, 3] = 0
    mask = np.zeros(tex.shape[:2], bool)
    mask[5:90, 5:115] = True
    tex[~mask, 3] = 0
    hole = mask & (tex[..., 3] == 0)
    col = holes.apply_policy(tex, mask, "colour")
    mean = holes.mean_colour(tex[..., :3], tex[..., 3] > 0)
    assert (col.rgba[hole, :3] == mean).all() and (col.rgba[hole, 3] == 255).all()
    assert (col.rgba[~mask, 3] == 0).all()          # outside the polygon: nothing delivered
    given = holes.apply_policy(tex, mask, "colour", "10,20,30")
    assert (given.rgba[hole, :3] == (10, 20, 30)).all()
    msk = holes.apply_policy(tex, mask, "mask")
    # holes cut out, the polygon's surroundings opaque (an alpha test never eats a facade's edge)
    assert (msk.rgba[hole, 3] == 0).all() and (msk.rgba[~mask, 3] == 255).all()
    assert msk.filled == 0 and (msk.content[hole] == holes.CONTENT_HOLE).all()


def test_periods_of_a_facade_are_found_from_its_seen_texels():
    tex = facade_texture(py=16, px=20)
    seen = np.ones(tex.shape[:2], bool)
    seen[20:70, 30:100] = False                     # a big hole does not hide the rhythm
    py, px = holes.facade_periods(tex[..., :3], seen)
    assert py == pytest.approx(16, abs=0.3) and px == pytest.approx(20, abs=0.3)
    flat = np.full_like(tex, 150)
    assert holes.facade_periods(flat[..., :3], seen) == (None, None)


def policy_errors(tex, truth, mask, hole) -> dict:
    """RMS error (8-bit levels) against ``truth`` at the ``hole`` texels of each hole policy's
    delivered colours (fill: the pull-push the atlas applies)."""
    err = {}
    for policy in ("fill", "colour", "complete"):
        out = holes.apply_policy(tex, mask, policy)
        rgb = fill_chart(out.rgba) if policy == "fill" else out.rgba[..., :3]
        err[policy] = np.sqrt(np.mean((rgb[hole].astype(float) - truth[hole, :3]) ** 2))
    return err


def test_complete_beats_fill_and_colour_on_a_repeated_facade():
    truth = facade_texture()
    tex = truth.copy()
    tex[30:66, 40:90, 3] = 0                        # ~16 % of the facade, across storeys and columns
    mask = np.ones(tex.shape[:2], bool)
    hole = tex[..., 3] == 0
    err = policy_errors(tex, truth, mask, hole)
    done = holes.apply_policy(tex, mask, "complete")
    assert done.completed == done.holes == hole.sum() and (done.rgba[hole, 3] == 255).all()
    assert err["complete"] < 0.3 * min(err["fill"], err["colour"]), err


def test_complete_without_structure_falls_back_to_a_membrane_fill():
    rng = np.random.default_rng(1)
    tex = np.zeros((64, 64, 4), np.uint8)
    tex[..., :3] = rng.integers(0, 255, (64, 64, 3))
    tex[..., 3] = 255
    tex[20:40, 20:40, 3] = 0
    mask = np.ones((64, 64), bool)
    seen = tex[..., 3] > 0
    assert all(holes.residual_period(tex[..., :3], seen, axis) is None for axis in (0, 1))   # noise: no repeat
    out = holes.apply_policy(tex, mask, "complete")
    hole = ~seen
    assert out.completed == 0 and (out.content[hole] == holes.CONTENT_FILL).all()
    want = holes.harmonic_fill(fill_chart(tex).astype(np.float64), seen, hole)
    assert np.abs(out.rgba[hole, :3].astype(float) - want[hole]).max() <= 0.5 + 1e-9
    # the smoothest surface through the seen texels: each hole texel is the mean of its 4 neighbours
    rgb = out.rgba[..., :3].astype(float)
    lap = 4 * rgb[20:40, 20:40] - rgb[19:39, 20:40] - rgb[21:41, 20:40] - rgb[20:40, 19:39] - rgb[20:40, 21:41]
    assert np.abs(lap).max() < 4.0


def rows_texture(h=90, w=140, period=2.5, seed=2):
    """A roof-like texture: tile rows of a fractional period (texels) repeating vertically, weak
    under a strong smooth stain, and a little noise; (h, w, 4) uint8."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:h, 0:w].astype(float)
    stain = 45 * np.sin(2 * np.pi * x / 97 + 1.0) * np.cos(2 * np.pi * y / 71)
    rows = 6 * np.cos(2 * np.pi * (y + 0.5) / period)
    lum = 140 + stain + rows + rng.normal(0, 3, (h, w))
    rgba = np.zeros((h, w, 4), np.uint8)
    rgba[..., :3] = np.clip(np.rint(lum[..., None] * np.array([1.0, 0.8, 0.7])), 0, 255)
    rgba[..., 3] = 255
    return rgba


def test_short_rows_are_found_at_a_whole_texel_step_where_the_lattice_sees_none():
    tex = rows_texture()
    seen = np.ones(tex.shape[:2], bool)
    seen[25:70, 40:110] = False
    assert holes.facade_periods(tex[..., :3], seen) == (None, None)     # below MIN_PERIOD, under the stain
    step, r = holes.residual_period(tex[..., :3], seen, 0)
    assert step == 5 and r > 0.5                                         # 2 periods of 2.5 texels


def test_complete_adds_the_repeated_rows_to_the_membrane_fill():
    truth = rows_texture()
    tex = truth.copy()
    tex[25:70, 40:110, 3] = 0                       # 25 % of the facade, one rectangle
    mask = np.ones(tex.shape[:2], bool)
    hole = tex[..., 3] == 0
    err = policy_errors(tex, truth, mask, hole)
    smooth = holes.harmonic_fill(fill_chart(tex).astype(np.float64), ~hole, hole)
    err["membrane"] = np.sqrt(np.mean((smooth[hole] - truth[hole, :3]) ** 2))
    done = holes.apply_policy(tex, mask, "complete")
    assert done.completed == hole.sum() and (done.content[hole] == holes.CONTENT_COMPLETED).all()
    assert err["complete"] < min(err["fill"], err["colour"]) and err["complete"] < err["membrane"] - 0.5, err


def test_unseen_reasons_prefer_occluder_then_trim():
    from fxtex.stages.resample import STATUS_OCCLUDED, STATUS_REJECTED, STATUS_TRIMMED
    mask = np.ones((1, 5), bool)
    mask[0, 4] = False
    a = np.array([[255, STATUS_TRIMMED, STATUS_TRIMMED, STATUS_OCCLUDED, 0]], np.uint8)
    b = np.array([[1, STATUS_OCCLUDED, STATUS_REJECTED, STATUS_OCCLUDED, 0]], np.uint8)
    seen = np.array([[True, False, False, False, False]])
    assert holes.unseen_reasons([a, b], mask, seen).tolist() == [[holes.REASON_SEEN, holes.REASON_TRIMMED,
                                                                   holes.REASON_OCCLUDER, holes.REASON_UNSEEN,
                                                                   holes.REASON_OUTSIDE]]


# --------------------------------------------------------------------------- quality layer encoding


def test_quality_encoding_round_trips_through_a_16_bit_png(tmp_path):
    photo = np.array([[-1, 0, 253, 254, 4000]])
    inc = np.array([[np.nan, 0.0, 12.345, 60.0, 89.99]])
    gsd = np.array([[np.nan, 0.1, 0.0123, 0.5, 3.0]])
    reason = np.array([[0, 1, 2, 3, 4]], np.uint8)
    content = np.array([[0, 0, 1, 3, 4]], np.uint8)
    path = tmp_path / "q.png"
    path.write_bytes(quality.png16_bytes(quality.encode(photo, inc, gsd, reason, content)))
    q = quality.read_quality(path)
    assert q.photo.tolist() == photo.tolist()       # > 254 photos: 16 bits
    assert np.isnan(q.incidence_deg[0, 0]) and np.allclose(q.incidence_deg[0, 1:], inc[0, 1:], atol=0.005)
    assert np.isnan(q.gsd_m[0, 0]) and np.allclose(q.gsd_m[0, 1:], gsd[0, 1:], rtol=2e-4)
    assert q.reason.tolist() == reason.tolist() and q.content.tolist() == content.tolist()
    cv2 = pytest.importorskip("cv2")                # a standard 16-bit PNG: another reader agrees
    assert (cv2.imread(str(path), cv2.IMREAD_UNCHANGED)[..., [2, 1, 0, 3]] == quality.read_png16(path)).all()


# --------------------------------------------------------------------------- bakes


@pytest.fixture(scope="module")
def demo():
    return load_scene(DEMO)


#: demo facades with holes (coverage 0.40, 0.55, 0.91, 0.75 in the default bake), baked alone
SUBSET = [17, 35, 36, 41]


@pytest.fixture(scope="module")
def subset():
    return SUBSET


@pytest.fixture(scope="module")
def bakes(demo, subset, gl, tmp_path_factory):
    """{policy: (result, out folder)} of the subset baked with each policy (default settings
    otherwise), the photos resampled once (the render farm's two-phase bake: the samples after
    trim, then the rest of the bake from them, bit for bit a whole bake's)."""
    from fxtex.pipeline import Resampled
    kept = fxtex.bake(demo, replace(demo.settings, balance=False, consensus=False, blend=False), facade_ids=subset,
                      keep_samples=True, gl=gl)
    resampled = Resampled(kept.samples, kept.photos, [], {})
    out = {}
    for policy in ("fill", "colour", "mask", "complete"):
        folder = tmp_path_factory.mktemp(policy) / "out"
        out[policy] = (fxtex.bake(demo, replace(demo.settings, holes=policy), facade_ids=subset, out=folder, gl=gl,
                                  resampled=resampled), folder)
    return out


def test_each_policy_bakes_the_demo_and_reports_its_texels(bakes):
    fill = bakes["fill"][0]
    assert all(0.3 < fill.textures[f].coverage < 0.95 for f in SUBSET)       # the demo still has these holes
    for policy, (result, folder) in bakes.items():
        rep = json.loads((folder / "report.json").read_text())
        assert rep["holes"] == {"policy": policy, "colour": None}
        assert [q["file"] for q in rep["files"]["quality"]] == [f"atlas_{k}_quality.png"
                                                                for k in range(len(rep["files"]["atlas"]))]
        for e in (e for e in rep["facades"] if e["baked"]):
            tex = result.textures[e["id"]]
            assert e["hole_texels"] == e["polygon_texels"] - e["covered_texels"] > 0
            assert e["filled_texels"] == (0 if policy == "mask" else e["hole_texels"])
            assert (e["completed_texels"] > 0) == (policy == "complete")
            # photo texels are the same under every policy
            seen = tex.source != NO_PHOTO
            assert (tex.rgba[seen] == fill.textures[e["id"]].rgba[seen]).all()


def test_materials_are_opaque_except_masked_pages(bakes):
    import trimesh
    for policy, (_, folder) in bakes.items():
        mtl = (folder / "model.mtl").read_text()
        scene = trimesh.load(folder / "model.glb")
        modes = {g.visual.material.name: getattr(g.visual.material, "alphaMode", None) for g in scene.geometry.values()}
        if policy == "mask":
            assert "map_d atlas_0_mask.png" in mtl and (folder / "atlas_0_mask.png").is_file()
            assert modes["atlas_0"] == "MASK"
            alpha = np.asarray(Image.open(folder / "atlas_0_mask.png"))
            page = np.asarray(Image.open(folder / "atlas_0.png"))
            assert (alpha[..., 0] == page[..., 3]).all() and (alpha[..., 1] == page[..., 3]).all()
        else:
            assert "map_d" not in mtl and not list(folder.glob("atlas_*_mask.png"))
            assert modes["atlas_0"] in (None, "OPAQUE")


def test_quality_layer_gives_back_photo_incidence_and_status(bakes, demo):
    result, folder = bakes["complete"]
    rep = json.loads((folder / "report.json").read_text())
    ids = rep["files"]["quality_photos"]
    q = quality.read_quality(folder / "atlas_0_quality.png")
    lay = result.layout
    rng = np.random.default_rng(0)
    checked = 0
    for c, fid in enumerate(result.atlas_facades):
        tex = result.textures[fid]
        facade = next(f for f in result.facades if f.id == fid)
        y0, x0 = int(lay.y[c]), int(lay.x[c])
        h, w = tex.mask.shape
        rows, cols = rng.integers(0, h, 200), rng.integers(0, w, 200)
        got_photo = q.photo[y0 + rows, x0 + cols]
        assert (got_photo == tex.source[rows, cols]).all()
        assert (q.reason[y0 + rows, x0 + cols] == tex.reason[rows, cols]).all()
        assert (q.content[y0 + rows, x0 + cols] == tex.content[rows, cols]).all()
        seen = got_photo >= 0
        pts = facade.texel_centres()[rows[seen], cols[seen]]
        want = np.full(len(pts), np.nan)
        for k in set(got_photo[seen].tolist()):     # per photo, vectorised over its texels
            sel = got_photo[seen] == k
            want[sel] = incidence_angle(pts[sel], facade.normal, demo.photos[k].camera.exterior.position)
        assert np.allclose(q.incidence_deg[y0 + rows[seen], x0 + cols[seen]], want, atol=0.006)
        assert np.isnan(q.incidence_deg[y0 + rows[~seen], x0 + cols[~seen]]).all()
        assert all(ids[k] == demo.photos[k].id for k in set(got_photo[seen].tolist()))
        # what the report says: seen texels by photo, holes completed or filled
        codes = q.reason[y0:y0 + h, x0:x0 + w][tex.mask]
        assert (codes == holes.REASON_SEEN).sum() == next(e for e in rep["facades"] if e["id"] == fid)["covered_texels"]
        content = q.content[y0:y0 + h, x0:x0 + w]
        assert (content == holes.CONTENT_COMPLETED).sum() == tex.completed_texels
        checked += int(seen.sum())
    assert checked > 100


# --------------------------------------------------------------------------- what a viewer shows


def render_rays(glb: Path, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """A glTF viewer's answer for each ray, by ray casting model.glb as trimesh loads it: the
    distance to the first surface the viewer draws (inf: background).
    As glTF 2.0 says: single-sided materials (back faces culled), alphaMode MASK drops the fragments
    whose texture alpha is below alphaCutoff, OPAQUE ignores alpha. origins, directions : (n, 3) in
    the file's frame (Y up)."""
    import trimesh
    scene = trimesh.load(glb, force="scene")
    best = np.full(len(origins), np.inf)
    for mesh in scene.dump(concatenate=False):
        mat = getattr(mesh.visual, "material", None)
        tex = getattr(mat, "baseColorTexture", None)
        ray, tri, dist, bary = ray_hits(origins, directions, mesh.triangles)
        if not len(ray):
            continue
        front = np.einsum("ij,ij->i", mesh.face_normals[tri], directions[ray]) < 0
        alpha = np.full(len(ray), 255.0)
        if tex is not None:
            alpha = texels_hit(mesh, tri, bary, np.asarray(tex.convert("RGBA")))[:, 3].astype(float)
        drawn = front.copy()
        if getattr(mat, "alphaMode", None) == "MASK":
            drawn &= alpha >= 255 * float(mat.alphaCutoff if mat.alphaCutoff is not None else 0.5)
        np.minimum.at(best, ray[drawn], dist[drawn])
    return best


@pytest.mark.parametrize("policy", ["mask", "colour", "complete"])
def test_a_viewer_sees_the_background_through_holes_only_under_mask(bakes, demo, policy):
    from scipy.ndimage import binary_erosion
    result, folder = bakes[policy]
    fid = max(result.atlas_facades, key=lambda f: result.textures[f].hole_texels)
    tex = result.textures[fid]
    facade = next(f for f in result.facades if f.id == fid)
    seen = binary_erosion(tex.source != NO_PHOTO, iterations=2)          # away from the holes' edges
    hole = binary_erosion(tex.mask & (tex.source == NO_PHOTO), iterations=2)
    rng = np.random.default_rng(1)
    picks = {}
    for name, sel in (("seen", seen), ("hole", hole)):
        rows, cols = np.nonzero(sel)
        k = rng.choice(len(rows), min(150, len(rows)), replace=False)
        picks[name] = facade.texel_centres(demo.origin)[rows[k], cols[k]]
    stand_off = 3.0
    n = np.asarray(facade.normal, np.float64)
    to_file = np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])                # Z up -> the file's Y up
    seen_at = {}
    for name, pts in picks.items():
        dist = render_rays(folder / "model.glb", (pts + stand_off * n) @ to_file.T,
                              np.broadcast_to(-n @ to_file.T, pts.shape).copy())
        seen_at[name] = np.abs(dist - stand_off) < 0.05                     # the facade itself is drawn
    assert seen_at["seen"].mean() > 0.97
    if policy == "mask":
        assert len(picks["hole"]) > 50 and seen_at["hole"].mean() < 0.03    # see-through: background or beyond
    else:
        assert seen_at["hole"].mean() > 0.97                                # opaque: the policy's content


# --------------------------------------------------------------------------- render farm


@pytest.fixture(scope="module")
def small_city(tmp_path_factory):
    from fxtex.synth import SynthSpec, write_synthetic_scene
    root = tmp_path_factory.mktemp("holes-city") / "city"
    write_synthetic_scene(root, SynthSpec(n_buildings=3, width=400, height=300, photos_per_direction=1,
                                          supersample=1, truth_texel_m=0.05, seed=2))
    return root


@pytest.mark.parametrize("policy", ["colour", "mask", "complete"])
def test_a_synthetic_city_bakes_the_same_bytes_in_one_or_two_chunks(small_city, tmp_path, policy):
    """The policies work per facade after the mosaic and the merge pastes each chunk's charts, so a
    farm run's atlas, quality layer, alpha masks and model files do not depend on the chunks.
    (Balance off: its city-wide two-phase bake is test_farm_identity's, not this one's.)"""
    from fxtex.cli.main import main
    outs = []
    for n in (1, 2):
        out = tmp_path / f"out{n}"
        assert main(["bake", str(small_city), "-o", str(out), "--chunks", str(n), "--holes", policy,
                     "--no-register", "--no-balance"]) in (0, 3)
        outs.append(out)
    names = sorted(p.name for p in outs[0].iterdir() if p.name.startswith(("model.", "atlas_")))
    assert "atlas_0_quality.png" in names and ("atlas_0_mask.png" in names) == (policy == "mask")
    assert names == sorted(p.name for p in outs[1].iterdir() if p.name.startswith(("model.", "atlas_")))
    for name in names:
        assert (outs[0] / name).read_bytes() == (outs[1] / name).read_bytes(), name
    a, b = (json.loads((o / "report.json").read_text()) for o in outs)
    assert a["facades"] == b["facades"] and a["holes"]["policy"] == policy
    assert sum(e["hole_texels"] for e in a["facades"]) > 0


def test_report_names_the_policy_and_a_given_colour(bakes):
    from fxtex.output.export import report
    result = bakes["colour"][0]
    given = replace(result, settings=replace(result.settings, holes="colour", hole_colour="10,20,30"))
    assert report(given)["holes"] == {"policy": "colour", "colour": [10, 20, 30]}
    other = replace(result, settings=replace(result.settings, holes="mask", hole_colour="10,20,30"))
    assert report(other)["holes"] == {"policy": "mask", "colour": None}
