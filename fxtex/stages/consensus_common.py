"""What the consensus's two GPU passes share, the vote (consensus.py, steps 1-5) and the occluder
marking (occluder.py, steps 6-8): the check of a (K, h, w, 4) sample stack, the 3 x 3 mean, the
rejections as bits (one uint32 word per 32 samples and texel, as the shaders write them), and the
batching of facades into dispatches: row bands with a halo (``_bands``), batches per shader variant
(``_batches``), SSBOs by role (``_Buffers``). Sizes in texels."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..gl.context import GLContext

#: half side of the square over which a sample's distance to the consensus is averaged, texels (1: 3 x 3)
NEIGHBOURHOOD_RADIUS = 1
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


def _check_stack(rgba: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rgba = np.asarray(rgba)
    if rgba.ndim != 4 or rgba.shape[-1] != 4 or rgba.dtype != np.uint8:
        raise ValueError(f"rgba: expected (K, h, w, 4) uint8, got {rgba.shape} {rgba.dtype}")
    mask = np.asarray(mask, bool)
    if mask.shape != rgba.shape[1:3]:
        raise ValueError(f"mask: shape {mask.shape} does not match the samples' {rgba.shape[1:3]}")
    return rgba, mask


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
