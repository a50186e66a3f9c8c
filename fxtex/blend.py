"""Seamless mosaicking (paper 2.6, Fig. 12): master + fill with an inverse-distance-weighted buffer
zone around every area a slave fills, so no hard seam is left where the source photo changes.

Per facade the photos are ranked as in ``mosaic.mosaic_facade`` (``photo_score``, ties by photo
index). The master (best score) supplies what it can; then each further photo in score order, the
slave, is processed against the current mosaic:

- F, the area it fills: polygon texels it can supply (alpha STATUS_USABLE) that no earlier photo
  supplied. There its colour is taken as it is (direct fill).
- Z, the buffer zone: texels already supplied that the slave can also supply, with
  d_F <= B, where d_F is the Euclidean distance in texels (centre to centre) to the nearest texel
  of F and B = settings.blend_band_texels. Z lies on the master's side of F's border: the only
  side where both colours exist.
- K, the kept area: every other texel already supplied (beyond the band, or the slave cannot
  supply it); d_K is the distance in texels to the nearest texel of K.

Inside Z the colour is the inverse-distance weighted average of the current mosaic (weight
1 / d_K) and the slave (weight 1 / d_F), i.e. the slave's share is

    a = (1 / d_F) / (1 / d_F + 1 / d_K) = d_K / (d_F + d_K),

averaged in linear RGB (sRGB decoded, mixed, encoded again). Next to F, a is near 1, next to K
near 0; along a straight border with the slave usable throughout the band, d_K = B + 1 - d_F and a
falls linearly from B / (B + 1) to 1 / (B + 1), so the colour is continuous across the seam: F
(a = 1), Z, K (a = 0). Both distances are capped at B + 1 (distance.py: GPU jump flooding); a Z
texel with no K texel within B + 1 keeps a >= 1/2. Blends accumulate: a texel can lie in the
zones of several slaves, each step mixing into the result of the previous ones.

Source per texel: the photo with the largest weight in the texel's colour. Each step scales every
earlier photo's weight by (1 - a) and gives the slave a, so the source's weight w becomes
w (1 - a) and the slave becomes the source where a > w (1 - a) + SOURCE_TIE_MARGIN (exact ties
keep the earlier photo). With one photo, or B = 0, the result equals ``mosaic_facade``'s exactly.

Everything but the colours follows from the photos' usability masks (what is filled before a step
is the union of the earlier photos' masks), so the distance maps of all steps are computed first
(two batched jump-flooding passes, distance.distance_to_areas) and the GPU pass
(shaders/blend_step.glsl) then runs every step of a facade in one dispatch, a loop per texel.
``blend_facades`` does many facades at once; ``blend_reference`` is the numpy twin (float32, same
formulas).

``seam_pairs`` / ``seam_step`` measure the colour step across seams against a synthetic scene's
truth (used by the tests and benchmarks/seam_quality.py)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np

from .balance import linear_to_srgb, srgb_to_linear
from .distance import distance_to_area_reference, distance_to_areas
from .gl.context import GLContext
from .mosaic import NO_PHOTO, FacadeSample, FacadeTexture, photo_score
from .resample import STATUS_USABLE

#: the slave becomes a texel's source only if its weight exceeds the source's by this much: keeps
#: exact ties (a = w (1 - a), e.g. a = 1/2 over a one-photo texel) on the earlier photo on every GPU
SOURCE_TIE_MARGIN = 1e-4
#: Rec. 709 luminance weights, applied to sRGB-encoded 0..255 values (as fxtex.evaluate)
_LUMA = np.array([0.2126, 0.7152, 0.0722])
_GROUP = 256

#: texel-steps (texels x photos) per group of facades sent to the GPU at once (bounds memory:
#: 12 bytes each, plus 20 per texel)
MAX_BATCH_TEXEL_STEPS = 1 << 23

#: distances(areas: list of (h, w) bool, cap) -> list of (h, w) float32 texels (distance.py)
DistancesFn = Callable[[list, float], list]


@dataclass
class _Step:
    """One photo's step on one facade. usable : (h, w) bool, slave usable in the polygon.
    d_fill, d_keep : (h, w) float32 texels (capped at B + 1), None when the step blends nothing."""

    photo: int
    rgba: np.ndarray
    usable: np.ndarray
    d_fill: np.ndarray | None = None
    d_keep: np.ndarray | None = None


@dataclass
class _Plan:
    mask: np.ndarray
    ranked: list
    steps: list


def _rank(samples: Sequence[FacadeSample], texel_size: float) -> list[FacadeSample]:
    for s in samples:
        s.score = photo_score(s, texel_size)
    return sorted((s for s in samples if s.score > 0), key=lambda s: (-s.score, s.photo))


def _band(settings) -> int:
    b = settings.blend_band_texels
    if int(b) != b or b < 0:
        raise ValueError(f"blend_band_texels = {b!r}: must be a whole number of texels >= 0")
    return int(b)


def _plan(facades: Sequence[tuple[Sequence[FacadeSample], np.ndarray]], settings,
          distances: DistancesFn) -> list[_Plan]:
    """What both executors do, for many facades at once: per facade the ranked photos, and per
    photo that fills something its usability mask and, where it blends, the two distance maps.

    All of it follows from the usability masks alone (what is filled before step k is the union of
    the earlier photos' masks), so the distance maps of every step of every facade are computed in
    two batched calls: first to each step's F, then to each step's K. Each on a window of F's
    bounding box grown by 2 B + 2 texels (exact: a Z texel is within B of F, and a K texel farther
    than B + 1 from every Z texel only meets the cap)."""
    band = _band(settings)
    cap = float(band + 1)
    plans, jobs = [], []  # jobs: (step, window, fill, overlap, filled before)
    for samples, mask in facades:
        mask = np.asarray(mask, bool)
        if mask.ndim != 2:
            raise ValueError(f"mask: expected (h, w) bool, got shape {mask.shape}")
        h, w = mask.shape
        ranked = _rank(samples, settings.texel_size)
        plan = _Plan(mask, ranked, [])
        filled = np.zeros((h, w), bool)
        for s in ranked:
            if s.rgba.shape != (h, w, 4) or s.rgba.dtype != np.uint8:
                raise ValueError(f"photo {s.photo}: rgba must be ({h}, {w}, 4) uint8, got {s.rgba.shape} {s.rgba.dtype}")
            usable = (s.rgba[..., 3] == STATUS_USABLE) & mask
            fill = usable & ~filled
            if not fill.any():
                continue  # fills nothing: no buffer zone either
            step = _Step(s.photo, s.rgba, usable)
            plan.steps.append(step)
            overlap = usable & filled
            if band > 0 and overlap.any():
                rows, cols = np.nonzero(fill)
                g = 2 * band + 2
                win = np.s_[max(rows.min() - g, 0):min(rows.max() + g + 1, h),
                            max(cols.min() - g, 0):min(cols.max() + g + 1, w)]
                jobs.append((step, win, fill[win], overlap[win], filled[win].copy()))
            filled |= fill
        plans.append(plan)
    if jobs:
        d_fill = distances([j[2] for j in jobs], cap)
        zones = [overlap & (df <= band) for (_, _, _, overlap, _), df in zip(jobs, d_fill)]
        keep = [(k, before & ~z) for k, ((*_, before), z) in enumerate(zip(jobs, zones)) if z.any()]
        d_keep = distances([area for _, area in keep], cap)
        for (k, _), dk in zip(keep, d_keep):
            step, win = jobs[k][0], jobs[k][1]
            h, w = step.usable.shape
            step.d_fill = np.full((h, w), cap, np.float32)
            step.d_keep = np.full((h, w), cap, np.float32)
            step.d_fill[win] = d_fill[k]
            step.d_keep[win] = dk
    return plans


def _texture(rgb: np.ndarray, source: np.ndarray, plan: _Plan) -> FacadeTexture:
    """rgb : (h, w, 3) float32 sRGB 0..255 -> FacadeTexture (rounded; alpha 255 where supplied)."""
    h, w = plan.mask.shape
    rgba = np.zeros((h, w, 4), np.uint8)
    have = source != NO_PHOTO
    rgba[..., :3] = np.where(have[..., None], np.clip(np.floor(rgb + np.float32(0.5)), 0, 255), 0)
    rgba[..., 3] = np.where(have, 255, 0)
    return FacadeTexture(rgba, source.astype(np.int32), plan.mask, [s.photo for s in plan.ranked],
                         [s.score for s in plan.ranked])


def _gpu_distances(gl: GLContext) -> DistancesFn:
    return lambda areas, cap: distance_to_areas(gl, areas, cap) if areas else []


def _reference_distances(areas, cap):
    return [distance_to_area_reference(a, cap) for a in areas]


def blend_facades(gl: GLContext, samples: Mapping[int, Sequence[FacadeSample]],
                  masks: Mapping[int, np.ndarray] | Sequence[np.ndarray], settings) -> dict[int, FacadeTexture]:
    """``blend_facade`` of every facade of ``samples`` ({facade id: [FacadeSample]}; masks[facade id]
    (h, w) bool), batched: two distance passes for the whole set and one dispatch per facade.
    Returns {facade id: FacadeTexture}."""
    ids = sorted(samples)
    plans = _plan([(samples[f], masks[f]) for f in ids], settings, _gpu_distances(gl))
    out: dict[int, FacadeTexture] = {}
    group: list[tuple[int, _Plan]] = []
    size = 0
    for fid, plan in zip(ids, plans):
        n = plan.mask.size * max(1, len(plan.steps))
        if group and size + n > MAX_BATCH_TEXEL_STEPS:
            out.update(_run_gpu(gl, group, _band(settings)))
            group, size = [], 0
        group.append((fid, plan))
        size += n
    if group:
        out.update(_run_gpu(gl, group, _band(settings)))
    return out


def _run_gpu(gl: GLContext, group: list[tuple[int, _Plan]], band: int) -> dict[int, FacadeTexture]:
    """One upload, a dispatch per facade (shaders/blend_step.glsl), one read-back."""
    slaves, fills, keeps, steps, spans = [], [], [], [], []
    n_texels = n_slave = n_dist = 0
    for _, plan in group:
        n = plan.mask.size
        spans.append((n_texels, len(steps), len(plan.steps)))
        for st in plan.steps:
            rgba = st.rgba.copy()
            rgba[..., 3] = np.where(st.usable, 255, 0)
            slaves.append(rgba.view(np.uint32).reshape(-1))
            dist = -1
            if st.d_fill is not None:
                fills.append(st.d_fill.reshape(-1))
                keeps.append(st.d_keep.reshape(-1))
                dist, n_dist = n_dist, n_dist + n
            steps.append((st.photo, n_slave, dist, 0))
            n_slave += n
        n_texels += n
    if n_texels == 0:
        return {fid: _texture(np.zeros(plan.mask.shape + (3,), np.float32),
                              np.full(plan.mask.shape, NO_PHOTO, np.int32), plan) for fid, plan in group}
    ctx = gl.ctx
    prog = gl.program("blend_step")
    bufs = []

    def buf(data, reserve=0):
        b = ctx.buffer(data) if data is not None else ctx.buffer(reserve=max(reserve, 16))
        bufs.append(b)
        return b

    try:
        mosaic = buf(None, 16 * n_texels)                                    # binding 0
        source = buf(None, 4 * n_texels)                                     # 1
        buf(np.concatenate(slaves).tobytes() if slaves else None, 16)       # 2 slave
        buf(np.concatenate(fills).tobytes() if fills else None, 16)         # 3 d_fill
        buf(np.concatenate(keeps).tobytes() if keeps else None, 16)         # 4 d_keep
        buf(np.array(steps, np.int32).tobytes() if steps else None, 16)     # 5 step descriptors
        for k, b in enumerate(bufs):
            b.bind_to_storage_buffer(k)
        prog["band"].value = float(band)
        prog["tie"].value = SOURCE_TIE_MARGIN
        for (_, plan), (base, first, count) in zip(group, spans):
            n = plan.mask.size
            if n == 0:
                continue
            prog["count"].value = n
            prog["base"].value = base
            prog["first_step"].value = first
            prog["n_steps"].value = count
            prog.run(-(-n // _GROUP))
        ctx.memory_barrier()
        rgbw = np.frombuffer(mosaic.read(), np.float32).reshape(-1, 4)
        src = np.frombuffer(source.read(), np.int32)
        gl.check("blend_step")
    finally:
        for b in bufs:
            b.release()
    out = {}
    for (fid, plan), (base, _, _) in zip(group, spans):
        h, w = plan.mask.shape
        n = h * w
        out[fid] = _texture(rgbw[base:base + n, :3].reshape(h, w, 3), src[base:base + n].reshape(h, w), plan)
    return out


def blend_facade(gl: GLContext, samples: Sequence[FacadeSample], mask: np.ndarray, settings) -> FacadeTexture:
    """Master + slaves in score order with inverse-distance-weighted buffer zones (module docstring).

    samples : every photo's FacadeSample of the facade (rgba (h, w, 4) uint8, alpha STATUS_*; their
    ``score`` is set, as mosaic_facade does). mask : (h, w) bool polygon texels. settings :
    BakeSettings (texel_size for the score, blend_band_texels = B). Returns a FacadeTexture: rgba
    (h, w, 4) uint8 with alpha 255 where a photo supplied the texel, source (h, w) int32 (photo of
    largest weight, NO_PHOTO where none). Distances and blending on the GPU; for many facades
    ``blend_facades`` batches the GPU work (fewer, larger passes)."""
    return blend_facades(gl, {0: samples}, {0: mask}, settings)[0]


def blend_reference(samples: Sequence[FacadeSample], mask: np.ndarray, settings,
                    distances: DistancesFn = _reference_distances) -> FacadeTexture:
    """numpy twin of ``blend_facade`` (float32, same formulas). ``distances`` : how the distance
    maps are computed (default: the exact ``distance_to_area_reference``; pass the GPU's,
    e.g. ``lambda areas, cap: distance_to_areas(gl, areas, cap)``, to compare the blending alone)."""
    plan = _plan([(samples, mask)], settings, distances)[0]
    band = np.float32(_band(settings))
    h, w = plan.mask.shape
    rgb = np.zeros((h, w, 3), np.float32)
    weight = np.zeros((h, w), np.float32)
    source = np.full((h, w), NO_PHOTO, np.int32)
    one = np.float32(1)
    for st in plan.steps:
        srgb = st.rgba[..., :3].astype(np.float32)
        fill = st.usable & (source == NO_PHOTO)
        if st.d_fill is not None:
            z = st.usable & (source != NO_PHOTO) & (st.d_fill <= band)
            df, dk = st.d_fill[z], st.d_keep[z]
            a = (dk / (df + dk)).astype(np.float32)
            lin = (srgb_to_linear(rgb[z] / np.float32(255)) * (one - a)[:, None]
                   + srgb_to_linear(srgb[z] / np.float32(255)) * a[:, None])
            rgb[z] = np.float32(255) * linear_to_srgb(lin)
            wz = weight[z] * (one - a)
            take = a > wz + np.float32(SOURCE_TIE_MARGIN)
            weight[z] = np.where(take, a, wz)
            source[z] = np.where(take, st.photo, source[z])
        rgb[fill] = srgb[fill]
        weight[fill] = 1
        source[fill] = st.photo
    return _texture(rgb, source, plan)


# --------------------------------------------------------------------------------------------
# Seam quality against the truth of a synthetic scene
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SeamStep:
    """Colour steps across seams (adjacent texel pairs whose source photos differ), luminance in
    8-bit levels (Rec. 709 weights on sRGB-encoded values).

    pairs : seam pairs measured (both texels covered and with a truth face).
    step : mean |dL_bake - dL_truth| over them, dL = L(texel) - L(neighbour): the step the bake adds.
    bake_step, truth_step : mean |dL_bake|, mean |dL_truth| (the latter: the texture's own edges)."""

    pairs: int
    step: float
    bake_step: float
    truth_step: float


def seam_pairs(source: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """source : (h, w) int32 photo per texel (NO_PHOTO none); mask : (h, w) bool.
    Returns (a, b): (n, 2) int64 (row, col) of the two texels of every 4-neighbour pair (right and
    down neighbours) in the polygon, both covered, from different photos."""
    have = (source != NO_PHOTO) & mask
    out_a, out_b = [], []
    for dr, dc in ((0, 1), (1, 0)):
        h, w = source.shape
        s0, s1 = source[: h - dr, : w - dc], source[dr:, dc:]
        sel = have[: h - dr, : w - dc] & have[dr:, dc:] & (s0 != s1)
        r, c = np.nonzero(sel)
        out_a.append(np.stack([r, c], 1))
        out_b.append(np.stack([r + dr, c + dc], 1))
    return np.concatenate(out_a).astype(np.int64), np.concatenate(out_b).astype(np.int64)


def seam_step(result, truth, facade_ids=None) -> SeamStep:
    """The colour step across the seams of ``result`` (pipeline.BakeResult) against ``truth``
    (synth.load_truth), true colours low-passed as in fxtex.evaluate (sigma = 0.5 x max(texel
    size, the facade's mean GSD)), at the centres of both texels of every seam pair."""
    facades = {f.id: f for f in result.facades}
    d_bake, d_true = [], []
    for fid in sorted(result.textures) if facade_ids is None else facade_ids:
        tex = result.textures[fid]
        a, b = seam_pairs(tex.source, tex.mask)
        if not len(a):
            continue
        fa = facades[fid]
        centres = fa.texel_centres()
        pts = np.concatenate([centres[a[:, 0], a[:, 1]], centres[b[:, 0], b[:, 1]]])
        normals = np.broadcast_to(fa.normal, pts.shape)
        gsds = [g for (_, g) in (result.photo_means or {}).get(fid, {}).values() if np.isfinite(g)]
        sigma = 0.5 * max(fa.texel_size, float(np.mean(gsds)) if gsds else fa.texel_size)
        ref = truth.sample_lowpass(pts, normals, sigma) @ _LUMA
        ok = np.isfinite(ref[: len(a)]) & np.isfinite(ref[len(a):])
        lum = tex.rgba[..., :3].astype(np.float64) @ _LUMA
        d_bake.append((lum[a[:, 0], a[:, 1]] - lum[b[:, 0], b[:, 1]])[ok])
        d_true.append((ref[: len(a)] - ref[len(a):])[ok])
    if not d_bake:
        return SeamStep(0, float("nan"), float("nan"), float("nan"))
    db, dt = np.concatenate(d_bake), np.concatenate(d_true)
    return SeamStep(len(db), float(np.abs(db - dt).mean()), float(np.abs(db).mean()), float(np.abs(dt).mean()))
