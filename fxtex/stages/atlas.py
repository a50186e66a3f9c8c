"""Chart packing: every facade texture gets a rectangle on an atlas page.

The same packing serves the resample pass (charts drawn straight into page-sized targets) and the
output atlas (charts with a gutter, filled by edge dilation so mipmapped viewers show no seams)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Default atlas page edge, texels (GL_MAX_TEXTURE_SIZE is >= 16384 on current drivers; 4096 keeps
#: read-backs and PNGs manageable).
PAGE_SIZE = 4096
#: Texels of gutter around each chart in the output atlas (mip level 2 still samples only the chart).
GUTTER_TEXELS = 4


@dataclass(frozen=True)
class AtlasLayout:
    """Where each chart lies. Chart i occupies columns x[i] .. x[i] + w[i] - 1 and rows
    y[i] .. y[i] + h[i] - 1 of page page[i] (row 0 at the top); page_sizes[p] = (width, height)."""

    page: np.ndarray
    x: np.ndarray
    y: np.ndarray
    w: np.ndarray
    h: np.ndarray
    page_sizes: list[tuple[int, int]]
    gutter: int


def pack_charts(sizes: np.ndarray, page_size: int = PAGE_SIZE, gutter: int = GUTTER_TEXELS) -> AtlasLayout:
    """Shelf packing, tallest charts first (ties by index, so the layout is deterministic).

    sizes : (n, 2) int (width, height) texels. A chart larger than a page gets a page of its own,
    sized to fit. Pages are cropped to the rows actually used, rounded up to a power of two (width
stays page_size; an oversize page gets power-of-two sides)."""
    sizes = np.asarray(sizes, dtype=np.int64).reshape(-1, 2)
    n = len(sizes)
    page = np.zeros(n, np.int64)
    x = np.zeros(n, np.int64)
    y = np.zeros(n, np.int64)
    order = sorted(range(n), key=lambda i: (-int(sizes[i, 1]), -int(sizes[i, 0]), i))
    page_sizes: list[list[int]] = []
    cur = -1
    shelf_y = shelf_h = cursor_x = 0
    for i in order:
        cw, ch = int(sizes[i, 0]) + 2 * gutter, int(sizes[i, 1]) + 2 * gutter
        if cw > page_size or ch > page_size:  # oversize: a page of its own
            page_sizes.append([cw, ch])
            page[i], x[i], y[i] = len(page_sizes) - 1, gutter, gutter
            continue
        if cur < 0 or cursor_x + cw > page_size:
            shelf_y += shelf_h
            cursor_x, shelf_h = 0, 0
        if cur < 0 or shelf_y + ch > page_size:
            page_sizes.append([page_size, 0])
            cur = len(page_sizes) - 1
            shelf_y = cursor_x = shelf_h = 0
        page[i], x[i], y[i] = cur, cursor_x + gutter, shelf_y + gutter
        cursor_x += cw
        shelf_h = max(shelf_h, ch)
        page_sizes[cur][1] = max(page_sizes[cur][1], shelf_y + ch)
    # Power-of-two page sides: WebGL 1 viewers (and some older engines) mipmap only those.
    pages = [(_next_pow2(w), _next_pow2(h)) for w, h in page_sizes]
    return AtlasLayout(page, x, y, sizes[:, 0].copy(), sizes[:, 1].copy(), pages, gutter)


def _next_pow2(n: int) -> int:
    return 1 << max(0, int(n) - 1).bit_length()


#: RGB of a chart that no photo supplied a single texel of (alpha stays 0 there).
EMPTY_CHART_RGB = (128, 128, 128)


def build_pages(layout: AtlasLayout, textures: list[np.ndarray]) -> list[np.ndarray]:
    """Atlas pages: every chart placed at its rectangle, its gaps and gutter filled for mipmapping.

    layout : the packing of the charts. textures : per chart i (layout order), (h[i], w[i], 4) uint8
    RGBA, alpha 255 where a photo supplied the texel and 0 elsewhere (holes, texels outside the
    facade polygon). Returns one (height, width, 4) uint8 array per page (row 0 at the top).

    Supplied texels are copied unchanged. Every alpha-0 texel of a chart's rectangle gets RGB by
    pull-push (``fill_chart``) from that chart's own supplied texels, and the gutter repeats the
    chart's edge texels (clamp to edge), so bilinear and mipmapped sampling near a chart's edge
    never mixes in another chart or the page background. Alpha stays 0 on all filled texels and
    on the page background; a chart with no supplied texel is filled with EMPTY_CHART_RGB."""
    n = len(layout.page)
    if len(textures) != n:
        raise ValueError(f"textures: expected {n} arrays (one per chart of the layout), got {len(textures)}")
    pages = [np.zeros((int(h), int(w), 4), np.uint8) for w, h in layout.page_sizes]
    g = int(layout.gutter)
    for i, tex in enumerate(textures):
        w, h = int(layout.w[i]), int(layout.h[i])
        tex = np.asarray(tex)
        if tex.shape != (h, w, 4) or tex.dtype != np.uint8:
            raise ValueError(f"textures[{i}]: chart {i} needs an ({h}, {w}, 4) uint8 array, "
                             f"got {tex.shape} {tex.dtype}")
        rgb = np.pad(fill_chart(tex), ((g, g), (g, g), (0, 0)), mode="edge")
        alpha = np.zeros(rgb.shape[:2], np.uint8)
        alpha[g:g + h, g:g + w] = tex[..., 3]
        page = pages[int(layout.page[i])]
        # the chart plus its gutter, clipped to the page (pack_charts always leaves room for it)
        y0, x0 = int(layout.y[i]) - g, int(layout.x[i]) - g
        py0, px0 = max(y0, 0), max(x0, 0)
        py1, px1 = min(y0 + h + 2 * g, page.shape[0]), min(x0 + w + 2 * g, page.shape[1])
        if py1 <= py0 or px1 <= px0:
            continue
        src = (slice(py0 - y0, py1 - y0), slice(px0 - x0, px1 - x0))
        page[py0:py1, px0:px1, :3] = rgb[src]
        page[py0:py1, px0:px1, 3] = alpha[src]
    return pages


def fill_chart(rgba: np.ndarray) -> np.ndarray:
    """RGB of one chart with every alpha-0 texel filled from the chart's supplied texels.

    rgba : (h, w, 4) uint8, alpha > 0 = supplied. Returns (h, w, 3) uint8: supplied texels
    unchanged; the others by pull-push (Gortler et al. 1996): a pyramid of 2 x 2 weighted means
    (weights clamped to 1) is built up to 1 x 1, then pushed down with bilinear upsampling, each
    level keeping its own colour in proportion to its weight. Every hole so takes a smooth blend of
    the nearest supplied colours, at any hole size, in O(h w). No supplied texel: EMPTY_CHART_RGB."""
    valid = rgba[..., 3] > 0
    out = np.array(rgba[..., :3], dtype=np.uint8, copy=True)
    if valid.all():
        return out
    if not valid.any():
        out[...] = EMPTY_CHART_RGB
        return out
    rows, cols = np.nonzero(~valid)
    out[rows, cols] = np.clip(np.rint(_pull_push_at(out, valid, rows, cols)), 0, 255).astype(np.uint8)
    return out


def _pull_push_at(rgb: np.ndarray, valid: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """The pull-push colour (fill_chart) at the unsupplied texels (rows, cols) of a chart: (n, 3)
    float32. rgb (h, w, 3) uint8, valid (h, w) bool (some True, some False; h w >= 2).

    The float32 values of the whole-chart pyramid, computed only where needed (issue 14.5: the
    chart blocks of a city took seconds): level 1 is summed from the uint8 texels in integers
    (sums of at most four values <= 255 are exact in float32, so they equal the float sums), and
    level 0 is pushed only at the holes, where its weight is 0 and its texel is the upsampled
    level 1 (the same products and sums, elementwise, as the whole-level push)."""
    h, w = valid.shape
    eh, ew = h % 2, w % 2
    m = rgb * valid[..., None]                       # premultiplied level 0 (weights 0 or 1), uint8
    v = valid.view(np.uint8)
    if eh or ew:                                     # odd size: a zero-weight row/column
        m, v = _even(m), _even(v)
    sp = (m[0::2, 0::2].astype(np.uint16) + m[1::2, 0::2] + m[0::2, 1::2] + m[1::2, 1::2]).astype(np.float32)
    sa = (v[0::2, 0::2] + v[1::2, 0::2] + v[0::2, 1::2] + v[1::2, 1::2]).astype(np.float32)
    clamped = np.minimum(sa, 1.0)
    scale = np.divide(clamped, sa, out=np.zeros_like(sa), where=sa > 0)
    F = _pull_push(sp * scale[..., None], clamped)   # level 1, every texel defined
    # level 0 at the holes: bilinear 2x upsampling of level 1 along rows, then columns (_upsample2)
    n0, n1 = F.shape[0] - 1, F.shape[1] - 1
    r, q = rows // 2, cols // 2
    rn = np.where(rows % 2 == 0, np.maximum(r - 1, 0), np.minimum(r + 1, n0))
    qn = np.where(cols % 2 == 0, np.maximum(q - 1, 0), np.minimum(q + 1, n1))
    near = 0.75 * F[r, q] + 0.25 * F[rn, q]
    side = 0.75 * F[r, qn] + 0.25 * F[rn, qn]
    return 0.75 * near + 0.25 * side


def _pull_push(premultiplied: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """premultiplied (h, w, 3) float32 colour x weight, weight (h, w) float32 in [0, 1] (some > 0)
    -> (h, w, 3) float32 with every texel defined (see fill_chart)."""
    P = [premultiplied]                         # premultiplied colour per level
    A = [weight]                                # weight per level, clamped to [0, 1]
    while A[-1].shape[0] > 1 or A[-1].shape[1] > 1:
        p, a = P[-1], A[-1]
        eh, ew = a.shape[0] % 2, a.shape[1] % 2
        if eh or ew:                            # odd size: a zero-weight row/column
            p, a = _even(p), _even(a)
        sp = p[0::2, 0::2] + p[1::2, 0::2] + p[0::2, 1::2] + p[1::2, 1::2]
        sa = a[0::2, 0::2] + a[1::2, 0::2] + a[0::2, 1::2] + a[1::2, 1::2]
        clamped = np.minimum(sa, 1.0)
        # mean colour of the supplied children, at weight min(1, total weight)
        scale = np.divide(clamped, sa, out=np.zeros_like(sa), where=sa > 0)
        P.append(sp * scale[..., None])
        A.append(clamped)
    F = P[-1] / A[-1][..., None]                # 1 x 1: the chart's mean colour (A > 0 there)
    for k in range(len(P) - 2, -1, -1):
        up = _upsample2(_upsample2(F, P[k].shape[0], 0), P[k].shape[1], 1)
        F = P[k] + (1.0 - A[k])[..., None] * up
    return F


def _even(a: np.ndarray) -> np.ndarray:
    """``a`` with a zero row and / or column appended where its first two sides are odd."""
    h, w = a.shape[:2]
    out = np.zeros((h + h % 2, w + w % 2) + a.shape[2:], a.dtype)
    out[:h, :w] = a
    return out


def _upsample2(a: np.ndarray, n: int, axis: int) -> np.ndarray:
    """Bilinear 2x upsampling of ``a`` along ``axis`` (edge clamped), cropped to ``n`` samples:
    fine sample i lies at coarse coordinate i / 2 - 1/4 (2i: 0.75 a[i] + 0.25 a[i - 1], 2i + 1:
    0.75 a[i] + 0.25 a[i + 1], the index clamped to the ends)."""

    def at(s):
        return (slice(None),) * axis + (s,)
    t, q = 0.75 * a, 0.25 * a
    shape = list(a.shape)
    shape[axis] *= 2
    out = np.empty(shape, a.dtype)
    out[at(0)] = t[at(0)] + q[at(0)]
    out[at(slice(2, None, 2))] = t[at(slice(1, None))] + q[at(slice(None, -1))]
    out[at(slice(1, -1, 2))] = t[at(slice(None, -1))] + q[at(slice(1, None))]
    out[at(-1)] = t[at(-1)] + q[at(-1)]
    return out[at(slice(None, n))]
