"""NCC border trimming (paper 2.5): remove the wrong texels along the border of occluded areas.

Orientation and model errors shift a photo's occluder a few texels against the occlusion mask that
the bake computed from the (wrong) orientation, so along one side of every occluded area a strip
of usable texels shows the occluder (a roof edge, a neighbouring wall) instead of the facade. The
paper indexes the texels by their distance to the occluded area and compares neighbouring
parallel rows by normalized cross-correlation, removing texels from the occluded area outward
until the correlation is stable. Here, per photo sample of a facade (FacadeSample.rgba):

  lum        luminance of the stored colours, (0.2126 R + 0.7152 G + 0.0722 B) / 255 (as evaluate.py)
  usable     polygon texels with alpha == STATUS_USABLE
  occluded   polygon texels with alpha == STATUS_OCCLUDED (the occluded area)
  d          distance.py: distance in texels to the occluded area, capped at B + 2
  row k      the texels with d in [k - 0.5, k + 0.5), i.e. k = floor(d + 0.5); examined: k = 1 .. B-1
  g          outward direction, the unit gradient of d (central differences; one-sided at the
             rectangle's edges; texels where the gradient is 0 have no outward direction)
  profile    v_j(p) = lum at p + j g (bilinear, all four taps usable), j = 0 .. S; v_0 = lum(p),
             v_j is what lies j rows farther out, so v_j and v_j+1 are the parallel rows k + j, k + j + 1
  window     for texel p in row k: the texels q of row k with |q - p|_inf <= W // 2 whose
             profiles v_0 .. v_S are all defined (the row along the border); n = their number
  pair j     over the window: means m_j, population variances s_j^2, covariance c_j of v_j, v_j+1;
             NCC_j = c_j / sqrt((s_j^2 + e^2) (s_j+1^2 + e^2)), e = NOISE_FLOOR (keeps it finite,
             pulls it to 0 where a profile is only noise)
  pair j is consistent when |m_j - m_j+1| < trim_max_step and (NCC_j >= trim_min_ncc, or both
             profiles are flat: s_j, s_j+1 < trim_flat_std, where an NCC means nothing)
  stable     p is stable when n >= MIN_PAIRS and pairs 0 .. S-1 are all consistent: the rows from k
             to k + S correlate and keep their level ("high and stable correlation")
  removed    row 1: usable, not stable; row k > 1: usable, not stable, and an 8-neighbour in row
             k - 1 was removed — moving outward from the occluded area, a path stops at the first
             stable row. Removed texels get alpha STATUS_TRIMMED.

Why more than the paper's pair (k, k + 1): a strip two or more texels wide is self-consistent
(rows 1 and 2 both show the occluder), so the first pair alone would stop at once. Asking the S
pairs outward from a row finds the break at the far side of any strip up to S texels wide (rows
1 .. w and the pair (w, w + 1) across the break): S should cover the widest strip the orientation
errors make, error / texel size (0.3 m at 0.15 m texels: 2, at times 4 or 5). And why the level
step: a strip is often flat (a roof edge, a wall seen edge-on), where a zero-mean NCC sees
nothing, while its level differs from the facade's. The cost: where the facade's own structure
(a window's edge) runs parallel to a clean border within S rows, the texels up to it go too; the
other photos fill them (benchmarks/trim_quality.py measures the coverage this costs).

Settings (fxtex.settings.BakeSettings, defaults):
  trim_band_texels = 10     B: rows 1 .. B-1 are examined (a removal never reaches farther)
  trim_window_texels = 7    W: window along the border (W x W square, row k only)
  trim_min_ncc = 0.5        NCC below this breaks the consistency of a pair of rows
  trim_stable_rows = 4      S: successive pairs (1 .. 6) that must be consistent for a stable row
  trim_max_step = 0.05      luminance (of 1.0 = white) step between the rows' means that breaks it
  trim_flat_std = 0.02      luminance standard deviation under which a profile counts as flat

``trim_samples`` runs on the GPU (shaders/trim_border.glsl: row by row outward over the examined
texels only; row 1 whole, in a row k > 1 only the texels next to a removal in row k - 1 are
judged and only their windows get profiles, since no other texel of the row can be removed: the
cost follows the removal front, not the band; every sample cropped to its occluded area's
neighbourhood and packed with the others on a few canvases); ``trim_reference`` is the numpy twin
(whole sample, exact distances). Stated agreement (``TWIN_TOLERANCE``): the same decision on
>= 99.5 % of the examined texels. A decision can differ only where float32 and float64 fall on
two sides of a threshold (the distances are exact at this cap: distance.distance_to_area_exact), and
then along the path outward from it; on the tests' crafted samples and on the 49 occluded samples
of the test scene, none does."""
from __future__ import annotations

