"""Big frames (issue 14.4): a photo is decoded, cached and uploaded at the coarsest scale its texels
need (scene.images.decode_shift: 1 / 2**k where every texel it can serve has a footprint minor axis
>= DECODE_SAFETY x 2**k photo pixels), and a city baked from 12x-upsampled copies of its photos
(calibration scaled) scores as one baked from the originals.

Tolerances: the reduced path against the full one (same photos, same bake), per texel where both
are usable: alpha (status) identical everywhere; mean of the largest channel difference <= 1.5
levels, >= 99 % of texels within 4 levels (JPEG's DCT-domain 1/2**k against the full frame's box
mipmaps). The 12x city against the original (evaluate_bake against the synthetic truth, both with
the originals' ground sampling distances, so that the truth is low-passed alike): coverage within
0.5 percentage points, leak at most 0.1 percentage points above; PSNR within 0.5 dB (the issue's
target; not met yet: strict xfail below). The 12x city is 8 photos of 400 x 300 -> 4800 x 3600
(1200 x 900 -> 14400 x 10800 takes minutes on the 2-core CI machine; benchmarks/bigframe.py bakes
14204 x 10652 frames)."""
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bigframe_scene import scale_calibration_xml, upsample_scene
from fxtex import pipeline
from fxtex.camera import Calibration, Camera, ExteriorOrientation
from fxtex.errors import SceneError
from fxtex.farm.cache import PhotoCache
from fxtex.scene.facades import extract_facades
from fxtex.scene.images import ReducedPhoto, decode_image, decode_shift, decode_shifts, footprint_grid, reduced_size
from fxtex.scene.load import load_scene, make_scene
from fxtex.scene.model import Photo
from fxtex.stages.atlas import AtlasLayout
from fxtex.synth import SynthSpec, load_truth, write_synthetic_scene
from fxtex.synth.evaluate import evaluate_bake
from fxtex.synth.spec import FLIP

PLAIN = dict(trim=False, balance=False, consensus=False, blend=False)


def box_reduce(a: np.ndarray, f: int) -> np.ndarray:
    h, w = a.shape[0] // f, a.shape[1] // f
    return a[:h * f, :w * f].astype(np.float64).reshape(h, f, w, f, -1).mean(axis=(1, 3))


@pytest.mark.parametrize("suffix", [".jpg", ".png"])
def test_decode_at_a_scale_is_the_box_reduced_frame(tmp_path, suffix):
    rng = np.random.default_rng(1)
    # smooth content (JPEG keeps it) with odd sizes: the last reduced pixel covers a partial block
    y, x = np.mgrid[0:301, 0:403]
    img = np.stack([128 + 100 * np.sin(x / 17.0 + c) * np.cos(y / 23.0) for c in range(3)], -1)
    img = np.clip(img + rng.normal(0, 2, img.shape), 0, 255).astype(np.uint8)
    path = tmp_path / f"photo{suffix}"
    Image.fromarray(img).save(path, quality=95)
    full = decode_image(path)
    for k in (1, 2, 3):
        got = decode_image(path, k)
        assert got.shape == (*reduced_size(403, 301, k)[::-1], 3)
        f = 1 << k
        ref = box_reduce(full, f)
        diff = np.abs(got[:ref.shape[0], :ref.shape[1]] - ref)
        assert diff.mean() < 1.0, (suffix, k, diff.mean())


def test_the_photo_cache_keys_and_charges_the_decoded_scale(tmp_path):
    path = tmp_path / "p.jpg"
    Image.fromarray(np.full((600, 800, 3), 90, np.uint8)).save(path)
    photo = Photo("p", 0, ExteriorOrientation(np.zeros(3), np.eye(3)), path, Calibration(800, 600, 1000.0))
    cache = PhotoCache("10MB")
    full = cache.get(photo)
    quarter = cache.get(ReducedPhoto(photo, 2))
    assert full.shape == (600, 800, 3) and quarter.shape == (150, 200, 3)
    assert cache.stats.misses == 2 and len(cache) == 2
    assert cache.stats.bytes == full.nbytes + quarter.nbytes
    assert cache.get(ReducedPhoto(photo, 2)) is quarter and cache.stats.hits == 1
    # an in-memory photo is box-reduced (and not cached)
    pixels = np.arange(600 * 800 * 3, dtype=np.uint32).reshape(600, 800, 3).astype(np.uint8)
    mem = replace(photo, image=pixels)
    half = cache.get(ReducedPhoto(mem, 1))
    assert half.shape == (300, 400, 3) and len(cache) == 2
    assert np.abs(half.astype(float) - box_reduce(pixels, 2)).max() <= 1.0


