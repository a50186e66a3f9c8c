"""What the delivered model shows where no photo supplied a texel (issue 15): the hole policies,
applied to one facade's texture (its RGBA, which texels a photo supplied, its polygon mask), numpy.

    fill      nothing is done here: the atlas's pull-push (atlas.fill_chart) gives every hole a
              smooth blend of the nearest seen colours and alpha stays 0 (the bake before issue 15,
              byte for byte)
    colour    one flat colour per facade: the mean of its seen texels in linear RGB (or a given
              sRGB colour); alpha 255, so the model is opaque and the colour says "not seen"
    mask      holes stay alpha 0 and the texels outside the polygon get alpha 255 (RGB by pull-push),
              so a viewer's alpha test (glTF alphaMode MASK, OBJ map_d) cuts out exactly the holes,
              never a facade's edge
    complete  copied from the facade's own seen parts (``complete_facade``): storeys and window
              columns repeat, so the vertical and horizontal periods of the seen texels are found by
              masked, normalised autocorrelation and whole cells of that lattice are copied from
              seen ones; with no such lattice, fine detail that repeats along one axis or both at
              short whole-texel steps (tile rows of 2-3 texels, found on the texels minus their
              local mean) is added, as the shrunk mean of its whole-step copies, to a membrane
              (Laplace) fill of the local colour; with neither, the dominant 2-D self-similarity
              offsets (an exemplar method: He & Sun, "Statistics of patch offsets for image
              completion", 2012) copy texels; what none reaches is membrane filled. Alpha 255.

Per texel, the policy's content is a CONTENT_* code and the reason a polygon texel is unseen a
REASON_* code (``unseen_reasons``); the quality layer (fxtex.output.quality) stores both."""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from .atlas import EMPTY_CHART_RGB, fill_chart
from .mosaic import NO_PHOTO, FacadeTexture
from .resample import STATUS_REJECTED, STATUS_TRIMMED

#: how each texel's RGB came about (quality layer, high byte of A)
CONTENT_PHOTO = 0       # a photo supplied it (or: outside the polygon, nothing to deliver)
CONTENT_FILL = 1        # pull-push of the seen colours (fill; complete: the membrane fill its copies do not reach)
CONTENT_COLOUR = 2      # the facade's flat colour (colour)
CONTENT_COMPLETED = 3   # copied from a seen texel of the facade's repeated structure (complete)
CONTENT_HOLE = 4        # transparent in a viewer (mask)

#: why a texel shows what it shows (quality layer, low byte of A)
REASON_OUTSIDE = 0      # outside the facade polygon (the chart's rectangle around it)
REASON_SEEN = 1         # a photo supplied it
REASON_TRIMMED = 2      # unseen: a photo's texel there was removed by NCC border trimming
REASON_OCCLUDER = 3     # unseen: a photo's texel there was rejected as an unmodelled occluder
REASON_UNSEEN = 4       # unseen: hidden by the model, off every frame or too grazing in every photo

#: sample statuses (resample STATUS_*) that mean "rejected as an unmodelled occluder"
OCCLUDER_STATUSES = (STATUS_REJECTED,)

