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

averaged in linear RGB (8-bit sRGB decoded through ``srgb8_linear_table``, mixed; a blended texel
stays linear through later steps and is encoded once at the end). Next to F, a is near 1, next to K
near 0; along a straight border with the slave usable throughout the band, d_K = B + 1 - d_F and a
falls linearly from B / (B + 1) to 1 / (B + 1), so the colour is continuous across the seam: F
(a = 1), Z, K (a = 0). Both distances are capped at B + 1 (distance.py, on the GPU); a Z
texel with no K texel within B + 1 keeps a >= 1/2. Blends accumulate: a texel can lie in the
zones of several slaves, each step mixing into the result of the previous ones.

Source per texel: the photo with the largest weight in the texel's colour. Each step scales every
earlier photo's weight by (1 - a) and gives the slave a, so the source's weight w becomes
w (1 - a) and the slave becomes the source where a > w (1 - a) + SOURCE_TIE_MARGIN (exact ties
keep the earlier photo). With one photo, or B = 0, the result equals ``mosaic_facade``'s exactly.

Everything but the colours follows from the photos' usability masks (what is filled before a step
is the union of the earlier photos' masks), so the distance maps of all steps are computed first
(two batched rounds on windows around each step's fill: distance.distance_to_area_exact in numpy,
the GPU's exact pass bit for bit; jump flooding on the GPU for caps above EXACT_MAX_CAP), master +
fill is copied in numpy, and the GPU pass (shaders/blend_step.glsl) then runs every step of every
facade of a group in one dispatch over the texels of the buffer zones only, a loop per texel, and
hands back finished 8-bit texels: the cost follows the zones, not the facades' texels.
``blend_facades`` does many facades at once (bake() passes groups of whole buildings: two
distance rounds and a dispatch per MAX_BATCH_TEXEL_STEPS); a facade's texture does not depend on
the facades batched with it.
``blend_reference`` is the numpy twin (float32, same formulas).

``seam_pairs`` / ``seam_step`` measure the colour step across seams against a synthetic scene's
truth (used by the tests and benchmarks/seam_quality.py)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np

from ..gl.context import GLContext
from .balance import linear_to_srgb, srgb_to_linear
from .distance import (
    EXACT_MAX_CAP,
    distance_to_area_exact,
    distance_to_area_reference,
    distance_to_areas,
)
from .mosaic import NO_PHOTO, FacadeSample, FacadeTexture, photo_score
from .resample import STATUS_USABLE

#: the slave becomes a texel's source only if its weight exceeds the source's by this much: keeps
#: exact ties (a = w (1 - a), e.g. a = 1/2 over a one-photo texel) on the earlier photo on every GPU
SOURCE_TIE_MARGIN = 1e-4
#: Rec. 709 luminance weights, applied to sRGB-encoded 0..255 values (as fxtex.synth.evaluate)
_LUMA = np.array([0.2126, 0.7152, 0.0722])
_GROUP = 256

#: texel-steps (texels x photos) per group of facades sent to the GPU at once (bounds memory:
#: 4 bytes each, 8 per texel of a blending step's distance window, plus 9 per texel)
MAX_BATCH_TEXEL_STEPS = 1 << 23

#: distances(areas: list of (h, w) bool, cap) -> list of (h, w) float32 texels (distance.py)
DistancesFn = Callable[[list, float], list]


@dataclass
class _Step:
    """One photo's step on one facade. fill : int64 flat indices (row-major, ascending) of F, the
    polygon texels it fills directly. Where the step blends: d_fill, d_keep : float32 texels
    (capped at cap = B + 1) on the windows win_fill, win_keep (row slice, column slice) of the
    facade in which they were computed, and zone : int64 flat indices of Z, the texels it blends
    (already supplied, slave usable, d_fill <= B); all None when the step blends nothing. Outside
    its window each distance is cap (``distances``)."""

    photo: int
    rgba: np.ndarray
    mask: np.ndarray
    fill: np.ndarray
    cap: float = 0.0
    win_fill: tuple | None = None
    d_fill: np.ndarray | None = None
    win_keep: tuple | None = None
    d_keep: np.ndarray | None = None
    zone: np.ndarray | None = None

    @property
    def usable(self) -> np.ndarray:
        """(h, w) bool: the slave is usable there, in the polygon (the whole facade: the twin's)."""
        return (self.rgba[..., 3] == STATUS_USABLE) & self.mask

    def distances(self) -> tuple[np.ndarray, np.ndarray]:
        """(d_fill, d_keep) over the whole facade, (h, w) float32."""
        full = [np.full(self.mask.shape, self.cap, np.float32) for _ in range(2)]
        full[0][self.win_fill] = self.d_fill
        full[1][self.win_keep] = self.d_keep
        return full[0], full[1]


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
    two batched calls: first to each step's F, then to each step's K, each on a window: d_F on F's
    bounding box grown by B (Z, the only place d_F is read, is within B of F, and all of F is in
    the window), d_K on Z's bounding box grown by B + 1 (d_K is read in Z only, and a K texel
    farther than that from Z only meets the cap). Small windows: the distance passes cost by area,
    most per texel far from the area. The maps are kept on their windows only."""
    band = _band(settings)
    cap = float(band + 1)
    plans, jobs = [], []  # jobs: (step, window, fill, overlap, outer window, filled before on it)
    for samples, mask in facades:
        mask = np.asarray(mask, bool)
        if mask.ndim != 2:
            raise ValueError(f"mask: expected (h, w) bool, got shape {mask.shape}")
        h, w = mask.shape
        ranked = _rank(samples, settings.texel_size)
        plan = _Plan(mask, ranked, [])
        for s in ranked:
            if s.rgba.shape != (h, w, 4) or s.rgba.dtype != np.uint8:
                raise ValueError(f"photo {s.photo}: rgba must be ({h}, {w}, 4) uint8, got {s.rgba.shape} {s.rgba.dtype}")
        # Each step reads its photo's alpha only at the polygon texels still open (not filled by an
        # earlier photo) and on its windows: the cost follows what is left to fill, not the stack.
        # Once every polygon texel is filled a later photo fills nothing, so it blends nothing.
        open_ = np.flatnonzero(mask)
        n_polygon = open_.size
        filled = np.zeros((h, w), bool)
        for s in ranked:
            if not open_.size:
                break
            got = (_texels32(s.rgba)[open_] >> np.uint32(24)) == STATUS_USABLE
            fill = open_[got]
            if not fill.size:
                continue  # fills nothing: no buffer zone either
            step = _Step(s.photo, s.rgba, mask, fill, cap)
            plan.steps.append(step)
            if band > 0 and open_.size < n_polygon:   # something was filled before
                rows, cols = fill // w, fill % w
                r0, r1, c0, c1 = int(rows[0]), int(rows[-1]), int(cols.min()), int(cols.max())
                win = _grown(r0, r1, c0, c1, band, h, w)
                # what was filled before, on the window that holds any d_K window (Z's box + B + 1)
                outer = _grown(r0, r1, c0, c1, 2 * band + 1, h, w)
                rel = _relative(win, outer)
                before = filled[outer].copy()
                overlap = ((s.rgba[win][..., 3] == STATUS_USABLE) & mask[win]) & before[rel]
                if overlap.any():
                    f = np.zeros(overlap.shape, bool)
                    f[rows - win[0].start, cols - win[1].start] = True
                    jobs.append((step, win, f, overlap, outer, before))
            filled.ravel()[fill] = True
            open_ = open_[~got]
        plans.append(plan)
    if jobs:
        d_fill = distances([j[2] for j in jobs], cap)
        keep = []  # (job, window of d_K, K on it, Z's flat indices)
        for k, ((step, win, _, overlap, outer, before), df) in enumerate(zip(jobs, d_fill)):
            z = overlap & (df <= band)
            zr, zc = np.flatnonzero(z.any(axis=1)), np.flatnonzero(z.any(axis=0))
            if not zr.size:
                continue
            h, w = step.mask.shape
            r0, c0 = win[0].start, win[1].start
            wk = _grown(r0 + zr[0], r0 + zr[-1], c0 + zc[0], c0 + zc[-1], band + 1, h, w)
            # Z and K on the outer window (coordinates relative to it)
            zone = np.zeros(before.shape, bool)
            zone[_relative(win, outer)] = z
            rk = _relative(wk, outer)
            zy, zx = np.nonzero(z)
            keep.append((k, wk, before[rk] & ~zone[rk], (zy + r0) * w + zx + c0))
        d_keep = distances([area for _, _, area, _ in keep], cap)
        for (k, wk, _, zone), dk in zip(keep, d_keep):
            step = jobs[k][0]
            step.win_fill, step.d_fill, step.win_keep, step.d_keep = jobs[k][1], d_fill[k], wk, dk
            step.zone = zone.astype(np.int64)
    return plans


def _relative(inner: tuple, outer: tuple) -> tuple:
    """The window ``inner`` (row slice, column slice) in the coordinates of ``outer``, which holds it."""
    return np.s_[inner[0].start - outer[0].start:inner[0].stop - outer[0].start,
                 inner[1].start - outer[1].start:inner[1].stop - outer[1].start]


def srgb8_linear_table() -> np.ndarray:
    """(256,) float32: balance.srgb_to_linear of every 8-bit value / 255. Both executors decode the
    photos' 8-bit colours through it (the GPU: a lookup, not a pow per channel)."""
    return srgb_to_linear(np.arange(256, dtype=np.float32) / np.float32(255))


