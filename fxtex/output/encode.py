"""Encoding the atlas pages (issue 14.5): PNG (zlib level PNG_COMPRESS_LEVEL), JPEG or WebP
(``texture_format``), once per page, in a pool of threads beside the caller's work (zlib, libjpeg
and libwebp release the GIL). ``export`` and the farm's merge write what this returns."""
from __future__ import annotations

import io
import os
from collections import deque
from concurrent.futures import ThreadPoolExecutor
from typing import Iterable, Iterator

import numpy as np
from PIL import Image

from ..errors import OutputError

#: zlib level of the PNG pages. 1 (issue 14.5): on the M scene's 4096 x 512 page 0.17 s instead of
#: 0.78 s at Pillow's default 6, for 18 % more bytes (1.46 MB instead of 1.23 MB; BENCHMARKS.md).
PNG_COMPRESS_LEVEL = 1
#: JPEG quality of the pages under texture_format = jpeg (90: no visible blocking on facade photos),
#: chroma subsampled 4:2:0 (stated, so another Pillow's default cannot change the bytes).
JPEG_QUALITY = 90
JPEG_SUBSAMPLING = "4:2:0"
#: WebP (lossy) quality and effort of the pages under texture_format = webp; the alpha is lossless
#: and ``exact`` keeps the RGB under alpha 0 (an opaque material shows the filled holes' colours).
WEBP_QUALITY, WEBP_METHOD = 90, 4
#: WebP's largest image edge, pixels (libwebp)
WEBP_MAX_EDGE = 16383
#: file extension and glTF / CityGML mime type of each texture_format (settings.TEXTURE_FORMATS)
TEXTURE_EXTENSIONS = {"png": ".png", "jpeg": ".jpg", "webp": ".webp"}
TEXTURE_MIME = {"png": "image/png", "jpeg": "image/jpeg", "webp": "image/webp"}
#: threads encoding atlas pages (zlib, libjpeg and libwebp release the GIL: the pages encode side
#: by side, and beside the OBJ / GLB / report work of the main thread)
ENCODE_THREADS = max(1, min(4, os.cpu_count() or 1))


def png_bytes(rgba: np.ndarray) -> bytes:
    """PNG file of an (h, w, 4) uint8 RGBA image (8 bits per channel, zlib level PNG_COMPRESS_LEVEL)."""

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgba, dtype=np.uint8), "RGBA").save(
        buf, format="PNG", compress_level=PNG_COMPRESS_LEVEL)
    return buf.getvalue()


def image_bytes(rgba: np.ndarray, fmt: str = "png") -> bytes:
    """The file of an (h, w, 4) uint8 RGBA atlas page in texture format ``fmt``: PNG (``png_bytes``),
    JPEG (RGB only: the alpha is dropped; JPEG_QUALITY) or lossy WebP with lossless alpha
    (WEBP_QUALITY; OutputError for an edge over WEBP_MAX_EDGE). Deterministic: the same texels
    give the same bytes (a chunked bake's merge writes what an unchunked bake writes)."""
    if fmt == "png":
        return png_bytes(rgba)
    rgba = np.ascontiguousarray(rgba, dtype=np.uint8)
    buf = io.BytesIO()
    if fmt == "jpeg":
        Image.fromarray(np.ascontiguousarray(rgba[..., :3]), "RGB").save(
            buf, format="JPEG", quality=JPEG_QUALITY, subsampling=JPEG_SUBSAMPLING, optimize=False)
    elif fmt == "webp":
        if max(rgba.shape[:2]) > WEBP_MAX_EDGE:
            raise OutputError(f"an atlas page of {rgba.shape[1]} x {rgba.shape[0]} texels is larger than WebP "
                              f"allows ({WEBP_MAX_EDGE}); use texture_format png or jpeg")
        Image.fromarray(rgba, "RGBA").save(buf, format="WEBP", quality=WEBP_QUALITY, method=WEBP_METHOD,
                                           alpha_quality=100, exact=True)
    else:
        raise ValueError(f"unknown texture format {fmt!r}")
    return buf.getvalue()


def encode_pages(pages: Iterable[np.ndarray], fmt: str = "png", threads: int | None = None,
                 encode=None) -> Iterator[bytes]:
    """The encoded file (``image_bytes``; ``encode(rgba)`` when given) of each page of ``pages``, in
    order, encoded in a pool of ``threads`` (ENCODE_THREADS) threads. The first pages are handed to the pool at once (before
    the result is iterated), later ones as earlier ones are taken, so at most threads + 1 pages wait
    encoded or raw beside the one being built; an encoding error is raised when its page is taken."""
    return _PageEncoder(iter(pages), fmt, ENCODE_THREADS if threads is None else max(1, int(threads)), encode)


class _PageEncoder:
    def __init__(self, pages: Iterator[np.ndarray], fmt: str, threads: int, encode=None):
        if fmt not in TEXTURE_EXTENSIONS:
            raise ValueError(f"unknown texture format {fmt!r}")
        self._pages, self._fmt, self._ahead, self._encode = pages, fmt, threads + 1, encode
        self._pool = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="fxtex-encode")
        self._queue: deque = deque()
        self._fill()

    def _fill(self) -> None:
        while len(self._queue) < self._ahead:
            page = next(self._pages, None)
            if page is None:
                return
            # the module-level functions, looked up per page (tests replace png_bytes)
            job = self._encode or ((lambda p: png_bytes(p)) if self._fmt == "png" else
                                   (lambda p, f=self._fmt: image_bytes(p, f)))
            self._queue.append(self._pool.submit(job, page))

    def __iter__(self):
        return self

    def __next__(self) -> bytes:
        try:
            if not self._queue:
                self._fill()
            if not self._queue:
                raise StopIteration
            data = self._queue.popleft().result()
            self._fill()
            return data
        except BaseException:
            self.close()
            raise

    def close(self) -> None:
        for f in self._queue:
            f.cancel()
        self._queue.clear()
        self._pool.shutdown(wait=True)

    def __del__(self):
        pool = getattr(self, "_pool", None)       # None: __init__ refused the format
        if pool is not None:
            pool.shutdown(wait=False)