# complete: period search and copying
#: shortest period looked for, texels (below it, autocorrelation only measures smoothness)
MIN_PERIOD = 4
#: a period needs a normalised autocorrelation peak of at least this (copying a texel from a
#: shift of correlation r errs by 2 (1 - r) of the variance; the mean colour by 1: copies pay
#: from r > 0.5 on, and the pull-push near a hole's edge does better than the mean) ...
MIN_NCC = 0.6
#: ... that rises at least this much above the lowest correlation at shorter shifts (a real
#: repeat, not the slow decay of a smooth wall)
MIN_DIP = 0.2
#: the shortest peak within this share of the best is taken (the fundamental, not a multiple)
PEAK_SHARE = 0.9
#: a shift counts only where at least this share of the seen texels overlap seen ones
MIN_OVERLAP = 0.2
#: a period (or 2-D offset) must fit this many times into the texture's extent along its axis:
#: fewer repeats are as often a stain or a dormer as structure (benchmarks/holes.py: roofs)
MIN_REPEATS = 3.0
#: lattice steps tried per axis (copies come from at most this many periods away)
MAX_STEPS = 8
#: a vertical step costs this much more than a horizontal one of the same length: ground floors
#: and attics differ from the storeys between them more often than window columns differ
VERTICAL_COST = 1.5
#: the 2-D offset search works on a grid of at most this many texels a side (block means)
OFFSET_GRID = 256
#: 2-D offsets kept (strongest first), and the correlation they need: the fallback copies
#: texels with no repeat along the axes to guide it, so only a near-exact repeat is worth it
#: (benchmarks/holes.py: at 0.6 it made roofs worse than the pull-push it replaces)
MAX_OFFSETS = 8
OFFSET_MIN_NCC = 0.8
#: fine detail with no lattice (``residual_period``, ``periodic_detail``): the detail is the
#: texels minus their RESIDUAL_SIGMA (texels) Gaussian mean; a step from RESIDUAL_MIN_STEP
#: texels with a correlation of at least RESIDUAL_MIN_NCC (benchmarks/holes.py: 0.45 and 0.55
#: win fewer facades); copies from up to RESIDUAL_COPIES steps on each side
RESIDUAL_SIGMA = 2.0
RESIDUAL_MIN_STEP = 2
RESIDUAL_MIN_NCC = 0.35
RESIDUAL_COPIES = 6
#: ... and the Wiener factor scaled by this: the correlation is the best of many shifts, so it
#: overstates what a copy predicts (benchmarks/holes.py: 0.5 and 1 win fewer facades)
RESIDUAL_TRUST = 0.75
#: the membrane fill of what no copy reaches (``harmonic_fill``): screening towards the
#: pull-push (per texel, against 4 for the neighbours), conjugate-gradient steps at most, the
#: RMS residual (sRGB levels) it stops at, and above how many unknowns it starts from its own
#: solution on 2 x 2 blocks
HARMONIC_SCREEN = 1e-3
HARMONIC_ITERATIONS = 200
HARMONIC_TOL = 0.02
HARMONIC_COARSE = 1024


@dataclass
class HoleFill:
    """A facade's texture under a hole policy.

    rgba : (h, w, 4) uint8, the texture to lay on the atlas (atlas.build_pages pull-push fills its
    alpha-0 texels' RGB). content : (h, w) uint8 CONTENT_* per texel. holes : polygon texels no
    photo supplied. filled : of them, those given the policy's content (all of them for fill,
    colour and complete, none for mask). completed : of them, those complete copied from the
    facade's structure (0 for the other policies)."""

    rgba: np.ndarray
    content: np.ndarray
    holes: int
    filled: int
    completed: int


def apply_policy(rgba: np.ndarray, mask: np.ndarray, policy: str, colour: str | Sequence[int] = "") -> HoleFill:
    """One facade's texture under ``policy`` (settings.HOLE_POLICIES).

    rgba : (h, w, 4) uint8, alpha > 0 where a photo supplied the texel (FacadeTexture.rgba).
    mask : (h, w) bool polygon texels. colour : for "colour", "R,G,B" / (r, g, b) sRGB 0-255, or
    empty for the mean of the seen texels. The input is not modified."""
    seen = rgba[..., 3] > 0
    holes = mask & ~seen
    n = int(holes.sum())
    content = np.zeros(mask.shape, np.uint8)
    if policy == "fill":
        content[holes] = CONTENT_FILL
        return HoleFill(rgba, content, n, n, 0)
    out = np.array(rgba, copy=True)
    if policy == "colour":
        rgb = _parse_rgb(colour)
        out[holes, :3] = rgb if rgb is not None else mean_colour(rgba[..., :3], seen)
        out[holes, 3] = 255
        content[holes] = CONTENT_COLOUR
        return HoleFill(out, content, n, n, 0)
    if policy == "mask":
        outside = ~mask & ~seen
        if outside.any():
            out[outside, :3] = fill_chart(rgba)[outside]
            out[outside, 3] = 255
        content[holes] = CONTENT_HOLE
        return HoleFill(out, content, n, 0, 0)
    if policy == "complete":
        rgb, copied = complete_facade(rgba[..., :3], seen & mask, mask)
        out[holes, :3] = rgb[holes]
        out[holes, 3] = 255
        content[holes] = CONTENT_FILL
        content[copied] = CONTENT_COMPLETED
        return HoleFill(out, content, n, n, int(copied.sum()))
    raise ValueError(f"policy: expected one of fill, colour, mask, complete, got {policy!r}")


