"""Photo files: header reads (size, EXIF orientation; no decode) and decodes to (h, w, 3) uint8,
full or reduced (1 / 2**shift: JPEG in the DCT domain), with the caps that keep a hostile or broken
file from costing time or memory. Errors are SceneError naming the file.

Big frames (issue 14.4): ``decode_shift`` picks per photo the coarsest scale at which every texel
the photo can serve is still sampled as from the full frame (its footprint's minor axis, over a
grid of every facade of the city it sees, >= DECODE_SAFETY x 2**shift photo pixels), so a bake
decodes, caches and uploads only what the resample reads; ``ReducedPhoto`` is that request.
"""
from __future__ import annotations

import logging
import os
import threading
import warnings as _pywarnings
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from PIL import Image

from ..camera import Calibration, Camera, project
from ..errors import SceneError

log = logging.getLogger(__name__)


#: EXIF tag 0x0112: 1 = the stored pixel grid is upright. Anything else means viewers rotate or
#: mirror the photo, and its grid may not match the calibration (conventions.md P14).
EXIF_ORIENTATION_TAG = 0x0112
#: Largest photo accepted, pixels. Aerial frames exceed PIL's decompression-bomb default (89 MP
#: warning, 179 MP error): e.g. 280 MP and 450 MP nadir heads. A header claiming more is refused.
MAX_PHOTO_PIXELS = 1_000_000_000
_PIL_OPEN_LOCK = threading.Lock()
#: Most PNG chunks / JPEG markers before the image data (real photos: a few dozen).
MAX_HEADER_SEGMENTS = 10_000


def _check_header_segments(path: Path) -> None:
    """Refuse a PNG or JPEG with more than MAX_HEADER_SEGMENTS chunks / markers before its
    image data: PIL walks them in Python (~10 us each), so a few MB of empty chunks would make
    one header read take seconds. Real photos have a few dozen. Other formats pass unchecked."""
    with open(path, "rb") as f:
        head = f.read(8)
        n = 0
        if head == b"\x89PNG\r\n\x1a\n":
            while n <= MAX_HEADER_SEGMENTS:
                rec = f.read(8)
                if len(rec) < 8 or rec[4:8] == b"IDAT":
                    return
                f.seek(int.from_bytes(rec[:4], "big") + 4, os.SEEK_CUR)
                n += 1
        elif head[:2] == b"\xff\xd8":
            f.seek(2)
            while n <= MAX_HEADER_SEGMENTS:
                rec = f.read(2)
                if len(rec) < 2 or rec[0] != 0xFF:
                    return                                   # PIL names what is wrong
                if rec[1] == 0xFF:                           # fill byte
                    f.seek(-1, os.SEEK_CUR)
                    continue
                if rec[1] == 0xDA:                           # start of scan: the header ends
                    return
                if not (0xD0 <= rec[1] <= 0xD7 or rec[1] == 0x01):
                    size = f.read(2)
                    if len(size) < 2:
                        return
                    f.seek(int.from_bytes(size, "big") - 2, os.SEEK_CUR)
                n += 1
        else:
            return
    what = "chunks" if head.startswith(b"\x89PNG") else "markers"
    raise SceneError(f"{path}: more than {MAX_HEADER_SEGMENTS} {what} before the image data: not a photo from a camera")


def _open_image(path: Path):
    """PIL.Image.open with PIL's decompression-bomb limit replaced by MAX_PHOTO_PIXELS for this
    call (PIL's module-global limit is lifted under a lock, only while the header is parsed).
    A PNG / JPEG header of more than MAX_HEADER_SEGMENTS segments is refused first."""

    _check_header_segments(path)
    with _PIL_OPEN_LOCK:
        saved = Image.MAX_IMAGE_PIXELS
        Image.MAX_IMAGE_PIXELS = None
        try:
            im = Image.open(path)
        finally:
            Image.MAX_IMAGE_PIXELS = saved
    w, h = im.size
    if w * h > MAX_PHOTO_PIXELS:
        im.close()
        raise SceneError(f"{path}: image header claims {w} x {h} px, more than MAX_PHOTO_PIXELS = {MAX_PHOTO_PIXELS}")
    return im


