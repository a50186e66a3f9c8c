"""CIELAB colours for the consensus pass (stages/consensus.py): the sRGB -> CIELAB conversion
of its vote, and the colour statistics of its occluder marking (issue 15 point 3, steps 6-7 of
occluder.py's docstring): each colour's CIELAB histogram bin and its occluder share per pool.

Colours are 8-bit sRGB; CIELAB is D65 / 2 degrees, L* 0..100; CIE76 distances."""
from __future__ import annotations

import numpy as np

from .balance import srgb_to_linear64

#: occluder colours (steps 6-8): side of a CIELAB histogram bin, CIE76 units (L* 0..104 in 13 bins,
#: a* and b* -104..104 in 26 each; beyond: the last bin)
OCCLUDER_BIN_DELTA_E = 8.0
_L_BINS, _AB_BINS = 13, 26
N_LAB_BINS = _L_BINS * _AB_BINS * _AB_BINS
#: rejected samples a colour's 3 x 3 x 3 bins must hold before the colour may be an occluder's
#: (a few stray rejections at edges do not make a wall colour foreign)
OCCLUDER_MIN_EVIDENCE = 10
#: a colour is foreign only where its share also exceeds this many times the pool's share of
#: rejected samples over all colours: where the vote rejects many samples of every colour (photos
#: misregistered: edges disagree everywhere) the wall's colours do not turn foreign
OCCLUDER_BASE_FACTOR = 8.0

#: CIELAB white point (D65, 2 degrees) and the sRGB -> XYZ matrix (IEC 61966-2-1)
LAB_WHITE_D65 = np.array([0.95047, 1.0, 1.08883])
SRGB_TO_XYZ = np.array([[0.4124564, 0.3575761, 0.1804375],
                        [0.2126729, 0.7151522, 0.0721750],
                        [0.0193339, 0.1191920, 0.9503041]])


def srgb_to_lab(rgb: np.ndarray) -> np.ndarray:
    """rgb : (..., 3) uint8 sRGB -> (..., 3) float64 CIELAB (L* 0..100), D65 white."""
    return _linear_to_lab(srgb_to_linear64(np.asarray(rgb, np.float64) / 255.0))


#: srgb_to_lab's linear value of each 8-bit level (the same elementwise float64 decoding, looked up)
_LINEAR8 = srgb_to_linear64(np.arange(256) / 255.0)


def _linear_to_lab(lin: np.ndarray) -> np.ndarray:
    t = (lin @ SRGB_TO_XYZ.T) / LAB_WHITE_D65
    d = 6.0 / 29.0
    f = np.where(t > d ** 3, np.cbrt(t), t / (3 * d * d) + 4.0 / 29.0)
    return np.stack([116.0 * f[..., 1] - 16.0, 500.0 * (f[..., 0] - f[..., 1]), 200.0 * (f[..., 1] - f[..., 2])], axis=-1)


