"""Colour balancing (issue 4; the paper's future work): one colour transfer per photo, solved jointly
over the whole scene, applied to every photo's facade samples before mosaicking.

Model. Photo i sees a texel's true linear-RGB colour c scaled per channel by an unknown factor
t_i (exposure, white balance, haze). The correction is a per-channel gain g_i in LINEAR RGB
(sRGB decoded with the IEC 61966-2-1 curve, not on the encoded 0..255 values), chosen so that
g_i t_i is the same for every photo.

Statistics (``overlap_statistics``). For every facade and every pair of its photos (i, j), over the
polygon texels usable in both samples (alpha STATUS_USABLE; in neither photo saturated nor with a
channel darker than DARK_LINEAR), the per-texel log ratio log(c_j / c_i) per channel; its robust
location (median, then Tukey-biweight iterations, so that an occluder seen by one photo only, e.g.
a tree, does not drag it) is the pair's ``log_ratio``; the number of such texels is its weight.
The ratios are taken over an evenly strided subset of each facade's texels and located from
histograms (no sort per pair): a location needs a few hundred texels, not every one.

Solve (``solve_gains``). One weighted least-squares system per channel over the whole scene, in
x_i = log g_i: for every (facade, pair) statistic ``x_i - x_j = log_ratio`` with weight = overlap
texels, re-weighted by Huber IRLS on the residuals (a facade where one photo's overlap is mostly
occluder gets a bounded say); anchor: the sum of x over each connected group of photos is 0, so the
scene keeps its overall exposure (a photo that overlaps nothing keeps gain 1).

Apply (``apply_gains``, numpy twin ``apply_gains_reference``): c' = srgb(g_i * linear(c)) per
channel, rounded to 8 bits, clipped to 255; alpha unchanged. An 8-bit input has 256 levels, so a
photo's transfer is three 256-entry tables (``transfer_tables``, float64), applied as two
65536-entry tables on the texel's 16-bit halves (``pair_tables``): two lookups per texel, in
numpy (it was a GPU pass, shaders/balance_apply.glsl: on llvmpipe its upload, dispatch and
read-back per sample cost 5x the lookups, for the same bytes).

Chunked scenes. Statistics of several chunks concatenate (``OverlapStats.concatenate``); a render
farm solves the gains once and passes them to every chunk's ``balance_samples(..., gains=gains)``."""
from __future__ import annotations

import logging
from dataclasses import dataclass, replace
from typing import Mapping, Sequence

import numpy as np

from ..gl.context import GLContext
from .mosaic import FacadeSample
from .resample import STATUS_USABLE

log = logging.getLogger(__name__)

#: texels with a channel darker than this linear value (8-bit sRGB level 13) in either photo are
#: skipped: quantisation and JPEG noise dominate their log ratio
DARK_LINEAR = 0.004
#: texels with any channel at or above this 8-bit value in either photo are skipped: clipping
#: makes their ratio a bound, not a measurement
SATURATED_U8 = 250
#: a (facade, pair) overlap with fewer usable texels than this gives no statistic
MIN_OVERLAP_TEXELS = 32
#: a facade's statistics are taken over an evenly strided subset of at most this many of its polygon
#: texels (a pair's weight counts the texels the subset stands for); of a pair's overlap in it, at
#: most MAX_PAIR_TEXELS (evenly strided) enter the pair's robust location
MAX_FACADE_TEXELS = 2048
MAX_PAIR_TEXELS = 256
#: the log ratios are binned about a start near their median (START_VALUES) for the robust
#: location: bin width, log units, and the half-width of the window in bins (+-0.4: a texel whose ratio is 50 % off the median is an
#: outlier for any pair)
LOG_RATIO_BIN = 0.002
BIWEIGHT_WINDOW_BINS = 200
#: Tukey biweight: iterations, tuning constant (x robust sigma) and a floor of the robust sigma
#: (log units) so that noise-free data does not reject everything but the median
BIWEIGHT_ITERATIONS = 4
BIWEIGHT_C = 4.685
BIWEIGHT_MIN_SIGMA = 0.005
#: Huber IRLS on the pair equations: iterations, threshold (x robust sigma of the residuals) and a
#: floor of that sigma, log units (1%: below it, pairs disagree by no more than noise)
HUBER_ITERATIONS = 20
HUBER_K = 1.345
HUBER_MIN_SIGMA = 0.01
#: conjugate gradients stop at this residual relative to the right-hand side
CG_TOLERANCE = 1e-12


