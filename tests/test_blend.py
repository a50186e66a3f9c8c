"""Seamless mosaicking (fxtex.stages.blend): the GPU pass equals its numpy twin, reduces to master + fill
where there is nothing to blend, ramps across a seam; and on a synthetic scene with +-15 % photo
gains, balancing + blending cut the colour step across seams by >= 60 % and raise the PSNR."""
from dataclasses import replace

import numpy as np
import pytest

from fxtex.pipeline import bake
from fxtex.scene.load import load_scene
from fxtex.settings import BakeSettings
from fxtex.stages.blend import blend_facade, blend_reference, seam_pairs, seam_step
from fxtex.stages.distance import distance_to_areas
from fxtex.stages.mosaic import NO_PHOTO, FacadeSample, mosaic_facade
from fxtex.stages.resample import STATUS_OCCLUDED, STATUS_USABLE
from fxtex.synth import SynthSpec, load_truth, write_synthetic_scene
from fxtex.synth.evaluate import evaluate_bake

#: stated tolerances of the GPU pass against blend_reference: 8-bit levels, and the share of
#: texels whose source photo may differ (float32 rounding near a weight tie)
BLEND_MAX_LEVELS = 1
SOURCE_MISMATCH_SHARE = 1e-3
#: issue 4 "Done when"
MIN_SEAM_STEP_CUT = 0.60

SETTINGS = BakeSettings(texel_size=0.1, blend_band_texels=8)


def _sample(photo, rgb, usable, coverage):
    alpha = np.where(usable, STATUS_USABLE, STATUS_OCCLUDED).astype(np.uint8)
    return FacadeSample(photo, np.dstack([rgb, alpha]).astype(np.uint8), coverage, 20.0, 0.1)


def _random_facade(seed, n_photos=5, shape=(70, 90)):
    """Photos of one facade: a shared smooth texture times per-photo gains, each photo with random
    occluded blobs; the polygon cuts a corner off the rectangle."""
    rng = np.random.default_rng(seed)
    h, w = shape
    yy, xx = np.mgrid[0:h, 0:w]
    base = 120 + 60 * np.sin(xx / 7.0)[..., None] * np.cos(yy / 11.0)[..., None] * np.array([1.0, 0.8, 0.6])
    mask = xx + yy < 1.4 * (h + w) / 2
    samples = []
    for p in range(n_photos):
        usable = np.ones((h, w), bool)
        for _ in range(4):
            cy, cx, r = rng.integers(0, h), rng.integers(0, w), rng.integers(4, 20)
            usable &= (yy - cy) ** 2 + (xx - cx) ** 2 > r * r
        usable &= rng.random((h, w)) > 0.02  # scattered single texels too
        rgb = np.clip(base * rng.uniform(0.8, 1.2, 3) + rng.normal(0, 2, (h, w, 3)), 0, 255)
        samples.append(_sample(p, rgb, usable, float((usable & mask).sum() / mask.sum()) * rng.uniform(0.8, 1.0)))
    return samples, mask


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_gpu_blend_equals_the_numpy_reference_within_1_level(gl_clean, seed):
    samples, mask = _random_facade(seed)
    gpu = blend_facade(gl_clean, samples, mask, SETTINGS)
    ref = blend_reference(samples, mask, SETTINGS, distances=lambda areas, cap: distance_to_areas(gl_clean, areas, cap))
    assert gpu.rgba.dtype == np.uint8 and gpu.source.dtype == np.int32
    assert np.array_equal(gpu.rgba[..., 3], ref.rgba[..., 3])
    assert np.abs(gpu.rgba.astype(int) - ref.rgba).max() <= BLEND_MAX_LEVELS
    assert (gpu.source != ref.source).mean() <= SOURCE_MISMATCH_SHARE
    assert gpu.ranking == ref.ranking and len(gpu.ranking) == 5


def test_gpu_blend_with_jump_flooding_matches_the_exact_reference(gl_clean):
    """With the exact distances as well: JFA's rare misses (distance.JFA_TOLERANCE) move a few texels."""
    samples, mask = _random_facade(3)
    gpu = blend_facade(gl_clean, samples, mask, SETTINGS)
    ref = blend_reference(samples, mask, SETTINGS)
    d = np.abs(gpu.rgba.astype(int) - ref.rgba)[mask]
    assert (d <= BLEND_MAX_LEVELS).mean() >= 0.999
    assert d.max() <= 4


def test_a_facades_texture_does_not_depend_on_the_facades_batched_with_it(gl_clean):
    """blend_facades (as bake() calls it, every facade at once) gives each facade, bit for bit, the
    texture blend_facade gives it alone; small batches (MAX_BATCH_TEXEL_STEPS) change nothing."""
    import fxtex.stages.blend as blend

    facades = {f: _random_facade(10 + f, n_photos=2 + f, shape=(30 + 7 * f, 50 - 5 * f)) for f in range(5)}
    facades[5] = (facades[0][0][:1], facades[0][1])  # one photo: nothing to blend
    samples = {f: s for f, (s, _) in facades.items()}
    masks = {f: m for f, (_, m) in facades.items()}
    together = blend.blend_facades(gl_clean, samples, masks, SETTINGS)
    old = blend.MAX_BATCH_TEXEL_STEPS
    blend.MAX_BATCH_TEXEL_STEPS = 5000
    try:
        grouped = blend.blend_facades(gl_clean, samples, masks, SETTINGS)
    finally:
        blend.MAX_BATCH_TEXEL_STEPS = old
    for f in facades:
        alone = blend_facade(gl_clean, samples[f], masks[f], SETTINGS)
        for got in (together[f], grouped[f]):
            assert np.array_equal(got.rgba, alone.rgba) and np.array_equal(got.source, alone.source)
            assert got.ranking == alone.ranking


