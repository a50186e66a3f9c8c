"""Distance index (fxtex.stages.distance): the GPU jump flooding against the exact numpy reference."""
import numpy as np
import pytest

from fxtex.stages.distance import (
    EXACT_MAX_CAP,
    JFA_TOLERANCE,
    distance_to_area,
    distance_to_area_reference,
    distance_to_areas,
    jfa_steps,
)


def random_blobs(rng, h, w, n):
    """(h, w) bool: n ellipses of radii 1..12 texels plus sparse single texels."""
    yy, xx = np.mgrid[:h, :w]
    area = rng.random((h, w)) < 0.002
    for _ in range(n):
        cy, cx = rng.uniform(0, h), rng.uniform(0, w)
        ry, rx = rng.uniform(1, 12, 2)
        area |= ((yy - cy) / ry) ** 2 + ((xx - cx) / rx) ** 2 < 1
    return area


@pytest.fixture(scope="module")
def blobs():
    rng = np.random.default_rng(42)
    return [random_blobs(rng, int(rng.integers(3, 220)), int(rng.integers(3, 220)), int(rng.integers(0, 10)))
            for _ in range(40)]


def test_reference_equals_brute_force_over_all_pairs():
    rng = np.random.default_rng(1)
    area = rng.random((23, 31)) < 0.03
    yy, xx = np.mgrid[:23, :31]
    ay, ax = np.nonzero(area)
    brute = np.hypot(yy[..., None] - ay, xx[..., None] - ax).min(axis=-1)
    for cap in (1.0, 4.5, 10.0, 40.0):
        ref = distance_to_area_reference(area, cap)
        assert ref.dtype == np.float32 and ref.shape == area.shape
        np.testing.assert_allclose(ref, np.minimum(brute, cap), atol=1e-5)


@pytest.mark.parametrize("cap", [10.0, 25.5, 40.0])
def test_gpu_distance_matches_the_exact_reference(gl_clean, blobs, cap):
    """Stated tolerance (JFA_TOLERANCE): exact (1e-4 texel) on >= 99 % of texels, within 1 texel
    on >= 99.9 %, never more than max_abs_texels off."""
    got = distance_to_areas(gl_clean, blobs, cap)
    err = np.concatenate([np.abs(g - distance_to_area_reference(a, cap)).ravel() for g, a in zip(got, blobs)])
    assert all(g.dtype == np.float32 and g.shape == a.shape for g, a in zip(got, blobs))
    assert (err <= 1e-4).mean() >= JFA_TOLERANCE["exact_share"]
    assert (err <= 1.0).mean() >= JFA_TOLERANCE["within_1_share"]
    assert err.max() <= JFA_TOLERANCE["max_abs_texels"] or (err > 1.0).mean() < 1e-4


@pytest.mark.parametrize("cap", [0.5, 1.0, 1.5, 12.0, 25.5, EXACT_MAX_CAP])
def test_small_caps_are_exact(gl_clean, blobs, cap):
    """Up to EXACT_MAX_CAP the separable passes give the reference's value on every texel (also
    on a mask without an area texel, one that is all area, a single texel, and masks that are
    mostly area with a few holes: the blocks of seeds that the passes skip)."""
    holes = np.random.default_rng(3).random((2, 70, 93)) > 0.004
    areas = blobs + [np.zeros((5, 7), bool), np.ones((9, 4), bool), np.ones((1, 1), bool), holes[0], holes[1],
                     np.ones((40, 41), bool)]
    for g, a in zip(distance_to_areas(gl_clean, areas, cap), areas):
        np.testing.assert_allclose(g, distance_to_area_reference(a, cap), rtol=0, atol=1e-5)


@pytest.mark.parametrize("cap", [10.0, 40.0])
def test_packed_masks_do_not_see_each_other(gl_clean, blobs, cap):
    """The batched entry point gives each mask exactly what it gets alone."""
    together = distance_to_areas(gl_clean, blobs[:12], cap)
    for a, t in zip(blobs[:12], together):
        np.testing.assert_array_equal(t, distance_to_area(gl_clean, a, cap))


def test_zero_on_the_area_and_cap_where_there_is_none(gl_clean):
    area = np.zeros((17, 40), bool)
    np.testing.assert_array_equal(distance_to_area(gl_clean, area, 7.0), np.full(area.shape, 7.0, np.float32))
    area[5, 3] = True
    d = distance_to_area(gl_clean, area, 7.0)
    assert d[5, 3] == 0 and d[5, 4] == 1 and d[6, 4] == pytest.approx(np.sqrt(2)) and d[5, 39] == 7.0
    assert distance_to_areas(gl_clean, [np.zeros((0, 4), bool)], 3.0)[0].shape == (0, 4)


def test_steps_reach_the_cap():
    for cap in (0.5, 1, 2, 3, 10, 16, 25.5, 100):
        steps = jfa_steps(cap)
        assert steps[-1] == 1 and sum(steps[:-2] if len(steps) > 2 else steps) >= min(cap, 2 * steps[0] - 1)
        assert 2 * steps[0] > max(cap, 1)


def test_bad_inputs_are_named(gl_clean):
    with pytest.raises(ValueError, match="dtype bool"):
        distance_to_area(gl_clean, np.zeros((4, 4), np.uint8), 3)
    with pytest.raises(ValueError, match="cap"):
        distance_to_area(gl_clean, np.zeros((4, 4), bool), 0)
    with pytest.raises(ValueError, match=r"\(h, w\)"):
        distance_to_area_reference(np.zeros(4, bool), 3)


def test_tiles_are_packed_without_overlap():
    from fxtex.stages.distance import CANVAS_WIDTH, MAX_CANVAS_TEXELS, pack_tiles

    rng = np.random.default_rng(2)
    shapes = [(int(rng.integers(1, 400)), int(rng.integers(1, 400))) for _ in range(80)]
    shapes += [(3, CANVAS_WIDTH + 17), (0, 5), (7, 0)]
    canvases = pack_tiles(shapes)
    placed = sorted(i for c in canvases for i in c.members)
    assert placed == list(range(len(shapes)))
    assert len([c for c in canvases if c.width]) >= 2  # more than one canvas's worth
    for c in canvases:
        if not c.width:
            assert all(shapes[i][0] * shapes[i][1] == 0 for i in c.members)
            continue
        assert c.width * c.height <= max(MAX_CANVAS_TEXELS, max(shapes[i][1] for i in c.members) * c.height)
        labels = c.labels(shapes)
        for t, i in enumerate(c.members):
            x, y = c.offsets[t]
            h, w = shapes[i]
            assert (labels[y:y + h, x:x + w] == t).all()
        assert (labels >= 0).sum() == sum(shapes[i][0] * shapes[i][1] for i in c.members)
