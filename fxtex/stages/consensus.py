"""Unmodelled occluders (issue 4 item 5): trees, cars and people are not in the building model, so
no z-buffer hides them; where enough photos see a texel, the photos that disagree with the others
are the ones that show something else.

Rule, per facade and texel. Over the photos whose sample is usable there (alpha STATUS_USABLE,
inside the facade polygon), when there are at least ``settings.consensus_min_photos`` of them:

1. each sample's colour in CIELAB (sRGB -> linear -> XYZ, D65 -> L*a*b*; ``srgb_to_lab``);
2. the consensus: the median of L*, a* and b* separately over those samples (even count: the mean
   of the two middle values, as numpy.median);
3. each sample's CIE76 distance (Euclidean in Lab) to the consensus;
4. a sample is rejected (alpha STATUS_REJECTED) where both its distance and the mean of its
   distances over the 3 x 3 texels around (NEIGHBOURHOOD_RADIUS; texels where the same sample was
   decided) exceed ``settings.consensus_max_delta_e``: a single noisy texel does not flicker out
   (its mean stays low), and the rejected area does not grow past the occluder's outline (the
   texels beside it keep their own low distance);
5. where every decided sample of a texel would be rejected there is no consensus: none is.

Where fewer photos see a texel nothing changes: the paper's rule (master + fill) decides there. A
majority is what makes the median right: an occluder that hides a texel from most of the photos
that see it wins the vote and is kept.

GPU pass: shaders/consensus_median.glsl (steps 1-3) and shaders/consensus_reject.glsl (4-5), one
dispatch each per batch of facades: the samples of many facades (facades with the same sample count
rounded up to _SAMPLES_STEP, up to MAX_DISPATCH_SAMPLE_TEXELS sample texels; a larger facade in row
bands) are packed in one SSBO with per-facade offsets, one work group per 8 x 8 tile of a facade.
A texel's result depends on its own facade's samples only, so batching changes no result. The
median pass decodes sRGB through a 256-entry table, sorts by a sorting network
(``sorting_network``) and skips texels with fewer than min_photos usable samples, and flags the
tiles where a distance exceeds the threshold; the reject pass runs on those tiles only (nothing is
rejected elsewhere) and writes its decisions as bits. numpy twin
``consensus_reference``; the twin test states the tolerance (``GPU_TOLERANCE_DELTA_E``).

The measure of leaks behind trees and cars on a synthetic scene is ``fxtex.synth.evaluate.occluder_leak``.

Unseen through an occluder (issue 15 point 3; ``settings.consensus_occluder_holes``). The vote
cannot help where every photo of a texel shows the tree, nor where only one or two photos see
it; there the tree would be painted on the wall. But the vote tells what the occluders in front of
a building look like: the samples it rejected. Per pool (a building: ``pools``; a farm chunk holds
whole buildings, so a chunk decides as the whole city), after the vote:

6. two histograms of the CIELAB colours (bins of OCCLUDER_BIN_DELTA_E, ``lab_bins``) of the
   pool's samples: O, those the vote rejected; W, those it kept at decided texels; each bin's counts
   summed over the 3 x 3 x 3 bins around it; a colour's occluder share is O / (O + W) where that O
   holds at least OCCLUDER_MIN_EVIDENCE samples, else 0 (``occluder_share_table``);
7. a usable sample is foreign where the mean of its colour's share over the 3 x 3 texels around
   (where the same sample is usable) exceeds ``settings.consensus_occluder_share`` and
   OCCLUDER_BASE_FACTOR times the pool's share over all colours: wall colours are rejected once in
   hundreds of samples (edges), foliage once in a few;
8. foreign samples are rejected (STATUS_REJECTED) at every texel, whatever the count; where every
   sample the vote kept is foreign (the occluder won the vote), the non-foreign samples it rejected
   there are restored. A texel left with no usable sample is a hole for the hole policy: "unseen
   through an occluder" rather than the tree on the wall.

Step 6 is numpy over every texel of a facade's samples (each colour's bin by a lookup table on
its RGBA8 word, ``cielab.texel_bins``; the histograms by one bincount of (class, bin) codes,
``_vote_counts``); steps 7-8, per texel, are shaders/consensus_occluder.glsl, a dispatch per batch
of facades (pieces and bands as the vote's; ``occluder_gpu``), in place on the vote's bits, only
for the facades where a usable sample's colour has a share above the limit and there only on the
tiles within reach of a share near it (elsewhere no 3 x 3 mean can exceed the limit and the vote
stands: the same result); numpy twin ``occluder_reference`` (tolerance OCCLUDER_GPU_TOLERANCE). The figure is
``fxtex.synth.evaluate.few_view_leak`` (benchmarks/occluder_holes.py)."""
from __future__ import annotations

import logging
import warnings
from dataclasses import dataclass, replace
from typing import Callable, Mapping, Sequence

import numpy as np

from ..gl.context import GLContext
from .balance import srgb_to_linear64
from .cielab import N_LAB_BINS, OCCLUDER_BASE_FACTOR, occluder_share_table, sample_bins, srgb_to_lab, texel_bins
from .mosaic import FacadeSample
from .resample import STATUS_REJECTED, STATUS_USABLE

log = logging.getLogger(__name__)