def test_supplies_the_same_texels_as_master_and_fill(gl_clean):
    samples, mask = _random_facade(4)
    got = blend_facade(gl_clean, samples, mask, SETTINGS)
    plain = mosaic_facade(samples, mask, SETTINGS.texel_size)
    assert np.array_equal(got.rgba[..., 3], plain.rgba[..., 3])
    assert np.array_equal(got.source == NO_PHOTO, plain.source == NO_PHOTO)
    assert got.ranking == plain.ranking and got.scores == plain.scores


@pytest.mark.parametrize("case", ["one photo", "band 0"])
def test_equals_mosaic_facade_where_nothing_is_blended(gl_clean, case):
    samples, mask = _random_facade(5)
    settings = SETTINGS
    if case == "one photo":
        samples = samples[:1]
    else:
        settings = replace(SETTINGS, blend_band_texels=0)
    got = blend_facade(gl_clean, samples, mask, settings)
    plain = mosaic_facade(samples, mask, settings.texel_size)
    assert np.array_equal(got.rgba, plain.rgba)
    assert np.array_equal(got.source, plain.source)


def test_the_colour_ramps_across_the_seam_on_the_masters_side(gl_clean):
    """Master grey 100 with its left half occluded, slave grey 200 everywhere: the slave fills the
    left half; in the B texels right of the border the slave's share falls linearly
    (a = d_K / (d_F + d_K) = (B + 1 - d) / (B + 1)), in linear RGB; beyond, the master is untouched."""
    h, w, B = 20, 60, 8
    mask = np.ones((h, w), bool)
    left = np.zeros((h, w), bool)
    left[:, :30] = True
    master = _sample(0, np.full((h, w, 3), 100), ~left, 0.5)
    slave = _sample(1, np.full((h, w, 3), 200), np.ones((h, w), bool), 0.4)
    tex = blend_facade(gl_clean, [master, slave], mask, replace(SETTINGS, blend_band_texels=B))
    row = tex.rgba[h // 2, :, 0].astype(float)
    assert np.all(row[:30] == 200) and np.all(row[30 + B:] == 100)
    from fxtex.stages.balance import linear_to_srgb, srgb_to_linear

    d = np.arange(1, B + 1)
    a = (B + 1 - d) / (B + 1)
    lo, hi = srgb_to_linear(np.float32(100 / 255)), srgb_to_linear(np.float32(200 / 255))
    want = np.floor(255 * linear_to_srgb(lo * (1 - a) + hi * a) + 0.5)
    assert np.abs(row[30:30 + B] - want).max() <= 1
    assert np.all(np.diff(row) <= 0) and np.abs(np.diff(row)).max() <= 20  # the 100-level step, spread
    # source: the photo of larger weight (slave while a > 1/2)
    assert np.array_equal(tex.source[h // 2, 30:30 + B] == 1, a > 0.5)


def test_seam_pairs_are_the_neighbours_from_different_photos():
    source = np.array([[0, 0, 1], [0, 2, 1], [NO_PHOTO, 2, 1]], np.int32)
    a, b = seam_pairs(source, np.ones((3, 3), bool))
    got = sorted(map(tuple, np.concatenate([a, b], 1)))
    assert got == sorted([(0, 1, 0, 2), (1, 1, 1, 2), (2, 1, 2, 2), (0, 1, 1, 1), (1, 0, 1, 1)])


# --------------------------------------------------------------------------------------------
# issue 4 "Done when": +-15 % per-photo gains
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def gain_scene(tmp_path_factory):
    root = tmp_path_factory.mktemp("gains") / "scene"
    write_synthetic_scene(root, SynthSpec(n_buildings=4, width=640, height=480, photos_per_direction=2,
                                          gain_jitter=0.15, seed=11))
    return root


def test_balancing_and_blending_cut_the_seam_step_by_60_percent(gain_scene, gl):
    scene = load_scene(gain_scene)
    truth = load_truth(gain_scene / "truth")
    # the occluder marking (consensus, issue 15) learns its colours from the vote's rejections, which
    # the exposure differences left by balance=False change: pinned off, so that only balance and
    # blend differ between the two bakes and the coverage check below is about them
    base = replace(scene.settings, consensus_occluder_holes=False)
    plain = bake(scene, replace(base, balance=False, blend=False), gl=gl)
    both = bake(scene, replace(base, balance=True, blend=True), gl=gl)
    s0, s1 = seam_step(plain, truth), seam_step(both, truth)
    e0, e1 = evaluate_bake(plain, truth, seed=1), evaluate_bake(both, truth, seed=1)
    assert s0.pairs > 500 and s1.pairs > 500
    assert s1.step <= (1 - MIN_SEAM_STEP_CUT) * s0.step, (s0, s1)
    assert e1.psnr_db > e0.psnr_db, (e0.summary(), e1.summary())
    assert abs(e1.coverage - e0.coverage) < 1e-9