def _lab_bins_exact(rgb: np.ndarray) -> np.ndarray:
    q = np.floor(_linear_to_lab(_LINEAR8[np.asarray(rgb, np.uint8)]) / OCCLUDER_BIN_DELTA_E).astype(np.int64)
    li = np.clip(q[:, 0], 0, _L_BINS - 1)
    ai = np.clip(q[:, 1] + _AB_BINS // 2, 0, _AB_BINS - 1)
    bi = np.clip(q[:, 2] + _AB_BINS // 2, 0, _AB_BINS - 1)
    return (li * _AB_BINS + ai) * _AB_BINS + bi


#: bin of every 24-bit sRGB colour met so far (-1: not yet), at the colour's packed key r + 256 g +
#: 65536 b (an RGBA8 texel read as a little-endian uint32, alpha masked off), filled as colours
#: come: a lookup instead of a CIELAB conversion per sample (32 MiB; concurrent fills write the same values)
_BIN_LUT: np.ndarray | None = None


def packed_bins(key: np.ndarray) -> np.ndarray:
    """key : uint32 array of packed colours (r + 256 g + 65536 b; bits 24-31, an RGBA8 texel's
    alpha, are ignored) -> same shape int16, each colour's ``lab_bins`` index."""
    global _BIN_LUT
    if _BIN_LUT is None:
        _BIN_LUT = np.full(1 << 24, -1, np.int16)
    key = np.bitwise_and(key, np.uint32(0xFFFFFF), dtype=np.uint32)
    got = _BIN_LUT[key]
    if got.size and got.min() < 0:
        miss = np.flatnonzero(got < 0)
        missing = key.reshape(-1)[miss]
        new = np.unique(missing)
        _BIN_LUT[new] = _lab_bins_exact(np.stack([new & 255, (new >> 8) & 255, new >> 16], axis=1).astype(np.uint8))
        got.reshape(-1)[miss] = _BIN_LUT[missing]   # the colours met before stay as looked up
    return got


def lab_bins(rgb: np.ndarray) -> np.ndarray:
    """rgb : (n, 3) uint8 sRGB -> (n,) int64 index of each colour's CIELAB bin (OCCLUDER_BIN_DELTA_E
    on a side; L* outer index, then a*, then b*; values beyond the range in the last bins)."""
    rgb = np.asarray(rgb, np.uint8).reshape(-1, 3)
    key = rgb[:, 0].astype(np.uint32) | (rgb[:, 1].astype(np.uint32) << 8) | (rgb[:, 2].astype(np.uint32) << 16)
    return packed_bins(key).astype(np.int64)


def _bin_neighbourhood_sum(hist: np.ndarray) -> np.ndarray:
    """(N_LAB_BINS,) counts -> each bin's sum over the 3 x 3 x 3 bins around it (clipped)."""
    h = np.pad(hist.reshape(_L_BINS, _AB_BINS, _AB_BINS), 1)
    out = np.zeros((_L_BINS, _AB_BINS, _AB_BINS))
    for dl in range(3):
        for da in range(3):
            for db in range(3):
                out += h[dl:dl + _L_BINS, da:da + _AB_BINS, db:db + _AB_BINS]
    return out.ravel()


def occluder_share_table(rejected: np.ndarray, kept: np.ndarray,
                         min_evidence: int = OCCLUDER_MIN_EVIDENCE) -> np.ndarray:
    """(N_LAB_BINS,) float64 occluder share of each colour bin (step 6): O / (O + W) of the counts
    summed over the 3 x 3 x 3 bins around, 0 where that O is below ``min_evidence``.

    rejected, kept : (N_LAB_BINS,) counts of the pool's samples the vote rejected / kept at
    decided texels (np.bincount of ``lab_bins``)."""
    o = _bin_neighbourhood_sum(np.asarray(rejected, np.float64))
    w = _bin_neighbourhood_sum(np.asarray(kept, np.float64))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(o >= min_evidence, o / (o + w), 0.0)


def sample_bins(rgba: np.ndarray, usable: np.ndarray) -> np.ndarray:
    """(K, h, w) int64 ``lab_bins`` of the usable samples, -1 elsewhere."""
    bins = np.full(usable.shape, -1, np.int64)
    bins[usable] = lab_bins(rgba[..., :3][usable])
    return bins


def texel_bins(rgba: np.ndarray) -> np.ndarray:
    """rgba : (..., 4) uint8 -> (...) int16 ``lab_bins`` of every texel's colour, usable or not (no
    mask to gather by: the RGBA8 texels read as uint32 keys of ``packed_bins``)."""
    rgba = np.ascontiguousarray(rgba, np.uint8)
    return packed_bins(rgba.view("<u4")[..., 0])


def vote_histograms(bins: np.ndarray, usable: np.ndarray, vote_reject: np.ndarray,
                     min_photos: int) -> tuple[np.ndarray, np.ndarray]:
    """(rejected, kept) bin counts of one facade's samples (step 6); bins : ``sample_bins``."""
    decided = usable & (usable.sum(axis=0) >= min_photos)[None]
    rej = vote_reject & usable
    kept = decided & ~rej
    return np.bincount(bins[rej], minlength=N_LAB_BINS), np.bincount(bins[kept], minlength=N_LAB_BINS)
