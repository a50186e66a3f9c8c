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
dispatch each per facade over SSBOs of the facade's stacked samples; numpy twin
``consensus_reference``; the twin test states the tolerance (``GPU_TOLERANCE_DELTA_E``).

``occluder_leak`` is the issue's measure on a synthetic scene with trees and cars (fxtex.synth)."""
from __future__ import annotations

import logging
import warnings
from dataclasses import dataclass, replace
from typing import Mapping, Sequence

import numpy as np

from .gl.context import GLContext
from .mosaic import FacadeSample
from .resample import STATUS_REJECTED, STATUS_USABLE

log = logging.getLogger(__name__)

#: half side of the square over which a sample's distance to the consensus is averaged, texels (1: 3 x 3)
NEIGHBOURHOOD_RADIUS = 1
#: the GPU (float32) against the numpy reference (float64): largest difference of the median L*a*b*,
#: of the distances and of their 3 x 3 means, CIE76 units; the decisions agree at every texel where
#: no sample's distance or mean lies within this of the threshold
GPU_TOLERANCE_DELTA_E = 2e-3
#: at most this many sample texels (K x rows x width) per dispatch, i.e. 64 MiB per SSBO; a larger
#: facade goes in bands of rows (with a halo of NEIGHBOURHOOD_RADIUS rows for the 3 x 3 means)
MAX_DISPATCH_SAMPLE_TEXELS = 1 << 24
#: compute work group (both shaders: local_size 8 x 8)
_GROUP = 8
#: the shaders are compiled for a sample count rounded up to a multiple of this (few variants)
_SAMPLES_STEP = 8

#: CIELAB white point (D65, 2 degrees) and the sRGB -> XYZ matrix (IEC 61966-2-1)
LAB_WHITE_D65 = np.array([0.95047, 1.0, 1.08883])
SRGB_TO_XYZ = np.array([[0.4124564, 0.3575761, 0.1804375],
                        [0.2126729, 0.7151522, 0.0721750],
                        [0.0193339, 0.1191920, 0.9503041]])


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


def srgb_to_lab(rgb: np.ndarray) -> np.ndarray:
    """rgb : (..., 3) uint8 sRGB -> (..., 3) float64 CIELAB (L* 0..100), D65 white."""
    c = np.asarray(rgb, np.float64) / 255.0
    lin = np.where(c > 0.04045, ((c + 0.055) / 1.055) ** 2.4, c / 12.92)
    t = (lin @ SRGB_TO_XYZ.T) / LAB_WHITE_D65
    d = 6.0 / 29.0
    f = np.where(t > d ** 3, np.cbrt(t), t / (3 * d * d) + 4.0 / 29.0)
    return np.stack([116.0 * f[..., 1] - 16.0, 500.0 * (f[..., 0] - f[..., 1]), 200.0 * (f[..., 1] - f[..., 2])], axis=-1)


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


class _Buffers:
    """SSBOs for the two passes, grown to the largest dispatch asked for; ``release()`` frees them."""

    def __init__(self, gl: GLContext):
        self.gl = gl
        self.samples_texels = 0
        self.texels = 0
        self.rgba = self.median = self.delta_e = self.smoothed = self.reject = None

    def ensure(self, samples_texels: int, texels: int) -> None:
        """Room for ``samples_texels`` (K x texels) sample texels and ``texels`` texels."""
        if samples_texels > self.samples_texels or texels > self.texels:
            self.release()
            self.samples_texels = max(samples_texels, self.samples_texels)
            self.texels = max(texels, self.texels)
            ctx = self.gl.ctx
            st = 4 * self.samples_texels
            self.rgba, self.delta_e, self.smoothed, self.reject = (ctx.buffer(reserve=st) for _ in range(4))
            self.median = ctx.buffer(reserve=16 * self.texels)

    def release(self) -> None:
        for b in (self.rgba, self.median, self.delta_e, self.smoothed, self.reject):
            if b is not None:
                b.release()
        self.rgba = self.median = self.delta_e = self.smoothed = self.reject = None


