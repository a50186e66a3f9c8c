"""Photo files: header reads (size, EXIF orientation; no decode) and full decodes to (h, w, 3) uint8,
with the caps that keep a hostile or broken file from costing time or memory. Errors are SceneError
naming the file.
"""
from __future__ import annotations

import logging
import os
import threading
import warnings as _pywarnings
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from PIL import Image

from ..camera import Calibration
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


def decode_image(path: Path) -> np.ndarray:
    """Decode an image file to (h, w, 3) uint8 RGB, row 0 at the top, the stored pixel grid.

    The one place photos are decoded (a later byte-budget cache wraps this function). 16-bit
    grey images keep their 8 high bits (mode "I" is taken as 16-bit, as older PIL reads 16-bit
    PNGs); grey, palette, CMYK and alpha images are converted to RGB."""
    with _image_errors(path, "cannot decode image"), _open_image(path) as im:
        if im.mode in ("I;16", "I;16B", "I;16L", "I"):
            grey = np.clip(np.asarray(im, dtype=np.int64), 0, 65535) >> 8
            return np.repeat(grey.astype(np.uint8)[:, :, None], 3, axis=2)
        if im.mode != "RGB":
            im = im.convert("RGB")
        pixels = np.asarray(im, dtype=np.uint8)
    return np.ascontiguousarray(pixels)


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
