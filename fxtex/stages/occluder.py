"""Unseen through an occluder (issue 15 point 3; ``settings.consensus_occluder_holes``). The vote
cannot help where every photo of a texel shows the tree, nor where only one or two photos see
it; there the tree would be painted on the wall. But the vote tells what the occluders in front of
a building look like: the samples it rejected. Per pool (a building: ``consensus_samples``' ``pools``; a
farm chunk holds whole buildings, so a chunk decides as the whole city), after the vote (consensus.py,
steps 1-5):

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
stands: the same result); numpy twin ``occluder_reference`` (tolerance OCCLUDER_GPU_TOLERANCE). The
figure is ``fxtex.synth.evaluate.few_view_leak`` (benchmarks/occluder_holes.py)."""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..gl.context import GLContext
from .cielab import N_LAB_BINS, sample_bins
from .consensus_common import (
    _GROUP,
    NEIGHBOURHOOD_RADIUS,
    _batches,
    _box_mean,
    _Buffers,
    _check_stack,
    _facade_pieces,
    _pack_bits,
    _Piece,
    _unpack_bits,
)
from .resample import STATUS_USABLE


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