def _bands(k: int, h: int, w: int, radius: int) -> list[tuple[int, int, int, int]]:
    """Row bands (y0, y1) to keep, each with its halo (a0, a1), of at most MAX_DISPATCH_SAMPLE_TEXELS."""
    rows = max(1, MAX_DISPATCH_SAMPLE_TEXELS // max(k * w, 1) - 2 * radius)
    return [(y0, min(y0 + rows, h), max(y0 - radius, 0), min(y0 + rows + radius, h)) for y0 in range(0, h, rows)]


def _consensus_facade(gl: GLContext, buffers: _Buffers, rgba: np.ndarray, mask: np.ndarray, min_photos: int,
                      max_delta_e: float, radius: int, diagnostics: bool):
    """``_run_gpu`` over the facade's row bands, results put together."""
    k, h, w = rgba.shape[:3]
    bands = _bands(k, h, w, radius)
    if len(bands) == 1:
        return _run_gpu(gl, buffers, rgba, mask, min_photos, max_delta_e, radius, diagnostics)
    parts = []
    for y0, y1, a0, a1 in bands:
        part = _run_gpu(gl, buffers, rgba[:, a0:a1], mask[a0:a1], min_photos, max_delta_e, radius, diagnostics)
        keep = slice(y0 - a0, y1 - a0)
        parts.append(Consensus(part.median_lab[keep], part.count[keep], part.delta_e[:, keep], part.smoothed[:, keep],
                               part.reject[:, keep]) if diagnostics else part[:, keep])
    if not diagnostics:
        return np.concatenate(parts, axis=1)
    return Consensus(np.concatenate([p.median_lab for p in parts]), np.concatenate([p.count for p in parts]),
                     *(np.concatenate([getattr(p, f) for p in parts], axis=1) for f in ("delta_e", "smoothed", "reject")))


def _run_gpu(gl: GLContext, buffers: _Buffers, rgba: np.ndarray, mask: np.ndarray, min_photos: int,
             max_delta_e: float, radius: int, diagnostics: bool) -> Consensus | np.ndarray:
    """Both passes over one facade's stack; the whole Consensus if ``diagnostics``, else only the
    (K, h, w) bool rejections (the one buffer the bake needs back)."""
    k, h, w = rgba.shape[:3]
    texels = h * w
    buffers.ensure(k * texels, texels)
    packed = np.array(rgba, copy=True, order="C")
    packed[:, ~mask, 3] = 0  # outside the polygon: not usable
    n_max = -(-k // _SAMPLES_STEP) * _SAMPLES_STEP
    median_prog = gl.program("consensus_median", MAX_SAMPLES=n_max)
    reject_prog = gl.program("consensus_reject")
    groups = (-(-w // _GROUP), -(-h // _GROUP))
    b = buffers
    b.rgba.write(packed.view(np.uint32).tobytes())
    b.rgba.bind_to_storage_buffer(0)
    b.median.bind_to_storage_buffer(1)
    b.delta_e.bind_to_storage_buffer(2)
    median_prog["size"].value = (w, h)
    median_prog["n_samples"].value = k
    median_prog["min_photos"].value = int(min_photos)
    median_prog.run(*groups)
    gl.ctx.memory_barrier()
    b.delta_e.bind_to_storage_buffer(0)
    b.smoothed.bind_to_storage_buffer(1)
    b.reject.bind_to_storage_buffer(2)
    reject_prog["size"].value = (w, h)
    reject_prog["n_samples"].value = k
    reject_prog["max_delta_e"].value = float(max_delta_e)
    reject_prog["radius"].value = int(radius)
    reject_prog.run(*groups)
    gl.ctx.memory_barrier()
    rej = np.frombuffer(b.reject.read(size=4 * k * texels), np.uint32).reshape(k, h, w) != 0
    if not diagnostics:
        return rej
    med = np.frombuffer(b.median.read(size=16 * texels), np.float32).reshape(h, w, 4)
    de = np.frombuffer(b.delta_e.read(size=4 * k * texels), np.float32).reshape(k, h, w).astype(np.float64)
    sm = np.frombuffer(b.smoothed.read(size=4 * k * texels), np.float32).reshape(k, h, w).astype(np.float64)
    count = med[..., 3].astype(np.int64)
    median = np.where((count > 0)[..., None], med[..., :3].astype(np.float64), np.nan)
    return Consensus(median, count, np.where(de >= 0, de, np.nan), np.where(sm >= 0, sm, np.nan), rej)


def consensus_gpu(gl: GLContext, rgba: np.ndarray, mask: np.ndarray, min_photos: int, max_delta_e: float,
                  radius: int = NEIGHBOURHOOD_RADIUS) -> Consensus:
    """``consensus_reference`` on the GPU (float32; see GPU_TOLERANCE_DELTA_E). Same arguments."""
    rgba, mask = _check_stack(rgba, mask)
    buffers = _Buffers(gl)
    try:
        out = _consensus_facade(gl, buffers, rgba, mask, min_photos, max_delta_e, radius, diagnostics=True)
        gl.check("consensus")
        return out
    finally:
        buffers.release()


def consensus_samples(gl: GLContext, samples: Mapping[int, list[FacadeSample]],
                      masks: Mapping[int, np.ndarray] | Sequence[np.ndarray], settings) -> dict[int, list[FacadeSample]]:
    """Reject the samples that disagree with the consensus of their facade's photos (module docstring).

    samples : {facade id: [FacadeSample]}, alpha = STATUS_*; masks : polygon texels per facade,
    ``masks[facade id]`` (h, w) bool; settings : BakeSettings (consensus_min_photos,
    consensus_max_delta_e). Returns new samples (new rgba arrays): rejected texels get alpha
    STATUS_REJECTED and each coverage is recomputed (usable polygon texels / polygon texels)."""
    min_photos = int(settings.consensus_min_photos)
    max_de = float(settings.consensus_max_delta_e)
    if min_photos < 2:
        raise ValueError(f"consensus_min_photos = {min_photos}: a consensus needs at least 2 photos")
    if not max_de > 0:
        raise ValueError(f"consensus_max_delta_e = {max_de}: must be positive")
    out: dict[int, list[FacadeSample]] = {}
    buffers = _Buffers(gl)
    rejected = considered = 0
    try:
        # one allocation for the largest dispatch
        sizes = [(len(g), *g[0].rgba.shape[:2]) for g in samples.values() if len(g) >= min_photos]
        if sizes:
            buffers.ensure(max(min(k * h * w, MAX_DISPATCH_SAMPLE_TEXELS) for k, h, w in sizes), max(h * w for _, h, w in sizes))
        for fid in sorted(samples):
            group = samples[fid]
            mask = np.asarray(masks[fid], bool)
            if len(group) < min_photos:
                out[fid] = [replace(s, rgba=s.rgba.copy()) for s in group]
                continue
            stack, mask = _check_stack(np.stack([s.rgba for s in group]), mask)
            reject = _consensus_facade(gl, buffers, stack, mask, min_photos, max_de, NEIGHBOURHOOD_RADIUS,
                                       diagnostics=False)
            stack[..., 3][reject] = STATUS_REJECTED
            n_mask = int(mask.sum())
            new = []
            for s, rgba in zip(group, stack):
                usable = int(((rgba[..., 3] == STATUS_USABLE) & mask).sum())
                new.append(replace(s, rgba=rgba, coverage=usable / n_mask if n_mask else 0.0))
            out[fid] = new
            rejected += int(reject.sum())
            considered += int(reject.size)
        gl.check("consensus")
    finally:
        buffers.release()
    log.info("consensus: %d of %d sample texels rejected", rejected, considered)
    return out


# --------------------------------------------------------------------------------------------
# The measure: leaks behind unmodelled occluders (synthetic scenes with ground truth)
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LeakCount:
    """Leaks over one set of texels, for each bake compared (in the order given).

    texels : sampled texels in the set; covered[i] / leaks[i] : of them, covered by bake i, and
    covered with a luminance more than evaluate.LEAK_LUMINANCE from the truth's."""

    texels: int
    covered: tuple[int, ...]
    leaks: tuple[int, ...]

    def rate(self, i: int) -> float:
        return self.leaks[i] / self.covered[i] if self.covered[i] else float("nan")

    def reduction(self, i: int = 1, base: int = 0) -> float:
        """1 - rate(i) / rate(base): the share of the leak that bake i removes (NaN: no leak to remove)."""
        r0 = self.rate(base)
        return 1.0 - self.rate(i) / r0 if r0 > 0 else float("nan")


@dataclass(frozen=True)
class OccluderLeak:
    """behind : sampled polygon texels (with a truth face) behind an unmodelled occluder, i.e. whose
    ray to the reference bake's master photo of the facade is blocked by an occluder triangle of
    truth.json and by no building or ground triangle (Truth.visible with and without the occluders);
    seen : those of them that at least ``min_photos`` photos see (oracle with the occluders, incidence
    below max_incidence_deg): the texels a consensus can fix; seen_model : those that at least
    ``min_photos`` photos see when the occluders are ignored (what the building model alone says)."""

    behind: int
    seen: LeakCount
    seen_model: LeakCount


def _segment_point_distance(start: np.ndarray, ends: np.ndarray, point: np.ndarray) -> np.ndarray:
    d = ends - start
    t = np.clip((d @ (point - start)) / np.maximum((d * d).sum(axis=1), 1e-300), 0.0, 1.0)
    return np.linalg.norm(start + t[:, None] * d - point, axis=1)


def occluder_leak(reference, results: Sequence, truth, *, min_photos: int = 3, stride: int = 1) -> OccluderLeak:
    """Leak rates of ``results`` (BakeResults of one synthetic scene) behind its occluders.

    reference : the BakeResult whose master photos define "behind" (the plain bake); the set is the
    same for every result. truth : fxtex.synth.load_truth of the scene. stride : every stride-th
    polygon texel (row-major) of every baked facade is sampled. True colours: the truth low-passed as
    in evaluate_bake (sigma = 0.5 x max(texel size, the facade's mean GSD))."""
    from .evaluate import LEAK_LUMINANCE, _LUMA
    from .camera import incidence_angle
    from .mosaic import NO_PHOTO
    from .synth import Truth

    model_only = Truth(truth.folder, dict(truth.data, occluders=[]))
    spheres = []
    for oc in truth.data.get("occluders", []):
        v = np.asarray(oc["vertices"], np.float64)
        c = v.mean(axis=0)
        spheres.append((c, float(np.linalg.norm(v - c, axis=1).max())))
    max_inc = reference.settings.max_incidence_deg
    facades = {f.id: f for f in reference.facades}
    n_res = len(results)
    counts = {k: [0, np.zeros(n_res, np.int64), np.zeros(n_res, np.int64)] for k in ("seen", "seen_model")}
    behind_total = 0
    for fid in sorted(reference.textures):
        tex = reference.textures[fid]
        if tex.master < 0 or not spheres:
            continue
        fa = facades[fid]
        photo = reference.scene.photos[tex.master]
        centre = photo.camera.exterior.position
        rows, cols = np.nonzero(tex.mask)
        rows, cols = rows[::stride], cols[::stride]
        pts = fa.texel_centres()[rows, cols]
        # only rays that pass through an occluder's bounding sphere can be blocked by it
        near = np.zeros(len(pts), bool)
        for c, r in spheres:
            near |= _segment_point_distance(centre, pts, c) <= r
        idx = np.flatnonzero(near)
        if idx.size == 0:
            continue
        normals = np.broadcast_to(fa.normal, (idx.size, 3))
        behind = (model_only.visible(pts[idx], photo.id, normals) & ~truth.visible(pts[idx], photo.id, normals)
                  & (truth.face_at(pts[idx], normals) >= 0))
        idx = idx[behind]
        if idx.size == 0:
            continue
        behind_total += int(idx.size)
        P = pts[idx]
        normals = np.broadcast_to(fa.normal, P.shape)
        n_seen = np.zeros(len(P), np.int64)
        n_model = np.zeros(len(P), np.int64)
        for cam in truth.cameras:
            ok = incidence_angle(P, fa.normal, cam.position) < max_inc
            n_seen += truth.visible(P, cam.label, normals) & ok
            n_model += model_only.visible(P, cam.label, normals) & ok
        gsds = [g for (_, g) in reference.photo_means.get(fid, {}).values() if np.isfinite(g)]
        sigma = 0.5 * max(fa.texel_size, float(np.mean(gsds)) if gsds else fa.texel_size)
        ref = truth.sample_lowpass(P, normals, sigma)
        for key, sel in (("seen", n_seen >= min_photos), ("seen_model", n_model >= min_photos)):
            sel &= np.isfinite(ref).all(axis=1)
            counts[key][0] += int(sel.sum())
            r, c = rows[idx[sel]], cols[idx[sel]]
            for i, res in enumerate(results):
                t = res.textures[fid]
                cov = t.source[r, c] != NO_PHOTO
                err = t.rgba[r, c, :3][cov].astype(np.float64) - ref[sel][cov]
                counts[key][1][i] += int(cov.sum())
                counts[key][2][i] += int((np.abs(err @ _LUMA) / 255.0 > LEAK_LUMINANCE).sum())
    lc = {k: LeakCount(v[0], tuple(int(x) for x in v[1]), tuple(int(x) for x in v[2])) for k, v in counts.items()}
    return OccluderLeak(behind_total, lc["seen"], lc["seen_model"])
