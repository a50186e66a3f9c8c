"""Distance index (issue 4, paper 2.5 / 2.6): per texel, the distance to an area, capped.

``distance_to_area(gl, area, cap)`` gives, for every texel of a (h, w) grid, the Euclidean distance
in texels (centre to centre) to the nearest texel of ``area`` — 0 inside it — capped at ``cap``:
texels farther away, and every texel when the area is empty, get ``cap``. The paper indexes these
distances by repeated morphological erosion; here the GPU computes them, for the small caps the
passes use (cap <= ``EXACT_MAX_CAP``), exactly in two separable passes (shaders/distance_exact.glsl:
per column the nearest area texel within the cap, by bit scans, then per row the nearest of those
columns' — O(cap) per texel at worst, O(1) next to the area; 8 x 8 blocks that lie wholly in the
area, most of a trim crop, and blocks with no area texel within the cap, where every distance is
the cap, are not visited at all: the cost follows the band around the area), and for larger caps
by jump flooding
(shaders/distance_jfa.glsl: log2(cap) + 2 compute passes over int32 SSBOs, ping-pong), which is
exact except in rare configurations (see ``JFA_TOLERANCE``).

``distance_to_areas(gl, areas, cap)`` does many masks in one set of dispatches: they are packed on
shelves of a canvas, each texel labelled with its mask, and seeds are accepted only from the same
label, so a mask's result equals the one it would get alone (the per-facade masks of a photo are
small; one dispatch per mask would cost more in overhead than in work).

``distance_to_area_reference(area, cap)`` is the exact numpy reference (brute force over the
offsets of the disc of radius ``cap``; no scipy)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..gl.context import GLContext

#: compute work group (shaders/distance_jfa.glsl, distance_exact.glsl: local_size 8 x 8)
_GROUP = 8
#: width of the packing canvas, texels (a mask wider than this gets a canvas of its own width)
CANVAS_WIDTH = 2048
#: at most this many texels per canvas (4 buffers of 4 bytes each); more masks -> more canvases
MAX_CANVAS_TEXELS = 1 << 22
#: largest side of a canvas, texels (seeds are packed as 16-bit x and y)
MAX_SIDE = 1 << 15
#: caps up to this many texels get the exact separable passes (work per texel grows with the cap;
#: jump flooding's with its log); reach = ceil(cap) - 1 must stay below 255 (a byte)
EXACT_MAX_CAP = 32.0
#: Stated accuracy of the jump flooding (caps above EXACT_MAX_CAP; below, the result is exact) against
#: the exact reference, on random blobs: the share of
#: texels that are exact (|error| <= 1e-4 texel), and of those within 1 texel. JFA with the two
#: extra passes (steps 2, 1: "JFA+2") is exact almost everywhere; its rare misses are a seed
#: slightly nearer than the one found, hidden behind a Voronoi cell that was cut off.
JFA_TOLERANCE = {"exact_share": 0.99, "within_1_share": 0.999, "max_abs_texels": 2.0}


def jfa_steps(cap: float) -> list[int]:
    """Jump lengths of the passes: powers of two from the largest below max(cap, 1) down to 1
    (together they reach cap texels), then 2 and 1 again (JFA+2: mends most of JFA's errors)."""
    top = 1
    while top * 2 <= max(float(cap), 1.0):
        top *= 2
    steps = []
    while top >= 1:
        steps.append(top)
        top //= 2
    return steps + [2, 1] if steps[0] >= 2 else steps + [1]


def distance_to_area(gl: GLContext, area: np.ndarray, cap: float) -> np.ndarray:
    """area : (h, w) bool, the texels distances are measured to; cap : > 0, texels.

    Returns (h, w) float32 texels: Euclidean distance to the nearest texel of ``area`` (0 on it),
    min(distance, cap); cap everywhere when ``area`` is empty. Computed on the GPU (jump flooding)."""
    return distance_to_areas(gl, [area], cap)[0]


def distance_to_areas(gl: GLContext, areas: list[np.ndarray], cap: float) -> list[np.ndarray]:
    """``distance_to_area`` of each mask of ``areas`` (list of (h_i, w_i) bool), in few dispatches.

    Returns a list of (h_i, w_i) float32 (texels, capped at ``cap``), in the order given."""
    areas = [_check_area(a, f"areas[{i}]") for i, a in enumerate(areas)]
    if not np.isfinite(cap) or cap <= 0:
        raise ValueError(f"cap = {cap!r}: must be a positive number of texels")
    out: list[np.ndarray | None] = [None] * len(areas)
    shapes = [a.shape for a in areas]
    for canvas in pack_tiles(shapes):
        if canvas.width == 0:  # masks without texels
            for i in canvas.members:
                out[i] = np.zeros(areas[i].shape, np.float32)
            continue
        buf = flood_canvas(gl, canvas.place(areas, False, bool), canvas.labels(shapes), float(cap))
        try:
            dist = np.frombuffer(buf.read(), np.float32).reshape(canvas.height, canvas.width)
        finally:
            buf.release()
        for i, part in canvas.cut(dist, shapes).items():
            out[i] = part
    return out  # type: ignore[return-value]


def distance_to_area_reference(area: np.ndarray, cap: float) -> np.ndarray:
    """Exact numpy twin of ``distance_to_area``: (h, w) bool -> (h, w) float32 texels, capped.

    For every offset (dy, dx) of the disc of radius cap (sorted by length), the texels whose
    shifted neighbour lies in the area and that have no nearer one yet get that offset's length:
    O(cap^2) vectorised shifts, exact."""
    area = _check_area(area, "area")
    if not np.isfinite(cap) or cap <= 0:
        raise ValueError(f"cap = {cap!r}: must be a positive number of texels")
    h, w = area.shape
    out = np.full((h, w), np.float64(cap))
    r = int(np.floor(cap))
    dy, dx = np.mgrid[-r:r + 1, -r:r + 1]
    length = np.hypot(dy, dx).ravel()
    keep = length < cap
    order = np.argsort(length[keep], kind="stable")
    for oy, ox, d in zip(dy.ravel()[keep][order], dx.ravel()[keep][order], length[keep][order]):
        # texel (y, x) sees area texel (y + oy, x + ox)
        ys, ye = max(0, -oy), min(h, h - oy)
        xs, xe = max(0, -ox), min(w, w - ox)
        if ys >= ye or xs >= xe:
            continue
        hit = area[ys + oy:ye + oy, xs + ox:xe + ox]
        view = out[ys:ye, xs:xe]
        np.minimum(view, np.where(hit, d, cap), out=view)
    return out.astype(np.float32)


def distance_to_area_exact(area: np.ndarray, cap: float) -> np.ndarray:
    """The GPU's exact pass (cap <= EXACT_MAX_CAP) in numpy, bit for bit: (h, w) bool -> (h, w)
    float32 texels, capped. Per column the nearest area texel within reach = ceil(cap) - 1 (running
    maxima / minima of the area's row indices), then per row the least dx^2 + v^2 over |dx| <= reach
    (2 reach shifted minima of integers), and sqrt of that integer in float32 (IEEE, as
    distance_exact.glsl's sqrt on llvmpipe), min cap; cap where no area texel is within the square.
    O(reach) integer operations per texel, no GPU round trip: on llvmpipe about a quarter of the
    GPU pass's CPU time for the trim crops (benchmarks/passes.py), and the same bytes on any machine."""
    area = _check_area(area, "area")
    if not np.isfinite(cap) or cap <= 0 or cap > EXACT_MAX_CAP:
        raise ValueError(f"cap = {cap!r}: must be in (0, {EXACT_MAX_CAP}] texels")
    reach = max(int(np.ceil(cap)) - 1, 0)
    # no area texel within reach: above any dx^2 + v^2 <= 2 * 31^2, and none + 31^2 fits int16
    none = np.int16(30000)
    full = np.full(area.shape, np.float32(cap))
    rows, cols = np.flatnonzero(area.any(axis=1)), np.flatnonzero(area.any(axis=0))
    if not rows.size:
        return full
    # beyond reach of the area's bounding box every distance is the cap: compute inside it only
    win = np.s_[max(rows[0] - reach, 0):rows[-1] + reach + 1, max(cols[0] - reach, 0):cols[-1] + reach + 1]
    area = area[win]
    h, w = area.shape
    y = np.arange(h, dtype=np.int32)[:, None]
    above = np.where(area, y, np.int32(-(1 << 24)))
    np.maximum.accumulate(above, axis=0, out=above)          # nearest area row at or above
    below = np.where(area, y, np.int32(1 << 24))[::-1]
    below = np.minimum.accumulate(below, axis=0)[::-1]       # nearest area row at or below
    v = np.minimum(y - above, below - y)
    best = np.where(v <= reach, v * v, none).astype(np.int16)
    col = best.copy()
    for dx in range(1, min(reach, w - 1) + 1):
        d2 = np.int16(dx * dx)
        np.minimum(best[:, dx:], col[:, :-dx] + d2, out=best[:, dx:])
        np.minimum(best[:, :-dx], col[:, dx:] + d2, out=best[:, :-dx])
    out = np.minimum(np.sqrt(best.astype(np.float32)), np.float32(cap))
    out[best >= none] = np.float32(cap)
    full[win] = out
    return full


# --------------------------------------------------------------------------------------------
# Packing many (h, w) tiles on canvases (also used by trim.py)
@dataclass
class Canvas:
    """Tiles packed side by side: tile ``members[t]`` has its top-left texel at ``offsets[t]``
    (x, y) and the label t. width, height : texels (0 for a canvas of empty tiles)."""

    width: int
    height: int
    members: list[int]
    offsets: list[tuple[int, int]]

    def labels(self, shapes: list[tuple[int, int]]) -> np.ndarray:
        """(height, width) int32: the tile label of each texel, -1 between tiles."""
        labels = np.full((self.height, self.width), -1, np.int32)
        for t, (i, (x, y)) in enumerate(zip(self.members, self.offsets)):
            h, w = shapes[i]
            labels[y:y + h, x:x + w] = t
        return labels

    def place(self, arrays: list[np.ndarray], fill, dtype) -> np.ndarray:
        """The member arrays (h_i, w_i, ...) pasted at their offsets; ``fill`` elsewhere."""
        first = arrays[self.members[0]]
        out = np.full((self.height, self.width) + first.shape[2:], fill, dtype)
        for i, (x, y) in zip(self.members, self.offsets):
            h, w = arrays[i].shape[:2]
            out[y:y + h, x:x + w] = arrays[i]
        return out

    def cut(self, canvas_array: np.ndarray, shapes: list[tuple[int, int]]) -> dict[int, np.ndarray]:
        """{member index: its (h, w, ...) part of a (height, width, ...) canvas array} (copies)."""
        return {i: canvas_array[y:y + shapes[i][0], x:x + shapes[i][1]].copy()
                for i, (x, y) in zip(self.members, self.offsets)}


def pack_tiles(shapes: list[tuple[int, int]]) -> list[Canvas]:
    """Shelf packing of (h, w) tiles, tallest first (ties by index: reproducible), on canvases of
    CANVAS_WIDTH (or the widest tile) with at most MAX_CANVAS_TEXELS each; tiles without texels
    go to a last canvas of size 0."""
    order = sorted((i for i, (h, w) in enumerate(shapes) if h * w), key=lambda i: (-shapes[i][0], i))
    canvases: list[Canvas] = []
    cur: Canvas | None = None
    shelf_y = shelf_h = x = 0
    for i in order:
        h, w = shapes[i]
        if cur is not None and x + w > cur.width:  # next shelf
            shelf_y, shelf_h, x = shelf_y + shelf_h, 0, 0
        if cur is None or w > cur.width or (shelf_y + h) * cur.width > MAX_CANVAS_TEXELS:
            cur = Canvas(max(CANVAS_WIDTH, w), 0, [], [])
            canvases.append(cur)
            shelf_y = shelf_h = x = 0
        cur.members.append(i)
        cur.offsets.append((x, shelf_y))
        x += w
        shelf_h = max(shelf_h, h)
        cur.height = max(cur.height, shelf_y + h)
    for c in canvases:  # trim the canvas to what is used
        c.width = max(x0 + shapes[i][1] for i, (x0, _) in zip(c.members, c.offsets))
        if c.width > MAX_SIDE or c.height > MAX_SIDE:
            raise ValueError(f"tile of {c.height} x {c.width} texels: the GPU passes take at most {MAX_SIDE} a side")
    empties = [i for i, (h, w) in enumerate(shapes) if not h * w]
    if empties:
        canvases.append(Canvas(0, 0, empties, [(0, 0)] * len(empties)))
    return canvases


def _check_area(area, name: str) -> np.ndarray:
    a = np.asarray(area)
    if a.ndim != 2:
        raise ValueError(f"{name}: expected a (h, w) bool mask, got shape {a.shape}")
    if a.dtype != bool:
        raise ValueError(f"{name}: expected dtype bool, got {a.dtype}")
    return a


def flood_canvas(gl: GLContext, area: np.ndarray, labels: np.ndarray, cap: float, labels_buffer=None):
    """Distances over one canvas: area, labels : (H, W) bool / int32 (tile per texel, -1 = none;
    below 2 ** 23 - 1 for the exact passes). Returns a moderngl Buffer of H * W float32 capped
    distances (texels, row-major), which the caller releases. ``labels_buffer`` : the labels
    already on the GPU (else uploaded here). Exact (two separable passes) for cap <=
    EXACT_MAX_CAP, jump flooding above."""
    if cap <= EXACT_MAX_CAP:
        return _flood_exact(gl, area, labels, cap, labels_buffer)
    return _flood_jfa(gl, area, labels, cap, labels_buffer)


def _flood_exact(gl: GLContext, area: np.ndarray, labels: np.ndarray, cap: float, labels_buffer):
    """shaders/distance_exact.glsl: a column pass, then a row pass over |dx|, |dy| <= ceil(cap) - 1,
    both over the 8 x 8 blocks that need them only: a block that is all seeds has distance 0, one
    with no seed within reach of any of its texels has distance cap everywhere (the result is
    written for them here, not computed), so the passes cost in proportion to the band around the
    area, not to the canvas."""
    H, W = area.shape
    if labels.size and int(labels.max()) + 1 >= 1 << 23:  # col packs label + 1 with a byte
        raise ValueError(f"{int(labels.max()) + 1} tiles on a canvas: at most {(1 << 23) - 1}")
    seeds = area & (labels >= 0)
    # column-wise bits: 8 rows per byte down each column, then 4 bytes of a column per uint32
    # word: bit b of word g * W + x is texel (x, 32 g + b) (a small array to transpose)
    packed = np.packbits(seeds, axis=0, bitorder="little")
    packed = np.pad(packed, ((0, -packed.shape[0] % 4), (0, -W % _GROUP)))
    # a block is all seeds when its 8 bytes (8 columns of 8 rows) are 0xff (partial blocks at the
    # bottom and right edges are padded with 0: never all seeds)
    blocks_y, blocks_x = (H + _GROUP - 1) // _GROUP, (W + _GROUP - 1) // _GROUP
    words = packed.view(np.uint64)[:blocks_y, :blocks_x]       # (rows of blocks, blocks a row)
    full = words == np.uint64(0xFFFFFFFFFFFFFFFF)
    reach = max(int(np.ceil(cap)) - 1, 0)
    # the row pass: blocks with a seed (of any tile: more than needed, never less) within reach
    # of one of their texels; the column pass also under every block whose columns the row pass
    # reads (reach to either side); elsewhere col stays 0, read only in blocks of seeds
    g = -(-reach // _GROUP)
    near = _grow_blocks(words != 0, g, g) & ~full
    col_blocks = np.flatnonzero(_grow_blocks(near, 0, g) & ~full).astype(np.int32)
    row_blocks = np.flatnonzero(near).astype(np.int32)
    bits = np.ascontiguousarray(packed[:, :W].reshape(-1, 4, W).transpose(0, 2, 1))
    ctx = gl.ctx
    columns = gl.program("distance_exact", PASS=0)
    rows = gl.program("distance_exact", PASS=1)
    with gl.buffers() as bufs:
        a = bufs.new(bits.tobytes())
        if labels_buffer is None:
            labels_buffer = bufs.new(np.ascontiguousarray(labels, np.int32).tobytes())
        col = bufs.new(reserve=H * W * 4)
        col.clear()  # 0: a block of seeds (not listed)
        if row_blocks.size == int((~full).sum()):
            out = bufs.new(reserve=H * W * 4)
            out.clear()  # float 0.0: the distance in a block of seeds
        else:
            # 0 in blocks of seeds, cap in blocks beyond reach of every seed; the rest is computed
            init = np.where(full, np.float32(0), np.float32(cap)).astype(np.float32)
            init = np.repeat(np.repeat(init, _GROUP, axis=0), _GROUP, axis=1)[:H, :W]
            out = bufs.new(np.ascontiguousarray(init).tobytes())
        gl.check("distance_exact")
        for prog, listed in ((columns, col_blocks), (rows, row_blocks)):
            if not listed.size:
                continue
            blocks = bufs.new(listed.tobytes())
            a.bind_to_storage_buffer(0)
            labels_buffer.bind_to_storage_buffer(1)
            col.bind_to_storage_buffer(2)
            out.bind_to_storage_buffer(3)
            blocks.bind_to_storage_buffer(4)
            prog["size"].value = (W, H)
            prog["reach"].value = reach
            prog["n_blocks"].value = int(listed.size)
            if prog is rows:
                prog["cap"].value = float(cap)
            gx = min(listed.size, 1 << 12)
            prog.run(gx, (listed.size + gx - 1) // gx, 1)
            ctx.memory_barrier()
        gl.check("distance_exact")
        return bufs.keep(out)


def _grow_blocks(b: np.ndarray, gy: int, gx: int) -> np.ndarray:
    """(rows, cols) bool block map dilated by gy blocks up and down and gx left and right."""
    out = b.copy()
    for d in range(1, min(gy, b.shape[0] - 1) + 1):
        out[d:] |= b[:-d]
        out[:-d] |= b[d:]
    tmp = out.copy()
    for d in range(1, min(gx, b.shape[1] - 1) + 1):
        out[:, d:] |= tmp[:, :-d]
        out[:, :-d] |= tmp[:, d:]
    return out


def _flood_jfa(gl: GLContext, area: np.ndarray, labels: np.ndarray, cap: float, labels_buffer):
    """shaders/distance_jfa.glsl: jump flooding, log2(cap) + 2 passes (JFA_TOLERANCE)."""
    H, W = area.shape
    yy, xx = np.mgrid[:H, :W].astype(np.int32)
    seeds = np.where(area & (labels >= 0), (yy << 16) | xx, -1).astype(np.int32)  # (y << 16) | x
    ctx = gl.ctx
    jump = gl.program("distance_jfa", PASS=0)
    final = gl.program("distance_jfa", PASS=1)
    groups = ((W + _GROUP - 1) // _GROUP, (H + _GROUP - 1) // _GROUP, 1)
    with gl.buffers() as bufs:
        a = bufs.new(seeds.tobytes())
        b = bufs.new(reserve=seeds.nbytes)
        if labels_buffer is None:
            labels_buffer = bufs.new(np.ascontiguousarray(labels, np.int32).tobytes())
        out = bufs.new(reserve=H * W * 4)
        labels_buffer.bind_to_storage_buffer(1)
        jump["size"].value = (W, H)
        for step in jfa_steps(cap):
            a.bind_to_storage_buffer(0)
            b.bind_to_storage_buffer(2)
            jump["step"].value = step
            jump.run(*groups)
            ctx.memory_barrier()
            a, b = b, a
        a.bind_to_storage_buffer(0)
        out.bind_to_storage_buffer(2)
        final["size"].value = (W, H)
        final["cap"].value = float(cap)
        final.run(*groups)
        ctx.memory_barrier()
        gl.check("distance_jfa")
        return bufs.keep(out)
