"""The photo side of the edge fit: a grey-level pyramid and the intensity profiles along the
projected edge normals, with the gradient peak nearest to each projected point.

Pixels: level L of the pyramid is the photo reduced 2^L times by box means, so the Metashape
pixel (u, v) of the photo is (u, v) / 2^L on level L (pixel centres at half-integers on every
level). Grey levels are 0..255 (PIL's "L": 0.299 R + 0.587 G + 0.114 B)."""
from __future__ import annotations

import numpy as np
from PIL import Image

#: step of the intensity profiles along the edge normals, pixels of the level
STEP_PX = 0.5


def grey_pyramid(rgb: np.ndarray, levels: int) -> list[np.ndarray]:
    """[(h, w) uint8 level 0, (ceil(h/2), ceil(w/2)) level 1, ...]: ``levels`` grey images
    (PIL box reductions: 2 x 2 means where whole, rounded). uint8: only the sampled pixels are
    ever converted (bilinear), not the whole frame."""
    im = Image.fromarray(np.ascontiguousarray(rgb)).convert("L")
    out = [np.asarray(im)]
    for _ in range(1, levels):
        im = im.reduce(2)
        out.append(np.asarray(im))
    return out


def bilinear(img: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Bilinear samples of ``img`` at pixel coordinates (u, v) (pixel centres at half-integers),
    float32; NaN outside the centres' hull."""
    h, w = img.shape
    x = np.asarray(u, np.float64) - 0.5
    y = np.asarray(v, np.float64) - 0.5
    with np.errstate(invalid="ignore"):
        inside = (x >= 0) & (y >= 0) & (x <= w - 1) & (y <= h - 1)
    x = np.where(inside, x, 0.0)
    y = np.where(inside, y, 0.0)
    x0 = np.minimum(x.astype(np.int64), w - 2)
    y0 = np.minimum(y.astype(np.int64), h - 2)
    fx = (x - x0).astype(np.float32)
    fy = (y - y0).astype(np.float32)
    flat = img.ravel()
    i = y0 * w + x0
    f32 = np.float32
    top = flat[i].astype(f32) * (1 - fx) + flat[i + 1].astype(f32) * fx
    bot = flat[i + w].astype(f32) * (1 - fx) + flat[i + w + 1].astype(f32) * fx
    out = top * (1 - fy) + bot * fy
    return np.where(inside, out, np.float32(np.nan))


def edge_offsets(img: np.ndarray, uv: np.ndarray, normal: np.ndarray, radius: int, *, min_gradient: float,
                 peak_share: float, groups: np.ndarray | None = None,
                 polarity: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Signed distance along ``normal`` from each point to the image edge nearest to it.

    uv : (m, 2) level pixels; normal : (m, 2) unit image normals; radius : search half-width,
    level pixels. Along each profile (steps of one pixel) the grey-level derivative's magnitude is
    searched for local maxima of at least ``min_gradient`` (grey levels per pixel) and
    ``peak_share`` of the profile's largest; the one nearest the point is refined to sub-pixel by
    a Gaussian through the three magnitudes. groups : (m,) int64 model edge of each point: an
    edge's points take only peaks of the edge's polarity (dark to bright along the normal or the
    reverse), the sign of the sum of their nearest peaks' signed derivatives, so that the other
    side of a thin bright or dark line (a roof's coping, a gutter) is not taken for the edge;
    polarity : (m,) those signs (+1, -1; 0 takes nothing) from an earlier call, instead of a vote.
    Returns (offset (m,) float64 level pixels, NaN where no edge; strength (m,) its derivative;
    the polarity used, None when neither groups nor polarity were given)."""
    m = len(uv)
    # half-pixel steps, the derivative over one pixel: the two sides of a line 1.5 px wide stay
    # two peaks instead of cancelling into a third edge's favour
    h = STEP_PX
    t = np.arange(-round(radius / h) - 1, round(radius / h) + 2, dtype=np.float64) * h
    q = uv[:, None, :] + t[None, :, None] * normal[:, None, :]
    prof = bilinear(img, q[..., 0], q[..., 1])                          # (m, 2R/h + 3)
    gs = (prof[:, 2:] - prof[:, :-2]) / (2 * h)                         # derivative at t = -R .. R
    gs = np.where(np.isfinite(gs), gs, 0.0)
    g = np.abs(gs)
    peak = np.zeros_like(g, dtype=bool)
    peak[:, 1:-1] = (g[:, 1:-1] >= g[:, :-2]) & (g[:, 1:-1] > g[:, 2:])
    strong = g >= np.maximum(min_gradient, peak_share * g.max(axis=1, keepdims=True))
    cand = peak & strong
    tt = t[1:-1]
    r = np.arange(m)
    if polarity is None and groups is not None and m:
        j = _nearest(cand, tt)
        vote = np.bincount(groups, weights=np.where(j >= 0, gs[r, np.maximum(j, 0)], 0.0))
        polarity = np.sign(vote)[groups]
    if polarity is None:
        j = _nearest(cand, tt)
    else:
        same = np.sign(gs) == polarity[:, None]
        cand = peak & same & (g >= np.maximum(min_gradient, peak_share * np.where(same, g, 0).max(axis=1, keepdims=True)))
        j = _nearest(cand, tt)
    found = j >= 0
    j = np.clip(j, 1, g.shape[1] - 2)
    # a Gaussian through the three magnitudes (a parabola through their logarithms): exact for
    # the blurred step's Gaussian-like derivative, where a plain parabola pulls the peak towards
    # the sample grid, i.e. towards the current pose (the fit would stall short of the edge)
    tiny = np.float32(1e-3)
    a, b, c = (np.log(np.maximum(x, tiny)) for x in (g[r, j - 1], g[r, j], g[r, j + 1]))
    den = a - 2 * b + c
    with np.errstate(divide="ignore", invalid="ignore"):
        delta = np.where(den < 0, 0.5 * (a - c) / den, 0.0)
    off = tt[j] + h * np.clip(delta, -0.5, 0.5)
    return np.where(found, off, np.nan), np.where(found, g[r, j], 0.0), polarity


def _nearest(cand: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Per row, the column of the candidate nearest t = 0 (-1: none)."""
    score = np.where(cand, np.abs(t)[None, :], np.inf)
    j = np.argmin(score, axis=1)
    return np.where(np.isfinite(score[np.arange(len(cand)), j]), j, -1)