#: half side of the square over which a sample's distance to the consensus is averaged, texels (1: 3 x 3)
NEIGHBOURHOOD_RADIUS = 1
#: the GPU (float32) against the numpy reference (float64): largest difference of the median L*a*b*,
#: of the distances and of their 3 x 3 means, CIE76 units; the decisions agree at every texel where
#: no sample's distance or mean lies within this of the threshold
GPU_TOLERANCE_DELTA_E = 2e-3
#: at most this many sample texels (K x rows x width, summed over the facades of a batch) per
#: dispatch, i.e. 16 MiB per SSBO; a larger facade goes in bands of rows (with a halo of
#: NEIGHBOURHOOD_RADIUS rows for the 3 x 3 means). Small enough that the buffers and upload arrays
#: stay under glibc's mmap threshold (at most 32 MiB): they reuse memory the process has touched
#: before, where a fresh mapping costs its page faults (~0.5 ms per MiB on llvmpipe; 64 MiB
#: batches made XL's consensus ~25 ms slower, with the same result)
MAX_DISPATCH_SAMPLE_TEXELS = 1 << 22
#: compute work group (both shaders: local_size 8 x 8)
_GROUP = 8
#: the median shader is compiled for a sample count rounded up to a multiple of this (few variants)
_SAMPLES_STEP = 8

@dataclass(frozen=True)
class Consensus:
    """The consensus of one facade's K samples (h x w texels).

    median_lab : (h, w, 3) float64, L*a*b* median over the usable samples (NaN where none).
    count : (h, w) int64, usable samples per texel.
    delta_e : (K, h, w) float64, CIE76 distance of each sample to the median; NaN where not decided
        (sample not usable, or fewer than min_photos usable samples at the texel).
    smoothed : (K, h, w) float64, delta_e averaged over the 3 x 3 texels around where the same sample
        was decided; only where delta_e > max_delta_e (the only place it decides), NaN elsewhere.
    reject : (K, h, w) bool, samples rejected: delta_e > max_delta_e and smoothed > max_delta_e,
        except at texels where that holds for every decided sample.
"""

    median_lab: np.ndarray
    count: np.ndarray
    delta_e: np.ndarray
    smoothed: np.ndarray
    reject: np.ndarray


def _check_stack(rgba: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rgba = np.asarray(rgba)
    if rgba.ndim != 4 or rgba.shape[-1] != 4 or rgba.dtype != np.uint8:
        raise ValueError(f"rgba: expected (K, h, w, 4) uint8, got {rgba.shape} {rgba.dtype}")
    mask = np.asarray(mask, bool)
    if mask.shape != rgba.shape[1:3]:
        raise ValueError(f"mask: shape {mask.shape} does not match the samples' {rgba.shape[1:3]}")
    return rgba, mask


def _check_group(group: Sequence[FacadeSample], mask) -> np.ndarray:
    """A facade's samples must share one (h, w, 4) uint8 shape, the mask's (h, w); returns the mask."""
    mask = np.asarray(mask, bool)
    for s in group:
        if s.rgba.ndim != 3 or s.rgba.shape[-1] != 4 or s.rgba.dtype != np.uint8:
            raise ValueError(f"photo {s.photo}: rgba must be (h, w, 4) uint8, got {s.rgba.shape} {s.rgba.dtype}")
        if s.rgba.shape[:2] != mask.shape:
            raise ValueError(f"photo {s.photo}: rgba {s.rgba.shape[:2]} does not match the mask's {mask.shape}")
    return mask


def _box_mean(values: np.ndarray, valid: np.ndarray, radius: int) -> np.ndarray:
    """(K, h, w): mean of ``values`` over the valid texels of each (2 radius + 1)^2 square, clipped
    at the borders; NaN where the square holds none."""
    v = np.pad(np.where(valid, values, 0.0), ((0, 0), (radius, radius), (radius, radius)))
    c = np.pad(valid.astype(np.int64), ((0, 0), (radius, radius), (radius, radius)))
    h, w = values.shape[1:]
    s = np.zeros(values.shape)
    n = np.zeros(values.shape, np.int64)
    for dy in range(2 * radius + 1):
        for dx in range(2 * radius + 1):
            s += v[:, dy:dy + h, dx:dx + w]
            n += c[:, dy:dy + h, dx:dx + w]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, s / n, np.nan)


def consensus_reference(rgba: np.ndarray, mask: np.ndarray, min_photos: int, max_delta_e: float,
                        radius: int = NEIGHBOURHOOD_RADIUS) -> Consensus:
    """The rule of the module docstring in numpy (float64): the GPU pass's twin.

    rgba : (K, h, w, 4) uint8, K samples of one facade, alpha = STATUS_*.
    mask : (h, w) bool, the facade's polygon texels (samples outside it take no part)."""
    rgba, mask = _check_stack(rgba, mask)
    if len(rgba) == 0:
        raise ValueError("rgba: no samples")
    usable = (rgba[..., 3] == STATUS_USABLE) & mask[None]
    lab = srgb_to_lab(rgba[..., :3])
    count = usable.sum(axis=0)
    with warnings.catch_warnings():  # texels no photo sees: all-NaN slices, expected
        warnings.simplefilter("ignore", RuntimeWarning)
        median = np.nanmedian(np.where(usable[..., None], lab, np.nan), axis=0)
    decided = usable & (count >= min_photos)[None]
    delta_e = np.where(decided, np.linalg.norm(lab - median[None], axis=-1), np.nan)
    over = decided & (delta_e > max_delta_e)   # NaN compares False
    smoothed = np.where(over, _box_mean(delta_e, decided, radius), np.nan)
    reject = over & (smoothed > max_delta_e)
    no_consensus = (reject.sum(axis=0) == decided.sum(axis=0)) & decided.any(axis=0)
    reject &= ~no_consensus[None]
    return Consensus(median, count, delta_e, smoothed, reject)


