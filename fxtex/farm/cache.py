"""Decoded photos under a byte budget: ``PhotoCache(budget).get(photo)``.

A render-farm process bakes chunk after chunk of nearby buildings, and neighbouring chunks see
the same photos; decoding a 100 MP oblique costs more than resampling it. The cache keeps the
most recently used decoded photos while their total size stays within ``budget_bytes`` and
drops the least recently used first, so a process's memory for photos is bounded by the budget
(plus the photos in use: the bake holds the current one and decodes one ahead), whatever the
number of photos in the scene.

Thread-safe: the bake decodes one photo ahead in a worker thread while the main thread reads the
cache. Two threads asking for the same photo at once decode it once. Decoding goes through
``Photo.load`` (``scene.decode_image``, the one place photos are decoded); its SceneError for a
corrupt or missing file passes through unchanged and nothing is cached for it.

Big frames (issue 14.4): the bake may ask for a photo decoded at 1 / 2**k (``scene.images.ReducedPhoto``,
chosen per photo from the whole city, so every chunk asks for the same k); entries are keyed by that
scale too and charged their decoded bytes, so a 150 MP frame decoded at 1/4 costs the budget 28 MB.
A bake process's peak is this budget plus a constant of its largest frame of P pixels at scale k, about
12 P (the full-frame depth + ID targets) + 22 P / 4**k bytes (the photo texture with llvmpipe's mipmap
transient, the frame being resampled and the next one decoding): 5.1 GB at 151 MP and k = 0 (4.6 GB
measured), 2.6 GB at k = 1 (BENCHMARKS.md "150 MP frames").
"""
from __future__ import annotations

import logging
import os
import re
import threading
from collections import OrderedDict
from concurrent.futures import Future
from dataclasses import dataclass

import numpy as np

from ..errors import FxtexError

log = logging.getLogger(__name__)

#: Multipliers of the size units ``parse_bytes`` accepts (case-insensitive). SI prefixes are
#: powers of 1000, IEC ones (KiB, MiB, ...) powers of 1024; a bare number is bytes.
BYTE_UNITS = {
    "": 1, "b": 1,
    "k": 10**3, "kb": 10**3, "m": 10**6, "mb": 10**6, "g": 10**9, "gb": 10**9, "t": 10**12, "tb": 10**12,
    "kib": 2**10, "mib": 2**20, "gib": 2**30, "tib": 2**40,
}
#: Default budget of ``--photo-cache`` per process (about twenty 100 MP photos).
DEFAULT_BUDGET = "2GB"

_SIZE = re.compile(r"^\s*(\d+(?:\.\d*)?|\.\d+)\s*([a-zA-Z]*)\s*$")


def parse_bytes(text: str | int) -> int:
    """``"2GB"`` -> 2000000000, ``"512MiB"`` -> 536870912, ``"0"`` -> 0 (bytes, rounded down).

    FxtexError naming the text for anything else (negative numbers, unknown units)."""
    if isinstance(text, int) and not isinstance(text, bool):
        if text < 0:
            raise FxtexError(f"photo cache size must not be negative, got {text}")
        return text
    m = _SIZE.match(str(text))
    unit = m.group(2).lower() if m else None
    if m is None or unit not in BYTE_UNITS:
        raise FxtexError(f"cannot read {text!r} as a size: expected a number and a unit such as 2GB, 512MiB or 0")
    return int(float(m.group(1)) * BYTE_UNITS[unit])


@dataclass
class CacheStats:
    hits: int = 0
    misses: int = 0
    evictions: int = 0
    #: decoded photos too large for the whole budget (returned, never kept)
    oversize: int = 0
    bytes: int = 0
    peak_bytes: int = 0


class PhotoCache:
    """LRU cache of decoded photos, at most ``budget_bytes`` of pixel data kept.

    ``get(photo)`` returns the (h, w, 3) uint8 RGB array of ``photo.load()`` (read-only: it may be
    shared with other callers); ``photo`` is a Photo or a ``ReducedPhoto`` (decoded at 1 / 2**shift).
    Entries are keyed by the image path, its size, its modification time and the decode shift, so a
    photo replaced on disk is decoded again, and charged their decoded bytes. In-memory images
    bypass the cache."""

    def __init__(self, budget_bytes: int | str = DEFAULT_BUDGET):
        self.budget = parse_bytes(budget_bytes)
        self.stats = CacheStats()
        self._items: OrderedDict[tuple, np.ndarray] = OrderedDict()
        self._loading: dict[tuple, Future] = {}
        self._lock = threading.Lock()

    def get(self, photo) -> np.ndarray:
        if isinstance(photo.image, np.ndarray):
            return photo.load()
        key = _key(photo)
        with self._lock:
            hit = self._items.get(key)
            if hit is not None:
                self._items.move_to_end(key)
                self.stats.hits += 1
                return hit
            pending = self._loading.get(key)
            if pending is None:             # this thread decodes it
                pending = self._loading[key] = Future()
                self.stats.misses += 1
                owner = True
            else:                           # another thread is decoding it: wait for that
                owner = False
        if not owner:
            return pending.result()
        try:
            image = photo.load()
        except BaseException as exc:
            with self._lock:
                del self._loading[key]
            pending.set_exception(exc)
            raise
        image.setflags(write=False)
        with self._lock:
            del self._loading[key]
            self._insert(key, image)
        pending.set_result(image)
        return image

    def _insert(self, key: tuple, image: np.ndarray) -> None:
        size = int(image.nbytes)
        if size > self.budget:
            self.stats.oversize += 1
            return
        while self._items and self.stats.bytes + size > self.budget:
            _, old = self._items.popitem(last=False)
            self.stats.bytes -= int(old.nbytes)
            self.stats.evictions += 1
        self._items[key] = image
        self.stats.bytes += size
        self.stats.peak_bytes = max(self.stats.peak_bytes, self.stats.bytes)

    def __len__(self) -> int:
        with self._lock:
            return len(self._items)

    def clear(self) -> None:
        with self._lock:
            self._items.clear()
            self.stats.bytes = 0


def _key(photo) -> tuple:
    path = os.fspath(photo.image)
    shift = int(getattr(photo, "shift", 0))      # ReducedPhoto: the scale it is decoded at
    try:
        st = os.stat(path)
        return (path, st.st_size, st.st_mtime_ns, shift)
    except OSError:
        return (path, -1, -1, shift)   # missing: Photo.load raises the SceneError that names it
