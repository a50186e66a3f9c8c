"""Colour balancing (fxtex.stages.balance): the joint solve recovers known per-photo gains from synthetic
overlaps, also with occluder outliers; the apply (table lookups) equals its numpy twin."""
import numpy as np
import pytest

from fxtex.settings import BakeSettings
from fxtex.stages.balance import (
    OverlapStats,
    apply_gains,
    apply_gains_reference,
    balance_samples,
    linear_to_srgb,
    overlap_statistics,
    solve_gains,
    srgb_to_linear,
    transfer_tables,
)
from fxtex.stages.mosaic import FacadeSample
from fxtex.stages.resample import STATUS_OCCLUDED, STATUS_USABLE

#: stated tolerances
GAIN_REL_TOL = 0.01          # recovered gains within 1 % of the truth
APPLY_MAX_LEVELS = 1         # apply (float64 tables) vs numpy twin (float32 curves), 8-bit levels


def _scene(seed: int, n_photos: int = 6, n_facades: int = 10, jitter: float = 0.15, outliers: float = 0.0,
           shape=(48, 64)):
    """Synthetic facades seen by random photo subsets. Photo i scales the true linear colour by t_i
    (per channel, exp(N(0, jitter)) clipped to +-2 jitter); ``outliers``: share of each sample's
    usable texels replaced by random colours (an occluder only that photo sees).
    Returns samples, masks, the expected gains (1 / t normalised to sum log = 0 per channel)."""
    rng = np.random.default_rng(seed)
    t = np.exp(np.clip(rng.normal(0, jitter, (n_photos, 3)), -2 * jitter, 2 * jitter))
    h, w = shape
    samples, masks = {}, {}
    for fid in range(n_facades):
        truth = rng.uniform(0.03, 0.7, (h, w, 3)).astype(np.float32)
        mask = np.ones((h, w), bool)
        mask[:, : rng.integers(0, w // 4)] = False  # a polygon that is not the whole rectangle
        masks[fid] = mask
        photos = np.sort(rng.choice(n_photos, size=rng.integers(2, n_photos + 1), replace=False))
        group = []
        for p in photos:
            rgb = np.floor(255 * linear_to_srgb(truth * t[p].astype(np.float32)) + 0.5).astype(np.uint8)
            alpha = np.full((h, w), STATUS_USABLE, np.uint8)
            r0, c0 = rng.integers(0, h // 2), rng.integers(0, w // 2)  # an occluded block
            alpha[r0:r0 + h // 3, c0:c0 + w // 3] = STATUS_OCCLUDED
            if outliers:
                bad = (rng.random((h, w)) < outliers) & (alpha == STATUS_USABLE)
                rgb[bad] = rng.integers(0, 256, (int(bad.sum()), 3), dtype=np.uint8)
            group.append(FacadeSample(int(p), np.dstack([rgb, alpha]), 1.0, 30.0, 0.1))
        samples[fid] = group
    expected = 1 / t
    expected /= np.exp(np.log(expected).mean(axis=0))
    return samples, masks, expected


def test_srgb_curve_round_trips_every_8_bit_level():
    v = np.arange(256) / np.float32(255)
    back = np.floor(255 * linear_to_srgb(srgb_to_linear(v)) + 0.5)
    assert np.array_equal(back, np.arange(256))


def test_solve_recovers_known_gains_within_1_percent():
    samples, masks, expected = _scene(seed=1)
    gains = solve_gains(overlap_statistics(samples, masks), 6)
    assert gains.shape == (6, 3) and gains.dtype == np.float64
    assert np.max(np.abs(gains / expected - 1)) < GAIN_REL_TOL


def test_solve_is_robust_to_20_percent_outlier_texels():
    samples, masks, expected = _scene(seed=2, outliers=0.20)
    gains = solve_gains(overlap_statistics(samples, masks), 6)
    assert np.max(np.abs(gains / expected - 1)) < GAIN_REL_TOL


def test_solve_bounds_the_say_of_a_facade_whose_overlap_is_mostly_occluder():
    """Huber IRLS: one (facade, pair) statistic off by 30 % barely moves the gains."""
    samples, masks, expected = _scene(seed=3, n_facades=14)
    stats = overlap_statistics(samples, masks)
    bad = stats.log_ratio.copy()
    bad[0] += np.log(1.3)
    gains = solve_gains(OverlapStats(stats.pairs, bad, stats.weight, stats.facade), 6)
    assert np.max(np.abs(gains / expected - 1)) < GAIN_REL_TOL


def test_gains_keep_the_scene_exposure_and_isolated_photos_keep_gain_1():
    samples, masks, _ = _scene(seed=4, n_photos=5)
    gains = solve_gains(overlap_statistics(samples, masks), 7)  # photos 5 and 6 overlap nothing
    seen = sorted({s.photo for g in samples.values() for s in g})
    assert np.allclose(np.log(gains[seen]).sum(axis=0), 0, atol=1e-9)
    assert np.array_equal(gains[5:], np.ones((2, 3)))


def test_statistics_of_chunks_concatenate_to_those_of_the_whole():
    samples, masks, _ = _scene(seed=5)
    whole = overlap_statistics(samples, masks)
    a = overlap_statistics({k: v for k, v in samples.items() if k < 5}, masks)
    b = overlap_statistics({k: v for k, v in samples.items() if k >= 5}, masks)
    both = OverlapStats.concatenate([a, b])
    assert np.array_equal(both.pairs, whole.pairs) and np.allclose(both.log_ratio, whole.log_ratio)
    assert np.allclose(solve_gains(both, 6), solve_gains(whole, 6))


def test_apply_equals_the_numpy_reference_within_1_level(gl_clean):
    rng = np.random.default_rng(6)
    samples = {fid: [FacadeSample(p, rng.integers(0, 256, (int(rng.integers(1, 90)), int(rng.integers(1, 70)), 4),
                                                   dtype=np.uint8), 1.0, 30.0, 0.1)
                     for p in rng.choice(5, size=3, replace=False)] for fid in range(7)}
    gains = rng.uniform(0.6, 1.6, (5, 3))
    gpu = apply_gains(gl_clean, samples, gains)
    ref = apply_gains_reference(samples, gains)
    tables = transfer_tables(gains)
    diffs = []
    for fid in samples:
        for s, g, r in zip(samples[fid], gpu[fid], ref[fid]):
            # exactly the photo's transfer tables, channel by channel (two 16-bit lookups a texel)
            for c in range(3):
                np.testing.assert_array_equal(g.rgba[..., c], tables[s.photo, c][s.rgba[..., c]])
            assert g.photo == s.photo and g.rgba.shape == s.rgba.shape and g.rgba.dtype == np.uint8
            assert np.array_equal(g.rgba[..., 3], s.rgba[..., 3]), "alpha (STATUS_*) must not change"
            diffs.append(np.abs(g.rgba[..., :3].astype(int) - r.rgba[..., :3]).ravel())
    d = np.concatenate(diffs)
    assert d.max() <= APPLY_MAX_LEVELS
    assert (d == 0).mean() > 0.99


def test_applied_gains_equalise_the_photos(gl_clean):
    samples, masks, expected = _scene(seed=7)
    out = balance_samples(gl_clean, samples, masks, BakeSettings(), n_photos=6)
    after = solve_gains(overlap_statistics(out, masks), 6)
    assert np.max(np.abs(after - 1)) < GAIN_REL_TOL


def test_given_gains_are_used_as_they_are(gl_clean):
    samples, masks, _ = _scene(seed=8, n_facades=3)
    gains = np.tile([1.2, 1.0, 0.8], (6, 1))
    out = balance_samples(gl_clean, samples, masks, BakeSettings(), n_photos=6, gains=gains)
    ref = apply_gains_reference(samples, gains)
    for fid in samples:
        for a, b in zip(out[fid], ref[fid]):
            assert np.abs(a.rgba.astype(int) - b.rgba).max() <= APPLY_MAX_LEVELS
    with pytest.raises(ValueError, match="gains"):
        balance_samples(gl_clean, samples, masks, BakeSettings(), n_photos=6, gains=gains[:3])


def test_ratios_of_facades_taken_together_equal_those_of_each_alone():
    """overlap_statistics takes the facades of one sample count together (subsets padded to the
    largest): each facade's pairs, overlap counts, log ratios and pair indices equal those it gets
    alone, bit for bit (facades of 48 x 64 and 90 x 60 texels: subsets of 2304 texels and more)."""
    from fxtex.stages.balance import _facade_log_ratios, _facades_log_ratios
    samples, masks, _ = _scene(seed=12, n_facades=6)
    big, big_masks, _ = _scene(seed=13, n_facades=4, shape=(90, 60))
    samples.update({10 + f: g for f, g in big.items()})
    masks.update({10 + f: m for f, m in big_masks.items()})
    by_n = {}
    for fid in sorted(samples):
        by_n.setdefault(len(samples[fid]), []).append(fid)
    assert max(map(len, by_n.values())) >= 2
    for fids in by_n.values():
        together = _facades_log_ratios([(fid, samples[fid], masks[fid]) for fid in fids])
        for fid, got in zip(fids, together):
            for a, b in zip(got, _facade_log_ratios(fid, samples[fid], masks[fid])):
                assert a.dtype == b.dtype
                np.testing.assert_array_equal(a, b)