import logging
from dataclasses import replace

import numpy as np

from ..gl.context import GLContext
from .distance import (
    EXACT_MAX_CAP,
    distance_to_area_exact,
    distance_to_area_reference,
    flood_canvas,
    pack_tiles,
)
from .mosaic import FacadeSample
from .resample import STATUS_OCCLUDED, STATUS_TRIMMED, STATUS_USABLE

log = logging.getLogger(__name__)

#: Rec. 709 luma weights on the stored 8-bit values (evaluate.py uses the same)
LUMA = np.array([0.2126, 0.7152, 0.0722])
#: e: luminance noise floor added to both variances of an NCC (about one 8-bit level)
NOISE_FLOOR = 1.0 / 255.0
#: fewer texel pairs than this in a window: the correlation cannot be judged (not stable)
MIN_PAIRS = 3
#: the distance field is computed this many texels past the band, so that its gradient is exact
#: (not flattened by the cap) on every examined row
DISTANCE_MARGIN = 2
#: most successive row pairs a stable row can ask for (the shader's per-texel arrays)
MAX_STABLE_ROWS = 6
#: stated agreement of the GPU pass with trim_reference: share of examined texels (usable, rows
#: 1 .. B-1) with the same removal decision
TWIN_TOLERANCE = 0.995

#: invocations per work group (shaders/trim_border.glsl: local_size_x)
_GROUP = 64


def luminance(rgba: np.ndarray) -> np.ndarray:
    """rgba : (h, w, 4) uint8 -> (h, w) float64 luminance in [0, 1] (LUMA on the stored values)."""
    return rgba[..., :3].astype(np.float64) @ LUMA / 255.0


def check_settings(settings) -> None:
    """Raise ValueError naming the trim_* setting that is out of range."""
    def bad(name, why):
        raise ValueError(f"{name} = {getattr(settings, name)!r}: {why}")

    if not 2 <= settings.trim_band_texels <= 64:
        bad("trim_band_texels", "expected 2 .. 64 texels")
    if settings.trim_window_texels < 1 or settings.trim_window_texels > 31:
        bad("trim_window_texels", "expected 1 .. 31 texels")
    if not -1.0 <= settings.trim_min_ncc <= 1.0:
        bad("trim_min_ncc", "a correlation is in -1 .. 1")
    if not 1 <= settings.trim_stable_rows <= MAX_STABLE_ROWS:
        bad("trim_stable_rows", f"expected 1 .. {MAX_STABLE_ROWS}")
    if not settings.trim_max_step > 0:
        bad("trim_max_step", "must be > 0 (luminance)")
    if not settings.trim_flat_std >= 0:
        bad("trim_flat_std", "must be >= 0 (luminance)")