def test_a_frame_over_the_texture_limit_is_refused_naming_the_file(tmp_path):
    scene = load_scene(Path(__file__).resolve().parent.parent / "scenes" / "demo")
    photo = scene.photos[0]
    limit = max(photo.calibration.width, photo.calibration.height) - 1
    with pytest.raises(SceneError, match=rf"{re.escape(photo.image.name)}: .* over the GL texture limit of {limit} px"):
        decode_shifts([photo], scene.facades, 80.0, max_texture=limit)


def test_the_scale_follows_the_finest_footprint_the_photo_can_serve():
    """One wall, seen head-on from 100 m by f = 1000 px: a texel of t metres is 10 t px across."""
    verts = np.array([[-20, 0, 0], [20, 0, 0], [20, 0, 20], [-20, 0, 20], [-20, 5, 0], [20, 5, 0], [20, 5, 20],
                      [-20, 5, 20]], float)
    faces = np.array([[0, 1, 2], [0, 2, 3], [5, 4, 7], [5, 7, 6], [4, 0, 3], [4, 3, 7], [1, 5, 6], [1, 6, 2],
                      [3, 2, 6], [3, 6, 7], [4, 5, 1], [4, 1, 0]])
    r_cv = np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])      # looking north (+y), image y down
    cal = Calibration(1000, 1000, 1000.0)
    ext = ExteriorOrientation(np.array([0.0, -100.0, 10.0]), FLIP @ r_cv)
    scene = make_scene([(verts, faces)], [("P", cal, ext, np.zeros((1000, 1000, 3), np.uint8))])
    cam = Camera(cal, ext)
    for texel, inc, want in [(0.1, 80.0, 0), (0.5, 30.0, 1), (1.0, 30.0, 2), (2.0, 30.0, 3), (4.0, 30.0, 3)]:
        grid = footprint_grid(extract_facades(scene.buildings, texel))
        assert decode_shift(cam, grid, inc) == want, (texel, inc)
    # from 1 m above the roof the roof is seen at 89.4 deg: a usable roof (max incidence 89.5) keeps
    # the photo at full scale, an unusable one (89.0) does not count
    high = Camera(cal, ExteriorOrientation(np.array([0.0, -100.0, 21.0]), FLIP @ r_cv))
    grid = footprint_grid(extract_facades(scene.buildings, 1.0))
    assert decode_shift(high, grid, 89.5) == 0
    assert decode_shift(high, grid, 89.0) == 2


@pytest.fixture(scope="module")
def fine_photos(tmp_path_factory):
    """4 photos of 800 x 600 at 5 cm GSD, baked at coarse texels: every photo decodes reduced."""
    root = tmp_path_factory.mktemp("bigframe") / "fine"
    write_synthetic_scene(root, SynthSpec(n_buildings=4, width=800, height=600, photos_per_direction=1, gsd_m=0.05,
                                          supersample=1, seed=7))
    return load_scene(root)


@pytest.mark.parametrize("texel, shift", [(0.5, 1), (1.0, 2)])
def test_the_reduced_decode_bakes_the_texels_of_the_full_frame(fine_photos, gl, monkeypatch, texel, shift):
    scene = fine_photos
    settings = replace(scene.settings, texel_size=texel, max_incidence_deg=60.0, **PLAIN)
    shifts = decode_shifts(scene.photos, extract_facades(scene.buildings, texel), 60.0)
    assert shifts == [shift] * len(scene.photos)
    reduced = pipeline.bake(scene, settings, gl=gl)
    monkeypatch.setattr(pipeline, "decode_shifts", lambda photos, *a: [0] * len(photos))
    full = pipeline.bake(scene, settings, gl=gl)
    diffs = []
    for fid, tex in full.textures.items():
        a, b = tex.rgba, reduced.textures[fid].rgba
        assert np.array_equal(a[..., 3], b[..., 3]), f"facade {fid}: status differs"
        both = (a[..., 3] == 255) & (b[..., 3] == 255)
        diffs.append(np.abs(a[..., :3].astype(int) - b[..., :3].astype(int))[both].max(axis=1))
    d = np.concatenate(diffs)
    assert len(d) > 500
    assert d.mean() <= 1.5 and (d <= 4).mean() >= 0.99, (d.mean(), (d <= 4).mean(), d.max())


