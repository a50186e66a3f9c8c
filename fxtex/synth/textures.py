"""Procedural textures of the synthetic city (numpy, seeded): facades, pitched and flat roofs, the
ground and the occluders.

Takes a building (``_Building`` with its style), a face's texture frame (size in texels, texel size
in metres, polygon in texture-frame metres) and a random generator; gives (h, w, 3) float32 RGB
images (0..255, row 0 at the top), turned into the truth's uint8 by ``_to_u8``. Photos are unlit:
these images are exactly what the photographer renders."""
from __future__ import annotations

import numpy as np

from .city import _Building, _City, _edge_distance, _inside_2d
from .spec import SynthSpec, _cv2, _rng

#: ground: near texture (roads, kerbs, markings) around the grid, then a repeated field tile.
GROUND_TEXEL_M = 0.1
GROUND_NEAR_MARGIN_M = 45.0
GROUND_TILE_TEXELS = 512
#: true textures use every TEXTURE_LEVEL_STEP-th grey level only (PNGs a third smaller; the truth
#: is whatever the PNG holds, the photos are rendered from exactly these values).
TEXTURE_LEVEL_STEP = 2
#: storeys of the facade texture (metres).
GROUND_FLOOR_M, STOREY_M, SILL_M = 3.8, 3.2, 0.9


def _smooth_noise(rng, h: int, w: int, cell: int) -> np.ndarray:
    """(h, w) float32 smooth noise, about unit variance, features ~cell texels wide."""
    cv2 = _cv2()
    cell = max(int(cell), 1)
    gh, gw = h // cell + 3, w // cell + 3
    g = rng.standard_normal((gh, gw)).astype(np.float32)
    big = cv2.resize(g, (gw * cell, gh * cell), interpolation=cv2.INTER_CUBIC)
    return np.ascontiguousarray(big[cell:cell + h, cell:cell + w])


def _rows_cols(u0, u1, v0, v1, ts, w, h):
    """Texel slices covering texture-frame rectangle [u0, u1) x [v0, v1) (v up, row 0 at the top)."""
    c0, c1 = int(round(u0 / ts)), int(round(u1 / ts))
    r0, r1 = int(round(h - v1 / ts)), int(round(h - v0 / ts))
    return slice(max(r0, 0), max(min(r1, h), 0)), slice(max(c0, 0), max(min(c1, w), 0))


def _fill(img, u0, u1, v0, v1, rgb, ts):
    h, w = img.shape[:2]
    rs, cs = _rows_cols(u0, u1, v0, v1, ts, w, h)
    img[rs, cs] = rgb


def _glass(img, u0, u1, v0, v1, rgb, ts):
    """A pane with a vertical sky-reflection gradient and a diagonal highlight."""
    h, w = img.shape[:2]
    rs, cs = _rows_cols(u0, u1, v0, v1, ts, w, h)
    nr, nc = rs.stop - rs.start, cs.stop - cs.start
    if nr <= 0 or nc <= 0:
        return
    t = (np.arange(nr, dtype=np.float32)[:, None] + 0.5) / nr       # 0 at the top
    s = (np.arange(nc, dtype=np.float32)[None, :] + 0.5) / nc
    shade = np.broadcast_to(1.35 - 0.6 * t, (nr, nc))
    hi = ((s * (u1 - u0) + t * (v1 - v0)) / 1.1) % 1.0 < 0.2
    img[rs, cs] = rgb * shade[..., None] + np.where(hi, 28.0, 0.0)[..., None]


def _window(img, u0, u1, v0, v1, style, ts, muntins=True):
    fw = 0.1
    _fill(img, u0 - fw, u1 + fw, v0 - fw, v1 + fw, style["frame"], ts)
    _fill(img, u0 - fw - 0.05, u1 + fw + 0.05, v0 - fw - 0.12, v0 - fw, style["facade"] * 0.72, ts)  # sill shadow
    _glass(img, u0, u1, v0, v1, style["glass"], ts)
    if muntins:
        um = (u0 + u1) / 2
        _fill(img, um - 0.03, um + 0.03, v0, v1, style["frame"], ts)
        vm = v0 + 0.62 * (v1 - v0)
        _fill(img, u0, u1, vm - 0.03, vm + 0.03, style["frame"], ts)


def _door(img, u0, u1, v0, v1, style, ts):
    _fill(img, u0 - 0.12, u1 + 0.12, v0, v1 + 0.12, style["frame"], ts)
    _fill(img, u0, u1, v0, v1, style["door"], ts)
    du = (u1 - u0)
    for a, b in ((0.12, 0.44), (0.56, 0.88)):
        _fill(img, u0 + a * du, u0 + b * du, v0 + 0.25, v0 + 0.48 * (v1 - v0), style["door"] * 0.78, ts)
        _fill(img, u0 + a * du, u0 + b * du, v0 + 0.55 * (v1 - v0), v1 - 0.25, style["door"] * 0.78, ts)
    _fill(img, u0 + 0.8 * du, u0 + 0.86 * du, v0 + 1.0, v0 + 1.1, (210, 190, 90), ts)