def deliver(tex: FacadeTexture, statuses: Sequence[np.ndarray], policy: str, colour: str = "") -> FacadeTexture:
    """``tex`` (the mosaic's) under the hole policy: a new FacadeTexture with the delivered rgba,
    the per-texel content and reason codes and the hole counts (source, mask, ranking as they were).
    statuses : the kept samples' status arrays (``unseen_reasons``)."""
    done = apply_policy(tex.rgba, tex.mask, policy, colour)
    reason = unseen_reasons(statuses, tex.mask, tex.source != NO_PHOTO)
    return replace(tex, rgba=done.rgba, content=done.content, reason=reason, hole_texels=done.holes,
                   filled_texels=done.filled, completed_texels=done.completed)


def _parse_rgb(colour) -> tuple[int, int, int] | None:
    if isinstance(colour, str):
        if not colour.strip():
            return None
        colour = colour.split(",")
    r, g, b = (int(c) for c in colour)
    return r, g, b


def _srgb_to_linear(c: np.ndarray) -> np.ndarray:
    c = c / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _linear_to_srgb(c: np.ndarray) -> np.ndarray:
    c = np.clip(c, 0.0, 1.0)
    return 255.0 * np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def mean_colour(rgb: np.ndarray, seen: np.ndarray) -> tuple[int, int, int]:
    """sRGB 0-255 of the mean of the ``seen`` texels in linear RGB (what the facade looks like from
    afar); atlas.EMPTY_CHART_RGB when none is seen."""
    if not seen.any():
        return EMPTY_CHART_RGB
    lin = _srgb_to_linear(rgb[seen].astype(np.float64)).mean(axis=0)
    r, g, b = np.clip(np.rint(_linear_to_srgb(lin)), 0, 255).astype(int).tolist()
    return r, g, b


def unseen_reasons(statuses: Sequence[np.ndarray], mask: np.ndarray, seen: np.ndarray) -> np.ndarray:
    """(h, w) uint8 REASON_* per texel: outside the polygon, seen, or why no photo supplied it.

    statuses : each kept photo's sample status per texel (FacadeSample.rgba[..., 3], resample
    STATUS_*). A rejection as an occluder (OCCLUDER_STATUSES) in any photo wins over trimming,
    trimming over the rest (hidden by the model, off the frame, grazing, or no photo kept). The
    statuses are read at the unseen polygon texels only (a facade's holes, not its whole stack)."""
    reason = np.where(mask, np.where(seen, REASON_SEEN, REASON_UNSEEN), REASON_OUTSIDE).astype(np.uint8)
    unseen = np.flatnonzero(mask & ~seen)
    if unseen.size and len(statuses):
        trimmed = np.zeros(unseen.size, bool)
        occluder = np.zeros(unseen.size, bool)
        for st in statuses:
            at = np.asarray(st).reshape(-1)[unseen]     # a view of rgba[..., 3] flattens without a copy
            trimmed |= at == STATUS_TRIMMED
            for code in OCCLUDER_STATUSES:
                occluder |= at == code
        reason.reshape(-1)[unseen] = np.where(occluder, REASON_OCCLUDER,
                                              np.where(trimmed, REASON_TRIMMED, REASON_UNSEEN))
    return reason


# --------------------------------------------------------------------------- complete


def masked_autocorrelation(f: np.ndarray, valid: np.ndarray, axis: int) -> tuple[np.ndarray, np.ndarray]:
    """Normalised autocorrelation of ``f`` over the ``valid`` texels along one axis.

    f : (h, w) float64; valid : (h, w) bool. For every shift d >= 0 along ``axis`` (0: rows, i.e.
    vertical; 1: columns), over the pairs of texels (p, p + d) that are both valid: the Pearson
    correlation of f(p) and f(p + d) (each side's own mean and variance; Padfield, "Masked object
    registration in the Fourier domain", 2012) and the number of such pairs. Returns (ncc, pairs),
    each of length f.shape[axis]; ncc is NaN where fewer than 2 pairs or no variance."""
    m = valid.astype(np.float64)
    if axis == 1:
        f, m = f.T, m.T
    n_len = f.shape[0]
    nfft = 1 << int(2 * n_len - 1).bit_length()
    mf = m * f

    def spec(x):
        return np.fft.rfft(x, n=nfft, axis=0)

    M, MF, MF2 = spec(m), spec(mf), spec(mf * f)

    def corr(A, B):     # sum over the other axis of sum_p a(p) b(p + d), for d = 0 .. n_len - 1
        return np.fft.irfft((np.conj(A) * B).sum(axis=1), n=nfft)[:n_len]

    n = np.rint(corr(M, M))
    s1, s2 = corr(MF, M), corr(M, MF)
    q1, q2 = corr(MF2, M), corr(M, MF2)
    a = corr(MF, MF)
    with np.errstate(divide="ignore", invalid="ignore"):
        num = a - s1 * s2 / n
        den = np.sqrt(np.maximum(q1 - s1 * s1 / n, 0) * np.maximum(q2 - s2 * s2 / n, 0))
        ncc = np.where((n >= 2) & (den > 1e-9 * np.maximum(n, 1)), num / den, np.nan)
    return np.clip(ncc, -1.0, 1.0), n


