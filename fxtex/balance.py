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

Solve (``solve_gains``). One weighted least-squares system per channel over the whole scene, in
x_i = log g_i: for every (facade, pair) statistic ``x_i - x_j = log_ratio`` with weight = overlap
texels, re-weighted by Huber IRLS on the residuals (a facade where one photo's overlap is mostly
occluder gets a bounded say); anchor: the sum of x over each connected group of photos is 0, so the
scene keeps its overall exposure (a photo that overlaps nothing keeps gain 1).

Apply (``apply_gains``; GPU pass shaders/balance_apply.glsl, numpy twin ``apply_gains_reference``):
c' = srgb(g_i * linear(c)) per channel, rounded to 8 bits, clipped to 255; alpha unchanged. An
8-bit input has 256 levels, so the GPU pass looks the result up in three 256-entry tables per
photo (``transfer_tables``, float64) instead of evaluating the curves per texel.

Chunked scenes. Statistics of several chunks concatenate (``OverlapStats.concatenate``); a render
farm solves the gains once and passes them to every chunk's ``balance_samples(..., gains=gains)``."""
from __future__ import annotations

import logging
from dataclasses import dataclass, replace
from typing import Mapping, Sequence

import numpy as np

from .gl.context import GLContext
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
#: at most this many texels (evenly strided) enter one pair's robust location
MAX_PAIR_TEXELS = 1024
#: the log ratios are binned about their median for the robust location: bin width, log units, and
#: the half-width of the window in bins (+-0.4: a texel whose ratio is 50 % off the median is an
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
#: texels per compute dispatch of the apply pass (4 bytes each in, 4 out)
MAX_DISPATCH_TEXELS = 1 << 22
_GROUP = 256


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
#: histogram rows (pair x channel) per batch of the robust location (bounds memory)
_BATCH_ROWS = 4096


def robust_location(hist: np.ndarray, start: np.ndarray) -> np.ndarray:
    """The Tukey-biweight location of each row of a histogram of log ratios, log units.

    hist : (r, 2 W + 1) float64 counts, bin k centred at start + (k - W) LOG_RATIO_BIN
    (W = BIWEIGHT_WINDOW_BINS; values outside the window are not counted); start : (r,) float64, the
    row's median. Scale: 1.4826 MAD (bisection on the interpolated CDF; counts outside the window
    count as farther than it), floored at BIWEIGHT_MIN_SIGMA; then BIWEIGHT_ITERATIONS re-weightings
    with weight 0 beyond BIWEIGHT_C sigmas. Returns (r,) float64."""
    hist = np.asarray(hist, np.float64)
    r, nb = hist.shape
    W = (nb - 1) // 2
    offsets = LOG_RATIO_BIN * (np.arange(nb) - W)
    cdf = np.concatenate([np.zeros((r, 1)), np.cumsum(hist, axis=1)], axis=1)
    total = hist.sum(axis=1)
    rows = np.arange(r)

    def mass_within(rad):  # counts within rad of the start, from the CDF interpolated over bins
        def cdf_at(x):
            t = np.clip(x / LOG_RATIO_BIN + W + 0.5, 0, nb)
            k = np.minimum(t.astype(np.int64), nb - 1)
            return cdf[rows, k] + (t - k) * hist[rows, k]
        return cdf_at(rad) - cdf_at(-rad)

    half = total / 2
    lo, hi = np.zeros(r), np.full(r, LOG_RATIO_BIN * (W + 1))
    for _ in range(16):  # MAD about the median: the radius that holds half the counts
        mid = (lo + hi) / 2
        inside = mass_within(mid) >= half
        hi = np.where(inside, mid, hi)
        lo = np.where(inside, lo, mid)
    sigma = np.maximum(1.4826 * hi, BIWEIGHT_MIN_SIGMA)
    mu = np.zeros(r)
    for _ in range(BIWEIGHT_ITERATIONS):
        u = (offsets[None, :] - mu[:, None]) / (BIWEIGHT_C * sigma[:, None])
        w = hist * np.square(np.maximum(1 - u * u, 0))
        sw = w.sum(axis=1)
        mu = np.where(sw > 0, (w @ offsets) / np.maximum(sw, 1e-300), mu)  # all rejected: keep the median
    return np.asarray(start, np.float64) + mu