def _grown(r0: int, r1: int, c0: int, c1: int, g: int, h: int, w: int) -> tuple:
    """The window (row slice, column slice) of rows r0..r1 and columns c0..c1 grown by g, clipped."""
    return np.s_[max(r0 - g, 0):min(r1 + g + 1, h), max(c0 - g, 0):min(c1 + g + 1, w)]


def _texture(rgb: np.ndarray, source: np.ndarray, plan: _Plan) -> FacadeTexture:
    """rgb : (h, w, 3) float32 sRGB 0..255 -> FacadeTexture (rounded; alpha 255 where supplied)."""
    h, w = plan.mask.shape
    rgba = np.zeros((h, w, 4), np.uint8)
    have = source != NO_PHOTO
    rgba[..., :3] = np.where(have[..., None], np.clip(np.floor(rgb + np.float32(0.5)), 0, 255), 0)
    rgba[..., 3] = np.where(have, 255, 0)
    return _facade_texture(rgba, source.astype(np.int32), plan)


def _facade_texture(rgba: np.ndarray, source: np.ndarray, plan: _Plan) -> FacadeTexture:
    return FacadeTexture(rgba, source, plan.mask, [s.photo for s in plan.ranked], [s.score for s in plan.ranked])


def _bake_distances(gl: GLContext) -> DistancesFn:
    """The distances the bake uses: exact in numpy for the small caps (distance_to_area_exact: the
    GPU's exact pass bit for bit, about half its CPU time on llvmpipe for the blend's windows), the
    GPU's jump flooding above EXACT_MAX_CAP."""
    def distances(areas, cap):
        if cap <= EXACT_MAX_CAP:
            return [distance_to_area_exact(a, cap) for a in areas]
        return distance_to_areas(gl, areas, cap) if areas else []
    return distances


