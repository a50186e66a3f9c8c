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
bands; consensus_common.py) are packed in one SSBO with per-facade offsets, one work group per 8 x 8 tile of a facade.
A texel's result depends on its own facade's samples only, so batching changes no result. The
median pass decodes sRGB through a 256-entry table, sorts by a sorting network
(``sorting_network``) and skips texels with fewer than min_photos usable samples, and flags the
tiles where a distance exceeds the threshold; the reject pass runs on those tiles only (nothing is
rejected elsewhere) and writes its decisions as bits. numpy twin
``consensus_reference``; the twin test states the tolerance (``GPU_TOLERANCE_DELTA_E``).

The measure of leaks behind trees and cars on a synthetic scene is ``fxtex.synth.evaluate.occluder_leak``.

Unseen through an occluder (issue 15 point 3, steps 6-8 after the vote): fxtex/stages/occluder.py."""
from __future__ import annotations

import logging
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..gl.context import GLContext
from .balance import srgb_to_linear64
from .cielab import N_LAB_BINS, OCCLUDER_BASE_FACTOR, occluder_share_table, srgb_to_lab, texel_bins
from .consensus_common import (
    _GROUP,
    NEIGHBOURHOOD_RADIUS,
    _batches,
    _box_mean,
    _Buffers,
    _check_stack,
    _facade_pieces,
    _Piece,
    _unpack_bits,
)
from .mosaic import FacadeSample
from .occluder import _KEPT, _NEAR_LIMIT, _REJECTED, _UNDECIDED, _dilate, _occluder_words, _vote_counts
from .resample import STATUS_REJECTED, STATUS_USABLE

log = logging.getLogger(__name__)

#: the GPU (float32) against the numpy reference (float64): largest difference of the median L*a*b*,
#: of the distances and of their 3 x 3 means, CIE76 units; the decisions agree at every texel where
#: no sample's distance or mean lies within this of the threshold
GPU_TOLERANCE_DELTA_E = 2e-3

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


def _check_group(group: Sequence[FacadeSample], mask) -> np.ndarray:
    """A facade's samples must share one (h, w, 4) uint8 shape, the mask's (h, w); returns the mask."""
    mask = np.asarray(mask, bool)
    for s in group:
        if s.rgba.ndim != 3 or s.rgba.shape[-1] != 4 or s.rgba.dtype != np.uint8:
            raise ValueError(f"photo {s.photo}: rgba must be (h, w, 4) uint8, got {s.rgba.shape} {s.rgba.dtype}")
        if s.rgba.shape[:2] != mask.shape:
            raise ValueError(f"photo {s.photo}: rgba {s.rgba.shape[:2]} does not match the mask's {mask.shape}")
    return mask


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


def consensus_samples(gl: GLContext, samples: Mapping[int, list[FacadeSample]],
                      masks: Mapping[int, np.ndarray] | Sequence[np.ndarray], settings,
                      pools: Mapping[int, int] | None = None) -> dict[int, list[FacadeSample]]:
    """Reject the samples that disagree with the consensus of their facade's photos, then those
    that show an occluder's colour (module docstring, steps 1-5; occluder.py, steps 6-8).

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