def test_a_chunk_decodes_a_photo_as_the_whole_city(fine_photos, gl):
    """The scale comes from every facade of the city: a bake of a few facades gives their texels bit for bit."""
    scene = fine_photos
    settings = replace(scene.settings, texel_size=1.0, max_incidence_deg=60.0, **PLAIN)
    whole = pipeline.bake(scene, settings, gl=gl)
    some = [f.id for f in whole.facades if f.building == 1 and f.kind != "floor"]
    # at their charts' places in the city's layout, as the farm bakes a chunk
    chart = {fid: i for i, fid in enumerate(whole.atlas_facades)}
    idx = np.array([chart[f] for f in some])
    lay = whole.layout
    layout = AtlasLayout(lay.page[idx], lay.x[idx], lay.y[idx], lay.w[idx], lay.h[idx], lay.page_sizes, lay.gutter)
    part = pipeline.bake(scene, settings, gl=gl, facade_ids=some, layout=layout)
    assert part.textures
    for fid, tex in part.textures.items():
        assert np.array_equal(tex.rgba, whole.textures[fid].rgba), fid


def test_scaled_calibration_maps_points_to_s_times_their_pixel():
    text = "<calibration><width>400</width><height>300</height><f>500.0</f><cx>6.5</cx><cy>-4.25</cy><b1>0.4</b1>" \
           "<k1>-0.1</k1></calibration>"
    out = scale_calibration_xml(text, 12)
    assert "<width>4800</width>" in out and "<height>3600</height>" in out and "<f>6000.0</f>" in out
    assert "<cx>78.0</cx>" in out and "<cy>-51.0</cy>" in out and "<b1>4.8" in out and "<k1>-0.1</k1>" in out


@pytest.fixture(scope="module")
def city_x12(tmp_path_factory, gl):
    """A synthetic city (9 buildings, 8 photos of 400 x 300) and its 12x copy (4800 x 3600), both baked."""
    root = tmp_path_factory.mktemp("bigframe12")
    write_synthetic_scene(root / "base", SynthSpec(n_buildings=9, width=400, height=300, photos_per_direction=2,
                                                   supersample=2, seed=5))
    upsample_scene(root / "base", root / "x12", 12)
    base, big = load_scene(root / "base"), load_scene(root / "x12")
    assert (big.photos[0].calibration.width, big.photos[0].calibration.height) == (4800, 3600)
    small = pipeline.bake(base, gl=gl)
    large = pipeline.bake(big, gl=gl)
    truth = load_truth(root / "base")
    # the same truth low-pass for both: the content's resolution is the originals' (evaluate_bake
    # low-passes by the bake's own GSD, which the upsampled photos claim 12x finer)
    return (evaluate_bake(small, truth), evaluate_bake(replace(large, photo_means=small.photo_means), truth))


def test_a_city_from_12x_upsampled_photos_covers_and_leaks_as_from_the_originals(city_x12):
    small, large = city_x12
    assert small.seeable == large.seeable > 5000
    assert abs(large.coverage - small.coverage) <= 0.005, (small.summary(), large.summary())
    assert large.leak_rate <= small.leak_rate + 0.001, (small.summary(), large.summary())


@pytest.mark.xfail(strict=True, reason="issue 14.4 target not met: the 12x bake scores ~1.0 dB below the originals' "
                                       "(30.4 vs 31.4 dB here) with the same source photo at 99 % of texels: at 12 px "
                                       "footprints the mip chain box-filters ~1 original pixel more than the originals' "
                                       "bilinear lookups at ~1 px (trilinear instead of 16x anisotropic: -0.8 dB; "
                                       "decoding at 1/8: -0.6 dB); neither the decode nor the depth pass")
def test_a_city_from_12x_upsampled_photos_scores_within_half_a_db(city_x12):
    small, large = city_x12
    assert abs(large.psnr_db - small.psnr_db) <= 0.5, (small.summary(), large.summary())