@dataclass(frozen=True)
class OverlapStats:
    """Robust colour ratios over the overlaps of the scene's photo pairs, one row per (facade, pair).

    pairs : (m, 2) int64 photo indices (i, j), i < j.
    log_ratio : (m, 3) float64, natural-log ratio log(c_j / c_i) of linear RGB, per channel.
    weight : (m, 3) float64, texels the ratio was taken over, per channel (0: no statistic).
    facade : (m,) int64 facade id of the overlap (diagnostics; the solve does not use it)."""

    pairs: np.ndarray
    log_ratio: np.ndarray
    weight: np.ndarray
    facade: np.ndarray

    @classmethod
    def empty(cls) -> "OverlapStats":
        return cls(np.zeros((0, 2), np.int64), np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0, np.int64))

    @classmethod
    def concatenate(cls, parts: Sequence["OverlapStats"]) -> "OverlapStats":
        """The statistics of several chunks of a scene as one (solve once, apply per chunk)."""
        parts = list(parts)
        if not parts:
            return cls.empty()
        return cls(*(np.concatenate([getattr(p, k) for p in parts])
                     for k in ("pairs", "log_ratio", "weight", "facade")))

    def __len__(self) -> int:
        return len(self.pairs)


# --------------------------------------------------------------------------------------------
# sRGB
# --------------------------------------------------------------------------------------------
def srgb_to_linear(c: np.ndarray) -> np.ndarray:
    """c : array in [0, 1], sRGB-encoded -> same shape float32, linear RGB (IEC 61966-2-1).
    Twin of shaders/balance_srgb.glsl."""
    c = np.asarray(c, np.float32)
    return np.where(c > np.float32(0.04045), ((c + np.float32(0.055)) / np.float32(1.055)) ** np.float32(2.4),
                    c / np.float32(12.92)).astype(np.float32)


def srgb_to_linear64(c: np.ndarray) -> np.ndarray:
    """c : array in [0, 1], sRGB-encoded -> same shape float64, linear RGB (IEC 61966-2-1): the
    float64 decoding that the tables of balance (``transfer_tables``) and consensus start from."""
    c = np.asarray(c, np.float64)
    return np.where(c > 0.04045, ((c + 0.055) / 1.055) ** 2.4, c / 12.92)


def linear_to_srgb(lin: np.ndarray) -> np.ndarray:
    """lin : array, linear RGB (clipped to [0, 1]) -> same shape float32, sRGB-encoded in [0, 1]."""
    lin = np.clip(np.asarray(lin, np.float32), 0, 1)
    return np.where(lin > np.float32(0.0031308),
                    np.float32(1.055) * lin ** np.float32(1 / 2.4) - np.float32(0.055),
                    lin * np.float32(12.92)).astype(np.float32)


# --------------------------------------------------------------------------------------------
# Statistics
# --------------------------------------------------------------------------------------------
#: natural log of the linear value of every 8-bit sRGB level (level 0: log of DARK_LINEAR / 2)
_LOG_LINEAR = np.log(np.maximum(srgb_to_linear(np.arange(256) / np.float32(255)).astype(np.float64),
                                DARK_LINEAR / 2)).astype(np.float32)
#: the first 8-bit level whose linear value exceeds DARK_LINEAR
_DARK_U8 = int(np.argmax(srgb_to_linear(np.arange(256) / np.float32(255)) > DARK_LINEAR))
_N_BINS = 2 * BIWEIGHT_WINDOW_BINS + 1
#: where a row's fine histogram is centred: the median of at most this many of its log ratios,
#: evenly spaced (a start within a fraction of the spread of the true median is all it needs)
START_VALUES = 63
#: histogram rows (pair x channel) per batch of the robust location (bounds memory)
_BATCH_ROWS = 4096