def _reference_distances(areas, cap):
    return [distance_to_area_reference(a, cap) for a in areas]


def blend_facades(gl: GLContext, samples: Mapping[int, Sequence[FacadeSample]],
                  masks: Mapping[int, np.ndarray] | Sequence[np.ndarray], settings) -> dict[int, FacadeTexture]:
    """``blend_facade`` of every facade of ``samples`` ({facade id: [FacadeSample]}; masks[facade id]
    (h, w) bool), batched: two distance passes for the whole set and one dispatch per group of
    facades (MAX_BATCH_TEXEL_STEPS). A facade's texture does not depend on the facades batched
    with it. Returns {facade id: FacadeTexture}.

    Cost in proportion to the buffer zones: master + fill is copied in numpy (each step's F), and
    only the texels of the zones (the union of the steps' Z) go to the GPU, with each step's colour
    at those texels; everywhere else the GPU pass would give the direct fill's colour unchanged."""
    ids = sorted(samples)
    plans = _plan([(samples[f], masks[f]) for f in ids], settings, _bake_distances(gl))
    out: dict[int, FacadeTexture] = {}
    group: list[tuple[int, _Plan, np.ndarray]] = []
    size = 0
    for fid, plan in zip(ids, plans):
        out[fid] = _direct_fill(plan)
        zones = [st.zone for st in plan.steps if st.zone is not None]
        if not zones:
            continue
        zone = np.unique(np.concatenate(zones))
        n = zone.size * len(plan.steps)
        if group and size + n > MAX_BATCH_TEXEL_STEPS:
            _run_gpu(gl, group, _band(settings), out)
            group, size = [], 0
        group.append((fid, plan, zone))
        size += n
    if group:
        _run_gpu(gl, group, _band(settings), out)
    return out


