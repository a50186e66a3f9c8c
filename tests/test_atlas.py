"""Atlas pages: charts placed where pack_charts put them, holes and gutters filled per chart."""
import numpy as np
import pytest

from fxtex.stages.atlas import EMPTY_CHART_RGB, build_pages, fill_chart, pack_charts


def solid(w, h, rgb, alpha=255):
    t = np.zeros((h, w, 4), np.uint8)
    t[..., :3] = rgb
    t[..., 3] = alpha
    return t


def region(page, layout, i, gutter=True):
    g = layout.gutter if gutter else 0
    x, y, w, h = (int(a[i]) for a in (layout.x, layout.y, layout.w, layout.h))
    return page[y - g:y + h + g, x - g:x + w + g]


def test_pages_have_the_layout_sizes_and_dtype():
    layout = pack_charts(np.array([[30, 20], [10, 50], [5, 5], [70, 10]]), page_size=64)
    pages = build_pages(layout, [solid(int(w), int(h), (10, 20, 30)) for w, h in zip(layout.w, layout.h)])
    assert len(pages) == len(layout.page_sizes) > 1
    for page, (w, h) in zip(pages, layout.page_sizes):
        assert page.shape == (h, w, 4) and page.dtype == np.uint8


def test_gutter_texels_equal_the_nearest_chart_edge_colour_for_a_solid_chart():
    rng = np.random.default_rng(1)
    layout = pack_charts(np.array([[9, 7], [4, 6]]), page_size=64)
    tex = [rng.integers(0, 256, (int(h), int(w), 4), dtype=np.uint8) for w, h in zip(layout.w, layout.h)]
    for t in tex:
        t[..., 3] = 255                                   # every texel supplied
    pages = build_pages(layout, tex)
    g = layout.gutter
    for i, t in enumerate(tex):
        r = region(pages[layout.page[i]], layout, i)
        h, w = t.shape[:2]
        rows = np.clip(np.arange(h + 2 * g) - g, 0, h - 1)
        cols = np.clip(np.arange(w + 2 * g) - g, 0, w - 1)
        np.testing.assert_array_equal(r[..., :3], t[rows][:, cols, :3])     # clamp to edge
        np.testing.assert_array_equal(r[g:g + h, g:g + w], t)
        alpha = r[..., 3].copy()
        alpha[g:g + h, g:g + w] = 0
        assert not alpha.any()                            # gutter: no photo supplied it


def test_a_charts_fill_never_takes_colour_from_a_neighbouring_chart():
    layout = pack_charts(np.array([[12, 10], [12, 10], [12, 10]]), page_size=64)
    colours = [(255, 0, 0), (0, 255, 0), (0, 0, 255)]
    tex = [solid(12, 10, c) for c in colours]
    tex[0][:, 6:, 3] = 0                                  # half of chart 0 is a hole ...
    tex[0][:, 6:, :3] = 77                                # ... with junk RGB under alpha 0
    tex[2][...] = 0
    tex[2][4, 3] = (0, 0, 255, 255)                       # one supplied texel
    pages = build_pages(layout, tex)
    assert len(pages) == 1
    for i, c in enumerate(colours):
        r = region(pages[0], layout, i)
        assert (r[..., :3] == c).all(), f"chart {i} got foreign colours"
    r0 = region(pages[0], layout, 0, gutter=False)
    assert (r0[:, :6, 3] == 255).all() and (r0[:, 6:, 3] == 0).all()


def test_supplied_texels_are_copied_and_holes_get_colours_between_the_charts_own():
    rng = np.random.default_rng(7)
    t = rng.integers(0, 256, (40, 57, 4), dtype=np.uint8)
    valid = rng.random((40, 57)) < 0.3
    valid[10:30, 20:50] = False                           # a big hole
    t[..., 3] = np.where(valid, 255, 0)
    layout = pack_charts(np.array([[57, 40]]), page_size=128)
    page = build_pages(layout, [t])[0]
    r = region(page, layout, 0, gutter=False)
    np.testing.assert_array_equal(r[valid], t[valid])
    assert not r[~valid, 3].any()
    lo, hi = t[valid, :3].min(axis=0), t[valid, :3].max(axis=0)
    assert (r[..., :3] >= lo).all() and (r[..., :3] <= hi).all()


def test_fill_is_smooth_across_a_hole_between_two_colours():
    t = np.zeros((16, 64, 4), np.uint8)
    t[:, :8] = (0, 0, 0, 255)
    t[:, 56:] = (200, 200, 200, 255)
    rgb = fill_chart(t)
    mid = rgb[8, :, 0].astype(int)
    assert (np.diff(mid) >= 0).all()                      # monotone from one side to the other
    assert 50 < mid[32] < 150


