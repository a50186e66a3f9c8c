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
    sized to fit. Pages are cropped to the rows actually used (width stays page_size)."""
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
    return AtlasLayout(page, x, y, sizes[:, 0].copy(), sizes[:, 1].copy(), [tuple(p) for p in page_sizes], gutter)
