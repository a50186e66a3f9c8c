"""The photo cache (fxtex.farm.cache): byte budget, LRU order, one decode per photo across threads."""
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fxtex.errors import FxtexError, SceneError
from fxtex.farm.cache import PhotoCache, parse_bytes
from fxtex.scene.load import Photo


class CountingPhoto:
    """A Photo stand-in: ``load`` decodes the file like Photo.load and counts its calls."""

    def __init__(self, path: Path, delay: float = 0.0):
        self.image = path
        self.id = path.stem
        self.loads = 0
        self.delay = delay

    def load(self):
        self.loads += 1
        time.sleep(self.delay)
        from fxtex.scene.images import decode_image
        return decode_image(self.image)


def photo_file(tmp_path: Path, name: str, w: int = 40, h: int = 30, value: int = 0) -> Path:
    path = tmp_path / f"{name}.png"
    Image.fromarray(np.full((h, w, 3), value, np.uint8)).save(path)
    return path


@pytest.mark.parametrize("text,expect", [("2GB", 2 * 10**9), ("512MiB", 512 * 2**20), ("0", 0), ("1.5 kb", 1500),
                                         ("100", 100), ("3gib", 3 * 2**30)])
def test_sizes_parse_with_si_and_iec_units(text, expect):
    assert parse_bytes(text) == expect


@pytest.mark.parametrize("text", ["", "-1GB", "2 parsecs", "GB", "1e3"])
def test_bad_sizes_name_the_text(text):
    with pytest.raises(FxtexError, match="cannot read"):
        parse_bytes(text)


def test_kept_photos_stay_within_the_budget_least_recently_used_out_first(tmp_path):
    photos = [CountingPhoto(photo_file(tmp_path, f"p{i}", value=i)) for i in range(4)]
    one = 40 * 30 * 3
    cache = PhotoCache(2 * one + 10)          # room for two
    for p in photos[:2]:
        cache.get(p)
    cache.get(photos[0])                      # p0 is now the most recent: p1 goes first
    cache.get(photos[2])
    assert len(cache) == 2 and cache.stats.bytes <= cache.budget and cache.stats.peak_bytes <= cache.budget
    cache.get(photos[0])
    assert photos[0].loads == 1               # kept
    cache.get(photos[1])
    assert photos[1].loads == 2               # evicted, decoded again
    assert cache.stats.evictions >= 2


def test_a_photo_larger_than_the_budget_is_returned_but_not_kept(tmp_path):
    p = CountingPhoto(photo_file(tmp_path, "big"))
    cache = PhotoCache(100)
    assert cache.get(p).shape == (30, 40, 3)
    cache.get(p)
    assert p.loads == 2 and len(cache) == 0 and cache.stats.oversize == 2


def test_concurrent_requests_for_one_photo_decode_it_once(tmp_path):
    p = CountingPhoto(photo_file(tmp_path, "slow"), delay=0.2)
    cache = PhotoCache("1MB")
    got = []
    threads = [threading.Thread(target=lambda: got.append(cache.get(p))) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert p.loads == 1 and len(got) == 4 and all(g is got[0] for g in got)
    assert not got[0].flags.writeable         # shared: read-only


def test_an_unreadable_photo_raises_its_scene_error_and_is_not_kept(tmp_path):
    path = tmp_path / "broken.jpg"
    path.write_bytes(b"\xff\xd8\xff\xe0 not a jpeg")
    cache = PhotoCache("1MB")
    for _ in range(2):
        with pytest.raises(SceneError, match="broken.jpg"):
            cache.get(CountingPhoto(path))
    assert len(cache) == 0


def test_a_photo_replaced_on_disk_is_decoded_again(tmp_path):
    path = photo_file(tmp_path, "p", value=10)
    p = CountingPhoto(path)
    cache = PhotoCache("1MB")
    assert cache.get(p)[0, 0, 0] == 10
    Image.fromarray(np.full((30, 40, 3), 99, np.uint8)).save(path)
    st = path.stat()
    import os
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))
    assert cache.get(p)[0, 0, 0] == 99 and p.loads == 2


def test_in_memory_photos_bypass_the_cache():
    from fxtex.camera import Calibration, ExteriorOrientation

    img = np.zeros((4, 6, 3), np.uint8)
    photo = Photo("mem", 0, ExteriorOrientation(np.zeros(3), np.eye(3)), img, Calibration(6, 4, 5.0))
    cache = PhotoCache("1MB")
    assert cache.get(photo) is img and len(cache) == 0