def find_period(ncc: np.ndarray, pairs: np.ndarray) -> tuple[float, float] | None:
    """(period in texels, its correlation) from ``masked_autocorrelation``'s output, or None.

    A period is a local maximum of the correlation at a shift >= MIN_PERIOD with >= MIN_NCC, at
    least MIN_DIP above the lowest correlation at shorter shifts and overlapping >= MIN_OVERLAP of
    the valid texels; of those within PEAK_SHARE of the best, the shortest (the fundamental),
    refined to a fraction of a texel by a parabola through its neighbours."""
    n0 = pairs[0] if len(pairs) else 0
    if len(ncc) < 2 * MIN_PERIOD + 1 or n0 <= 0:
        return None
    ok = (pairs >= max(MIN_OVERLAP * n0, 16)) & np.isfinite(ncc)
    c = np.where(ok, ncc, -np.inf)
    low = np.minimum.accumulate(np.where(np.isfinite(ncc), ncc, np.inf))      # lowest at shifts <= d
    d = np.arange(1, len(c) - 1)
    peak = ((c[d] >= c[d - 1]) & (c[d] >= c[d + 1]) & (c[d] >= MIN_NCC) & (d >= MIN_PERIOD)
            & (c[d] - low[d - 1] >= MIN_DIP))
    idx = d[peak]
    if not len(idx):
        return None
    best = c[idx].max()
    d0 = int(idx[c[idx] >= PEAK_SHARE * best][0])
    if d0 * MIN_REPEATS > len(ncc):
        return None
    y0, y1, y2 = c[d0 - 1], c[d0], c[d0 + 1]
    shift = 0.0
    if np.isfinite(y0) and np.isfinite(y2) and (y0 - 2 * y1 + y2) < 0:
        shift = float(np.clip(0.5 * (y0 - y2) / (y0 - 2 * y1 + y2), -0.5, 0.5))
    return d0 + shift, float(y1)


def facade_periods(rgb: np.ndarray, valid: np.ndarray) -> tuple[float | None, float | None]:
    """(vertical, horizontal) period in texels of the ``valid`` texels' luminance (None: none found)."""
    f = _luminance(rgb, valid)
    out = []
    for axis in (0, 1):
        found = find_period(*masked_autocorrelation(f, valid, axis))
        out.append(found[0] if found else None)
    return out[0], out[1]