def read_image_size(path: Path) -> tuple[int, int]:
    """(width, height) in pixels from the image header only (no decode); SceneError on an
    unreadable header or an EXIF orientation other than 1 (pitfall P14)."""

    with _image_errors(path, "cannot read image header"), _pywarnings.catch_warnings():
        # PIL warns (to stderr) on damaged EXIF and TIFF tags it skips; the size is what matters here
        _pywarnings.simplefilter("ignore")
        with _open_image(path) as im:
            size = im.size
            # The base-class getexif reads the header's EXIF only: PNG's override decodes the whole
            # image to look for an eXIf chunk after the pixels (the PNG spec puts it before them).
            orientation = Image.Image.getexif(im).get(EXIF_ORIENTATION_TAG, 1)
    if orientation != 1:
        raise SceneError(f"{path}: EXIF orientation is {orientation}, not 1: viewers show this photo rotated or "
                         "mirrored while Metashape calibrates the stored pixel grid; re-save it upright without "
                         "the orientation tag")
    return int(size[0]), int(size[1])


def reduced_size(width: int, height: int, shift: int) -> tuple[int, int]:
    """(width, height) of a frame decoded at 1 / 2**shift: ceil of each (libjpeg's scaled IDCT and
    PIL's reduce both keep the last, partial block of pixels). Reduced pixel i covers full-frame
    pixels [i 2**shift, (i + 1) 2**shift)."""
    f = 1 << shift
    return -(-width // f), -(-height // f)


def decode_image(path: Path, shift: int = 0) -> np.ndarray:
    """Decode an image file to (h, w, 3) uint8 RGB, row 0 at the top, the stored pixel grid; with
    ``shift`` > 0 at 1 / 2**shift of its size (``reduced_size``): a JPEG in the DCT domain (PIL's
    draft, libjpeg's scaled IDCT: the full frame is never in memory), other formats decoded and
    box-reduced (PIL's reduce).

    The one place photos are decoded (``farm.cache.PhotoCache`` wraps it). 16-bit grey images keep
    their 8 high bits (mode "I" is taken as 16-bit, as older PIL reads 16-bit PNGs); grey,
    palette, CMYK and alpha images are converted to RGB."""
    with _image_errors(path, "cannot decode image"), _open_image(path) as im:
        full = im.size
        want = reduced_size(*full, shift)
        if shift and im.format == "JPEG" and min(full) >> shift:
            im.draft("RGB", (full[0] >> shift, full[1] >> shift))     # scale 2**shift exactly (PIL picks 8, 4, 2)
        if im.mode in ("I;16", "I;16B", "I;16L", "I"):
            grey = (np.clip(np.asarray(im, dtype=np.int64), 0, 65535) >> 8).astype(np.uint8)
            im = Image.fromarray(grey, "L")
        if im.mode != "RGB":
            im = im.convert("RGB")
        if im.size != want:       # not a JPEG (or one the draft could not scale): decode, then reduce
            im = im.reduce(1 << shift)
        if im.size != want:
            raise SceneError(f"{path}: decoded at 1/{1 << shift} it is {im.size[0]} x {im.size[1]} px, "
                             f"expected {want[0]} x {want[1]} px")
        # np.asarray goes through a bytes copy: a 150 MP decode peaks at 3.3 x its array (PIL's 4-byte
        # pixels + the bytes + the array), 1.44 GB; copying strips out peaks at 2.5 x but costs +0.8 CPU s
        # (the conversion is 0.45 of the decode's 1.1 CPU s), so the whole frame at once
        pixels = np.asarray(im, dtype=np.uint8)
    return np.ascontiguousarray(pixels)


#: a photo is decoded at 1 / 2**k only if the finest texel footprint it can serve (minor axis, photo
#: pixels) is >= DECODE_SAFETY x 2**k. 2: the anisotropic filter reads down to one level below
#: log2(minor axis) (measured on llvmpipe 22.3 over footprints of 2..16 px, axis ratios 1..15,
#: every rotation and shear: worst level - log2(minor) = -1.000; EXT_texture_filter_anisotropic's
#: N = ceil(major / minor) allows the same), x 1.1 for the footprint grid's gaps (the footprint
#: varies smoothly: < 2 % between grid points DECODE_GRID_M apart at the usual ranges).
DECODE_SAFETY = 2.2
#: finest decode scale: JPEG's DCT-domain scaling goes to 1/8
MAX_DECODE_SHIFT = 3
#: spacing (m) of the footprint grid over each facade's texture rectangle (at least 3 x 3 points,
#: at most DECODE_GRID_MAX per side)
DECODE_GRID_M = 2.0
DECODE_GRID_MAX = 17


@dataclass(frozen=True)
class FootprintGrid:
    """Points of every facade of a city where ``finest_footprint`` measures a photo's texel
    footprint: per facade its texture rectangle's corners + centre (a cheap cull), per grid point
    its world position and one texel's step along u and v. Float64 world metres."""

    corners: np.ndarray     # (n, 5, 3) texture-rectangle corners + centre
    normals: np.ndarray     # (n, 3)
    start: np.ndarray       # (n + 1,) facade i's points are points[start[i]:start[i + 1]]
    points: np.ndarray      # (P, 3)
    du: np.ndarray          # (P, 3) one texel along u
    dv: np.ndarray          # (P, 3) one texel along v


def footprint_grid(facades: Sequence[Any]) -> FootprintGrid:
    """The grid of ``facades`` (scene.facades.Facade: origin, u_axis, v_axis, size, texel_size,
    normal): every facade of the city, so that a photo's scale does not depend on a chunk."""
    n = len(facades)
    corners, pts, du, dv, start = np.zeros((n, 5, 3)), [], [], [], [0]
    normals = np.array([f.normal for f in facades], float).reshape(n, 3)
    for i, f in enumerate(facades):
        w, h = f.size
        ts = f.texel_size
        rect = np.array([(0, 0), (w, 0), (w, h), (0, h), (w / 2, h / 2)], float) * ts
        corners[i] = f.origin + rect[:, :1] * f.u_axis + rect[:, 1:] * f.v_axis
        nu = int(np.clip(np.ceil(w * ts / DECODE_GRID_M) + 1, 3, DECODE_GRID_MAX))
        nv = int(np.clip(np.ceil(h * ts / DECODE_GRID_M) + 1, 3, DECODE_GRID_MAX))
        # texel centres from the first to the last (the resample's fragments)
        a, b = np.meshgrid(np.linspace(0.5, max(w - 0.5, 0.5), nu) * ts, np.linspace(0.5, max(h - 0.5, 0.5), nv) * ts)
        p = f.origin + a.reshape(-1, 1) * f.u_axis + b.reshape(-1, 1) * f.v_axis
        pts.append(p)
        du.append(np.broadcast_to(ts * np.asarray(f.u_axis, float), p.shape))
        dv.append(np.broadcast_to(ts * np.asarray(f.v_axis, float), p.shape))
        start.append(start[-1] + len(p))
    cat = (lambda a: np.concatenate(a) if a else np.zeros((0, 3)))
    return FootprintGrid(corners, normals, np.array(start, np.int64), cat(pts), cat(du), cat(dv))


def _minor_axes(camera: Camera, x: np.ndarray, du: np.ndarray, dv: np.ndarray, normal: np.ndarray,
                max_incidence_deg: float) -> np.ndarray:
    """(P,) the minor axis (photo pixels) of one texel's footprint at world points ``x`` (texel steps
    du, dv; facade normals), NaN where the camera cannot serve the point (off the frame, behind,
    incidence >= max_incidence_deg)."""
    cal = camera.calibration
    pos = camera.exterior.position
    uv = project(np.concatenate([x, x + du, x + dv]), camera).reshape(3, len(x), 2)
    to_cam = pos - x
    cos_inc = (to_cam * normal).sum(axis=1) / np.sqrt((to_cam * to_cam).sum(axis=1))
    with np.errstate(invalid="ignore"):
        ok = ((uv[0, :, 0] >= 0) & (uv[0, :, 0] <= cal.width) & (uv[0, :, 1] >= 0) & (uv[0, :, 1] <= cal.height)
              & (cos_inc > np.cos(np.radians(max_incidence_deg))))
    fx, fy = uv[1] - uv[0], uv[2] - uv[0]
    a, b, c = (fx * fx).sum(-1), (fy * fy).sum(-1), (fx * fy).sum(-1)
    root = np.sqrt(((a - b) / 2) ** 2 + c * c)
    minor = np.sqrt(np.maximum((a + b) / 2 - root, 0.0))
    return np.where(ok & np.isfinite(minor), minor, np.nan)


def finest_footprint(camera: Camera, grid: FootprintGrid, max_incidence_deg: float, *,
                     stop_below: float = 0.0) -> float:
    """The smallest minor axis (photo pixels) of one texel's footprint over the grid points this
    camera can serve: in the frame, in front, incidence < max_incidence_deg (the others are never
    usable texels). The footprint is the resample's: the pixel steps of one texel along u and v
    (finite differences through the camera model), its minor axis their Jacobian's smaller singular
    value. inf where the photo serves no grid point. Occlusion is ignored (conservative).

    stop_below : the facades' corners and centres are measured first; when one of them is already
    below this, that value is returned without the grid (any value below it decides the same k)."""
    n = len(grid.corners)
    if n == 0:
        return float("inf")
    cal = camera.calibration
    pos = camera.exterior.position
    # cull facades: back-facing (a plane faces the camera everywhere or nowhere), or every corner off
    # one side of the frame (as stages.visibility.visible_facades; partly behind the camera: kept)
    facing = ((pos - grid.corners[:, 4]) * grid.normals).sum(axis=1) > 0.0
    uv = project(grid.corners[:, :4].reshape(-1, 3), camera).reshape(n, 4, 2)
    with np.errstate(invalid="ignore"):
        off = ((uv[..., 0] < 0).all(1) | (uv[..., 0] > cal.width).all(1)
               | (uv[..., 1] < 0).all(1) | (uv[..., 1] > cal.height).all(1) | np.isnan(uv[..., 0]).all(1))
    keep = np.flatnonzero(facing & ~off)
    if not len(keep):
        return float("inf")
    counts = grid.start[keep + 1] - grid.start[keep]
    # the facades' first grid points (a corner texel) and their grid's middle point first: cheap, and on
    # oblique photos a grazing wall there already decides k = 0
    first = np.concatenate([grid.start[keep], grid.start[keep] + counts // 2])
    cheap = _minor_axes(camera, grid.points[first], grid.du[first], grid.dv[first],
                        np.concatenate([grid.normals[keep]] * 2), max_incidence_deg)
    if np.isfinite(cheap).any() and np.nanmin(cheap) < stop_below:
        return float(np.nanmin(cheap))
    idx = np.repeat(grid.start[keep] - np.cumsum(np.r_[0, counts[:-1]]), counts) + np.arange(counts.sum())
    minor = _minor_axes(camera, grid.points[idx], grid.du[idx], grid.dv[idx],
                        np.repeat(grid.normals[keep], counts, axis=0), max_incidence_deg)
    return float(np.nanmin(minor)) if np.isfinite(minor).any() else float("inf")


def decode_shift(camera: Camera, grid: FootprintGrid, max_incidence_deg: float, *,
                 max_texture: int | None = None, name: str = "photo") -> int:
    """k in 0..MAX_DECODE_SHIFT: decode this photo at 1 / 2**k, the largest k with
    finest_footprint >= DECODE_SAFETY x 2**k (the levels below k of the full frame's mipmaps are
    never read). Depends on the photo and the whole city only, so chunked, distributed and single
    runs decode a photo alike.

    SceneError naming ``name`` when the frame is over ``max_texture`` px (GL_MAX_TEXTURE_SIZE) on
    either side: the photo itself could be decoded reduced to fit, but the depth + ID pass renders
    the whole frame at its calibration's size, and GL would silently make no target (a reduced or
    tiled depth pass is open work)."""
    cal = camera.calibration
    if max_texture and max(cal.width, cal.height) > max_texture:
        raise SceneError(f"{name}: {cal.width} x {cal.height} px is over the GL texture limit of {max_texture} px "
                         "(the depth + ID pass renders the whole frame): split or downscale the photo and its calibration")
    foot = finest_footprint(camera, grid, max_incidence_deg, stop_below=DECODE_SAFETY * 2.0)
    if foot == float("inf"):
        return 0        # serves nothing: never decoded for a texel anyway
    k = 0
    while k < MAX_DECODE_SHIFT and foot >= DECODE_SAFETY * 2.0 ** (k + 1):
        k += 1
    return k


def decode_shifts(photos: Sequence[Any], facades: Sequence[Any], max_incidence_deg: float,
                  max_texture: int | None = None) -> list[int]:
    """``decode_shift`` of each photo (scene.model.Photo) over ``facades``: every facade of the city."""
    grid = footprint_grid(facades)
    return [decode_shift(p.camera, grid, max_incidence_deg, max_texture=max_texture,
                         name=str(p.image) if not isinstance(p.image, np.ndarray) else p.id) for p in photos]


@dataclass(frozen=True)
class ReducedPhoto:
    """A photo to be decoded at 1 / 2**shift (shift >= 1): what the bake hands its photo loader
    (``Photo.load``'s place: ``load()``; ``farm.cache.PhotoCache.get`` keys it by its shift) in place
    of the Photo. id, image and calibration are the photo's (the calibration of the full frame)."""

    photo: Any
    shift: int

    @property
    def id(self) -> str:
        return self.photo.id

    @property
    def image(self):
        return self.photo.image

    @property
    def calibration(self) -> Calibration:
        return self.photo.calibration

    def load(self) -> np.ndarray:
        """(ceil(h / 2**shift), ceil(w / 2**shift), 3) uint8 RGB; an in-memory image is box-reduced."""
        cal = self.photo.calibration
        want = reduced_size(cal.width, cal.height, self.shift)
        if isinstance(self.photo.image, np.ndarray):
            full = self.photo.load()
            return np.asarray(Image.fromarray(np.ascontiguousarray(full[..., :3])).reduce(1 << self.shift))
        pixels = decode_image(self.photo.image, self.shift)
        if pixels.shape[:2] != want[::-1]:
            raise SceneError(f"{self.photo.image}: decoded at 1/{1 << self.shift} it is {pixels.shape[1]} x "
                             f"{pixels.shape[0]} px; its calibration ({cal.width} x {cal.height} px) says "
                             f"{want[0]} x {want[1]} px")
        return pixels


@contextmanager
def _image_errors(path: Path, doing: str):
    """Any error reading ``path`` as one SceneError "<path>: <doing>: <why>" (a missing file:
    "<path>: image not found"); PIL raises assorted errors (SyntaxError, struct.error, ...) on
    broken files."""
    try:
        yield
    except SceneError:
        raise
    except FileNotFoundError:
        raise SceneError(f"{path}: image not found") from None
    except OSError as exc:
        raise SceneError(f"{path}: {doing}: {exc.strerror or exc}") from None
    except Exception as exc:
        raise SceneError(f"{path}: {doing}: {type(exc).__name__}: {exc}") from None


def _check_image_size(path: Path, cal: Calibration, cal_source: str) -> None:
    w, h = read_image_size(path)
    if (w, h) != (cal.width, cal.height):
        raise SceneError(f"{path}: image is {w} x {h} px but its calibration {cal_source} says "
                         f"{cal.width} x {cal.height} px")
