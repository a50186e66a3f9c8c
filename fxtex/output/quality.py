"""The per-texel quality layer (issue 15): ``atlas_<k>_quality.png`` beside each atlas page.

Same size as its page, texel for texel (a chart at the same place; gutters and the page
background are 0 = outside). A 16-bit RGBA PNG (colour type 6, big-endian samples, as every
16-bit PNG): 8 bits would cap the photo index at 254, and the angle and GSD would lose precision.

    R  source photo index + 1: index into report.json ``files.quality_photos`` (the scene's
       photos in exterior-file order); 0 = no photo supplied the texel
    G  incidence angle of that photo's ray on the facade, 0.01 degree units (0 .. 9000);
       65535 = none
    B  ground sampling distance of that photo on the facade, log scale:
       round(2048 * log2(GSD / 1 mm)) + 32768, i.e. GSD = 1 mm * 2 ** ((B - 32768) / 2048)
       (steps of 0.034 %, 15 nm .. 65 m); 0 = none
    A  status: low byte = why (holes.REASON_*: 0 outside the polygon, 1 seen, 2 trimmed,
       3 rejected as an occluder, 4 not seen), high byte = what the texel shows (holes.CONTENT_*:
       0 photo, 1 pull-push fill, 2 flat colour, 3 completed from the facade's structure,
       4 transparent hole); A = why + 256 * what. Not an opacity: a viewer shows the file as
       nearly transparent.

``read_quality(path)`` / ``decode(array)`` give the fields back as arrays (``Quality``); any
16-bit PNG reader works too (OpenCV's IMREAD_UNCHANGED gives BGRA order; Pillow reads only the
high bytes). Incidence and GSD are those of the texel centre seen from the photo that supplied
it (fxtex.camera.incidence_angle, ground_sampling_distance with the facade normal)."""
from __future__ import annotations

import struct
import zlib
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..scene.facades import Facade
from ..stages.atlas import AtlasLayout
from ..stages.holes import CONTENT_PHOTO, REASON_OUTSIDE, REASON_SEEN
from ..stages.mosaic import NO_PHOTO, FacadeTexture

#: report.json files.quality[...]["encoding"]
ENCODING = "fxtex-quality/1"
INCIDENCE_UNIT_DEG = 0.01
NO_INCIDENCE = 65535
GSD_STEPS_PER_OCTAVE = 2048
GSD_REFERENCE_M = 1e-3
GSD_ZERO = 32768
NO_GSD = 0
#: zlib level of the quality PNGs (1: the layer is mostly runs; level 6 saves ~10 % at 3x the time)
PNG_COMPRESS_LEVEL = 1

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def quality_file(page: int) -> str:
    return f"atlas_{page}_quality.png"


@dataclass
class Quality:
    """A decoded quality layer, (h, w) arrays: photo int64 (scene photo index, -1 none),
    incidence_deg float64 (NaN none), gsd_m float64 metres per pixel on the facade (NaN none),
    reason uint8 (holes.REASON_*), content uint8 (holes.CONTENT_*)."""

    photo: np.ndarray
    incidence_deg: np.ndarray
    gsd_m: np.ndarray
    reason: np.ndarray
    content: np.ndarray


def encode(photo: np.ndarray, incidence_deg: np.ndarray, gsd_m: np.ndarray, reason: np.ndarray,
           content: np.ndarray) -> np.ndarray:
    """(h, w, 4) uint16 quality texels from (h, w) arrays (see the module docstring; photo -1,
    NaN incidence / GSD = none)."""
    photo = np.asarray(photo, np.int64)
    if photo.size and photo.max() >= 65535:
        raise ValueError(f"photo index {int(photo.max())}: the quality layer holds at most 65534 photos")
    out = np.zeros(photo.shape + (4,), np.uint16)
    out[..., 0] = np.where(photo >= 0, photo + 1, 0)
    out[..., 1] = _incidence_code(np.asarray(incidence_deg, np.float64))
    out[..., 2] = _gsd_code(np.asarray(gsd_m, np.float64))
    out[..., 3] = np.asarray(reason, np.uint16) + 256 * np.asarray(content, np.uint16)
    return out


