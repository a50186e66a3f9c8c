"""Consensus of 3+ photos against unmodelled occluders (fxtex/consensus.py): the GPU pass against its
numpy twin, the rule on hand-made stacks, and the issue's figure on a synthetic scene with trees and
cars (fxtex.synth occluders: in the photos, not in buildings.obj nor the texture truth)."""
from dataclasses import replace

import numpy as np
import pytest

from fxtex.pipeline import bake
from fxtex.scene.load import load_scene
from fxtex.settings import BakeSettings
from fxtex.stages.cielab import srgb_to_lab
from fxtex.stages.consensus import (
    GPU_TOLERANCE_DELTA_E,
    consensus_gpu,
    consensus_reference,
    consensus_samples,
)
from fxtex.stages.mosaic import FacadeSample
from fxtex.stages.resample import STATUS_OCCLUDED, STATUS_REJECTED, STATUS_USABLE
from fxtex.synth import SynthSpec, load_truth, write_synthetic_scene
from fxtex.synth.evaluate import occluder_leak

#: issue 4 "Done when": leak behind occluders, where 3+ photos see the facade, falls by at least this
MIN_LEAK_REDUCTION = 0.70
#: the vote alone (steps 1-5); the occluder marking (steps 6-8) has tests/test_occluder_holes.py
SETTINGS = BakeSettings(consensus=True, consensus_occluder_holes=False)


def _wall(rng, h=40, w=50):
    """(h, w, 3) float: a light wall with smooth structure (sRGB 0..255)."""
    yy, xx = np.mgrid[0:h, 0:w]
    base = np.array([196.0, 178.0, 150.0])
    return base + 14 * np.sin(xx / 4.0)[..., None] + 10 * np.cos(yy / 5.0)[..., None] + rng.normal(0, 2, (h, w, 3))


def _photos(rng, wall, k, noise=2.5):
    """(k, h, w, 4) uint8 samples of ``wall``, each with its own noise, all usable."""
    h, w = wall.shape[:2]
    out = np.empty((k, h, w, 4), np.uint8)
    out[..., :3] = np.clip(np.rint(wall[None] + rng.normal(0, noise, (k, h, w, 3))), 0, 255)
    out[..., 3] = STATUS_USABLE
    return out


def _disc(shape, centre, radius):
    yy, xx = np.mgrid[0:shape[0], 0:shape[1]]
    return (yy - centre[0]) ** 2 + (xx - centre[1]) ** 2 <= radius ** 2


def _as_samples(stack, fid=0):
    return {fid: [FacadeSample(i, s.copy(), 1.0, 30.0, 0.1) for i, s in enumerate(stack)]}


def test_srgb_to_lab_matches_published_values():
    lab = srgb_to_lab(np.array([[255, 255, 255], [0, 0, 0], [255, 0, 0], [0, 255, 0], [0, 0, 255], [128, 128, 128]], np.uint8))
    want = np.array([[100.0, 0.0, 0.0], [0.0, 0.0, 0.0], [53.24, 80.09, 67.20], [87.73, -86.18, 83.18],
                     [32.30, 79.19, -107.86], [53.59, 0.0, 0.0]])
    np.testing.assert_allclose(lab, want, atol=0.01)