def _texel_grid(w, h, ts):
    U = ((np.arange(w, dtype=np.float64) + 0.5) * ts)[None, :]
    V = ((h - np.arange(h, dtype=np.float64) - 0.5) * ts)[:, None]
    return U, V


def _wall_texture(rng, size, ts, poly2d, zoff, bld: _Building) -> np.ndarray:
    """A facade: stone courses with mortar and stains, storeys of framed windows, doors below.

    zoff : height of the texture's bottom edge above the ground (metres)."""
    w, h = size
    st = bld.style
    U, V = _texel_grid(w, h, ts)
    Z = V + zoff
    ch, bl = st["course_m"], st["block_m"]
    mort = max(0.03, ts)
    course = np.floor(Z / ch)
    uu = (U + np.mod(course, 2) * 0.5 * bl) / bl
    blk = np.floor(uu)
    table = rng.uniform(-1.0, 1.0, (97, 89)).astype(np.float32)
    jit = table[np.mod(course, 97).astype(np.int64), np.mod(blk, 89).astype(np.int64)]
    mortar = ((Z / ch - course) < mort / ch) | ((uu - blk) < mort / bl)
    stain = _smooth_noise(rng, h, w, int(2.5 / ts))
    factor = 1.0 + 0.07 * jit + 0.05 * stain
    factor = np.where(mortar, 0.8 + 0.03 * stain, factor)
    factor = np.where(Z < 0.45, factor * 0.78, factor)  # plinth
    img = st["facade"][None, None, :] * factor[..., None].astype(np.float32)

    eave = bld.eave_z - bld.ground_z
    u_lo, u_hi = poly2d[:, 0].min(), poly2d[:, 0].max()
    length = u_hi - u_lo
    pitch = st["pitch"]
    ncol = max(int((length - 1.2) // pitch), 1 if length > 2.2 else 0)
    centres = [u_lo + length / 2 + (i - (ncol - 1) / 2) * pitch for i in range(ncol)]
    ww, wh = min(st["window_w"], 0.6 * pitch), st["window_h"]
    # storey bands (cornices) help stereo/NCC along the wall
    z = GROUND_FLOOR_M
    while z < eave - 0.3:
        _fill(img, u_lo, u_hi, z - zoff - 0.08, z - zoff + 0.08, st["facade"] * 1.12, ts)
        z += STOREY_M
    door_at = int(rng.integers(ncol)) if ncol and length >= 4.0 and rng.random() < 0.8 else -1
    for i, uc in enumerate(centres):
        if i == door_at:
            _door(img, uc - 0.6, uc + 0.6, -zoff, 2.4 - zoff, st, ts)
        elif GROUND_FLOOR_M <= eave:
            sw = min(1.8, 0.75 * pitch)
            _window(img, uc - sw / 2, uc + sw / 2, 0.7 - zoff, 3.0 - zoff, st, ts, muntins=False)
        zs = GROUND_FLOOR_M
        while zs + SILL_M + wh <= eave - 0.5:
            _window(img, uc - ww / 2, uc + ww / 2, zs + SILL_M - zoff, zs + SILL_M + wh - zoff, st, ts)
            zs += STOREY_M
    top = poly2d[:, 1].max() + zoff
    if top - eave >= 2.6:  # gable end: an attic window
        um = (u_lo + u_hi) / 2
        z0 = eave + 0.3 * (top - eave) - 0.4
        _window(img, um - 0.4, um + 0.4, z0 - zoff, z0 + 0.8 - zoff, st, ts, muntins=False)
    return img


def _rect_inside(rng, poly2d, rw, rh, clearance, tries=40):
    """A random axis-aligned rectangle (u0, u1, v0, v1) of rw x rh inside the polygon, or None."""
    lo, hi = poly2d.min(axis=0), poly2d.max(axis=0)
    for _ in range(tries):
        u0 = rng.uniform(lo[0], max(hi[0] - rw, lo[0]))
        v0 = rng.uniform(lo[1], max(hi[1] - rh, lo[1]))
        cu = np.array([u0, u0 + rw, u0 + rw, u0, u0 + rw / 2])
        cv = np.array([v0, v0, v0 + rh, v0 + rh, v0 + rh / 2])
        if _inside_2d(cu, cv, poly2d).all() and _edge_distance(cu, cv, poly2d).min() > clearance:
            return u0, u0 + rw, v0, v0 + rh
    return None


def _pitched_roof_texture(rng, size, ts, poly2d, bld: _Building) -> np.ndarray:
    """Roof tiles: rows up the slope with a shadow at each row's lower edge, staggered joints."""
    w, h = size
    st = bld.style
    U, V = _texel_grid(w, h, ts)
    th, tw = st["tile_row"], st["tile_w"]
    row = np.floor(V / th)
    fr = V / th - row
    cu = (U + np.mod(row, 2) * 0.5 * tw) / tw
    col = np.floor(cu)
    table = rng.uniform(-1.0, 1.0, (97, 89)).astype(np.float32)
    jit = table[np.mod(row, 97).astype(np.int64), np.mod(col, 89).astype(np.int64)]
    stain = _smooth_noise(rng, h, w, int(3.0 / ts))
    shade = np.where(fr < max(0.1, ts / th), 0.58, 0.86 + 0.22 * fr)
    shade = np.where((cu - col) < max(0.05, ts / tw), shade * 0.8, shade)
    factor = shade * (1.0 + 0.08 * jit) + 0.06 * stain
    img = st["roof"][None, None, :] * factor[..., None].astype(np.float32)
    area = 0.5 * abs(np.sum(poly2d[:, 0] * np.roll(poly2d[:, 1], -1) - np.roll(poly2d[:, 0], -1) * poly2d[:, 1]))
    if area > 30.0 and rng.random() < 0.7:
        r = _rect_inside(rng, poly2d, 0.9, 1.3, 0.8)
        if r:
            u0, u1, v0, v1 = r
            _fill(img, u0 - 0.08, u1 + 0.08, v0 - 0.08, v1 + 0.08, (200, 200, 196), ts)
            _glass(img, u0, u1, v0, v1, st["glass"], ts)
    return img


def _flat_roof_texture(rng, size, ts, poly2d, bld: _Building) -> np.ndarray:
    """A flat roof: concrete slabs, stains, a light coping along the outline, rooftop units."""
    w, h = size
    st = bld.style
    U, V = _texel_grid(w, h, ts)
    slab = 1.0
    su, sv = U / slab, V / slab
    table = rng.uniform(-1.0, 1.0, (97, 89)).astype(np.float32)
    jit = table[np.mod(np.floor(sv), 97).astype(np.int64), np.mod(np.floor(su), 89).astype(np.int64)]
    seam = ((su - np.floor(su)) < max(0.03, ts / slab)) | ((sv - np.floor(sv)) < max(0.03, ts / slab))
    stain = _smooth_noise(rng, h, w, int(4.0 / ts))
    factor = np.where(seam, 0.8, 1.0 + 0.05 * jit) + 0.08 * stain
    d = _edge_distance(U, V, poly2d)
    factor = np.where(d < 0.35, 1.28, np.where(d < 0.47, 0.7, factor))
    img = st["roof"][None, None, :] * factor[..., None].astype(np.float32)
    for _ in range(int(rng.integers(1, 4))):
        r = _rect_inside(rng, poly2d, rng.uniform(1.5, 3.5), rng.uniform(1.2, 3.0), 1.2)
        if r:
            u0, u1, v0, v1 = r
            _fill(img, u0, u1, v0, v1, st["roof"] * 0.62, ts)
            _fill(img, u0 + 0.15, u1 - 0.15, v0 + 0.15, v1 - 0.15, (188, 190, 192), ts)
            _fill(img, (u0 + u1) / 2 - 0.35, (u0 + u1) / 2 + 0.35, (v0 + v1) / 2 - 0.35, (v0 + v1) / 2 + 0.35, (40, 40, 44), ts)
    return img


def _to_u8(img: np.ndarray, step: int = 1) -> np.ndarray:
    """float RGB -> uint8, optionally on a grid of ``step`` levels."""
    if step > 1:
        img = np.rint(np.asarray(img) / step) * step
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)


def _ground_textures(spec: SynthSpec, city: _City):
    """Near-ground texture over the grid (city frame, axis aligned) and a periodic field tile."""
    cv2 = _cv2()
    rng = _rng(spec.seed, 3)
    ts = GROUND_TEXEL_M
    a0, a1, b0, b1 = city.grid
    m = GROUND_NEAR_MARGIN_M
    ext = (a0 - m, a1 + m, b0 - m, b1 + m)
    w, h = int(round((ext[1] - ext[0]) / ts)), int(round((ext[3] - ext[2]) / ts))
    ext = (ext[0], ext[0] + w * ts, ext[2], ext[2] + h * ts)
    A = ext[0] + (np.arange(w) + 0.5) * ts
    B = ext[3] - (np.arange(h) + 0.5) * ts       # row 0 at the top (largest b)
    A2, B2 = A[None, :], B[:, None]
    stain = _smooth_noise(rng, h, w, int(6.0 / ts))
    grit = _smooth_noise(rng, h, w, 4)
    asphalt = np.array([80, 80, 84], np.float32)
    img = asphalt * (1.0 + 0.07 * stain + 0.04 * grit)[..., None]
    walk = 2.5
    for (la0, la1, lb0, lb1) in city.lots:
        rs = slice(int(round((ext[3] - lb1 - walk) / ts)), int(round((ext[3] - lb0 + walk) / ts)))
        cs = slice(int(round((la0 - walk - ext[0]) / ts)), int(round((la1 + walk - ext[0]) / ts)))
        aa, bb = A2[:, cs], B2[rs, :]
        seam = ((aa / 0.8) % 1.0 < 0.06) | ((bb / 0.8) % 1.0 < 0.06)
        pav = np.where(seam, 0.82, 1.0 + 0.04 * stain[rs, cs])
        inner = (aa > la0) & (aa < la1) & (bb > lb0) & (bb < lb1)
        colour = np.where(inner[..., None], np.array([128, 124, 112], np.float32), np.array([168, 162, 152], np.float32))
        img[rs, cs] = colour * pav[..., None]
    # beyond the ring road: fields like the far tile
    outside = (A2 < a0 - 10.0 - walk) | (A2 > a1 + 10.0 + walk) | (B2 < b0 - 10.0 - walk) | (B2 > b1 + 10.0 + walk)
    field_rgb = np.array([86, 112, 62], np.float32) * (1.0 + 0.12 * stain)[..., None]
    img = np.where(outside[..., None], field_rgb, img)
    # markings: dashed centre lines, solid edge lines
    road_a = (B2 > b0 - 10.0) & (B2 < b1 + 10.0)
    road_b = (A2 > a0 - 10.0) & (A2 < a1 + 10.0)
    white = np.array([228, 228, 222], np.float32)
    for sa in city.streets_a:
        line = (np.abs(A2 - sa) < 0.08) & ((B2 / 6.0) % 1.0 < 0.5) & road_a
        img[line] = white
    for sb in city.streets_b:
        line = (np.abs(B2 - sb) < 0.08) & ((A2 / 6.0) % 1.0 < 0.5) & road_b
        img[line] = white
    near = _to_u8(img)

    n = GROUND_TILE_TEXELS
    cell = 16
    g = rng.standard_normal((n // cell, n // cell)).astype(np.float32)
    big = cv2.resize(np.tile(g, (3, 3)), (3 * n, 3 * n), interpolation=cv2.INTER_CUBIC)[n:2 * n, n:2 * n]
    g2 = rng.standard_normal((n // 4, n // 4)).astype(np.float32)
    fine = cv2.resize(np.tile(g2, (3, 3)), (3 * n, 3 * n), interpolation=cv2.INTER_CUBIC)[n:2 * n, n:2 * n]
    green = np.array([86, 112, 62], np.float32)
    brown = np.array([128, 112, 82], np.float32)
    mix = np.clip(0.5 + 0.45 * big, 0, 1)[..., None]
    tile = _to_u8((green * mix + brown * (1 - mix)) * (1.0 + 0.06 * fine)[..., None])
    return near, ext, tile


def _occluder_textures(spec: SynthSpec) -> dict[str, np.ndarray]:
    rng = _rng(spec.seed, 5)
    n = 128
    blot = _smooth_noise(rng, n, n, 8)
    fine = _smooth_noise(rng, n, n, 2)
    foliage = np.array([52, 92, 40], np.float32) * (1.0 + 0.22 * blot + 0.12 * fine)[..., None]
    bark = np.array([92, 70, 50], np.float32) * (1.0 + 0.1 * _smooth_noise(rng, 32, 32, 4))[..., None]
    tex = {"foliage": _to_u8(foliage), "bark": _to_u8(bark)}
    body = [(170, 30, 30), (220, 220, 224), (30, 50, 110), (40, 40, 44)]
    for k, rgb in enumerate(body):
        img = np.tile(np.array(rgb, np.float32), (64, 64, 1))
        rows = (np.arange(64) + 0.5) / 64 * 1.5          # metres below the roof (t = 1 - z / 1.5)
        img[(rows > 0.12) & (rows < 0.55)] = (28, 34, 42)
        img[rows > 1.25] = (20, 20, 20)
        tex[f"car{k}"] = _to_u8(img)
    return tex


def _occluder_uv(kind: str, P: np.ndarray, axis: np.ndarray, base_z: float) -> np.ndarray:
    if kind == "car":
        s = (P[:, :2] - P[:, :2].min(axis=0)) @ axis[:2] / 4.4
        return np.column_stack([s, 1.0 - (P[:, 2] - base_z) / 1.5])
    return np.column_stack([(P[:, 0] + P[:, 1]) * 0.35, P[:, 2] * 0.35])