def robust_location(hist: np.ndarray, start: np.ndarray) -> np.ndarray:
    """The Tukey-biweight location of each row of a histogram of log ratios, log units.

    hist : (r, 2 W + 1) counts, bin k centred at start + (k - W) LOG_RATIO_BIN (W =
    BIWEIGHT_WINDOW_BINS; values outside the window are not counted); start : (r,) float64, where
    the row's window is centred (near its median). From the counts, the CDF interpolated linearly
    inside each bin gives the median m and the scale 1.4826 MAD about m (bisection), floored at
    BIWEIGHT_MIN_SIGMA; then BIWEIGHT_ITERATIONS re-weightings from m, weight 0 beyond BIWEIGHT_C
    sigmas. Returns (r,) float64."""
    hist = np.asarray(hist)  # integer counts stay integers: no float copy of the whole histogram
    r, nb = hist.shape
    W = (nb - 1) // 2
    offsets = LOG_RATIO_BIN * (np.arange(nb) - W)
    cdf = np.cumsum(hist, axis=1)
    total = cdf[:, -1].astype(np.float64)
    rows = np.arange(r)

    def cdf_at(x):  # counts below offset x
        t = np.clip(x / LOG_RATIO_BIN + W + 0.5, 0, nb)
        k = np.minimum(t.astype(np.int64), nb - 1)
        return cdf[rows, k] - (1 - (t - k)) * hist[rows, k]

    half = total / 2
    k = np.minimum(np.count_nonzero(cdf < half[:, None], axis=1), nb - 1)  # the bin that reaches half the counts
    below = cdf[rows, k] - hist[rows, k]
    median = LOG_RATIO_BIN * (k - W - 0.5 + np.clip((half - below) / np.maximum(hist[rows, k], 1e-300), 0, 1))
    lo, hi = np.zeros(r), np.full(r, 2 * LOG_RATIO_BIN * (W + 1))
    for _ in range(16):  # MAD about the median: the radius that holds half the counts
        mid = (lo + hi) / 2
        inside = cdf_at(median + mid) - cdf_at(median - mid) >= half
        hi = np.where(inside, mid, hi)
        lo = np.where(inside, lo, mid)
    sigma = np.maximum(1.4826 * hi, BIWEIGHT_MIN_SIGMA)
    # the iterations over the filled bins only (a row holds at most MAX_PAIR_TEXELS counts)
    filled = np.flatnonzero(hist)
    row, x, count = filled // nb, offsets[filled % nb], hist.reshape(-1)[filled].astype(np.float64)
    scale = 1.0 / (BIWEIGHT_C * sigma)
    mu = median
    for _ in range(BIWEIGHT_ITERATIONS):
        u = (x - mu[row]) * scale[row]
        w = count * np.square(np.maximum(1 - u * u, 0))
        sw = np.bincount(row, w, r)
        mu = np.where(sw > 0, np.bincount(row, w * x, r) / np.maximum(sw, 1e-300), mu)  # all rejected: keep the median
    return np.asarray(start, np.float64) + mu