def overlap_statistics(samples: Mapping[int, Sequence[FacadeSample]],
                       masks: Mapping[int, np.ndarray] | Sequence[np.ndarray]) -> OverlapStats:
    """Per facade and pair of its photos, the robust linear-RGB log ratio over their overlap.

    samples : {facade id: [FacadeSample]} (rgba (h, w, 4) uint8, alpha STATUS_*), as bake() holds them.
    masks : masks[facade id] (h, w) bool, the facade's polygon texels.
    Overlap of a pair: polygon texels usable in both samples, neither saturated (SATURATED_U8) nor
    dark (DARK_LINEAR) in either; over an evenly strided subset of at most MAX_PAIR_TEXELS of them,
    per channel, the median of the log ratios, then their ``robust_location`` (binned about it). Returns an OverlapStats
    with one row per (facade, pair) of >= MIN_OVERLAP_TEXELS such texels, weight = their count."""
    meta: list[tuple[int, int, int, int]] = []  # (photo i, photo j, facade, texels)
    ratios: list[np.ndarray] = []
    pending: list[np.ndarray] = []  # flat histogram indices (row * bins + bin) not yet located
    starts: list[np.ndarray] = []    # (3,) medians of those rows
    n_pending = 0

    def flush():
        nonlocal pending, starts, n_pending
        if n_pending:
            first = sum(len(x) for x in ratios)  # rows located so far
            idx = np.concatenate(pending) - first * _N_BINS
            hist = np.bincount(idx, minlength=n_pending * _N_BINS).reshape(-1, _N_BINS)
            ratios.append(robust_location(hist, np.concatenate(starts)))
        pending, starts, n_pending = [], [], 0

    for fid in sorted(samples):
        group = sorted(samples[fid], key=lambda s: s.photo)
        if len(group) < 2:
            continue
        mask = np.asarray(masks[fid], bool)
        rgbs, valid = [], []
        for s in group:
            if s.rgba.shape[:2] != mask.shape:
                raise ValueError(f"facade {fid}, photo {s.photo}: sample {s.rgba.shape[:2]} != mask {mask.shape}")
            r, g, b = (s.rgba[..., c].reshape(-1) for c in range(3))
            lo, hi = np.minimum(np.minimum(r, g), b), np.maximum(np.maximum(r, g), b)
            valid.append(((s.rgba[..., 3] == STATUS_USABLE) & mask).reshape(-1) & (lo >= _DARK_U8) & (hi < SATURATED_U8))
            rgbs.append(s.rgba.reshape(-1, 4))
        for a in range(len(group)):
            for b in range(a + 1, len(group)):
                if group[a].photo == group[b].photo:
                    raise ValueError(f"facade {fid}: photo {group[a].photo} has two samples")
                idx = np.flatnonzero(valid[a] & valid[b])
                n = len(idx)
                if n < MIN_OVERLAP_TEXELS:
                    continue
                idx = idx[:: -(-n // MAX_PAIR_TEXELS)]  # evenly strided subset
                d = (_LOG_LINEAR[rgbs[b][idx, :3].T] - _LOG_LINEAR[rgbs[a][idx, :3].T])  # (3, k) float32
                med = np.median(d, axis=1).astype(np.float64)
                bins = np.rint((d - med[:, None].astype(np.float32)) / np.float32(LOG_RATIO_BIN)).astype(np.int64)
                bins += BIWEIGHT_WINDOW_BINS + (3 * len(meta) + np.arange(3)[:, None]) * _N_BINS
                keep = np.abs(d - med[:, None].astype(np.float32)) < np.float32(LOG_RATIO_BIN * (BIWEIGHT_WINDOW_BINS + 0.5))
                pending.append(bins[keep])
                starts.append(med)
                meta.append((group[a].photo, group[b].photo, fid, n))
                n_pending += 3
                if n_pending >= _BATCH_ROWS:
                    flush()
    flush()
    if not meta:
        return OverlapStats.empty()
    m = np.array(meta, np.int64)
    return OverlapStats(m[:, :2].copy(), np.concatenate(ratios).reshape(-1, 3),
                        np.repeat(m[:, 3:4].astype(np.float64), 3, axis=1), m[:, 2].copy())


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
    level = np.arange(256) / 255.0
    lin = np.where(level > 0.04045, ((level + 0.055) / 1.055) ** 2.4, level / 12.92)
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


def apply_gains(gl: GLContext, samples: Mapping[int, Sequence[FacadeSample]], gains: np.ndarray
                ) -> dict[int, list[FacadeSample]]:
    """Each sample's colours times its photo's gain in linear RGB, on the GPU (balance_apply.glsl,
    driven by the photo's ``transfer_tables``).

    samples : {facade id: [FacadeSample]}; gains : (n_photos, 3) float64, linear RGB.
    Returns new samples (new rgba arrays; alpha, the STATUS_* codes, unchanged; other fields copied).
    The samples of one photo are concatenated and processed in dispatches of at most
    MAX_DISPATCH_TEXELS texels."""
    g = _check_gains(gains, samples)
    by_photo: dict[int, list[tuple[int, int]]] = {}
    for fid, group in samples.items():
        for k, s in enumerate(group):
            by_photo.setdefault(s.photo, []).append((fid, k))
    out = {fid: list(group) for fid, group in samples.items()}
    if not by_photo:
        return out
    tables = transfer_tables(g).astype(np.uint32)
    prog = gl.program("balance_apply")
    ctx = gl.ctx
    bufs = []
    try:
        largest = max(sum(samples[f][k].rgba[..., 0].size for f, k in m) for m in by_photo.values())
        size = 4 * max(1, min(MAX_DISPATCH_TEXELS, largest))  # one photo's run
        src = ctx.buffer(reserve=size); bufs.append(src)
        dst = ctx.buffer(reserve=size); bufs.append(dst)
        lut = ctx.buffer(reserve=3 * 256 * 4); bufs.append(lut)
        src.bind_to_storage_buffer(0)
        dst.bind_to_storage_buffer(1)
        lut.bind_to_storage_buffer(2)
        for photo in sorted(by_photo):
            lut.write(tables[photo].tobytes())
            members = by_photo[photo]
            # runs of whole samples up to MAX_DISPATCH_TEXELS (a larger sample goes in slices)
            flat = [np.ascontiguousarray(samples[fid][k].rgba).view(np.uint32).reshape(-1) for fid, k in members]
            results = [np.empty_like(f) for f in flat]
            jobs = [(m, a, min(a + MAX_DISPATCH_TEXELS, len(f))) for m, f in enumerate(flat)
                    for a in range(0, len(f), MAX_DISPATCH_TEXELS)]
            while jobs:
                batch, total = [], 0
                while jobs and total + (jobs[0][2] - jobs[0][1]) <= MAX_DISPATCH_TEXELS:
                    batch.append(jobs.pop(0))
                    total += batch[-1][2] - batch[-1][1]
                src.write(np.concatenate([flat[m][a:b] for m, a, b in batch]).tobytes())
                prog["count"].value = total
                prog.run(-(-total // _GROUP))
                ctx.memory_barrier()
                res = np.frombuffer(dst.read(size=4 * total), np.uint32)
                o = 0
                for m, a, b in batch:
                    results[m][a:b] = res[o:o + b - a]
                    o += b - a
            for (fid, k), f in zip(members, results):
                s = samples[fid][k]
                out[fid][k] = replace(s, rgba=f.view(np.uint8).reshape(s.rgba.shape))
        gl.check("balance_apply")
    finally:
        for buf in bufs:
            buf.release()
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