def _texels32(rgba: np.ndarray) -> np.ndarray:
    """(h * w,) little-endian uint32 per texel of an (h, w, 4) uint8 array (alpha in the top byte):
    a view when rgba is contiguous (then writes go through), else a copy. One element a texel
    makes the gathers and scatters of texels cheap."""
    return np.ascontiguousarray(rgba).view("<u4").reshape(-1)


def _direct_fill(plan: _Plan) -> FacadeTexture:
    """Master + fill: each step's F takes its photo's RGBA (alpha STATUS_USABLE = 255) and source;
    0 and NO_PHOTO where no photo supplied the texel (the GPU pass's values off the zones)."""
    h, w = plan.mask.shape
    rgba = np.zeros((h, w, 4), np.uint8)
    source = np.full((h, w), NO_PHOTO, np.int32)
    flat, src = _texels32(rgba), source.reshape(-1)
    for st in plan.steps:
        flat[st.fill] = _texels32(st.rgba)[st.fill]
        src[st.fill] = st.photo
    return _facade_texture(rgba, source, plan)


def _run_gpu(gl: GLContext, group: list[tuple[int, _Plan, np.ndarray]], band: int,
             out: dict[int, FacadeTexture]) -> None:
    """The zone texels of a group of facades: one upload, one dispatch (shaders/blend_step.glsl:
    an invocation per zone texel), one read-back of the finished 8-bit texels and their sources,
    written into out[facade id] (its direct fill). group : (facade id, plan, zone texels (flat,
    ascending)). Each step's slave colours are uploaded at the zone texels only."""
    n_zone = np.array([zone.size for _, _, zone in group], np.int64)
    z_off = np.concatenate([[0], np.cumsum(n_zone)]).astype(np.int64)
    n_entries = int(z_off[-1])
    n_steps = sum(len(plan.steps) for _, plan, _ in group)
    blending = [st for _, plan, _ in group for st in plan.steps if st.d_fill is not None]
    d_fill = np.empty(sum(st.d_fill.size for st in blending), np.float32)
    d_keep = np.empty(sum(st.d_keep.size for st in blending), np.float32)
    slave = np.empty(int((n_zone * [len(plan.steps) for _, plan, _ in group]).sum()), np.uint32)
    # (photo, slave offset, d_fill offset or -1, d_keep offset), d_fill's window, d_keep's (x, y, w, h)
    steps = np.zeros((n_steps, 3, 4), np.int32)
    facades = np.zeros((len(group), 4), np.int32)  # (first step, steps, width, -)
    entries = np.zeros((n_entries, 4), np.int32)   # (facade, texel in the facade, entry in the facade, -)
    n_slave = n_f = n_k = k = 0
    for i, (_, plan, zone) in enumerate(group):
        w = plan.mask.shape[1]
        nz = zone.size
        facades[i] = (k, len(plan.steps), w, 0)
        entries[z_off[i]:z_off[i + 1], 0] = i
        entries[z_off[i]:z_off[i + 1], 1] = zone
        entries[z_off[i]:z_off[i + 1], 2] = np.arange(nz)
        for st in plan.steps:
            # the raw samples at the zone texels: the shader takes alpha STATUS_USABLE as usable
            slave[n_slave:n_slave + nz] = _texels32(st.rgba)[zone]
            if st.d_fill is None:
                steps[k, 0] = (st.photo, n_slave, -1, -1)
            else:
                (fh, fw), (kh, kw) = st.d_fill.shape, st.d_keep.shape
                d_fill[n_f:n_f + fh * fw] = st.d_fill.ravel()
                d_keep[n_k:n_k + kh * kw] = st.d_keep.ravel()
                steps[k] = [(st.photo, n_slave, n_f, n_k), (st.win_fill[1].start, st.win_fill[0].start, fw, fh),
                            (st.win_keep[1].start, st.win_keep[0].start, kw, kh)]
                n_f, n_k = n_f + fh * fw, n_k + kh * kw
            n_slave += nz
            k += 1
    n_wg = -(-n_entries // _GROUP)
    gx = min(n_wg, 1 << 15)
    prog = gl.program("blend_step")
    with gl.buffers() as bufs:
        def buf(data=None, reserve=0):
            return bufs.new(data) if data is not None and data.nbytes else bufs.new(reserve=max(reserve, 16))

        texels = buf(reserve=4 * n_entries)
        source = buf(reserve=4 * n_entries)
        # bindings 0..7, in the order of blend_step.glsl
        for b, x in enumerate([texels, source, buf(slave), buf(d_fill), buf(d_keep), buf(steps), buf(facades),
                               buf(entries)]):
            x.bind_to_storage_buffer(b)
        prog["srgb_linear"].write(srgb8_linear_table().tobytes())
        prog["band"].value = float(band)
        prog["tie"].value = SOURCE_TIE_MARGIN
        prog["n_entries"].value = n_entries
        prog.run(gx, -(-n_wg // gx))
        gl.ctx.memory_barrier()
        rgba = np.frombuffer(texels.read(), "<u4")
        src = np.frombuffer(source.read(), np.int32)
        gl.check("blend_step")
    for i, (fid, _, zone) in enumerate(group):
        tex = out[fid]
        _texels32(tex.rgba)[zone] = rgba[z_off[i]:z_off[i + 1]]
        tex.source.reshape(-1)[zone] = src[z_off[i]:z_off[i + 1]]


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
    rgb = np.zeros((h, w, 3), np.float32)     # sRGB 0..255 where not blended (a photo's 8-bit colour)
    lin = np.zeros((h, w, 3), np.float32)     # linear RGB where blended
    blended = np.zeros((h, w), bool)
    weight = np.zeros((h, w), np.float32)
    source = np.full((h, w), NO_PHOTO, np.int32)
    one = np.float32(1)
    table = srgb8_linear_table()
    for st in plan.steps:
        s8 = st.rgba[..., :3]
        fill = st.usable & (source == NO_PHOTO)
        if st.d_fill is not None:
            d_fill, d_keep = st.distances()
            z = st.usable & (source != NO_PHOTO) & (d_fill <= band)
            df, dk = d_fill[z], d_keep[z]
            a = (dk / (df + dk)).astype(np.float32)
            cur = np.where(blended[z][:, None], lin[z], table[rgb[z].astype(np.intp)])
            lin[z] = cur * (one - a)[:, None] + table[s8[z]] * a[:, None]
            blended[z] = True
            wz = weight[z] * (one - a)
            take = a > wz + np.float32(SOURCE_TIE_MARGIN)
            weight[z] = np.where(take, a, wz)
            source[z] = np.where(take, st.photo, source[z])
        rgb[fill] = s8[fill]
        weight[fill] = 1
        source[fill] = st.photo
    rgb[blended] = np.float32(255) * linear_to_srgb(lin[blended])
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
    (synth.load_truth), true colours low-passed as in fxtex.synth.evaluate (sigma = 0.5 x max(texel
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