# --------------------------------------------------------------------------------------------
# numpy reference
# --------------------------------------------------------------------------------------------
def outward_directions(distance: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """distance : (h, w) float -> (gy, gx) (h, w) float64, the unit gradient (rows down, columns
    right): central differences, one-sided at the edges, 0 where the gradient is 0 (or the
    rectangle is one texel across in that direction)."""
    d = np.asarray(distance, np.float64)

    def diff(axis):
        g = np.zeros_like(d)
        n = d.shape[axis]
        if n < 2:
            return g
        a = np.moveaxis(d, axis, 0)
        out = np.moveaxis(g, axis, 0)
        out[1:-1] = (a[2:] - a[:-2]) / 2.0
        out[0] = a[1] - a[0]
        out[-1] = a[-1] - a[-2]
        return g

    gy, gx = diff(0), diff(1)
    norm = np.hypot(gy, gx)
    with np.errstate(invalid="ignore", divide="ignore"):
        gy = np.where(norm > 0, gy / norm, 0.0)
        gx = np.where(norm > 0, gx / norm, 0.0)
    return gy, gx


def _bilinear(lum: np.ndarray, ok: np.ndarray, y: np.ndarray, x: np.ndarray):
    """lum at (y, x) (texel index coordinates), and whether the four taps exist and are ok."""
    h, w = lum.shape
    y0 = np.floor(y).astype(np.int64)
    x0 = np.floor(x).astype(np.int64)
    fy, fx = y - y0, x - x0
    inside = (y0 >= 0) & (x0 >= 0) & (y0 + 1 < h) & (x0 + 1 < w)
    ya, xa = np.clip(y0, 0, h - 1), np.clip(x0, 0, w - 1)
    yb, xb = np.clip(y0 + 1, 0, h - 1), np.clip(x0 + 1, 0, w - 1)
    valid = inside & ok[ya, xa] & ok[yb, xa] & ok[ya, xb] & ok[yb, xb]
    val = (lum[ya, xa] * (1 - fy) * (1 - fx) + lum[yb, xa] * fy * (1 - fx)
           + lum[ya, xb] * (1 - fy) * fx + lum[yb, xb] * fy * fx)
    return val, valid


def _box(x: np.ndarray, r: int) -> np.ndarray:
    """Sum over the (2r + 1)^2 square around every texel (zero outside), float64."""
    c = np.pad(x, ((r + 1, r), (r + 1, r))).cumsum(0).cumsum(1)
    n = 2 * r + 1
    return c[n:, n:] - c[:-n, n:] - c[n:, :-n] + c[:-n, :-n]


def _dilate8(x: np.ndarray) -> np.ndarray:
    h, w = x.shape
    p = np.pad(x, 1)
    out = np.zeros_like(x)
    for dy in range(3):
        for dx in range(3):
            out |= p[dy:dy + h, dx:dx + w]
    return out


def border_stability(rgba: np.ndarray, mask: np.ndarray, settings, distance: np.ndarray | None = None):
    """The per-texel quantities of the module docstring, in numpy.

    rgba : (h, w, 4) uint8 (alpha = STATUS_*); mask : (h, w) bool polygon texels; distance :
    (h, w) float32 texels to the occluded area capped at B + DISTANCE_MARGIN (computed here when
    None). Returns (row (h, w) int64, usable (h, w) bool, stable (h, w) bool, ncc (S, h, w),
    step (S, h, w) float64; NaN where a texel is not examined)."""
    check_settings(settings)
    B, S = settings.trim_band_texels, settings.trim_stable_rows
    r = settings.trim_window_texels // 2
    alpha = rgba[..., 3]
    usable = (alpha == STATUS_USABLE) & mask
    if distance is None:
        distance = distance_to_area_reference((alpha == STATUS_OCCLUDED) & mask, B + DISTANCE_MARGIN)
    d = np.asarray(distance, np.float64)
    lum = luminance(rgba)
    gy, gx = outward_directions(d)
    has_dir = (gy != 0) | (gx != 0)
    yy, xx = np.mgrid[:d.shape[0], :d.shape[1]].astype(np.float64)
    prof, defined = [lum], usable & has_dir
    for j in range(1, S + 1):
        v, ok = _bilinear(lum, usable, yy + j * gy, xx + j * gx)
        prof.append(v)
        defined &= ok
    row = np.floor(d + 0.5).astype(np.int64)
    stable = np.zeros(d.shape, bool)
    ncc = np.full((S,) + d.shape, np.nan)
    step = np.full((S,) + d.shape, np.nan)
    flat2 = settings.trim_flat_std ** 2
    e2 = NOISE_FLOOR ** 2
    for k in range(1, B):
        here = usable & (row == k)
        if not here.any():
            continue
        m = (here & defined).astype(np.float64)
        n = _box(m, r)
        enough = n >= MIN_PAIRS
        nn = np.where(enough, n, 1.0)
        means = [_box(m * v, r) / nn for v in prof]
        var = [np.maximum(_box(m * v * v, r) / nn - mu * mu, 0.0) for v, mu in zip(prof, means)]
        ok = enough.copy()
        for j in range(S):
            cov = _box(m * prof[j] * prof[j + 1], r) / nn - means[j] * means[j + 1]
            c = cov / np.sqrt((var[j] + e2) * (var[j + 1] + e2))
            st = np.abs(means[j] - means[j + 1])
            flat = (var[j] < flat2) & (var[j + 1] < flat2)
            ok &= (st < settings.trim_max_step) & (flat | (c >= settings.trim_min_ncc))
            ncc[j][here] = np.where(enough, c, np.nan)[here]
            step[j][here] = np.where(enough, st, np.nan)[here]
        stable[here] = ok[here]
    return row, usable, stable, ncc, step


def trim_reference(rgba: np.ndarray, mask: np.ndarray, settings, distance: np.ndarray | None = None) -> np.ndarray:
    """numpy twin of the GPU pass for one sample: (h, w) bool, the texels to remove.

    rgba : (h, w, 4) uint8 (alpha = STATUS_*); mask : (h, w) bool polygon texels; distance : as in
    ``border_stability`` (pass the GPU's to compare the passes alone)."""
    row, usable, stable, _, _ = border_stability(rgba, mask, settings, distance)
    removed = np.zeros(row.shape, bool)
    prev = None
    for k in range(1, settings.trim_band_texels):
        cur = usable & (row == k) & ~stable
        if k > 1:
            cur &= _dilate8(prev)
        removed |= cur
        prev = cur
    return removed


# --------------------------------------------------------------------------------------------
# GPU pass
# --------------------------------------------------------------------------------------------
def trim_masks(gl: GLContext, rgbas: list[np.ndarray], masks: list[np.ndarray], settings) -> list[np.ndarray]:
    """The GPU pass over many samples at once: rgbas[i] (h_i, w_i, 4) uint8, masks[i] (h_i, w_i)
    bool -> list of (h_i, w_i) bool, the texels to remove (same rule as ``trim_reference``)."""
    shapes = _check_inputs(rgbas, masks, settings)
    out = [np.zeros(sh, bool) for sh in shapes]
    for i, (y0, y1, x0, x1), part in _trim_crops(gl, rgbas, masks, settings):
        out[i][y0:y1, x0:x1] = part
    return out


def _check_inputs(rgbas: list[np.ndarray], masks: list[np.ndarray], settings) -> list[tuple[int, int]]:
    """Raise ValueError naming a bad setting or sample; the (h, w) of each sample."""
    check_settings(settings)
    if len(rgbas) != len(masks):
        raise ValueError(f"{len(rgbas)} samples but {len(masks)} masks")
    shapes = []
    for i, (a, m) in enumerate(zip(rgbas, masks)):
        if a.ndim != 3 or a.shape[2] != 4 or a.dtype != np.uint8:
            raise ValueError(f"rgbas[{i}]: expected (h, w, 4) uint8, got {a.shape} {a.dtype}")
        if m.shape != a.shape[:2] or m.dtype != bool:
            raise ValueError(f"masks[{i}]: expected {a.shape[:2]} bool, got {m.shape} {m.dtype}")
        shapes.append(m.shape)
    return shapes


def _trim_crops(gl: GLContext, rgbas: list[np.ndarray], masks: list[np.ndarray], settings):
    """The GPU pass on the checked inputs of ``trim_masks``: [(sample index, (y0, y1, x0, x1),
    (y1 - y0, x1 - x0) bool removed texels)] for the samples that can lose texels."""
    # Only the neighbourhood of each occluded area can change: crop every sample to the bounding
    # box of its occluded polygon texels grown by CROP_MARGIN (which holds every occluded texel,
    # so distances stay exact, and every texel a decision reads: rows < B, their windows, their
    # profiles' taps); samples without an occluded or a usable texel are skipped.
    crops, boxes, c_dist, c_lum = [], [], [], []
    margin = crop_margin(settings)
    cap = float(settings.trim_band_texels + DISTANCE_MARGIN)
    # the distances per crop, exact, in numpy (distance.distance_to_area_exact: the GPU pass's values
    # bit for bit, at a quarter of its CPU time on llvmpipe); caps above EXACT_MAX_CAP (bands over
    # 30 texels) go to the GPU's jump flooding on the canvas, as before
    exact = cap <= EXACT_MAX_CAP
    for i, (a, m) in enumerate(zip(rgbas, masks)):
        occ = (a[..., 3] == STATUS_OCCLUDED) & m
        if not occ.any():
            continue
        rows, cols = np.flatnonzero(occ.any(axis=1)), np.flatnonzero(occ.any(axis=0))
        y0, y1 = max(rows[0] - margin, 0), min(rows[-1] + margin + 1, a.shape[0])
        x0, x1 = max(cols[0] - margin, 0), min(cols[-1] + margin + 1, a.shape[1])
        # every usable polygon texel lies in the crop or farther than any decision looks
        usable = (a[y0:y1, x0:x1, 3] == STATUS_USABLE) & m[y0:y1, x0:x1]
        if not usable.any():
            continue
        # luminance of the usable texels only, -1 elsewhere: one buffer tells the shader both.
        # The texels are gathered as uint32 (one per texel: far cheaper than (n, 4) bytes) and
        # split into the same float64 (n, 3) that luminance() would multiply: the same values.
        px = np.ascontiguousarray(a).view("<u4")[y0:y1, x0:x1, 0][usable]
        rgb = np.empty((px.size, 3), np.float64)
        for c in range(3):
            rgb[:, c] = (px >> np.uint32(8 * c)) & np.uint32(255)
        lum = np.full(usable.shape, -1.0, np.float32)
        lum[usable] = rgb @ LUMA / 255.0
        crops.append(i)
        boxes.append((y0, y1, x0, x1))
        c_dist.append(distance_to_area_exact(occ[y0:y1, x0:x1], cap) if exact else occ[y0:y1, x0:x1])
        c_lum.append(lum)
    out = []
    c_shapes = [d.shape for d in c_dist]
    for canvas in pack_tiles(c_shapes):
        removed = _run_canvas(gl, canvas.labels(c_shapes), canvas.place(c_lum, -1.0, np.float32),
                              canvas.place(c_dist, cap, np.float32) if exact else canvas.place(c_dist, False, bool),
                              settings)
        for t, part in canvas.cut(removed, c_shapes).items():
            out.append((crops[t], boxes[t], part))
    return out


def crop_margin(settings) -> int:
    """Texels around an occluded area's bounding box that can take part in a decision: rows up to
    B, the window, the S profile taps (+ 1 for bilinear), the gradient (+ 1), the distance margin."""
    return (settings.trim_band_texels + DISTANCE_MARGIN + settings.trim_window_texels // 2
            + settings.trim_stable_rows + 2)


def _run_canvas(gl: GLContext, labels: np.ndarray, lum: np.ndarray, distance: np.ndarray, settings) -> np.ndarray:
    """(H, W) bool removed texels of one packed canvas. lum : (H, W) float32 luminance of the
    usable polygon texels, -1 elsewhere; distance : (H, W) float32 texels to the tile's occluded
    area, capped at B + DISTANCE_MARGIN (cap between tiles), or (H, W) bool, the occluded polygon
    texels, whose distances the GPU then computes (flood_canvas)."""
    H, W = labels.shape
    B, S = settings.trim_band_texels, settings.trim_stable_rows
    if labels.max() >= 1 << 22:  # the shader's state packs the label with row and flags
        raise ValueError(f"{int(labels.max()) + 1} samples on a canvas: at most {1 << 22}")
    ctx = gl.ctx
    with gl.buffers() as bufs:
        lab = bufs.new(labels.astype(np.int32).tobytes())
        if distance.dtype == bool:
            dist = bufs.own(flood_canvas(gl, distance, labels, B + DISTANCE_MARGIN, labels_buffer=lab))
            d = np.frombuffer(dist.read(), np.float32)
        else:
            d = np.ascontiguousarray(distance, np.float32).ravel()
            dist = bufs.new(d.tobytes())
        # the examined texels, sorted by row: the passes run over them only (a few % of the canvas)
        row = np.floor(d + np.float32(0.5))
        examined = np.flatnonzero((lum.ravel() >= 0) & (row >= 1) & (row <= B - 1))
        if examined.size == 0:
            return np.zeros((H, W), bool)
        rows = row[examined].astype(np.uint8)  # B <= 64; a stable sort of bytes is a radix sort
        order = np.argsort(rows, kind="stable")
        texels = examined[order].astype(np.int32)
        starts = np.searchsorted(rows[order], np.arange(1, B + 1))  # row k: texels[starts[k-1]:starts[k]]
        n = texels.size
        lum_b = bufs.new(np.ascontiguousarray(lum, np.float32).tobytes())
        tindex = np.full(H * W, -1, np.int32)   # t per examined texel, -1 elsewhere
        tindex[texels] = np.arange(n, dtype=np.int32)
        index = bufs.new(tindex.tobytes())
        prof = bufs.new(reserve=n * 4 * 8)  # float v_0 .. v_S per t, padded to 2 vec4
        # int row | DEFINED | label << 9, 0 = not examined; + 16 bytes: PASS 1 loads whole ivec4s
        state = bufs.new(reserve=H * W * 4 + 16)
        state.clear()
        removed = bufs.new(reserve=n * 4)  # int per t: 2 stable, 1 removed, 0 neither (or not asked)
        removed.clear()
        list_b = bufs.new(texels.tobytes())
        need = bufs.new(reserve=H * W * 4)  # int per texel: 2 k + 1 asked in row k, 2 k in such a window
        need.clear()
        # lists of t, n each: PASS 0's (the texels of the next row's windows), PASS 1's (the next
        # row's texels next to a removal), the texels PASS 1 removed; their lengths
        sub = bufs.new(reserve=3 * n * 4)
        counters = bufs.new(reserve=16)
        for b, binding in ((lab, 0), (dist, 1), (lum_b, 2), (index, 3), (prof, 4), (state, 5), (removed, 6),
                           (list_b, 7), (need, 8), (sub, 9), (counters, 10)):
            b.bind_to_storage_buffer(binding)
        common = {"size": (W, H), "band": B, "removed_at": 2 * n}
        radius = settings.trim_window_texels // 2

        def run(prog, first, count, listed):
            prog["first"].value = int(first)
            prog["count"].value = int(count)
            prog["listed"].value = int(listed)
            prog.run((count + _GROUP - 1) // _GROUP)
            ctx.memory_barrier()

        p0 = gl.program("trim_border", PASS=0, STABLE_ROWS=S)
        _set(p0, common)
        p1 = gl.program("trim_border", PASS=1, STABLE_ROWS=S)
        _set(p1, dict(common, radius=radius, min_ncc=float(settings.trim_min_ncc),
                      max_step=float(settings.trim_max_step), flat_var=float(settings.trim_flat_std) ** 2,
                      noise_var=NOISE_FLOOR ** 2, min_pairs=MIN_PAIRS))
        p2 = gl.program("trim_border", PASS=2, STABLE_ROWS=S)
        _set(p2, dict(common, radius=radius))
        # row by row outward: row 1 whole; in a row k > 1 only the texels next to a removal in row
        # k - 1 are asked, and only their windows get profiles: PASS 2 lists them from the removals
        # (so every dispatch after row 1 runs over the front only, not the band)
        zero = np.zeros(4, np.int32).tobytes()
        n0 = n1 = 0
        for k in range(1, B):
            first, count = int(starts[k - 1]), int(starts[k] - starts[k - 1])
            if k == 1:
                if not count:
                    break
                run(p0, first, count, 0)
            elif n0:
                run(p0, 0, n0, 1)
            counters.write(zero)
            _set(p1, {"row": k})
            if k == 1:
                run(p1, first, count, 0)
            elif n1:
                run(p1, n, n1, 1)
            n2 = int(np.frombuffer(counters.read(12), np.int32)[2])
            if not n2 or k + 1 >= B:
                break   # no removal in row k: none farther out either
            counters.write(zero)
            p2["row"].value = k
            p2["next_rows"].value = (int(starts[k]), int(starts[k + 1]))
            for mark, at in ((0, 0), (1, n)):
                p2["mark"].value = mark
                p2["append_at"].value = at
                run(p2, 2 * n, n2, 1)
            n0, n1 = (int(x) for x in np.frombuffer(counters.read(8), np.int32))
        result = np.zeros(H * W, bool)
        result[texels[np.frombuffer(removed.read(), np.int32) == 1]] = True
        gl.check("trim_border")
        return result.reshape(H, W)


def _set(prog, values: dict) -> None:
    for name, value in values.items():
        if name in prog:  # the compiler drops uniforms a pass does not use
            prog[name].value = value


# --------------------------------------------------------------------------------------------
def trim_samples(gl: GLContext, samples: dict[int, list[FacadeSample]], masks: list[np.ndarray],
                 settings) -> dict[int, list[FacadeSample]]:
    """The pipeline stage: every sample of every facade trimmed on the GPU, in one batch.

    samples : {facade id (local, = index into masks): [FacadeSample]}; masks : (h, w) bool polygon
    texels per facade. Returns new FacadeSample objects. A sample that loses texels gets a new rgba
    array (removed texels get alpha STATUS_TRIMMED) and coverage = usable polygon texels / polygon
    texels recomputed; one that loses none keeps its coverage and gets a read-only view of its
    input rgba (no copy: the later passes only read it). The incidence and GSD means are kept
    (means over a few texels fewer)."""
    keys = [(fid, j) for fid in sorted(samples) for j in range(len(samples[fid]))]
    rgbas = [samples[fid][j].rgba for fid, j in keys]
    sample_masks = [masks[fid] for fid, _ in keys]
    _check_inputs(rgbas, sample_masks, settings)
    # only the crops can change
    removed = {i: (box, part) for i, box, part in _trim_crops(gl, rgbas, sample_masks, settings)}
    n_mask = {fid: int(np.count_nonzero(masks[fid])) for fid in samples}
    out: dict[int, list[FacadeSample]] = {fid: [] for fid in samples}
    n_removed = 0
    for i, (fid, j) in enumerate(keys):
        s = samples[fid][j]
        (y0, y1, x0, x1), part = removed.get(i, ((0, 0, 0, 0), None))
        n = int(np.count_nonzero(part)) if part is not None else 0
        if n == 0:
            # nothing removed: the same texels, so the same coverage; a read-only view, so that no
            # later writer can change the caller's array through it
            rgba = s.rgba.view()
            rgba.flags.writeable = False
            out[fid].append(replace(s, rgba=rgba))
            continue
        rgba = s.rgba.copy()
        rgba[y0:y1, x0:x1, 3][part] = STATUS_TRIMMED
        n_removed += n
        usable = int(np.count_nonzero((rgba[..., 3] == STATUS_USABLE) & masks[fid]))
        out[fid].append(replace(s, rgba=rgba, coverage=usable / n_mask[fid] if n_mask[fid] else 0.0))
    log.info("trim: %d texels removed from %d samples", n_removed, len(keys))
    return out