@pytest.mark.parametrize("k", [1, 2, 3, 4, 5, 8, 9, 16, 31, 32, 33])
def test_gpu_pass_equals_numpy_reference(gl_clean, k):
    """Random stacks (random colours, statuses, outliers, polygon mask): median Lab, distances and
    their 3 x 3 means within GPU_TOLERANCE_DELTA_E (float32 against float64); the decisions agree
    wherever the reference's deciding value is farther than that from the threshold."""
    rng = np.random.default_rng(100 + k)
    h, w = 29, 43
    base = rng.integers(0, 256, (h, w, 3))
    rgba = np.zeros((k, h, w, 4), np.uint8)
    rgba[..., :3] = np.clip(base[None] + rng.normal(0, 12, (k, h, w, 3)), 0, 255)
    rgba[..., 3] = np.where(rng.random((k, h, w)) < 0.8, STATUS_USABLE, rng.integers(0, 6, (k, h, w)))
    wild = rng.random((k, h, w)) < 0.1
    rgba[wild, :3] = rng.integers(0, 256, (int(wild.sum()), 3))
    mask = rng.random((h, w)) < 0.9
    ref = consensus_reference(rgba, mask, 3, 20.0)
    got = consensus_gpu(gl_clean, rgba, mask, 3, 20.0)
    np.testing.assert_array_equal(got.count, ref.count)
    tol = GPU_TOLERANCE_DELTA_E
    for name in ("median_lab", "delta_e"):
        a, b = getattr(got, name), getattr(ref, name)
        np.testing.assert_array_equal(np.isfinite(a), np.isfinite(b), err_msg=name)
        fin = np.isfinite(b)
        assert not fin.any() or np.abs(a[fin] - b[fin]).max() <= tol, name
    both = np.isfinite(got.smoothed) & np.isfinite(ref.smoothed)
    assert not both.any() or np.abs(got.smoothed[both] - ref.smoothed[both]).max() <= tol
    # a decision can differ only at a texel where a distance or a mean lies within tol of the
    # threshold (and through "none where all would be")
    near = (np.abs(ref.delta_e - 20.0) <= tol) | (np.abs(ref.smoothed - 20.0) <= tol)
    clear = ~near.any(axis=0)
    np.testing.assert_array_equal(np.isfinite(got.smoothed)[:, clear], np.isfinite(ref.smoothed)[:, clear])
    np.testing.assert_array_equal(got.reject[:, clear], ref.reject[:, clear])
    assert clear.mean() > 0.99
    if k >= 3:
        assert ref.reject.any()  # the stacks do exercise rejection


def test_a_facade_too_large_for_one_dispatch_goes_in_bands_with_the_same_result(gl_clean, monkeypatch):
    from fxtex.stages import consensus_common

    rng = np.random.default_rng(7)
    wall = _wall(rng, 61, 37)
    stack = _photos(rng, wall, 5)
    for k, centre in enumerate([(10, 10), (30, 20), (50, 8)]):
        stack[k, _disc(wall.shape[:2], centre, 6), :3] = (34, 62, 28)
    mask = np.ones(wall.shape[:2], bool)
    whole = consensus_reference(stack, mask, 3, 20.0)
    monkeypatch.setattr(consensus_common, "MAX_DISPATCH_SAMPLE_TEXELS", 5 * 37 * 9)  # bands of 7 rows + halo
    assert len(consensus_common._bands(5, 61, 37, 1)) == 9
    banded = consensus_gpu(gl_clean, stack, mask, 3, 20.0)
    np.testing.assert_array_equal(banded.reject, whole.reject)
    np.testing.assert_array_equal(np.isfinite(banded.smoothed), np.isfinite(whole.smoothed))
    out = consensus_samples(gl_clean, _as_samples(stack), {0: mask}, SETTINGS)[0]
    np.testing.assert_array_equal(np.stack([s.rgba[..., 3] == STATUS_REJECTED for s in out]), whole.reject)
    assert whole.reject.sum() > 300


def test_the_sorting_network_sorts():
    """0-1 principle: a comparator network sorts every input iff it sorts every 0/1 input."""
    from fxtex.stages.consensus import sorting_network

    for n in range(1, 13):
        x = ((np.arange(2 ** n)[:, None] >> np.arange(n)) & 1).astype(np.int8)
        for i, j in sorting_network(n):
            x[:, i], x[:, j] = np.minimum(x[:, i], x[:, j]), np.maximum(x[:, i], x[:, j])
        assert (np.diff(x, axis=1) >= 0).all(), n
    x = np.random.default_rng(1).random((2000, 40))
    for i, j in sorting_network(40):
        x[:, i], x[:, j] = np.minimum(x[:, i], x[:, j]), np.maximum(x[:, i], x[:, j])
    assert (np.diff(x, axis=1) >= 0).all()