def decode(q: np.ndarray) -> Quality:
    """The fields of (h, w, 4) uint16 quality texels (``encode``'s inverse up to its quantisation)."""
    q = np.asarray(q)
    if q.ndim != 3 or q.shape[2] != 4:
        raise ValueError(f"quality layer: expected (h, w, 4), got {q.shape}")
    q = q.astype(np.int64)
    inc = np.where(q[..., 1] == NO_INCIDENCE, np.nan, q[..., 1] * INCIDENCE_UNIT_DEG)
    gsd = np.where(q[..., 2] == NO_GSD, np.nan,
                   GSD_REFERENCE_M * np.exp2((q[..., 2] - GSD_ZERO) / GSD_STEPS_PER_OCTAVE))
    return Quality(q[..., 0] - 1, inc, gsd, (q[..., 3] & 255).astype(np.uint8), (q[..., 3] >> 8).astype(np.uint8))


def facade_quality(facade: Facade, tex: FacadeTexture, photos: Sequence) -> np.ndarray:
    """(h, w, 4) uint16 quality texels of one baked facade: per texel its source photo (tex.source),
    that photo's incidence and GSD at the texel centre, tex.reason and tex.content (from
    holes.deliver; without them: seen / outside and photo content). photos : the scene's photos."""
    return facades_quality([facade], [tex], photos)[0]


#: seen texels per batch of facades in ``facades_quality`` (bounds its temporaries: about 150
#: bytes a texel; a larger facade is a batch of its own)
BATCH_TEXELS = 1 << 19


def facades_quality(facades: Sequence[Facade], textures: Sequence[FacadeTexture], photos: Sequence) -> list[np.ndarray]:
    """``facade_quality`` of many facades at once: the seen texels of a batch of facades (about
    BATCH_TEXELS) go through the camera geometry together, a few array operations per batch
    rather than a handful of calls per facade and photo. Every operation is elementwise per texel
    (no matrix product, whose rounding can depend on the batch), so a facade's layer does not
    depend on the facades batched with it. Incidence and GSD as fxtex.camera.incidence_angle /
    ground_sampling_distance (with the facade normal) give them, up to the last bits of a float64
    (the range is taken from the world vector, which the camera rotation keeps, the depth along
    the camera's viewing axis): far below the layer's 0.01 degree and 0.034 % steps."""
    cams = _CameraTable(photos)
    out: list[np.ndarray | None] = [None] * len(textures)
    batch, size = [], 0
    for k, tex in enumerate(textures):
        seen = np.flatnonzero(tex.source.reshape(-1) != NO_PHOTO)
        batch.append((k, seen))
        size += seen.size
        if size >= BATCH_TEXELS:
            _quality_batch(facades, textures, batch, cams, out)
            batch, size = [], 0
    if batch:
        _quality_batch(facades, textures, batch, cams, out)
    return out  # type: ignore[return-value]


class _CameraTable:
    """Per photo index: perspective centre, viewing axis (the CV frame's +z, world) and focal
    length, filled as photos are first used."""

    def __init__(self, photos: Sequence):
        self.photos = photos
        n = len(photos)
        self.known = np.zeros(n, bool)
        self.position = np.zeros((3, n))
        self.axis = np.zeros((3, n))
        self.focal = np.ones(n)

    def use(self, src: np.ndarray) -> None:
        if src.size and src.max() >= 65535:
            raise ValueError(f"photo index {int(src.max())}: the quality layer holds at most 65534 photos")
        used = np.bincount(src, minlength=len(self.photos)) > 0
        for p in np.flatnonzero(used & ~self.known).tolist():
            cam = self.photos[p].camera
            self.position[:, p] = cam.exterior.position
            self.axis[:, p] = cam.exterior.rotation_cv[2]
            self.focal[p] = cam.calibration.f
            self.known[p] = True


