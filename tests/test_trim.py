"""NCC border trimming (fxtex.stages.trim): the rule on crafted borders, the GPU pass against its numpy
twin, the pipeline stage, and the issue-4 experiment against the ground truth."""
import importlib.util
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fxtex.settings import BakeSettings
from fxtex.stages.mosaic import FacadeSample
from fxtex.stages.resample import STATUS_OCCLUDED, STATUS_OUTSIDE, STATUS_TRIMMED, STATUS_USABLE
from fxtex.stages.trim import TWIN_TOLERANCE, border_stability, check_settings, trim_masks, trim_reference, trim_samples

SETTINGS = BakeSettings()
FACADE_RGB = np.array([200.0, 180.0, 150.0])
OCCLUDER_RGB = np.array([90.0, 60.0, 45.0])


def smooth_noise(rng, h, w, cell):
    """(h, w) float, about unit variance, features ~cell texels wide (bilinear upsampling)."""
    gh, gw = h // cell + 2, w // cell + 2
    g = rng.normal(size=(gh, gw))
    y = np.arange(h) / cell
    x = np.arange(w) / cell
    y0, x0 = y.astype(int), x.astype(int)
    fy, fx = (y - y0)[:, None], (x - x0)[None, :]
    return (g[y0][:, x0] * (1 - fy) * (1 - fx) + g[y0 + 1][:, x0] * fy * (1 - fx)
            + g[y0][:, x0 + 1] * (1 - fy) * fx + g[y0 + 1][:, x0 + 1] * fy * fx)


def facade_texture(rng, h, w):
    """(h, w, 3) float: stucco with stains and a grid of dark windows (about fxtex.synth's at
    0.15 m texels: storeys of ~21 texels, windows ~8 x 6)."""
    img = FACADE_RGB + 12.0 * smooth_noise(rng, h, w, 6)[..., None]
    period_y, period_x = rng.integers(18, 24), rng.integers(12, 20)
    ph, pw = rng.integers(6, 10), rng.integers(4, 7)
    yy, xx = np.mgrid[:h, :w]
    win = ((yy + rng.integers(0, 20)) % period_y < ph) & ((xx + rng.integers(0, 20)) % period_x < pw)
    img[win] = np.array([40.0, 50.0, 80.0]) + 6.0 * rng.normal(size=(int(win.sum()), 1))
    return img