def test_a_facades_result_does_not_depend_on_the_facades_batched_with_it(gl_clean):
    """consensus_samples batches many facades (and sample counts) per dispatch: each facade's
    rejections equal those it gets alone, bit for bit."""
    rng = np.random.default_rng(21)
    stacks, masks = {}, {}
    for fid, (k, h, w) in enumerate([(4, 23, 31), (9, 17, 40), (3, 35, 12), (6, 8, 9), (33, 12, 14)]):
        stack = _photos(rng, _wall(rng, h, w), k, noise=6.0)
        stack[0, _disc((h, w), (h // 2, w // 2), 4), :3] = (30, 80, 30)
        stack[..., 3] = np.where(rng.random((k, h, w)) < 0.85, STATUS_USABLE, STATUS_OCCLUDED)
        stacks[fid], masks[fid] = stack, rng.random((h, w)) < 0.9
    together = consensus_samples(gl_clean, {f: _as_samples(s)[0] for f, s in stacks.items()}, masks, SETTINGS)
    for fid, stack in stacks.items():
        alone = consensus_samples(gl_clean, _as_samples(stack, fid), masks, SETTINGS)[fid]
        for a, b in zip(alone, together[fid]):
            np.testing.assert_array_equal(a.rgba, b.rgba)
            assert a.coverage == b.coverage
    assert any((s.rgba[..., 3] == STATUS_REJECTED).any() for g in together.values() for s in g)


def test_a_blob_one_of_four_photos_paints_is_rejected_there_and_nowhere_else(gl_clean):
    rng = np.random.default_rng(1)
    wall = _wall(rng)
    stack = _photos(rng, wall, 4)
    blob = _disc(wall.shape[:2], (18, 22), 7)
    stack[2, blob, :3] = (34, 62, 28)  # a tree crown in photo 2 (CIE76 > 44 from the wall)
    mask = np.ones(wall.shape[:2], bool)
    mask[:, :3] = False  # the facade polygon leaves out a strip
    out = consensus_samples(gl_clean, _as_samples(stack), {0: mask}, SETTINGS)[0]
    rejected = np.stack([s.rgba[..., 3] == STATUS_REJECTED for s in out])
    np.testing.assert_array_equal(rejected[2], blob & mask)
    assert not rejected[[0, 1, 3]].any()
    # everything else untouched, coverage recomputed
    for s, before in zip(out, stack):
        keep = s.rgba[..., 3] != STATUS_REJECTED
        np.testing.assert_array_equal(s.rgba[keep], before[keep])
    assert out[2].coverage == pytest.approx(1.0 - (blob & mask).sum() / mask.sum())
    assert out[0].coverage == 1.0


def test_with_two_photos_nothing_is_rejected(gl_clean):
    rng = np.random.default_rng(2)
    wall = _wall(rng)
    stack = _photos(rng, wall, 2)
    stack[1, _disc(wall.shape[:2], (20, 25), 8), :3] = (48, 90, 38)
    mask = np.ones(wall.shape[:2], bool)
    out = consensus_samples(gl_clean, _as_samples(stack), {0: mask}, SETTINGS)[0]
    for s, before in zip(out, stack):
        np.testing.assert_array_equal(s.rgba, before)
        assert s.coverage == 1.0


def test_texels_that_fewer_than_three_photos_see_keep_the_papers_rule(gl_clean):
    """Four photos, but where two of them are occluded by a building (STATUS_OCCLUDED) only two
    see the texel: the blob a third photo paints there stays."""
    rng = np.random.default_rng(3)
    wall = _wall(rng)
    stack = _photos(rng, wall, 4)
    left = np.zeros(wall.shape[:2], bool)
    left[:, :20] = True
    stack[0, left, 3] = STATUS_OCCLUDED
    stack[1, left, 3] = STATUS_OCCLUDED
    blob = _disc(wall.shape[:2], (20, 10), 5) | _disc(wall.shape[:2], (20, 35), 5)
    stack[2, blob, :3] = (48, 90, 38)
    out = consensus_samples(gl_clean, _as_samples(stack), {0: np.ones(wall.shape[:2], bool)}, SETTINGS)[0]
    rejected = out[2].rgba[..., 3] == STATUS_REJECTED
    np.testing.assert_array_equal(rejected, blob & ~left)


def test_a_single_noisy_texel_is_not_rejected(gl_clean):
    rng = np.random.default_rng(4)
    wall = _wall(rng)
    stack = _photos(rng, wall, 5)
    stack[1, 10, 10, :3] = (20, 200, 20)          # a lone outlier texel (JPEG, a bird)
    stack[3, 30, 40, :3] = (255, 255, 255)
    out = consensus_samples(gl_clean, _as_samples(stack), {0: np.ones(wall.shape[:2], bool)}, SETTINGS)[0]
    assert not any((s.rgba[..., 3] == STATUS_REJECTED).any() for s in out)


def test_where_every_photo_disagrees_none_is_rejected(gl_clean):
    """Three photos with three unrelated colours, each far (CIE76 > 78) from their per-channel
    median: no consensus, so the paper's rule decides."""
    h, w = 12, 12
    stack = np.zeros((3, h, w, 4), np.uint8)
    stack[..., 3] = STATUS_USABLE
    stack[0, ..., :3] = (20, 20, 230)
    stack[1, ..., :3] = (20, 230, 230)
    stack[2, ..., :3] = (230, 120, 20)
    ref = consensus_reference(stack, np.ones((h, w), bool), 3, 20.0)
    assert np.isfinite(ref.delta_e).all() and (ref.delta_e > 20).all()
    assert not ref.reject.any()


def test_consensus_samples_returns_new_arrays_and_leaves_the_input_alone(gl_clean):
    rng = np.random.default_rng(5)
    wall = _wall(rng)
    stack = _photos(rng, wall, 3)
    stack[0, _disc(wall.shape[:2], (20, 25), 6), :3] = (30, 30, 30)
    samples = _as_samples(stack)
    before = [s.rgba.copy() for s in samples[0]]
    out = consensus_samples(gl_clean, samples, [np.ones(wall.shape[:2], bool)], SETTINGS)
    assert (out[0][0].rgba[..., 3] == STATUS_REJECTED).any()
    for s, b, o in zip(samples[0], before, out[0]):
        np.testing.assert_array_equal(s.rgba, b)
        assert s.coverage == 1.0
        assert not np.shares_memory(o.rgba, s.rgba)
        assert (o.photo, o.mean_incidence_deg, o.mean_gsd_m) == (s.photo, s.mean_incidence_deg, s.mean_gsd_m)


def test_bad_settings_are_refused(gl_clean):
    with pytest.raises(ValueError, match="consensus_min_photos"):
        consensus_samples(gl_clean, {}, {}, replace(SETTINGS, consensus_min_photos=1))
    with pytest.raises(ValueError, match="consensus_max_delta_e"):
        consensus_samples(gl_clean, {}, {}, replace(SETTINGS, consensus_max_delta_e=0.0))
    with pytest.raises(ValueError, match="mask"):
        consensus_reference(np.zeros((3, 4, 4, 4), np.uint8), np.ones((5, 4), bool), 3, 20.0)


# --- the figure ----------------------------------------------------------------------
#: trees and cars on the streets; five stations per direction, so that behind a tree three or more
#: photos see the wall where the parallax between them uncovers it
OCCLUDER_SCENE = SynthSpec(n_buildings=6, width=640, height=480, photos_per_direction=5, occluders=40, supersample=1, seed=11)


@pytest.fixture(scope="module")
def occluder_scene(tmp_path_factory):
    root = tmp_path_factory.mktemp("occluders") / "scene"
    write_synthetic_scene(root, OCCLUDER_SCENE)
    return root


def _covered(result) -> float:
    """Covered polygon texels / polygon texels over the baked facades."""
    n = sum(int(t.mask.sum()) for t in result.textures.values())
    return sum(t.coverage * int(t.mask.sum()) for t in result.textures.values()) / n


def test_consensus_cuts_occluder_leak_by_70_percent(occluder_scene, gl):
    """Behind an occluder (the plain bake's master photo of the facade sees a tree or car there, the
    building model nothing), where three or more photos see the wall itself: leak rate falls by at
    least 70%, and the bake covers as much as without the pass. The other passes as in the settings."""
    scene = load_scene(occluder_scene)
    truth = load_truth(occluder_scene)
    base = replace(scene.settings, consensus=False, consensus_occluder_holes=False)
    plain = bake(scene, base, gl=gl)
    voted = bake(scene, replace(base, consensus=True), gl=gl)
    leak = occluder_leak(plain, [plain, voted], truth, stride=3)
    seen = leak.seen
    assert seen.texels >= 150, leak
    assert seen.rate(0) > 0.2, leak  # the occluders do leak into the plain bake
    assert seen.reduction(1, 0) >= MIN_LEAK_REDUCTION, leak
    assert _covered(voted) >= _covered(plain) - 1e-4
    assert "consensus" in voted.timings and "consensus" not in plain.timings


@pytest.mark.parametrize("k", [1, 8, 32, 33, 70])
def test_vote_bits_unpack_to_the_flags_they_were_packed_from(k):
    from fxtex.stages.consensus_common import _pack_bits, _unpack_bits
    flags = np.random.default_rng(k).random((k, 9, 13)) < 0.3
    words = _pack_bits(flags)
    assert words.shape == (-(-k // 32), 9, 13) and words.dtype == np.uint32
    np.testing.assert_array_equal(_unpack_bits(words, k), flags)