def _quality_batch(facades, textures, batch, cams: _CameraTable, out: list) -> None:
    """The quality layers of the facades ``batch`` ((index, seen texels (flat)) pairs) into out."""
    n = sum(seen.size for _, seen in batch)
    pts = np.empty((3, n))           # component-major: every operation below runs on contiguous rows
    normal = np.empty((3, n))
    src = np.empty(n, np.int64)
    at = 0
    for k, seen in batch:
        f, tex = facades[k], textures[k]
        # the centres of the seen texels, as Facade.texel_centres computes them (the same float
        # operations: origin + column term, then + row term), from per-column and per-row terms
        w, h = f.size
        rows = seen // w
        cols = seen - rows * w
        cterm = (np.arange(w, dtype=np.float64) + 0.5) * f.texel_size
        rterm = (h - np.arange(h, dtype=np.float64) - 0.5) * f.texel_size
        unit = np.asarray(f.normal, np.float64) / np.linalg.norm(f.normal)
        sl = slice(at, at + seen.size)
        for j in range(3):
            pts[j, sl] = (f.origin[j] + cterm * f.u_axis[j])[cols] + (rterm * f.v_axis[j])[rows]
            normal[j, sl] = unit[j]
        src[sl] = tex.source.reshape(-1)[seen]
        at += seen.size
    cams.use(src)
    to_cam = np.empty((3, n))       # metres, texel to perspective centre
    axis = np.empty((3, n))
    for j in range(3):
        np.subtract(np.take(cams.position[j], src), pts[j], out=to_cam[j])
        np.take(cams.axis[j], src, out=axis[j])
    rng = np.sqrt(np.einsum("ij,ij->j", to_cam, to_cam))
    cos = np.einsum("ij,ij->j", to_cam, normal) / rng
    inc = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
    z = -np.einsum("ij,ij->j", to_cam, axis)                 # depth along the viewing axis
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        gsd = np.where((z > 0) & (inc < 90.0), rng / np.take(cams.focal, src) / np.cos(np.radians(inc)), np.nan)
    g_code, b_code = _incidence_code(inc), _gsd_code(gsd)
    at = 0
    for k, seen in batch:
        tex = textures[k]
        source = tex.source
        q = np.zeros(source.shape + (4,), np.uint16)
        q[..., 0] = np.where(source >= 0, source + 1, 0)
        q[..., 1] = NO_INCIDENCE
        flat = q.reshape(-1, 4)         # a view: q is contiguous
        flat[seen, 1] = g_code[at:at + seen.size]
        flat[seen, 2] = b_code[at:at + seen.size]
        has = source != NO_PHOTO
        reason = tex.reason if tex.reason is not None else np.where(has, REASON_SEEN, REASON_OUTSIDE).astype(np.uint8)
        content = tex.content if tex.content is not None else np.full(has.shape, CONTENT_PHOTO, np.uint8)
        q[..., 3] = np.asarray(reason, np.uint16) + 256 * np.asarray(content, np.uint16)
        out[k] = q
        at += seen.size


def _incidence_code(inc: np.ndarray) -> np.ndarray:
    """G of ``encode``: 0.01 degree units, NO_INCIDENCE where NaN."""
    ok = np.isfinite(inc)
    return np.where(ok, np.clip(np.rint(np.where(ok, inc, 0) / INCIDENCE_UNIT_DEG), 0, 65534), NO_INCIDENCE)