def crafted_sample(rng, h=90, w=110, strip=2, shape="corner"):
    """A photo's sample whose occluder shows ``strip`` texels beyond the area marked occluded
    (towards the top and left), as an orientation error makes it: (rgba, mask, strip texels)."""
    yy, xx = np.mgrid[:h, :w]
    y0, x0 = int(rng.integers(h // 4, h // 2)), int(rng.integers(w // 4, w // 2))
    if shape == "corner":
        marked = (yy >= y0) & (xx >= x0)
        shown = (yy >= y0 - strip) & (xx >= x0 - strip)
    else:  # a slanted edge
        slope = rng.uniform(0.3, 1.5)
        marked = (yy - y0) > slope * (xx - x0)
        shown = (yy - y0 + strip * np.hypot(1, slope)) > slope * (xx - x0)
    occluder = OCCLUDER_RGB + 8.0 * smooth_noise(rng, h, w, 4)[..., None]
    img = np.where(shown[..., None], occluder, facade_texture(rng, h, w))
    img += rng.normal(0, 1.5, img.shape)  # sensor / JPEG noise
    rgba = np.zeros((h, w, 4), np.uint8)
    rgba[..., :3] = np.clip(np.rint(img), 0, 255)
    rgba[..., 3] = np.where(marked, STATUS_OCCLUDED, STATUS_USABLE)
    mask = np.ones((h, w), bool)
    mask[:, :3] = False                                  # polygon edges
    mask[h - 6:, : w // 5] = False
    rgba[: 2, :, 3] = STATUS_OUTSIDE                     # a frame edge
    return rgba, mask, shown & ~marked & mask


def straight_border(profile_across, profile_along=None, h=40, x0=30, w=60):
    """A vertical border at column x0 (occluded to its right); luminance-grey texels whose value
    is profile_across[x0 - x] (distance to the border) plus profile_along[y]."""
    yy, xx = np.mgrid[:h, :w]
    k = np.clip(x0 - xx, 0, len(profile_across) - 1)
    v = np.asarray(profile_across, float)[k] + (0.0 if profile_along is None else np.asarray(profile_along)[yy])
    rgba = np.zeros((h, w, 4), np.uint8)
    rgba[..., :3] = np.clip(np.rint(255 * v), 0, 255)[..., None]
    rgba[..., 3] = np.where(xx >= x0, STATUS_OCCLUDED, STATUS_USABLE)
    return rgba, np.ones((h, w), bool)


# ---- the rule -------------------------------------------------------------------------------
def test_rows_that_continue_the_texture_are_stable_and_kept():
    along = 0.15 * np.sin(np.arange(40) / 2.0)
    rgba, mask = straight_border(np.full(30, 0.5), along)
    row, usable, stable, ncc, step = border_stability(rgba, mask, SETTINGS)
    band = usable & (row >= 1) & (row < SETTINGS.trim_band_texels)
    assert stable[band].all()
    assert np.nanmin(ncc[:, band]) > 0.99 and np.nanmax(step[:, band]) < 1e-3
    assert not trim_reference(rgba, mask, SETTINGS).any()


def test_a_flat_strip_of_another_level_is_removed_up_to_its_far_side():
    across = np.full(30, 0.6)
    across[1:3] = 0.3                     # rows 1 and 2: the occluder's edge, flat
    rgba, mask = straight_border(across)
    removed = trim_reference(rgba, mask, SETTINGS)
    assert removed[:, 28:30].all() and not removed[:, :28].any()


def test_a_textured_strip_that_does_not_correlate_is_removed():
    rng = np.random.default_rng(3)
    along = 0.1 * np.sin(np.arange(40) / 1.5)
    rgba, mask = straight_border(np.full(30, 0.55), along)
    # rows 1 and 2 show another texture at the same mean level: only the NCC can tell
    rgba[:, 28:30, :3] = np.clip(np.rint(255 * 0.55 + rng.normal(0, 25, (40, 2, 1))), 0, 255).astype(np.uint8)
    removed = trim_reference(rgba, mask, SETTINGS)
    assert removed[3:-3, 28:30].mean() > 0.9 and not removed[:, :26].any()


def test_the_occluders_strip_goes_and_a_clean_border_mostly_stays():
    """A clean border loses texels only where the facade's own structure (window edges) runs
    parallel to it within S rows: about a quarter of the band here (S = 4; 14 % with S = 2),
    which the other photos fill."""
    rng = np.random.default_rng(7)
    got, clean_removed, clean_band = [], 0, 0
    for i in range(6):
        rgba, mask, strip = crafted_sample(rng, strip=2, shape=("corner", "slanted")[i % 2])
        got.append(trim_reference(rgba, mask, SETTINGS)[strip].mean())
        rgba, mask, _ = crafted_sample(rng, strip=0, shape=("corner", "slanted")[i % 2])
        row, usable, _, _, _ = border_stability(rgba, mask, SETTINGS)
        band = usable & (row >= 1) & (row < SETTINGS.trim_band_texels)
        clean_removed += int((trim_reference(rgba, mask, SETTINGS) & band).sum())
        clean_band += int(band.sum())
    assert np.mean(got) > 0.9, got
    assert clean_removed / clean_band < 0.3


def test_settings_out_of_range_are_named():
    for name, value in (("trim_band_texels", 1), ("trim_window_texels", 0), ("trim_min_ncc", 2.0),
                        ("trim_stable_rows", 7), ("trim_max_step", 0.0), ("trim_flat_std", -1.0)):
        with pytest.raises(ValueError, match=name):
            check_settings(replace(SETTINGS, **{name: value}))


# ---- GPU pass against the numpy twin --------------------------------------------------------
@pytest.mark.parametrize("overrides", [{}, {"trim_stable_rows": 1, "trim_window_texels": 5},
                                       {"trim_stable_rows": 6, "trim_band_texels": 6, "trim_min_ncc": 0.3}])
def test_gpu_pass_matches_the_numpy_reference(gl_clean, overrides):
    """Stated tolerance (TWIN_TOLERANCE): the same decision on >= 99.5 % of the examined texels
    (float32 against float64 near the thresholds). The GPU crops and packs the samples; the
    reference sees each whole sample with the exact distances."""
    settings = replace(SETTINGS, **overrides)
    rng = np.random.default_rng(11)
    samples = [crafted_sample(rng, h=int(rng.integers(40, 130)), w=int(rng.integers(40, 160)),
                              strip=int(rng.integers(0, 4)), shape=("corner", "slanted")[i % 2]) for i in range(14)]
    # one without an occluded texel, one without a usable texel: skipped, nothing removed
    plain = samples[0][0].copy(); plain[..., 3] = STATUS_USABLE
    hidden = samples[1][0].copy(); hidden[..., 3] = STATUS_OCCLUDED
    rgbas = [s[0] for s in samples] + [plain, hidden]
    masks = [s[1] for s in samples] + [samples[0][1], samples[1][1]]
    got = trim_masks(gl_clean, rgbas, masks, settings)
    same = examined = removed = 0
    for g, rgba, mask in zip(got, rgbas, masks):
        ref = trim_reference(rgba, mask, settings)
        row, usable, _, _, _ = border_stability(rgba, mask, settings)
        band = usable & (row >= 1) & (row < settings.trim_band_texels)
        assert g.shape == mask.shape and g.dtype == bool and not (g & ~band).any()
        same += int((g == ref)[band].sum())
        examined += int(band.sum())
        removed += int(ref.sum())
    assert not got[-2].any() and not got[-1].any()
    assert removed > 300  # the samples do have strips to remove
    assert same / examined >= TWIN_TOLERANCE, f"{examined - same} of {examined} differ"


def test_trim_samples_returns_new_samples_with_trimmed_texels_and_their_coverage(gl_clean):
    rng = np.random.default_rng(5)
    (a, mask_a, _), (b, _, _) = crafted_sample(rng), crafted_sample(rng, strip=1, shape="slanted")
    mask_b = np.ones(b.shape[:2], bool)
    samples = {0: [FacadeSample(2, a, 0.5, 30.0, 0.1)], 1: [FacadeSample(0, b, 0.5, 40.0, 0.2),
                                                          FacadeSample(3, a[: b.shape[0], : b.shape[1]].copy(), 0.4, 35.0, 0.1)]}
    before = {k: [s.rgba.copy() for s in v] for k, v in samples.items()}
    out = trim_samples(gl_clean, samples, [mask_a, mask_b], SETTINGS)
    assert sorted(out) == [0, 1] and [len(v) for v in out.values()] == [1, 2]
    for fid, mask in ((0, mask_a), (1, mask_b)):
        for s, new, old in zip(samples[fid], out[fid], before[fid]):
            assert new is not s and new.rgba is not s.rgba
            np.testing.assert_array_equal(s.rgba, old)  # the input is untouched
            assert (new.photo, new.mean_incidence_deg, new.mean_gsd_m) == (s.photo, s.mean_incidence_deg, s.mean_gsd_m)
            changed = new.rgba[..., 3] != old[..., 3]
            assert changed.any() and (new.rgba[changed, 3] == STATUS_TRIMMED).all()
            assert (old[changed, 3] == STATUS_USABLE).all()
            np.testing.assert_array_equal(new.rgba[..., :3], old[..., :3])
            assert new.coverage == pytest.approx(((new.rgba[..., 3] == STATUS_USABLE) & mask).sum() / mask.sum())


# ---- the experiment (issue 4, "Done when") --------------------------------------------------
def _trim_quality():
    path = Path(__file__).resolve().parent.parent / "benchmarks" / "trim_quality.py"
    spec = importlib.util.spec_from_file_location("trim_quality", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def noisy_scene(tmp_path_factory):
    from fxtex.synth import write_synthetic_scene

    root = tmp_path_factory.mktemp("trim") / "scene"
    write_synthetic_scene(root, _trim_quality().spec_for("test", seed=11))
    return root


def test_trimming_halves_the_border_leak_with_orientation_errors(noisy_scene, gl):
    """Positions off by 0.3 m and angles by 0.02 degrees in exterior.txt: in the 10-texel band
    along occluded areas, the leak (benchmarks/trim_quality.py: luminance off by > 0.25 from the
    truth at the point the photo really shows) falls by half or more, at <= 2 points of coverage."""
    from fxtex.scene.load import load_scene
    from fxtex.synth import load_truth

    tq = _trim_quality()
    r = tq.measure(load_scene(noisy_scene), load_truth(noisy_scene / "truth"), gl)
    without, with_ = r["without"], r["with"]
    assert r["band_texels"] > 5000 and without["leak"] > 0.002, r  # the errors do leak along the borders
    assert with_["leak"] <= 0.5 * without["leak"], r
    assert without["coverage"] - with_["coverage"] <= 0.02, r
    assert with_["other"] < without["other"], r