def occluder_reference(rgba: np.ndarray, mask: np.ndarray, vote_reject: np.ndarray, share: np.ndarray,
                       threshold: float, radius: int = NEIGHBOURHOOD_RADIUS,
                       bins: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Steps 7-8 of the module docstring for one facade: (reject, foreign), both (K, h, w) bool.

    rgba : (K, h, w, 4) uint8 samples before the vote (alpha = STATUS_*); mask : (h, w) polygon
    texels; vote_reject : (K, h, w) bool, the vote's rejections; share : (N_LAB_BINS,) the pool's
    ``occluder_share_table``; threshold : settings.consensus_occluder_share. reject is the final
    rejection: the foreign samples, and the vote's except where the occluder won it. bins : the
    samples' ``sample_bins`` when known."""
    rgba, mask = _check_stack(rgba, mask)
    usable = (rgba[..., 3] == STATUS_USABLE) & mask[None]
    bins = sample_bins(rgba, usable) if bins is None else bins
    score = np.zeros(usable.shape)
    score[usable] = share[bins[usable]]
    foreign = usable & (np.nan_to_num(_box_mean(score, usable, radius)) > threshold)
    kept = usable & ~vote_reject
    elected = kept.any(axis=0) & ~(kept & ~foreign).any(axis=0)   # every sample the vote kept is foreign
    reject = foreign | (vote_reject & usable & ~elected[None])
    return reject, foreign


#: the occluder pass on the GPU (float32 shares and means) against ``occluder_reference``
#: (float64): the decisions agree at every texel where no sample's 3 x 3 mean share lies within
#: this of the limit
OCCLUDER_GPU_TOLERANCE = 1e-6


def _pack_bits(flags: np.ndarray) -> np.ndarray:
    """(k, h, w) bool -> (ceil(k / 32), h, w) uint32, bit j % 32 of word j / 32 = flags[j]."""
    k = flags.shape[0]
    out = np.zeros((-(-k // 32),) + flags.shape[1:], np.uint32)
    for j in range(out.shape[0]):
        part = flags[32 * j:32 * j + 32].astype(np.uint32)
        out[j] = np.bitwise_or.reduce(part << np.arange(len(part), dtype=np.uint32)[:, None, None], axis=0)
    return out


def _unpack_bits(words: np.ndarray, k: int) -> np.ndarray:
    """(ceil(k / 32), h, w) uint32 -> (k, h, w) bool, the inverse of ``_pack_bits``."""
    nw, h, w = words.shape
    b = np.ascontiguousarray(words, "<u4").view(np.uint8).reshape(nw, h, w, 4)
    out = np.empty((k, h, w), np.uint8)
    for j in range(k):  # sample j: bit j % 8 of byte (j % 32) / 8 of word j / 32
        np.bitwise_and(b[j >> 5, :, :, (j & 31) >> 3] >> np.uint8(j & 7), np.uint8(1), out=out[j])
    return out.view(bool)


def _dilate(flags: np.ndarray, radius: int) -> np.ndarray:
    """(h, w) bool: True within ``radius`` texels (Chebyshev) of a True texel."""
    out = flags.copy()
    for _ in range(radius):
        rows = out.copy()
        rows[1:] |= out[:-1]
        rows[:-1] |= out[1:]
        out = rows.copy()
        out[:, 1:] |= rows[:, :-1]
        out[:, :-1] |= rows[:, 1:]
    return out


def _tiles(i: int, h: int, w: int, active: np.ndarray | None = None) -> np.ndarray:
    """(n, 4) the _GROUP x _GROUP tiles (piece i, x0, y0, 0) of an h x w piece, row-major; only those
    holding an ``active`` texel ((h, w) bool) when given."""
    ty, tx = np.mgrid[0:-(-h // _GROUP), 0:-(-w // _GROUP)]
    if active is not None:
        pad = np.zeros((ty.shape[0] * _GROUP, tx.shape[1] * _GROUP), bool)
        pad[:h, :w] = active
        keep = pad.reshape(ty.shape[0], _GROUP, tx.shape[1], _GROUP).any(axis=(1, 3))
        ty, tx = ty[keep], tx[keep]
    return np.stack([np.full(tx.size, i), tx.ravel() * _GROUP, ty.ravel() * _GROUP, np.zeros(tx.size, int)], 1)


def _occluder_words(gl: GLContext, inputs: Mapping[int, tuple[np.ndarray, np.ndarray, float, np.ndarray | None]],
                    radius: int) -> dict[int, np.ndarray]:
    """Steps 7-8 on the GPU. inputs : {key: (score, vote, limit, active)}: score (k, h, w) float32
    as ``occluder_gpu``'s, vote (ceil(k / 32), h, w) uint32 the vote's rejections as bits
    (``_pack_bits``), active (h, w) bool or None: the texels the pass may change (elsewhere the
    vote stands: the shader runs only on the tiles holding one). Returns {key: the final rejections
    as bits}, in the vote's layout."""
    pieces: list[_Piece] = []
    for key, (score, vote, limit, active) in inputs.items():
        pieces += _facade_pieces(key, score.shape[0], score.shape[1], score.shape[2], radius)
    out = {key: np.array(vote, np.uint32, copy=True) for key, (_, vote, _, _) in inputs.items()}
    if not pieces:
        return out
    buffers = _Buffers(gl)
    try:
        for batch in _batches(pieces):
            texels = [p.texels for p in batch]
            s_off = np.concatenate([[0], np.cumsum([p.k * n for p, n in zip(batch, texels)])]).astype(np.int64)
            r_off = np.concatenate([[0], np.cumsum([-(-p.k // 32) * n for p, n in zip(batch, texels)])]).astype(np.int64)
            scores = np.empty(int(s_off[-1]), np.float32)
            votes = np.empty(max(int(r_off[-1]), 1), np.uint32)
            table = np.zeros((len(batch), 2, 4), np.int32)
            tiles = []
            for i, p in enumerate(batch):
                score, vote, limit, active = inputs[p.key]
                h = p.a1 - p.a0
                scores[s_off[i]:s_off[i + 1]] = score[:, p.a0:p.a1].ravel()
                votes[r_off[i]:r_off[i + 1]] = vote[:, p.a0:p.a1].ravel()
                table[i] = [[s_off[i], 0, p.w, h], [p.k, r_off[i], np.float32(limit).view(np.int32), 0]]
                tiles.append(_tiles(i, h, p.w, None if active is None else active[p.a0:p.a1]))
            tiles = np.concatenate(tiles).astype(np.int32)
            if len(tiles):
                gx = min(len(tiles), 1 << 15)
                # the vote's bits go in and come out changed where the pass ran (in place: an
                # invocation reads its texel's words before it writes them); the tiles it skips keep them
                for binding, role, data in ((0, "score", scores), (1, "vote", votes), (3, "pieces", table),
                                            (4, "tiles", tiles)):
                    b = buffers.get(role, data.nbytes)
                    b.write(data)
                    b.bind_to_storage_buffer(binding)
                prog = gl.program("consensus_occluder", MAX_WORDS=-(-batch[0].variant // 32))
                prog["n_tiles"].value = len(tiles)
                prog["radius"].value = int(radius)
                prog.run(gx, -(-len(tiles) // gx))
                gl.ctx.memory_barrier()
                bits = np.frombuffer(buffers.bufs["vote"].read(size=int(r_off[-1]) * 4), np.uint32)
            else:
                bits = votes
            for i, p in enumerate(batch):
                wd = bits[r_off[i]:r_off[i + 1]].reshape(-1, p.a1 - p.a0, p.w)
                out[p.key][:, p.y0:p.y1] = wd[:, p.y0 - p.a0:p.y1 - p.a0]
        gl.check("consensus occluders")
    finally:
        buffers.release()
    return out


def occluder_gpu(gl: GLContext, inputs: Mapping[int, tuple[np.ndarray, np.ndarray, float]],
                 radius: int = NEIGHBOURHOOD_RADIUS) -> dict[int, np.ndarray]:
    """Steps 7-8 (``occluder_reference``) for many facades in a few dispatches
    (shaders/consensus_occluder.glsl; pieces and bands as the vote's).

    inputs : {key: (score, vote, limit)}: score (k, h, w) float, the occluder share of each usable
    sample's colour (``occluder_share_table`` at its bin), negative where not usable; vote (k, h, w)
    bool, the vote's rejections; limit: the share above which a sample is foreign. Returns {key:
    (k, h, w) bool final rejections} (see OCCLUDER_GPU_TOLERANCE)."""
    out: dict = {}
    todo = {}
    for key, (score, vote, limit) in inputs.items():
        # no share above the limit: no mean above it, nothing foreign, the vote stands (exact)
        if not (score > limit).any():
            out[key] = np.array(vote, bool, copy=True)
            continue
        score = np.asarray(score, np.float32)
        todo[key] = (score, _pack_bits(np.asarray(vote, bool)), limit, None)
    for key, words in _occluder_words(gl, todo, radius).items():
        out[key] = _unpack_bits(words, inputs[key][0].shape[0]).copy()
    return out


def srgb8_decode_table() -> np.ndarray:
    """(256,) float32: linear RGB of each 8-bit sRGB value, decoded in float64 as ``srgb_to_lab``
    (balance.srgb_to_linear64), then rounded: the GPU looks it up instead of computing a pow per
    channel and sample. (blend.srgb8_linear_table is the float32 decoding its twin shares.)"""
    return srgb_to_linear64(np.arange(256) / 255.0).astype(np.float32)


def sorting_network(n: int) -> list[tuple[int, int]]:
    """Compare-exchanges (i < j: the smaller value to i) that sort n slots: Batcher's odd-even merge
    sort for the power of two >= n, less its comparators that touch a slot >= n. Those slots hold
    BIG (above every value) from the start, and a compare-exchange with them never moves anything,
    so they keep it and may be dropped (19 comparators for 8 slots, 191 for 32)."""
    size = 1
    while size < n:
        size *= 2
    pairs = []
    p = 1
    while p < size:
        k = p
        while k >= 1:
            for j in range(k % p, size - k, 2 * k):
                for i in range(min(k, size - j - k)):
                    if (i + j) // (2 * p) == (i + j + k) // (2 * p) and i + j + k < n:
                        pairs.append((i + j, i + j + k))
            k //= 2
        p *= 2
    return pairs


class _Buffers:
    """SSBOs by role, each grown to the largest batch asked for; ``release()`` frees them."""

    def __init__(self, gl: GLContext):
        self.gl = gl
        self.bufs: dict[str, object] = {}

    def get(self, role: str, nbytes: int):
        b = self.bufs.get(role)
        if b is None or b.size < nbytes:
            if b is not None:
                b.release()
                del self.bufs[role]
            b = self.bufs[role] = self.gl.ctx.buffer(reserve=max(nbytes, 16))
        return b

    def release(self) -> None:
        for b in self.bufs.values():
            b.release()
        self.bufs.clear()


def _bands(k: int, h: int, w: int, radius: int) -> list[tuple[int, int, int, int]]:
    """Row bands (y0, y1) to keep, each with its halo (a0, a1), of at most MAX_DISPATCH_SAMPLE_TEXELS."""
    rows = max(1, MAX_DISPATCH_SAMPLE_TEXELS // max(k * w, 1) - 2 * radius)
    return [(y0, min(y0 + rows, h), max(y0 - radius, 0), min(y0 + rows + radius, h)) for y0 in range(0, h, rows)]


@dataclass
class _Piece:
    """A facade, or one row band of it with its halo (rows a0:a1 of the facade, of which y0:y1 are
    kept), as the GPU passes see it: k samples, w texels wide, ``whole`` when it is the facade."""

    key: int
    k: int
    w: int
    y0: int
    y1: int
    a0: int
    a1: int
    whole: bool

    @property
    def texels(self) -> int:
        return (self.a1 - self.a0) * self.w

    @property
    def variant(self) -> int:
        """MAX_SAMPLES of the shader that takes it: the sample count rounded up (few variants)."""
        return -(-self.k // _SAMPLES_STEP) * _SAMPLES_STEP


def _facade_pieces(key: int, k: int, h: int, w: int, radius: int) -> list[_Piece]:
    bands = _bands(k, h, w, radius)
    return [_Piece(key, k, w, y0, y1, a0, a1, len(bands) == 1) for y0, y1, a0, a1 in bands]


def _batches(pieces: list[_Piece]) -> list[list[_Piece]]:
    """Pieces grouped by shader variant (in the order given within one), at most
    MAX_DISPATCH_SAMPLE_TEXELS sample texels per group (a piece larger than that alone)."""
    out: list[list[_Piece]] = []
    for variant in sorted({p.variant for p in pieces}):
        group, size = [], 0
        for p in (p for p in pieces if p.variant == variant):
            n = p.k * p.texels
            if group and size + n > MAX_DISPATCH_SAMPLE_TEXELS:
                out.append(group)
                group, size = [], 0
            group.append(p)
            size += n
        if group:
            out.append(group)
    return out


#: stack_into(piece, dst): write the piece's samples, (k, a1 - a0, w, 4) uint8, into dst
StackInto = Callable[[_Piece, np.ndarray], None]


def _run_batch(gl: GLContext, buffers: _Buffers, pieces: list[_Piece], stack_into: StackInto,
               masks: Mapping[int, np.ndarray], min_photos: int, max_delta_e: float, radius: int,
               diagnostics: bool) -> list[Consensus | np.ndarray]:
    """Both passes over a batch of pieces of one shader variant, two dispatches in all; per piece
    the whole Consensus if ``diagnostics``, else only the rejections (the one result the bake
    needs) as the (ceil(k / 32), h, w) uint32 bits the GPU wrote (``_pack_bits``' layout). The samples are stacked straight into the upload array."""
    ks = [p.k for p in pieces]
    texels = [p.texels for p in pieces]
    s_off = np.concatenate([[0], np.cumsum([k * n for k, n in zip(ks, texels)])]).astype(np.int64)
    t_off = np.concatenate([[0], np.cumsum(texels)]).astype(np.int64)
    r_off = np.concatenate([[0], np.cumsum([-(-k // 32) * n for k, n in zip(ks, texels)])]).astype(np.int64)
    n_st, n_t, n_words = int(s_off[-1]), int(t_off[-1]), int(r_off[-1])
    if n_st >= 1 << 31:
        raise ValueError(f"{n_st} sample texels in one dispatch: more than int32 indexes")
    data = np.empty((n_st, 4), np.uint8)
    inside = np.zeros(-(-n_t // 4) * 4, np.uint8)  # polygon texels, one byte each
    table = np.zeros((len(pieces), 2, 4), np.int32)
    tiles = []
    for i, p in enumerate(pieces):
        h = p.a1 - p.a0
        stack_into(p, data[s_off[i]:s_off[i + 1]].reshape(p.k, h, p.w, 4))
        inside[t_off[i]:t_off[i + 1]] = masks[p.key][p.a0:p.a1].ravel()
        table[i] = [[s_off[i], t_off[i], p.w, h], [p.k, r_off[i], 0, 0]]
        ty, tx = np.mgrid[0:-(-h // _GROUP), 0:-(-p.w // _GROUP)]
        tiles.append(np.stack([np.full(tx.size, i), tx.ravel() * _GROUP, ty.ravel() * _GROUP, np.zeros(tx.size, int)], 1))
    tiles = np.concatenate(tiles).astype(np.int32)
    n_tiles = len(tiles)
    gx = min(n_tiles, 1 << 15)
    groups = (gx, -(-n_tiles // gx))
    # one buffer for the samples in and the distances out (pass 1 overwrites each texel's samples
    # after reading them): half the memory, and a large buffer costs its page faults
    b_data = buffers.get("data", data.nbytes)
    b_inside = buffers.get("inside", inside.nbytes)
    b_rej = buffers.get("reject", 4 * n_words)   # pass 1 puts its per-texel "over" flags here
    b_pieces = buffers.get("pieces", table.nbytes)
    b_tiles = buffers.get("tiles", tiles.nbytes)
    b_flags = buffers.get("tile_flags", 4 * n_tiles)
    b_flags.clear(size=4 * n_tiles)
    if any(p.k > 32 for p in pieces):
        b_rej.clear(size=4 * n_words)   # pass 1 writes word 0 only; pass 2 skips tiles (below)
    b_data.write(data)
    b_inside.write(inside)
    b_pieces.write(table)
    b_tiles.write(tiles)
    defines = {"DIAGNOSTICS": 1} if diagnostics else {}
    median_prog = gl.program("consensus_median", MAX_SAMPLES=pieces[0].variant,
                             SORT_NETWORK=" ".join(f"CE({i},{j})" for i, j in sorting_network(pieces[0].variant)),
                             **defines)
    reject_prog = gl.program("consensus_reject", **defines)
    for k, b in enumerate((b_data, b_inside, b_rej, b_pieces, b_tiles)):
        b.bind_to_storage_buffer(k)
    b_flags.bind_to_storage_buffer(7)
    if diagnostics:
        b_med = buffers.get("median", 16 * n_t)
        b_sm = buffers.get("smoothed", 4 * n_st)
        b_med.bind_to_storage_buffer(5)
        b_sm.bind_to_storage_buffer(6)
    median_prog["n_tiles"].value = n_tiles
    median_prog["min_photos"].value = int(min_photos)
    median_prog["max_delta_e"].value = float(max_delta_e)
    median_prog["srgb_linear"].write(srgb8_decode_table().tobytes())
    median_prog.run(*groups)
    gl.ctx.memory_barrier()
    if not diagnostics:
        # pass 2 only on the tiles where pass 1 flagged a distance over the limit (a few percent:
        # nothing is rejected elsewhere, and pass 1 left those texels' word 0 at 0)
        flagged = np.frombuffer(b_flags.read(size=4 * n_tiles), np.uint32) != 0
        tiles = tiles[flagged]
        n_tiles = len(tiles)
        if n_tiles:
            b_tiles.write(np.ascontiguousarray(tiles))
            gx = min(n_tiles, 1 << 15)
            groups = (gx, -(-n_tiles // gx))
    reject_prog["n_tiles"].value = n_tiles
    reject_prog["max_delta_e"].value = float(max_delta_e)
    reject_prog["radius"].value = int(radius)
    if n_tiles:
        reject_prog.run(*groups)
    gl.ctx.memory_barrier()
    bits = np.frombuffer(b_rej.read(size=4 * n_words), np.uint32)
    if diagnostics:
        med_all = np.frombuffer(b_med.read(size=16 * n_t), np.float32).reshape(-1, 4)
        de_all = np.frombuffer(b_data.read(size=4 * n_st), np.float32)
        sm_all = np.frombuffer(b_sm.read(size=4 * n_st), np.float32)
    out = []
    for i, p in enumerate(pieces):
        k, h, w = p.k, p.a1 - p.a0, p.w
        kk = np.arange(k)
        wd = bits[r_off[i]:r_off[i + 1]].reshape(-1, h, w)
        if not diagnostics:
            out.append(wd)
            continue
        rej = ((wd[kk // 32] >> (kk % 32).astype(np.uint32)[:, None, None]) & 1) != 0
        med = med_all[t_off[i]:t_off[i + 1]].reshape(h, w, 4)
        de = de_all[s_off[i]:s_off[i + 1]].reshape(k, h, w).astype(np.float64)
        sm = sm_all[s_off[i]:s_off[i + 1]].reshape(k, h, w).astype(np.float64)
        count = med[..., 3].astype(np.int64)
        median = np.where((count > 0)[..., None], med[..., :3].astype(np.float64), np.nan)
        out.append(Consensus(median, count, np.where(de >= 0, de, np.nan), np.where(sm >= 0, sm, np.nan), rej))
    return out


def _run_pieces(gl: GLContext, buffers: _Buffers, pieces: list[_Piece], stack_into: StackInto,
                masks: Mapping[int, np.ndarray], min_photos: int, max_delta_e: float, radius: int,
                diagnostics: bool) -> dict:
    """Every piece through the GPU passes in batches; {key: result} with each facade's bands put
    back together (only their kept rows)."""
    parts: dict = {}
    for batch in _batches(pieces):
        got = _run_batch(gl, buffers, batch, stack_into, masks, min_photos, max_delta_e, radius, diagnostics)
        for p, res in zip(batch, got):
            parts.setdefault(p.key, []).append((p, res))
    out = {}
    for key, got in parts.items():
        got.sort(key=lambda pr: pr[0].y0)
        keeps = [slice(p.y0 - p.a0, p.y1 - p.a0) for p, _ in got]
        if not diagnostics:
            out[key] = got[0][1] if len(got) == 1 else np.concatenate([r[:, s] for (_, r), s in zip(got, keeps)], axis=1)
            continue
        out[key] = Consensus(np.concatenate([r.median_lab[s] for (_, r), s in zip(got, keeps)]),
                             np.concatenate([r.count[s] for (_, r), s in zip(got, keeps)]),
                             *(np.concatenate([getattr(r, f)[:, s] for (_, r), s in zip(got, keeps)], axis=1)
                               for f in ("delta_e", "smoothed", "reject")))
    return out


def consensus_gpu(gl: GLContext, rgba: np.ndarray, mask: np.ndarray, min_photos: int, max_delta_e: float,
                  radius: int = NEIGHBOURHOOD_RADIUS) -> Consensus:
    """``consensus_reference`` on the GPU (float32; see GPU_TOLERANCE_DELTA_E). Same arguments."""
    rgba, mask = _check_stack(rgba, mask)
    k, h, w = rgba.shape[:3]
    if h * w == 0:
        empty = np.zeros((k, h, w))
        return Consensus(np.zeros((h, w, 3)), np.zeros((h, w), np.int64), empty, empty.copy(), empty.astype(bool))

    def stack_into(p: _Piece, dst: np.ndarray) -> None:
        dst[...] = rgba[:, p.a0:p.a1]

    buffers = _Buffers(gl)
    try:
        out = _run_pieces(gl, buffers, _facade_pieces(0, k, h, w, radius), stack_into, {0: mask}, min_photos,
                          max_delta_e, radius, diagnostics=True)[0]
        gl.check("consensus")
        return out
    finally:
        buffers.release()


#: classes of a sample in step 6's histograms (``_vote_counts``)
_NOT_USABLE, _UNDECIDED, _KEPT, _REJECTED = range(4)
#: the tiles the occluder pass runs on: those within reach of a usable sample whose share exceeds
#: the limit less this relative margin (a float32 mean of shares at or below that cannot exceed it)
_NEAR_LIMIT = 1e-4


def _vote_counts(bins: np.ndarray, usable: np.ndarray, vote_reject: np.ndarray, min_photos: int) -> np.ndarray:
    """(4, N_LAB_BINS) int64 counts of one facade's samples per class and colour bin (step 6; the
    twin of ``cielab.vote_histograms``, whose (rejected, kept) are rows _REJECTED and _KEPT): a
    sample is _REJECTED where usable and rejected by the vote, else _KEPT where usable at a texel
    of >= min_photos usable samples, else _UNDECIDED where usable, else _NOT_USABLE.

    bins : (k, h, w) int16 ``texel_bins``; usable, vote_reject : (k, h, w) bool."""
    k = len(usable)
    decided = usable.sum(axis=0, dtype=np.uint8 if k < 256 else np.int64) >= min_photos
    rej = usable & vote_reject
    mid = decided[None] | rej
    mid &= usable
    cls = usable.view(np.uint8) + mid.view(np.uint8)
    cls += rej.view(np.uint8)
    code = cls * np.uint16(N_LAB_BINS)          # < 4 N_LAB_BINS = 35152: uint16
    code += bins.view(np.uint16)                # bins >= 0
    return np.bincount(code.ravel(), minlength=4 * N_LAB_BINS).reshape(4, N_LAB_BINS)


def consensus_samples(gl: GLContext, samples: Mapping[int, list[FacadeSample]],
                      masks: Mapping[int, np.ndarray] | Sequence[np.ndarray], settings,
                      pools: Mapping[int, int] | None = None) -> dict[int, list[FacadeSample]]:
    """Reject the samples that disagree with the consensus of their facade's photos, then those
    that show an occluder's colour (module docstring, steps 1-5 and 6-8).

    samples : {facade id: [FacadeSample]}, alpha = STATUS_*; masks : polygon texels per facade,
    ``masks[facade id]`` (h, w) bool; settings : BakeSettings (consensus_min_photos,
    consensus_max_delta_e, consensus_occluder_holes, consensus_occluder_share); pools : {facade
    id: pool key} (the bake: its building), the facades whose vote teaches the occluder colours
    (default: each facade alone). Returns new samples (new rgba arrays): rejected texels get alpha
    STATUS_REJECTED and each coverage is recomputed (usable polygon texels / polygon texels)."""
    min_photos = int(settings.consensus_min_photos)
    max_de = float(settings.consensus_max_delta_e)
    holes = bool(getattr(settings, "consensus_occluder_holes", False))
    share_max = float(getattr(settings, "consensus_occluder_share", 0.03))
    if min_photos < 2:
        raise ValueError(f"consensus_min_photos = {min_photos}: a consensus needs at least 2 photos")
    if not max_de > 0:
        raise ValueError(f"consensus_max_delta_e = {max_de}: must be positive")
    out: dict[int, list[FacadeSample]] = {}
    fmasks: dict[int, np.ndarray] = {}
    pieces: list[_Piece] = []
    for fid in sorted(samples):
        group = samples[fid]
        if len(group) < min_photos:
            out[fid] = [replace(s, rgba=s.rgba.copy()) for s in group]
            continue
        h, w = fmasks.setdefault(fid, _check_group(group, masks[fid])).shape
        if h * w == 0:  # no texels: nothing to decide
            out[fid] = [replace(s, rgba=s.rgba.copy(), coverage=0.0) for s in group]
            continue
        pieces += _facade_pieces(fid, len(group), h, w, NEIGHBOURHOOD_RADIUS)
    stacks: dict[int, np.ndarray] = {}

    def stack_into(p: _Piece, dst: np.ndarray) -> None:
        """A whole facade is stacked in its batch's upload array, which then holds the new samples
        (one copy of the input in all); a banded one gets a stack of its own."""
        group = samples[p.key]
        if p.whole:
            stacks[p.key] = np.stack([s.rgba for s in group], out=dst)
            return
        if p.key not in stacks:
            stacks[p.key] = np.stack([s.rgba for s in group])
        dst[...] = stacks[p.key][:, p.a0:p.a1]

    buffers = _Buffers(gl)
    try:
        # every facade in few batches: two dispatches per batch, not per facade
        rejects = _run_pieces(gl, buffers, pieces, stack_into, fmasks, min_photos, max_de, NEIGHBOURHOOD_RADIUS,
                              diagnostics=False)
        gl.check("consensus")
    finally:
        buffers.release()
    if holes:
        # steps 6-8 also judge the facades too few photos see for a vote (their stacks: copies)
        for fid in sorted(samples):
            group = samples[fid]
            if fid in stacks or not group:
                continue
            mask = fmasks.setdefault(fid, _check_group(group, masks[fid]))
            if mask.size:
                stacks[fid] = np.stack([s.rgba for s in group])
                rejects[fid] = np.zeros((-(-len(group) // 32),) + mask.shape, np.uint32)
        pool_of = (lambda f: f) if pools is None else (lambda f: pools[f])
        # step 6: per facade one bincount of (class, bin) codes; the pools' histograms are sums
        hists: dict = {}
        seen = {}
        for fid, stack in stacks.items():
            usable = (stack[..., 3] == STATUS_USABLE) & fmasks[fid][None]
            counts = _vote_counts(texel_bins(stack), usable, _unpack_bits(rejects[fid], len(stack)), min_photos)
            acc = hists.setdefault(pool_of(fid), np.zeros((2, N_LAB_BINS), np.int64))
            acc[0] += counts[_REJECTED]
            acc[1] += counts[_KEPT]
            seen[fid] = counts[_UNDECIDED:].any(axis=0)     # the colours of its usable samples
        shares = {key: occluder_share_table(o, w) for key, (o, w) in hists.items()}
        limits = {key: max(share_max, OCCLUDER_BASE_FACTOR * o.sum() / max(o.sum() + w.sum(), 1))
                  for key, (o, w) in hists.items()}
        # steps 7-8 on the GPU for the facades where a usable sample's colour has a share above the
        # limit (elsewhere no 3 x 3 mean exceeds it: nothing is foreign and the vote stands, exact),
        # and there only on the tiles within reach of a share near the limit (the others keep the
        # vote: their means cannot exceed it); the final rejections replace the vote's
        inputs = {}
        for fid, stack in stacks.items():
            share = shares[pool_of(fid)].astype(np.float32)   # the score the shader compares, float32
            limit = limits[pool_of(fid)]
            if not (share[seen[fid]] > limit).any():
                continue
            usable = (stack[..., 3] == STATUS_USABLE) & fmasks[fid][None]
            idx = np.where(usable, texel_bins(stack), np.int16(N_LAB_BINS))   # N_LAB_BINS: not usable
            score = np.append(share, np.float32(-1.0))[idx]
            near = np.append(share > np.float32(limit) * np.float32(1 - _NEAR_LIMIT), False)[idx].any(axis=0)
            inputs[fid] = (score, rejects[fid], limit, _dilate(near, NEIGHBOURHOOD_RADIUS))
        rejects.update(_occluder_words(gl, inputs, NEIGHBOURHOOD_RADIUS))
    rejected = considered = 0
    for fid, stack in stacks.items():
        mask = fmasks[fid]
        reject = _unpack_bits(rejects[fid], len(stack))
        alpha = stack[..., 3]
        np.copyto(alpha, STATUS_REJECTED, where=reject)
        n_mask = int(np.count_nonzero(mask))
        usable = ((alpha == STATUS_USABLE) & mask).reshape(len(stack), -1)
        out[fid] = [replace(s, rgba=rgba, coverage=np.count_nonzero(u) / n_mask if n_mask else 0.0)
                    for s, rgba, u in zip(samples[fid], stack, usable)]
        rejected += int(np.count_nonzero(reject))
        considered += int(reject.size)
    log.info("consensus: %d of %d sample texels rejected", rejected, considered)
    return {fid: out[fid] for fid in sorted(out)}
