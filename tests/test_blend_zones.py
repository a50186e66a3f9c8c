"""Blending in proportion to its buffer zones (issue 14 point 3): the GPU pass gets the texels of
the zones only, master + fill is copied everywhere else, and a facade that one photo covers
whole reads no other photo's texels."""
import numpy as np

import fxtex.stages.blend as blend
from fxtex.settings import BakeSettings
from fxtex.stages.distance import distance_to_areas
from fxtex.stages.mosaic import FacadeSample, mosaic_facade
from fxtex.stages.resample import STATUS_OCCLUDED, STATUS_USABLE

SETTINGS = BakeSettings(texel_size=0.1, blend_band_texels=8)


def _facade(seed, n_photos=4, shape=(60, 80)):
    rng = np.random.default_rng(seed)
    h, w = shape
    yy, xx = np.mgrid[0:h, 0:w]
    mask = xx + yy < 1.3 * (h + w) / 2
    samples = []
    for p in range(n_photos):
        usable = np.ones((h, w), bool)
        for _ in range(3):
            cy, cx, r = rng.integers(0, h), rng.integers(0, w), rng.integers(5, 18)
            usable &= (yy - cy) ** 2 + (xx - cx) ** 2 > r * r
        rgb = rng.integers(40, 220, (h, w, 3))
        alpha = np.where(usable, STATUS_USABLE, STATUS_OCCLUDED)
        cov = float((usable & mask).sum() / mask.sum())
        samples.append(FacadeSample(p, np.dstack([rgb, alpha]).astype(np.uint8), cov * (1 - 0.1 * p), 20.0, 0.1))
    return samples, mask


def _zones_of_the_reference(samples, mask, gl):
    """(h, w) bool: the texels some step of blend_reference blends (Z of the module docstring)."""
    plan = blend._plan([(samples, mask)], SETTINGS, lambda a, cap: distance_to_areas(gl, a, cap))[0]
    zone = np.zeros(mask.shape, bool)
    source_before = np.zeros(mask.shape, bool)
    for st in plan.steps:
        if st.d_fill is not None:
            d_fill, _ = st.distances()
            zone |= st.usable & source_before & (d_fill <= SETTINGS.blend_band_texels)
        source_before |= st.usable
    return zone


def test_the_gpu_pass_gets_the_buffer_zones_only(gl_clean, monkeypatch):
    facades = {f: _facade(20 + f) for f in range(3)}
    sent = {}
    run = blend._run_gpu

    def spy(gl, group, band, out):
        for fid, _, zone in group:
            sent[fid] = zone.copy()
        return run(gl, group, band, out)

    monkeypatch.setattr(blend, "_run_gpu", spy)
    got = blend.blend_facades(gl_clean, {f: s for f, (s, _) in facades.items()}, {f: m for f, (_, m) in facades.items()},
                              SETTINGS)
    for f, (samples, mask) in facades.items():
        zone = _zones_of_the_reference(samples, mask, gl_clean)
        assert zone.any()
        assert np.array_equal(np.sort(sent[f]), np.flatnonzero(zone))
        # off the zones: master + fill, byte for byte
        plain = mosaic_facade(samples, mask, SETTINGS.texel_size)
        assert np.array_equal(got[f].rgba[~zone], plain.rgba[~zone])
        assert np.array_equal(got[f].source[~zone], plain.source[~zone])


def test_a_facade_one_photo_covers_reads_no_other_photo(gl_clean, monkeypatch):
    """The master supplies every polygon texel: the other photos fill nothing and blend nothing,
    so their texels are not read at all (an rgba that raises when read stands for them)."""
    samples, mask = _facade(5, n_photos=1)
    full = samples[0]
    full.rgba[..., 3] = STATUS_USABLE
    full.coverage = 1.0

    class Untouchable(np.ndarray):
        def __getitem__(self, key):
            raise AssertionError("a photo that cannot supply a texel was read")

    others = []
    for p in (1, 2):
        rgba = np.full(full.rgba.shape, STATUS_USABLE, np.uint8).view(Untouchable)
        others.append(FacadeSample(p, rgba, 0.5, 30.0, 0.1))
    texels32 = blend._texels32

    def reading(rgba):
        assert not isinstance(rgba, Untouchable), "a photo that cannot supply a texel was read"
        return texels32(rgba)

    monkeypatch.setattr(blend, "_texels32", reading)
    monkeypatch.setattr(blend, "_run_gpu", lambda *a: (_ for _ in ()).throw(AssertionError("GPU pass run")))
    got = blend.blend_facades(gl_clean, {0: [full] + others}, {0: mask}, SETTINGS)[0]
    plain = mosaic_facade([full], mask, SETTINGS.texel_size)
    assert np.array_equal(got.rgba, plain.rgba) and np.array_equal(got.source, plain.source)
    assert got.ranking == [0, 1, 2]