def _luminance(rgb: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """Luminance (Rec. 709 weights on the sRGB values), standardised over the valid texels (keeps
    the FFT sums small)."""
    f = rgb[..., :3].astype(np.float64) @ np.array([0.2126, 0.7152, 0.0722])
    if valid.any():
        v = f[valid]
        f = (f - v.mean()) / max(float(v.std()), 1e-6)
    return np.where(valid, f, 0.0)


def _lattice_offsets(py: float | None, px: float | None, h: int, w: int) -> list[tuple[int, int]]:
    """(dy, dx) texel offsets of the period lattice, cheapest first (VERTICAL_COST), none (0, 0)."""
    ky = range(-MAX_STEPS, MAX_STEPS + 1) if py else [0]
    kx = range(-MAX_STEPS, MAX_STEPS + 1) if px else [0]
    cand = []
    for a in ky:
        for b in kx:
            dy, dx = round(a * py) if py else 0, round(b * px) if px else 0
            if (dy, dx) == (0, 0) or abs(dy) >= h or abs(dx) >= w:
                continue
            cand.append((VERTICAL_COST * abs(dy) + abs(dx), abs(a), a, b, dy, dx))
    cand.sort()
    return [(dy, dx) for *_, dy, dx in cand]


def _copy(rgb: np.ndarray, src_ok: np.ndarray, need: np.ndarray, offsets, cells: np.ndarray | None) -> np.ndarray:
    """Fill ``need`` texels of ``rgb`` (in place) from texel + offset where ``src_ok`` there, the
    offsets in order (each texel takes the first that works). With ``cells`` ((h, w) int cell id),
    a cell's needed texels are copied only all together, from one offset (whole repeated cells).
    Returns the texels filled."""
    h, w = need.shape
    ys, xs = np.nonzero(need)          # the texels still to fill (shrinks as offsets fill them)
    done = np.zeros(need.shape, bool)
    if cells is not None:
        cell = cells[ys, xs]
        n_cells = int(cells.max()) + 1
    for dy, dx in offsets:
        if not len(ys):
            break
        sy, sx = ys + dy, xs + dx
        ok = (sy >= 0) & (sy < h) & (sx >= 0) & (sx < w)
        ok[ok] = src_ok[sy[ok], sx[ok]]
        if cells is not None:
            want = np.bincount(cell, minlength=n_cells)
            got = np.bincount(cell[ok], minlength=n_cells)
            ok &= (got == want)[cell]
        if not ok.any():
            continue
        rgb[ys[ok], xs[ok]] = rgb[sy[ok], sx[ok]]
        done[ys[ok], xs[ok]] = True
        keep = ~ok
        ys, xs = ys[keep], xs[keep]
        if cells is not None:
            cell = cell[keep]
    return done


def dominant_offsets(rgb: np.ndarray, valid: np.ndarray) -> list[tuple[int, int]]:
    """The 2-D offsets (dy, dx) texels at which the ``valid`` texels repeat best, strongest first
    (at most MAX_OFFSETS, each a local maximum of the masked normalised autocorrelation with
    >= OFFSET_MIN_NCC, >= MIN_OVERLAP overlap and >= 2 MIN_PERIOD long), on block means of at most
    OFFSET_GRID texels a side (a block counts when all its texels are valid)."""
    h, w = valid.shape
    s = max(1, -(-max(h, w) // OFFSET_GRID))
    hh, ww = -(-h // s), -(-w // s)
    f = np.zeros((hh * s, ww * s))
    m = np.zeros((hh * s, ww * s), bool)
    f[:h, :w] = _luminance(rgb, valid)
    m[:h, :w] = valid
    f = f.reshape(hh, s, ww, s).mean(axis=(1, 3))
    m = m.reshape(hh, s, ww, s).all(axis=(1, 3))
    if m.sum() < 16:
        return []
    shape = (1 << int(2 * hh - 1).bit_length(), 1 << int(2 * ww - 1).bit_length())
    mm = m.astype(np.float64)
    mf = mm * f
    M, MF, MF2 = (np.fft.rfft2(x, s=shape) for x in (mm, mf, mf * f))

    def corr(A, B):
        return np.fft.irfft2(np.conj(A) * B, s=shape)

    n = np.rint(corr(M, M))
    s1, s2, q1, q2, a = corr(MF, M), corr(M, MF), corr(MF2, M), corr(M, MF2), corr(MF, MF)
    with np.errstate(divide="ignore", invalid="ignore"):
        den = np.sqrt(np.maximum(q1 - s1 * s1 / n, 0) * np.maximum(q2 - s2 * s2 / n, 0))
        ncc = np.where((n >= max(MIN_OVERLAP * n[0, 0], 16)) & (den > 1e-9), (a - s1 * s2 / n) / den, -np.inf)
    dy = np.fft.fftfreq(shape[0], 1.0 / shape[0]).astype(int)[:, None]
    dx = np.fft.fftfreq(shape[1], 1.0 / shape[1]).astype(int)[None, :]
    far = np.maximum(np.abs(dy), np.abs(dx)) * s >= 2 * MIN_PERIOD
    nb = np.stack([np.roll(ncc, (i, j), axis=(0, 1)) for i in (-1, 0, 1) for j in (-1, 0, 1) if (i, j) != (0, 0)])
    repeats = (np.abs(dy) * s * MIN_REPEATS <= h) & (np.abs(dx) * s * MIN_REPEATS <= w)
    peak = far & repeats & (ncc >= OFFSET_MIN_NCC) & (ncc >= nb.max(axis=0))
    iy, ix = np.nonzero(peak)
    order = np.lexsort((ix, iy, -ncc[iy, ix]))[:MAX_OFFSETS]
    return [(int(dy[iy[k], 0]) * s, int(dx[0, ix[k]]) * s) for k in order]


def complete_facade(rgb: np.ndarray, seen: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unseen polygon texels of one facade filled from its seen ones (policy "complete").

    rgb : (h, w, 3) uint8; seen : (h, w) bool texels a photo supplied (inside ``mask``); mask :
    (h, w) bool polygon texels. In order, each texel taking the first that reaches it:
    1. the period lattice (``facade_periods``: vertical storeys, horizontal window columns): whole
       cells (one period by one period) copied from the nearest cell (VERTICAL_COST) whose texels
       at the same place are all seen, then single texels from the nearest seen lattice copy;
    2. with no lattice: the fine detail's repeats along either axis (``residual_period``, steps
       from 2 texels) added to the membrane fill as the shrunk mean of their copies
       (``periodic_detail``: mean colour from the fill, detail from the repeats);
    3. with neither: the dominant 2-D offsets (``dominant_offsets``);
    4. the membrane fill (``harmonic_fill``, started from the pull-push) of the seen and copied
       texels for the rest.
    Copies come only from seen texels. Returns ((h, w, 3) uint8, (h, w) bool copied in 1 to 3)."""
    out = np.array(rgb[..., :3], dtype=np.uint8, copy=True)
    need = mask & ~seen
    copied = np.zeros(mask.shape, bool)
    if not need.any() or not seen.any():
        if need.any():
            out[need] = EMPTY_CHART_RGB
        return out, copied
    h, w = mask.shape
    py, px = facade_periods(rgb, seen)
    if py or px:
        offsets = _lattice_offsets(py, px, h, w)
        cy = max(1, round(py)) if py else h
        cx = max(1, round(px)) if px else w
        cells = (np.arange(h)[:, None] // cy) * (-(-w // cx)) + np.arange(w)[None, :] // cx
        copied |= _copy(out, seen, need, offsets, cells)
        copied |= _copy(out, seen, need & ~copied, offsets, None)
    detail = []
    if not (py or px):
        detail = [(axis, *found) for axis in (0, 1) if (found := residual_period(rgb, seen, axis))]
    if not (py or px or detail):
        copied |= _copy(out, seen, need & ~copied, dominant_offsets(rgb, seen), None)
    rest = need & ~copied
    if rest.any():
        known = np.zeros(mask.shape + (4,), np.uint8)
        known[..., :3] = out
        known[..., 3] = np.where(seen | copied, 255, 0)
        prior = fill_chart(known).astype(np.float64)
        smooth = harmonic_fill(prior, seen | copied, rest)
        if detail:
            rgbf = rgb[..., :3].astype(np.float64)
            resid = np.where(seen[..., None], rgbf - _masked_blur(rgbf, seen), 0.0)
            add, reached = periodic_detail(resid, seen, detail)
            smooth[rest] += add[rest]
            copied |= rest & reached
        out[rest] = np.clip(np.rint(smooth[rest]), 0, 255).astype(np.uint8)
    return out, copied


def _blur(x: np.ndarray, sigma: float) -> np.ndarray:
    """(h, w[, c]) float64 Gaussian blur of standard deviation ``sigma`` texels, zero outside
    (separable sums of shifted copies, radius 3 sigma)."""
    rad = max(1, int(np.ceil(3 * sigma)))
    k = np.exp(-0.5 * (np.arange(-rad, rad + 1) / sigma) ** 2)
    k /= k.sum()
    for axis in (0, 1):
        n = x.shape[axis]
        pad = [(0, 0)] * x.ndim
        pad[axis] = (rad, rad)
        xp = np.pad(x, pad)
        acc = np.zeros_like(x)
        for i, ki in enumerate(k):                  # 6 sigma + 1 shifted array sums, not per texel
            acc += ki * np.take(xp, np.arange(i, i + n), axis=axis)
        x = acc
    return x


def _masked_blur(x: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """Normalised convolution: the RESIDUAL_SIGMA Gaussian mean of ``x`` over the ``valid`` texels."""
    m = valid.astype(np.float64)
    num = _blur(x * (m[..., None] if x.ndim == 3 else m), RESIDUAL_SIGMA)
    den = np.maximum(_blur(m, RESIDUAL_SIGMA), 1e-9)
    return num / (den[..., None] if x.ndim == 3 else den)


def residual_period(rgb: np.ndarray, valid: np.ndarray, axis: int) -> tuple[int, float] | None:
    """(step in texels, correlation) at which the fine detail of the ``valid`` texels repeats along
    ``axis`` (0: vertical), or None.

    The detail is the luminance minus its RESIDUAL_SIGMA masked Gaussian mean, so a stain or a
    colour gradient (which makes every short shift look alike) does not count, and steps down to
    RESIDUAL_MIN_STEP (2) texels can be told from smoothness. A step is the first local maximum of
    the detail's masked normalised autocorrelation within PEAK_SHARE of the best, with at least
    RESIDUAL_MIN_NCC and MIN_OVERLAP, fitting MIN_REPEATS times into the extent along ``axis``: an
    integer shift, so a fractional period is taken at the multiple that lands on a whole texel.
    Noise passes it only by chance: its correlation at a shift is ~ 1 / sqrt(pairs)."""
    f = _luminance(rgb, valid)
    det = np.where(valid, f - _masked_blur(f, valid), 0.0)
    ncc, pairs = masked_autocorrelation(det, valid, axis)
    n_len = len(ncc)
    if not n_len or pairs[0] <= 0:
        return None
    ok = (pairs >= max(MIN_OVERLAP * pairs[0], 16)) & np.isfinite(ncc)
    c = np.where(ok, ncc, -np.inf)
    d = np.arange(RESIDUAL_MIN_STEP, min(n_len - 1, int(n_len / MIN_REPEATS) + 1))
    if not len(d):
        return None
    peak = (c[d] >= c[d - 1]) & (c[d] >= c[d + 1]) & (c[d] >= RESIDUAL_MIN_NCC)
    idx = d[peak]
    if not len(idx):
        return None
    d0 = int(idx[c[idx] >= PEAK_SHARE * c[idx].max()][0])
    return d0, float(c[d0])


def periodic_detail(resid: np.ndarray, valid: np.ndarray, steps) -> tuple[np.ndarray, np.ndarray]:
    """The detail that a texel's repeats predict for it: the mean of ``resid`` at the ``valid``
    texels 1 .. RESIDUAL_COPIES whole steps away on either side along each (axis, step, r) of
    ``steps`` (``residual_period``), shrunk by RESIDUAL_TRUST times the Wiener factor
    n r / (1 + (n - 1) r) for n such copies of mean correlation r (one copy of r counts r; many
    agreeing ones nearly 1). Both axes'
    copies are pooled into one mean: a row pattern seen along the rows and across them is added
    once. resid : (h, w, 3) float64 detail (0 where not valid). Returns ((h, w, 3) float64 detail
    to add, (h, w) bool texels that had a copy)."""
    acc = np.zeros(resid.shape)
    cnt = np.zeros(valid.shape)
    rsum = np.zeros(valid.shape)
    for axis, step, r in steps:
        length = valid.shape[axis]
        for k in range(1, RESIDUAL_COPIES + 1):
            for sh in (k * step, -k * step):
                if abs(sh) >= length:
                    continue
                dst = [slice(None), slice(None)]
                src = [slice(None), slice(None)]
                dst[axis] = slice(0, length - sh) if sh > 0 else slice(-sh, length)
                src[axis] = slice(sh, length) if sh > 0 else slice(0, length + sh)
                dst, src = tuple(dst), tuple(src)
                acc[dst] += resid[src] * valid[src][..., None]
                cnt[dst] += valid[src]
                rsum[dst] += r * valid[src]
    n = np.maximum(cnt, 1.0)
    r = rsum / n
    beta = RESIDUAL_TRUST * cnt * r / (1.0 + np.maximum(cnt - 1.0, 0.0) * r)
    return acc * (beta / n)[..., None], cnt > 0


def _coarse_start(rgb: np.ndarray, known: np.ndarray, need: np.ndarray) -> np.ndarray:
    """A start for ``harmonic_fill``: its solution on 2 x 2 blocks (a block with a known texel
    known as their mean, else its prior's mean), back at full size. The conjugate gradients then
    only fix the fine scales, which they do fast (cascadic multigrid)."""
    h, w = need.shape
    hh, ww = -(-h // 2), -(-w // 2)

    def blocks(x):
        pad = np.zeros((2 * hh, 2 * ww) + x.shape[2:])
        pad[:h, :w] = x
        return pad.reshape(hh, 2, ww, 2, *x.shape[2:]).sum(axis=(1, 3))

    nk = blocks(known.astype(np.float64))
    nn = blocks(need.astype(np.float64))
    vk = blocks(rgb * known[..., None])
    vn = blocks(rgb * need[..., None])
    known_c = nk > 0
    rgb_c = np.where(known_c[..., None], vk / np.maximum(nk, 1)[..., None], vn / np.maximum(nn, 1)[..., None])
    sol = harmonic_fill(rgb_c, known_c, (nn > 0) & ~known_c)
    return np.repeat(np.repeat(sol, 2, axis=0), 2, axis=1)[:h, :w]


def harmonic_fill(rgb: np.ndarray, known: np.ndarray, need: np.ndarray) -> np.ndarray:
    """The ``need`` texels of ``rgb`` as the smoothest surface through the ``known`` ones.

    rgb : (h, w, 3) float64, its values at ``need`` the start and prior (the pull-push); known,
    need : (h, w) bool, disjoint. Solves the membrane (discrete Laplace) equation on ``need`` with
    the ``known`` texels as boundary values and no flux across the other texels (outside the
    polygon), screened by HARMONIC_SCREEN towards the prior (so that a part with no known texel
    stays determined), by Jacobi-preconditioned conjugate gradients (at most HARMONIC_ITERATIONS,
    to an RMS residual of HARMONIC_TOL sRGB levels, from ``_coarse_start`` when large). Why:
    the pull-push's 2 x 2 pyramid blends in blocks and leans on the hole's corners; the
    membrane's value is the mean of the boundary as seen from each texel (benchmarks/holes.py:
    lower error than the pull-push on most roofs, where no structure is copied). Returns (h, w, 3) float64, ``rgb`` elsewhere."""
    out = np.array(rgb, dtype=np.float64, copy=True)
    ys, xs = np.nonzero(need)
    n = len(ys)
    if not n:
        return out
    h, w = need.shape
    index = np.full((h + 2, w + 2), -1, np.int64)            # -1: not an unknown (1-texel frame)
    index[ys + 1, xs + 1] = np.arange(n)
    part = np.zeros((h + 2, w + 2), bool)
    part[1:-1, 1:-1] = need | known
    nbs = []                                                 # per side: unknown neighbour or n (a 0)
    deg = np.full(n, HARMONIC_SCREEN)
    b = HARMONIC_SCREEN * out[ys, xs]
    for dy, dx in ((-1, 0), (1, 0), (0, -1), (0, 1)):
        ny, nx = ys + 1 + dy, xs + 1 + dx
        deg += part[ny, nx]
        j = index[ny, nx]
        nbs.append(np.where(j >= 0, j, n))
        fixed = part[ny, nx] & (j < 0)                       # a known neighbour: boundary value
        b[fixed] += out[ny[fixed] - 1, nx[fixed] - 1]
    inv = (1.0 / deg)[:, None]
    deg = deg[:, None]

    def apply(p):                                            # p: (n + 1, 3), its row n is 0
        q = deg * p[:n]
        for j in nbs:
            q -= np.take(p, j, axis=0)
        return q

    x = _coarse_start(out, known, need)[ys, xs] if n > HARMONIC_COARSE else out[ys, xs]
    p = np.zeros((n + 1, 3))
    p[:n] = x
    r = b - apply(p)
    z = r * inv
    p[:n] = z
    rz = np.einsum("ij,ij->j", r, z)
    stop = HARMONIC_TOL ** 2 * n                             # RMS residual, sRGB levels
    for _ in range(HARMONIC_ITERATIONS):
        ap = apply(p)
        alpha = rz / np.maximum(np.einsum("ij,ij->j", p[:n], ap), 1e-300)
        x += alpha * p[:n]
        r -= alpha * ap
        if np.einsum("ij,ij->j", r, r).max() <= stop:
            break
        z = r * inv
        rz_new = np.einsum("ij,ij->j", r, z)
        p[:n] = z + (rz_new / np.maximum(rz, 1e-300)) * p[:n]
        rz = rz_new
    out[ys, xs] = x
    return out