def _start_values(d: np.ndarray, pair: np.ndarray, n_pairs: int) -> np.ndarray:
    """(n_pairs, 3) float32: per pair and channel, the median of at most START_VALUES of its log
    ratios, evenly spaced over them. d : (k, 3) float32, pair : (k,) int64 ascending."""
    count = np.bincount(pair, minlength=n_pairs)
    first = np.concatenate([[0], np.cumsum(count)[:-1]])
    n = np.minimum(count, START_VALUES)
    j = np.arange(START_VALUES)
    pos = first[:, None] + (((2 * j[None, :] + 1) * count[:, None]) // np.maximum(2 * n[:, None], 1))
    taken = j[None, :] < n[:, None]
    v = np.where(taken[:, :, None], d[np.where(taken, pos, 0)], np.float32(np.inf))  # (pairs, S, 3)
    v.sort(axis=1)
    lo, hi = np.maximum(n - 1, 0) // 2, n // 2
    idx = np.arange(n_pairs)
    return ((v[idx, lo] + v[idx, np.minimum(hi, START_VALUES - 1)]) / np.float32(2)).astype(np.float32)


def _locate(d: np.ndarray, pair: np.ndarray, n_pairs: int) -> np.ndarray:
    """Robust location of each pair's log ratios per channel. d : (k, 3) float32 log ratios, pair :
    (k,) int64 the pair (0 .. n_pairs - 1, ascending) of each; returns (3 n_pairs,) float64, row =
    3 pair + channel."""
    start = _start_values(d, pair, n_pairs)
    off = (d - start[pair]).ravel()
    rows = (3 * pair[:, None] + np.arange(3)[None, :]).ravel()
    keep = np.abs(off) < np.float32(LOG_RATIO_BIN * (BIWEIGHT_WINDOW_BINS + 0.5))
    bins = np.rint(off[keep] / np.float32(LOG_RATIO_BIN)).astype(np.int64) + BIWEIGHT_WINDOW_BINS
    fine = np.bincount(rows[keep] * _N_BINS + bins, minlength=3 * n_pairs * _N_BINS).reshape(3 * n_pairs, _N_BINS)
    return robust_location(fine, start.reshape(-1).astype(np.float64))


def _by_photo(fid: int, group: Sequence[FacadeSample], mask: np.ndarray) -> list[FacadeSample]:
    """One facade's samples sorted by photo, checked: one sample per photo, each of the mask's shape."""
    group = sorted(group, key=lambda s: s.photo)
    for a, b in zip(group, group[1:]):
        if a.photo == b.photo:
            raise ValueError(f"facade {fid}: photo {a.photo} has two samples")
    for s in group:
        if s.rgba.shape[:2] != mask.shape:
            raise ValueError(f"facade {fid}, photo {s.photo}: sample {s.rgba.shape[:2]} != mask {mask.shape}")
    return group


def _pair_texels(both: np.ndarray, count: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """About MAX_PAIR_TEXELS of each row's overlap: the overlap texels among every step-th texel of
    the subset, step = ceil(overlap / MAX_PAIR_TEXELS) (rows grouped by step: a strided view each).
    both : (rows, P) bool overlap of a pair in a facade's strided subset; count : (rows,) its
    texels. Returns (row, texel index into the subset), int64, sorted by row, then texel."""
    step = -(-count // MAX_PAIR_TEXELS)
    parts = []
    for st in np.unique(step):
        rows = np.flatnonzero(step == st)
        p, t = np.nonzero(both[rows, ::st])
        parts.append((rows[p], t * st))
    pair = np.concatenate([p for p, _ in parts]) if parts else np.zeros(0, np.int64)
    texel = np.concatenate([t for _, t in parts]) if parts else np.zeros(0, np.int64)
    order = np.argsort(pair, kind="stable")
    return pair[order], texel[order]


def _facade_log_ratios(fid: int, group: Sequence[FacadeSample], mask: np.ndarray):
    """One facade's pairs: ((m, 2) photo pairs, (m,) overlap texels (counted in the facade's
    strided subset, times its stride), (k, 3) float32 natural-log ratios log(c_j / c_i) of linear
    RGB over each pair's strided share, (k,) int64 pair of each, ascending), pairs whose overlap
    is >= MIN_OVERLAP_TEXELS only. (overlap_statistics takes facades in groups, ``_facades_log_ratios``;
    this is its one-facade twin, test.)"""
    group = _by_photo(fid, group, mask)
    poly = np.flatnonzero(mask.reshape(-1))
    stride = -(-len(poly) // MAX_FACADE_TEXELS)
    poly = poly[::stride]  # the facade's evenly strided subset
    rgba = np.stack([s.rgba.reshape(-1, 4)[poly] for s in group])  # (n, P, 4)
    r, g, b = rgba[..., 0], rgba[..., 1], rgba[..., 2]
    valid = ((rgba[..., 3] == STATUS_USABLE) & (np.minimum(np.minimum(r, g), b) >= _DARK_U8)
             & (np.maximum(np.maximum(r, g), b) < SATURATED_U8))
    ia, ib = np.triu_indices(len(group), 1)  # pairs in the order (0, 1), (0, 2), ..., (1, 2), ...
    both = valid[ia] & valid[ib]
    count = np.count_nonzero(both, axis=1)
    texels = count * stride  # overlap texels the subset stands for
    ok = texels >= MIN_OVERLAP_TEXELS
    ia, ib, both, count, texels = ia[ok], ib[ok], both[ok], count[ok], texels[ok]
    pair, texel = _pair_texels(both, count)
    log_rgb = _LOG_LINEAR[rgba[..., :3]]  # (n, P, 3) float32
    d = log_rgb[ib[pair], texel] - log_rgb[ia[pair], texel]
    photos = np.array([s.photo for s in group], np.int64)
    return np.stack([photos[ia], photos[ib]], axis=1), texels, d, pair


#: facades of one sample count whose strided subsets go through ``_facades_log_ratios`` together
_FACADES_PER_GROUP = 64


def _facades_log_ratios(items: Sequence[tuple[int, Sequence[FacadeSample], np.ndarray]]) -> list:
    """``_facade_log_ratios`` of several facades with the same number of samples at once (the same
    arithmetic on the same values, in arrays padded to the largest subset, padding unusable), so
    the per-facade numpy calls are paid per group. items : [(facade id, samples, mask)]; returns
    their results in that order."""
    groups, polys, strides = [], [], []
    for fid, group, mask in items:
        group = _by_photo(fid, group, mask)
        poly = np.flatnonzero(mask.reshape(-1))
        stride = max(-(-len(poly) // MAX_FACADE_TEXELS), 1)
        groups.append(group)
        polys.append(poly[::stride])  # the facade's evenly strided subset
        strides.append(stride)
    f_n, n = len(items), len(groups[0])
    width = max(max(len(p) for p in polys), 1)
    words = np.zeros((f_n, n, width), np.uint32)           # RGBA8 as uint32; alpha 0 (unusable) pads
    for f, (group, poly) in enumerate(zip(groups, polys)):
        for k, smp in enumerate(group):
            words[f, k, :len(poly)] = np.ascontiguousarray(smp.rgba).view("<u4").reshape(-1)[poly]
    rgb = words.view(np.uint8).reshape(f_n, n, width, 4)[..., :3]
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    valid = ((words >> np.uint32(24) == STATUS_USABLE) & (np.minimum(np.minimum(r, g), b) >= _DARK_U8)
             & (np.maximum(np.maximum(r, g), b) < SATURATED_U8))
    ia, ib = np.triu_indices(n, 1)  # pairs in the order (0, 1), (0, 2), ..., (1, 2), ...
    both = valid[:, ia] & valid[:, ib]                      # (f_n, m, width)
    count = np.count_nonzero(both, axis=2)
    texels = count * np.array(strides)[:, None]             # overlap texels the subset stands for
    ok = texels >= MIN_OVERLAP_TEXELS
    row_f, row_j = np.nonzero(ok)                           # kept (facade, pair) rows, facade-major
    both, count = both[ok], count[ok]
    pair, texel = _pair_texels(both, count)     # rows: (facade, then pair)
    log_rgb = _LOG_LINEAR[rgb]  # (f_n, n, width, 3) float32
    fa = row_f[pair]
    d = log_rgb[fa, ib[row_j[pair]], texel] - log_rgb[fa, ia[row_j[pair]], texel]
    first_row = np.searchsorted(row_f, np.arange(f_n + 1))  # each facade's rows: a contiguous run
    first_val = np.searchsorted(pair, first_row)
    out = []
    for f, group in enumerate(groups):
        r0, r1, v0, v1 = first_row[f], first_row[f + 1], first_val[f], first_val[f + 1]
        photos = np.array([s.photo for s in group], np.int64)
        js = row_j[r0:r1]
        out.append((np.stack([photos[ia[js]], photos[ib[js]]], axis=1), texels[f][js], d[v0:v1], pair[v0:v1] - r0))
    return out


def overlap_statistics(samples: Mapping[int, Sequence[FacadeSample]],
                       masks: Mapping[int, np.ndarray] | Sequence[np.ndarray]) -> OverlapStats:
    """Per facade and pair of its photos, the robust linear-RGB log ratio over their overlap.

    samples : {facade id: [FacadeSample]} (rgba (h, w, 4) uint8, alpha STATUS_*), as bake() holds them.
    masks : masks[facade id] (h, w) bool, the facade's polygon texels.
    Overlap of a pair: polygon texels usable in both samples, neither saturated (SATURATED_U8) nor
    dark (DARK_LINEAR) in either, counted over the facade's evenly strided subset of at most
    MAX_FACADE_TEXELS texels (times the stride); over every step-th of them, about MAX_PAIR_TEXELS,
    per channel, the ``robust_location`` of the log ratios (in LOG_RATIO_BIN bins about the median of
    START_VALUES of them). Returns an OverlapStats with one row per (facade, pair) of
    >= MIN_OVERLAP_TEXELS such texels, weight = their count. Each row depends on its facade's
    samples only (a chunk's rows equal the whole scene's)."""
    pairs, counts, facades, located = [], [], [], []
    batch_d, batch_pair, n_batch = [], [], 0

    def flush():
        nonlocal batch_d, batch_pair, n_batch
        if n_batch:
            located.append(_locate(np.concatenate(batch_d), np.concatenate(batch_pair), n_batch))
        batch_d, batch_pair, n_batch = [], [], 0

    # the facades' ratios in groups of one sample count, then taken in facade order (the rows'
    # order is the solve's)
    todo = [fid for fid in sorted(samples) if len(samples[fid]) >= 2]
    by_n: dict[int, list[int]] = {}
    for fid in todo:
        by_n.setdefault(len(samples[fid]), []).append(fid)
    ratios = {}
    for fids in by_n.values():
        for a in range(0, len(fids), _FACADES_PER_GROUP):
            part = fids[a:a + _FACADES_PER_GROUP]
            got = _facades_log_ratios([(fid, samples[fid], np.asarray(masks[fid], bool)) for fid in part])
            ratios.update(zip(part, got))
    for fid in todo:
        p, count, d, pair = ratios.pop(fid)
        if not len(p):
            continue
        pairs.append(p)
        counts.append(count)
        facades.append(np.full(len(p), fid, np.int64))
        batch_d.append(d)
        batch_pair.append(pair + n_batch)
        n_batch += len(p)
        if 3 * n_batch >= _BATCH_ROWS:
            flush()
    flush()
    if not pairs:
        return OverlapStats.empty()
    weight = np.repeat(np.concatenate(counts).astype(np.float64)[:, None], 3, axis=1)
    return OverlapStats(np.concatenate(pairs), np.concatenate(located).reshape(-1, 3), weight,
                        np.concatenate(facades))


# --------------------------------------------------------------------------------------------
# Solve
# --------------------------------------------------------------------------------------------
def _components(n: int, edges: np.ndarray) -> np.ndarray:
    """(n,) int64 connected-component label of each photo under the (m, 2) edges (union-find)."""
    parent = list(range(n))

    def root(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for i, j in edges:
        ri, rj = root(int(i)), root(int(j))
        if ri != rj:
            parent[max(ri, rj)] = min(ri, rj)
    return np.array([root(a) for a in range(n)], np.int64)


def solve_gains(stats: OverlapStats, n_photos: int) -> np.ndarray:
    """The per-photo linear-RGB gains that make every overlap agree: (n_photos, 3) float64.

    Per channel, weighted least squares in x = log g over the rows of ``stats``:
    x_i - x_j = log_ratio (i.e. g_i mean_i = g_j mean_j), weight = overlap texels x Huber IRLS weight
    of the row's residual (threshold HUBER_K robust sigmas, sigma = 1.4826 weighted MAD of the
    residuals, floored at HUBER_MIN_SIGMA). Anchor: over each connected group of photos sum x = 0;
    photos in no row keep gain 1. The normal equations are the photo graph's weighted Laplacian,
    solved by Jacobi-preconditioned conjugate gradients on sparse rows (memory O(rows + photos), so
    a city's photos solve together)."""
    if n_photos < 1:
        raise ValueError(f"n_photos = {n_photos!r}: need at least one photo")
    if len(stats) and (stats.pairs.min() < 0 or stats.pairs.max() >= n_photos):
        raise ValueError(f"stats name photo {int(stats.pairs.max())} (or a negative one); n_photos = {n_photos}")
    gains = np.ones((n_photos, 3))
    for c in range(3):
        rows = stats.weight[:, c] > 0
        i, j = stats.pairs[rows, 0], stats.pairs[rows, 1]
        r, w0 = stats.log_ratio[rows, c], stats.weight[rows, c]
        if not len(i):
            continue
        comp = _components(n_photos, np.stack([i, j], 1))
        size = np.bincount(comp, minlength=n_photos)
        huber = np.ones(len(i))
        x = np.zeros(n_photos)
        for _ in range(HUBER_ITERATIONS):
            x_new = _weighted_least_squares(n_photos, i, j, r, w0 * huber, x)
            x_new -= (np.bincount(comp, x_new, n_photos) / np.maximum(size, 1))[comp]  # the anchor
            res = x_new[i] - x_new[j] - r
            sigma = max(1.4826 * _weighted_median(np.abs(res), w0), HUBER_MIN_SIGMA)
            a = np.abs(res) / (HUBER_K * sigma)
            huber = np.where(a <= 1, 1.0, 1.0 / np.maximum(a, 1e-12))
            done = np.max(np.abs(x_new - x)) < 1e-9
            x = x_new
            if done:
                break
        gains[:, c] = np.exp(x)
    return gains


def _weighted_least_squares(n: int, i: np.ndarray, j: np.ndarray, r: np.ndarray, w: np.ndarray,
                            x0: np.ndarray) -> np.ndarray:
    """argmin_x sum w (x_i - x_j - r)^2 (up to a constant per connected group), from x0: CG on the
    weighted graph Laplacian L x = b, preconditioned by its diagonal (the weighted degree)."""
    def laplacian(x):
        d = w * (x[i] - x[j])
        return np.bincount(i, d, n) - np.bincount(j, d, n)

    b = np.bincount(i, w * r, n) - np.bincount(j, w * r, n)
    diag = np.bincount(i, w, n) + np.bincount(j, w, n)
    diag[diag <= 0] = 1.0  # a photo in no row: its x stays where it is
    x = x0.copy()
    res = b - laplacian(x)
    z = res / diag
    p = z.copy()
    rz = float(res @ z)
    stop = CG_TOLERANCE * float(np.linalg.norm(b))
    for _ in range(10 * n + 100):
        if float(np.linalg.norm(res)) <= stop or rz <= 0:
            break
        lp = laplacian(p)
        alpha = rz / float(p @ lp)
        x += alpha * p
        res -= alpha * lp
        z = res / diag
        rz_new = float(res @ z)
        p = z + (rz_new / rz) * p
        rz = rz_new
    return x


def _weighted_median(v: np.ndarray, w: np.ndarray) -> float:
    order = np.argsort(v)
    cw = np.cumsum(w[order])
    return float(v[order][np.searchsorted(cw, 0.5 * cw[-1])])


# --------------------------------------------------------------------------------------------
# Apply
# --------------------------------------------------------------------------------------------
def _check_gains(gains, samples) -> np.ndarray:
    g = np.asarray(gains, np.float64)
    if g.ndim != 2 or g.shape[1] != 3:
        raise ValueError(f"gains: expected (n_photos, 3), got shape {g.shape}")
    if not np.all(np.isfinite(g)) or np.any(g <= 0):
        raise ValueError("gains: must be finite and positive")
    top = max((s.photo for group in samples.values() for s in group), default=-1)
    if top >= len(g):
        raise ValueError(f"gains has {len(g)} rows but a sample comes from photo {top}")
    return g


def transfer_tables(gains: np.ndarray) -> np.ndarray:
    """gains : (n, 3) float64 linear-RGB gains -> (n, 3, 256) uint8: the output level of every 8-bit
    input level, floor(255 srgb(g linear(level / 255)) + 0.5) in float64 (an 8-bit sRGB input has
    256 levels, so a photo's transfer is three tables)."""
    g = np.asarray(gains, np.float64)
    lin = srgb_to_linear64(np.arange(256) / 255.0)
    out = np.clip(g[:, :, None] * lin[None, None, :], 0, 1)
    enc = np.where(out > 0.0031308, 1.055 * out ** (1 / 2.4) - 0.055, out * 12.92)
    return np.clip(np.floor(255 * enc + 0.5), 0, 255).astype(np.uint8)


def apply_gains_reference(samples: Mapping[int, Sequence[FacadeSample]], gains: np.ndarray
                          ) -> dict[int, list[FacadeSample]]:
    """numpy twin of ``apply_gains``, per texel: rgb' = floor(255 srgb(g linear(rgb / 255)) + 0.5)
    (float32 arithmetic, the sRGB curves of ``srgb_to_linear`` / ``linear_to_srgb``)."""
    g = _check_gains(gains, samples).astype(np.float32)
    out = {}
    for fid, group in samples.items():
        out[fid] = []
        for s in group:
            rgba = s.rgba.copy()
            lin = srgb_to_linear(s.rgba[..., :3] / np.float32(255)) * g[s.photo]
            rgba[..., :3] = np.clip(np.floor(np.float32(255) * linear_to_srgb(lin) + np.float32(0.5)), 0, 255)
            out[fid].append(replace(s, rgba=rgba))
    return out


def pair_tables(tables: np.ndarray) -> np.ndarray:
    """tables : (n, 3, 256) uint8 ``transfer_tables`` -> (n, 2, 65536) uint16: a photo's transfer on
    the two 16-bit halves of an RGBA8 texel read as little-endian uint16, (r, g) -> (r', g') and
    (b, alpha) -> (b', alpha): two lookups per texel instead of three, alpha carried through."""
    t = np.asarray(tables, np.uint8).astype(np.uint16)
    lo = np.arange(1 << 16, dtype=np.uint16) & np.uint16(255)
    hi = np.arange(1 << 16, dtype=np.uint16) >> np.uint16(8)
    out = np.empty((len(t), 2, 1 << 16), np.uint16)
    out[:, 0] = t[:, 0][:, lo] | (t[:, 1][:, hi] << np.uint16(8))
    out[:, 1] = t[:, 2][:, lo] | (hi << np.uint16(8))[None]
    return out


def apply_gains(gl: GLContext | None, samples: Mapping[int, Sequence[FacadeSample]], gains: np.ndarray
                ) -> dict[int, list[FacadeSample]]:
    """Each sample's colours times its photo's gain in linear RGB, by its photo's ``transfer_tables``.

    samples : {facade id: [FacadeSample]}; gains : (n_photos, 3) float64, linear RGB; gl : unused
    (the apply was a GPU pass; two table lookups per texel in numpy cost less than its upload,
    dispatch and read-back on llvmpipe, with the same bytes). Returns new samples (new rgba arrays;
    alpha, the STATUS_* codes, unchanged; other fields copied)."""
    g = _check_gains(gains, samples)
    out = {fid: list(group) for fid, group in samples.items()}
    photos = sorted({s.photo for group in samples.values() for s in group})
    if not photos:
        return out
    # the pair tables of the photos that have samples only (256 KiB each)
    pairs = dict(zip(photos, pair_tables(transfer_tables(g[photos]))))
    u16 = np.dtype("<u2")
    for fid, group in samples.items():
        for k, s in enumerate(group):
            src = np.ascontiguousarray(s.rgba)
            rgba = np.empty_like(src)
            v, o = src.view(u16).reshape(-1, 2), rgba.view(u16).reshape(-1, 2)
            table = pairs[s.photo]
            o[:, 0] = table[0][v[:, 0]]
            o[:, 1] = table[1][v[:, 1]]
            out[fid][k] = replace(s, rgba=rgba)
    return out


def balance_samples(gl: GLContext, samples: Mapping[int, Sequence[FacadeSample]],
                    masks: Mapping[int, np.ndarray] | Sequence[np.ndarray], settings, n_photos: int,
                    gains: np.ndarray | None = None) -> dict[int, list[FacadeSample]]:
    """The bake's balance pass: gains from the overlaps of ``samples`` (unless ``gains``, (n_photos, 3)
    float64, is given: e.g. solved once for a whole scene that is baked in chunks), applied on the GPU.

    samples : {facade id: [FacadeSample]}; masks : masks[facade id] (h, w) bool; settings : BakeSettings
    (no balance knob of its own yet); n_photos : photos of the scene (gains rows). Returns new samples."""
    if gains is None:
        stats = overlap_statistics(samples, masks)
        gains = solve_gains(stats, n_photos)
        log.info("colour balance: %d overlaps, gains %.3f .. %.3f", len(stats), float(gains.min()), float(gains.max()))
    elif np.shape(gains) != (n_photos, 3):
        raise ValueError(f"gains: expected shape ({n_photos}, 3), got {np.shape(gains)}")
    return apply_gains(gl, samples, gains)