def _gsd_code(g: np.ndarray) -> np.ndarray:
    """B of ``encode``: the log-scale GSD code, NO_GSD where NaN or not positive."""
    ok = np.isfinite(g) & (g > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        code = np.rint(GSD_STEPS_PER_OCTAVE * np.log2(np.where(ok, g, 1.0) / GSD_REFERENCE_M)) + GSD_ZERO
    return np.where(ok, np.clip(code, 1, 65535), NO_GSD)


def quality_pages(layout: AtlasLayout, block: Callable[[int], np.ndarray]) -> Iterator[np.ndarray]:
    """Each page's (height, width, 4) uint16 quality layer in page order: chart i's ``block(i)``
    ((h[i], w[i], 4) uint16) at its place, 0 elsewhere. One page in memory at a time."""
    for page, (pw, ph) in enumerate(layout.page_sizes):
        img = np.zeros((int(ph), int(pw), 4), np.uint16)
        for c in np.flatnonzero(layout.page == page).tolist():
            y, x, h, w = int(layout.y[c]), int(layout.x[c]), int(layout.h[c]), int(layout.w[c])
            img[y:y + h, x:x + w] = block(c)[: img.shape[0] - y, : img.shape[1] - x]
        yield img


# --------------------------------------------------------------------------- 16-bit PNG


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png16_bytes(img: np.ndarray, level: int = PNG_COMPRESS_LEVEL) -> bytes:
    """PNG file of an (h, w, 4) uint16 image (16-bit RGBA, every row with the Up filter)."""
    img = np.asarray(img)
    if img.ndim != 3 or img.shape[2] != 4 or img.dtype != np.uint16:
        raise ValueError(f"expected an (h, w, 4) uint16 image, got {img.shape} {img.dtype}")
    h, w = img.shape[:2]
    raw = np.ascontiguousarray(img.astype(">u2")).view(np.uint8).reshape(h, w * 8)
    rows = np.empty((h, w * 8 + 1), np.uint8)
    rows[:, 0] = 2                               # Up: the byte minus the one above (mod 256)
    rows[:, 1:] = raw
    if h > 1:
        rows[1:, 1:] -= raw[:-1]
    ihdr = struct.pack(">IIBBBBB", w, h, 16, 6, 0, 0, 0)
    return (_PNG_SIGNATURE + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", zlib.compress(rows.tobytes(), level))
            + _chunk(b"IEND", b""))


def read_png16(path_or_bytes: str | Path | bytes) -> np.ndarray:
    """(h, w, 4) uint16 of a 16-bit RGBA PNG (non-interlaced). Rows filtered None, Sub or Up (what
    fxtex writes, and most writers' choice for such data) are decoded here; Average or Paeth rows
    (another tool's re-save) go to OpenCV when it is installed, else ValueError."""
    data = path_or_bytes if isinstance(path_or_bytes, bytes) else Path(path_or_bytes).read_bytes()
    if not data.startswith(_PNG_SIGNATURE):
        raise ValueError("not a PNG file")
    pos, idat, ihdr = 8, [], None
    while pos + 8 <= len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + n
    if ihdr is None:
        raise ValueError("PNG without IHDR")
    w, h, depth, colour, _, _, interlace = ihdr
    if depth != 16 or colour != 6 or interlace:
        raise ValueError(f"expected a 16-bit RGBA non-interlaced PNG, got bit depth {depth}, colour type {colour}")
    rows = np.frombuffer(zlib.decompress(b"".join(idat)), np.uint8).reshape(h, w * 8 + 1)
    kinds = rows[:, 0]
    if (kinds > 2).any():
        return _read_with_opencv(data)
    out = np.empty((h, w * 8), np.uint8)
    prev = np.zeros(w * 8, np.uint8)
    for y in range(h):          # per row: Up needs the row above, decoded (a vector op each)
        row = rows[y, 1:]
        if kinds[y] == 1:       # Sub: each byte plus the one a pixel (8 bytes) to the left
            row = np.cumsum(row.reshape(w, 8), axis=0, dtype=np.uint8).ravel()
        elif kinds[y] == 2:
            row = row + prev
        out[y] = row
        prev = out[y]
    return out.view(">u2").reshape(h, w, 4).astype(np.uint16)


def _read_with_opencv(data: bytes) -> np.ndarray:
    try:
        import cv2  # optional: only for PNGs another tool re-saved with Average/Paeth filters
    except ImportError:
        raise ValueError("this quality PNG uses Average/Paeth row filters (re-saved by another tool): "
                         "install opencv-python-headless to read it") from None
    img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED)
    if img is None or img.dtype != np.uint16 or img.ndim != 3 or img.shape[2] != 4:
        raise ValueError("not a 16-bit RGBA PNG")
    return img[..., [2, 1, 0, 3]]               # OpenCV's BGRA -> RGBA


def read_quality(path: str | Path) -> Quality:
    """The decoded quality layer of an ``atlas_<k>_quality.png`` (``decode(read_png16(path))``)."""
    return decode(read_png16(path))


def write_quality_pages(folder: Path, layout: AtlasLayout, block: Callable[[int], np.ndarray]) -> list[str]:
    """Every page's ``atlas_<k>_quality.png`` into ``folder`` (``quality_pages``); their names."""
    names = []
    for k, img in enumerate(quality_pages(layout, block)):
        (Path(folder) / quality_file(k)).write_bytes(png16_bytes(img))
        names.append(quality_file(k))
    return names


def report_files(layout: AtlasLayout) -> list[dict]:
    """report.json ``files.quality``: per page its quality file, size and encoding."""
    return [{"file": quality_file(k), "width": int(w), "height": int(h), "encoding": ENCODING}
            for k, (w, h) in enumerate(layout.page_sizes)]


def texture_quality(tex: FacadeTexture) -> np.ndarray:
    """``tex.quality`` (what the bake computed), else the layer of what ``tex`` itself says (source
    photo and status; no incidence or GSD): a FacadeTexture made by hand, not by ``bake()``."""
    if tex.quality is not None:
        return tex.quality
    seen = tex.source != NO_PHOTO
    reason = tex.reason if tex.reason is not None else np.where(seen, REASON_SEEN, REASON_OUTSIDE).astype(np.uint8)
    content = tex.content if tex.content is not None else np.full(seen.shape, CONTENT_PHOTO, np.uint8)
    nan = np.full(seen.shape, np.nan)
    return encode(tex.source, nan, nan, reason, content)