def test_a_chart_with_no_supplied_texel_is_neutral_grey():
    layout = pack_charts(np.array([[5, 4]]), page_size=32)
    page = build_pages(layout, [np.zeros((4, 5, 4), np.uint8)])[0]
    r = region(page, layout, 0)
    assert (r[..., :3] == EMPTY_CHART_RGB).all() and not r[..., 3].any()


def test_oversize_chart_gets_its_own_page_with_its_gutter():
    layout = pack_charts(np.array([[100, 20], [10, 10]]), page_size=64)
    pages = build_pages(layout, [solid(100, 20, (9, 8, 7)), solid(10, 10, (1, 2, 3))])
    big = pages[layout.page[0]]
    g = layout.gutter
    assert big.shape == (32, 128, 4)  # chart + gutter (20 + 2g, 100 + 2g) rounded up to powers of two
    assert (big[: 20 + 2 * g, : 100 + 2 * g, :3] == (9, 8, 7)).all()


def test_page_sides_are_powers_of_two():
    layout = pack_charts(np.array([[30, 17], [12, 9], [50, 3]]), page_size=64)
    for w, h in layout.page_sizes:
        assert w & (w - 1) == 0 and h & (h - 1) == 0


def test_texture_shape_or_dtype_mismatch_names_the_chart():
    layout = pack_charts(np.array([[5, 4], [3, 3]]), page_size=32)
    with pytest.raises(ValueError, match=r"textures\[1\]"):
        build_pages(layout, [np.zeros((4, 5, 4), np.uint8), np.zeros((3, 3, 3), np.uint8)])
    with pytest.raises(ValueError, match=r"textures\[0\]"):
        build_pages(layout, [np.zeros((4, 5, 4), np.float32), np.zeros((3, 3, 4), np.uint8)])
    with pytest.raises(ValueError, match="expected 2"):
        build_pages(layout, [np.zeros((4, 5, 4), np.uint8)])


def _reference_fill(rgba):
    """fill_chart as it was before issue 14.5 (the whole float32 pyramid pushed down to level 0)."""
    def up2(a, n, axis):
        c = np.moveaxis(a, axis, 0)
        prev, nxt = np.concatenate([c[:1], c[:-1]]), np.concatenate([c[1:], c[-1:]])
        out = np.empty((2 * len(c),) + c.shape[1:], c.dtype)
        out[0::2], out[1::2] = 0.75 * c + 0.25 * prev, 0.75 * c + 0.25 * nxt
        return np.moveaxis(out[:n], 0, axis)

    valid = rgba[..., 3] > 0
    out = rgba[..., :3].copy()
    if valid.all():
        return out
    if not valid.any():
        out[...] = EMPTY_CHART_RGB
        return out
    weight = valid.astype(np.float32)
    P, A = [rgba[..., :3].astype(np.float32) * weight[..., None]], [weight]
    while A[-1].shape[0] > 1 or A[-1].shape[1] > 1:
        p, a = P[-1], A[-1]
        eh, ew = a.shape[0] % 2, a.shape[1] % 2
        p, a = np.pad(p, ((0, eh), (0, ew), (0, 0))), np.pad(a, ((0, eh), (0, ew)))
        sp = p[0::2, 0::2] + p[1::2, 0::2] + p[0::2, 1::2] + p[1::2, 1::2]
        sa = a[0::2, 0::2] + a[1::2, 0::2] + a[0::2, 1::2] + a[1::2, 1::2]
        clamped = np.minimum(sa, 1.0)
        P.append(sp * np.divide(clamped, sa, out=np.zeros_like(sa), where=sa > 0)[..., None])
        A.append(clamped)
    F = P[-1] / A[-1][..., None]
    for k in range(len(P) - 2, -1, -1):
        F = P[k] + (1.0 - A[k])[..., None] * up2(up2(F, P[k].shape[0], 0), P[k].shape[1], 1)
    out[~valid] = np.clip(np.rint(F[~valid]), 0, 255).astype(np.uint8)
    return out


@pytest.mark.parametrize("h,w", [(1, 2), (2, 1), (2, 2), (3, 3), (1, 17), (16, 1), (7, 64), (33, 65), (128, 96)])
def test_fill_equals_the_whole_pyramid_push_bit_for_bit(h, w):
    """fill_chart pushes level 0 only at the holes and sums level 1 in integers: every texel is
    the one the whole float32 pyramid gives (random colours, holes of every size)."""
    rng = np.random.default_rng(h * 1000 + w)
    for share in (0.02, 0.3, 0.9, 0.999):
        t = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
        t[..., 3] = np.where(rng.random((h, w)) < share, 0, rng.integers(1, 256, (h, w)))
        if h * w > 40:      # a big hole too
            t[h // 4:h // 2 + 1, w // 4:(3 * w) // 4 + 1, 3] = 0
        assert np.array_equal(fill_chart(t), _reference_fill(t)), (h, w, share)
