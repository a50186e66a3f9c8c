"""The QA page's facade thumbnails (``qa.write_qa_report``): OUT/qa/thumbs/ (hole maps) and
OUT/qa/delivered/ (what a viewer shows), cut from the atlas pages or handed over by the caller
(the farm's merge: the chunks' blocks, no page decoded again), shrunk and encoded in threads."""
from __future__ import annotations

import logging
import os
from collections import deque
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
from PIL import Image

from ..stages.holes import REASON_SEEN
from .encode import ENCODE_THREADS
from .quality import read_png16

log = logging.getLogger(__name__)

FACADE_FOLDER = "facades"        # export.FACADE_FOLDER
THUMB_FOLDER = "qa/thumbs"
DELIVERED_FOLDER = "qa/delivered"
#: Longest side of a facade thumbnail, pixels (smaller facades keep their own size).
THUMB_MAX_PX = 128
#: zlib level of thumbnail PNGs (1: five times faster than 6, ~15 % larger; a city has a million).
THUMB_PNG_COMPRESS_LEVEL = 1
#: Thumbnails per sub-folder of qa/thumbs (a million facades make 1000 folders, not one huge one).
THUMBS_PER_FOLDER = 1000

#: ChartTexels(facade id) -> (rgba, seen): the (h, w, 4) uint8 texels of a facade's chart as its
#: atlas page holds them and the (h, w) bool "a photo supplied this texel" of its quality layer
ChartTexels = Callable[[int], "tuple[np.ndarray, np.ndarray]"]


def chart_rgba(page: np.ndarray, chart: dict) -> np.ndarray:
    """The texels of one chart, (h, w, 4) uint8 RGBA (a copy), cut from its atlas page.

    page : (H, W, 4) uint8, row 0 at the top. chart : report.json's ``{"page", "x", "y", "w", "h"}``,
    texels: the chart's top-left texel and size (the gutter around it is not included)."""
    x, y, w, h = (int(chart[k]) for k in ("x", "y", "w", "h"))
    if x < 0 or y < 0 or w < 1 or h < 1 or y + h > page.shape[0] or x + w > page.shape[1]:
        raise ValueError(f"chart {x},{y} {w}x{h} does not lie on a {page.shape[1]}x{page.shape[0]} page")
    return page[y:y + h, x:x + w].copy()


def thumbnail(rgba: np.ndarray, max_px: int = THUMB_MAX_PX) -> np.ndarray:
    """A facade texture shrunk to at most ``max_px`` on its longer side (never enlarged).

    rgba : (h, w, 4) uint8. Resampled with premultiplied alpha (a texel's colour does not bleed
    into holes), so a partly covered thumbnail pixel keeps partial alpha; RGB is 0 where alpha is 0.
    Returns (h', w', 4) uint8."""

    h, w = rgba.shape[:2]
    scale = min(1.0, max_px / max(h, w))
    size = (max(1, round(w * scale)), max(1, round(h * scale)))
    img = Image.fromarray(np.ascontiguousarray(rgba, np.uint8), "RGBA")
    if size != (w, h):
        img = img.convert("RGBa").resize(size, Image.Resampling.BOX).convert("RGBA")
    small = np.array(img, np.uint8)
    small[small[..., 3] == 0, :3] = 0
    return small


def thumb_path(facade_id: int, folder: str = THUMB_FOLDER) -> str:
    """A facade thumbnail's path relative to OUT (the page's script builds the same one); folder:
    THUMB_FOLDER (the hole map) or DELIVERED_FOLDER (what a viewer shows)."""
    return f"{folder}/{facade_id // THUMBS_PER_FOLDER}/{facade_id}.png"


def hole_policy(report: dict) -> str:
    """report.json's hole policy (``holes.policy``; "fill" for a report from before issue 15)."""
    holes = report.get("holes")
    policy = holes.get("policy") if isinstance(holes, dict) else None
    return str(policy) if policy else "fill"


def delivered_rgba(rgba: np.ndarray, policy: str) -> np.ndarray:
    """What a viewer shows of a chart's texels: alpha 255 (the material is opaque, so the hole
    policy's RGB shows where no photo saw), except under the ``mask`` policy, whose alpha the
    viewer uses (holes see through). rgba : (h, w, 4) uint8; returns a new array."""
    out = np.array(rgba, np.uint8, copy=True)
    if policy != "mask":
        out[..., 3] = 255
    return out


def _quality_seen(out: Path, report: dict, k: int, problems: list[str]) -> np.ndarray | None:
    """(H, W) bool "a photo supplied this texel" of atlas page k from its quality layer
    (report.json files.quality[k]), or None when there is none or it cannot be read."""
    listed = (report.get("files") or {}).get("quality") or []
    entry = listed[k] if 0 <= k < len(listed) and isinstance(listed[k], dict) else None
    if not entry or not entry.get("file"):
        return None
    try:
        return (read_png16(out / str(entry["file"]))[..., 3] & 255) == REASON_SEEN
    except (OSError, ValueError, ImportError) as exc:
        problems.append(f"qa: {entry['file']}: cannot read the quality layer ({exc}); hole maps from the atlas alpha")
        return None


def _save_thumbnails(out: Path, fid: int, rgba: np.ndarray, seen: np.ndarray | None, policy: str) -> tuple[int, int]:
    """The hole map (alpha 0 where no photo supplied a texel: ``seen`` when given, else the
    texels' own alpha) and the delivered texture of facade ``fid``; returns the thumbnails' (w, h)."""
    holes = rgba if seen is None else np.concatenate([rgba[..., :3], np.where(seen, 255, 0).astype(np.uint8)[..., None]], axis=-1)
    for folder, img in ((THUMB_FOLDER, holes), (DELIVERED_FOLDER, delivered_rgba(rgba, policy))):
        small = thumbnail(img)
        path = out / thumb_path(fid, folder)
        path.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(small, "RGBA").save(path, format="PNG", compress_level=THUMB_PNG_COMPRESS_LEVEL)
    return small.shape[1], small.shape[0]


def write_thumbnails(out: Path, report: dict, facades: list[dict], problems: list[str],
                     charts: ChartTexels | None = None) -> dict[int, tuple[int, int]]:
    """Write qa/thumbs/ for every baked facade; returns {facade id: (width, height)} of those written.

    Charts are cut from their atlas page (report["files"]["atlas"][page]["file"]), one page decoded
    at a time, or taken from ``charts`` when given (write_qa_report); a baked facade without a chart
    uses facades/<id>.png when it exists. Pages or charts that cannot be read are appended to
    ``problems`` and skipped. The thumbnails are shrunk and encoded in ENCODE_THREADS threads (PIL's
    resize and zlib release the GIL), a few facades ahead of the one being cut."""

    pages = (report.get("files") or {}).get("atlas") or []
    by_page: dict[int, list[dict]] = {}
    loose = []
    for e in facades:
        if not e.get("baked"):
            continue
        chart = e.get("chart")
        if isinstance(chart, dict) and "page" in chart:
            by_page.setdefault(int(chart["page"]), []).append(e)
        else:
            loose.append(e)
    written: dict[int, tuple[int, int]] = {}
    policy = hole_policy(report)
    jobs: deque = deque()
    with ThreadPoolExecutor(max_workers=ENCODE_THREADS, thread_name_prefix="fxtex-thumbs") as pool:

        def save(fid: int, rgba: np.ndarray, seen: np.ndarray | None = None) -> None:
            jobs.append((fid, pool.submit(_save_thumbnails, out, fid, rgba, seen, policy)))
            while len(jobs) > 4 * ENCODE_THREADS:       # a few ahead, not the whole city's charts
                done_fid, job = jobs.popleft()
                written[done_fid] = job.result()

        for k in sorted(by_page):
            if charts is not None:
                for e in by_page[k]:
                    save(int(e["id"]), *charts(int(e["id"])))
                continue
            name = pages[k].get("file") if 0 <= k < len(pages) and isinstance(pages[k], dict) else None
            if not name:
                problems.append(f"qa: atlas page {k} is not listed in report.json; {len(by_page[k])} facades have no thumbnail")
                continue
            try:
                with Image.open(out / name) as img:
                    page = np.asarray(img.convert("RGBA"))
            except (OSError, ValueError, Image.DecompressionBombError) as exc:
                problems.append(f"qa: {name}: cannot read the atlas page ({exc}); {len(by_page[k])} facades have no thumbnail")
                continue
            seen = _quality_seen(out, report, k, problems)
            if seen is not None and seen.shape != page.shape[:2]:
                problems.append(f"qa: the quality layer of atlas page {k} is not the page's size; hole maps from the atlas alpha")
                seen = None
            for e in by_page[k]:
                try:
                    c = e["chart"]
                    save(int(e["id"]), chart_rgba(page, c),
                         None if seen is None else seen[int(c["y"]):int(c["y"]) + int(c["h"]), int(c["x"]):int(c["x"]) + int(c["w"])])
                except ValueError as exc:
                    problems.append(f"qa: facade {e['id']}: {exc} ({name}); no thumbnail")
            del page, seen
        try:   # one listing, not a stat per facade
            own = set(os.listdir(out / FACADE_FOLDER)) if loose else set()
        except OSError:
            own = set()
        for e in loose:
            if f"{int(e['id'])}.png" not in own:
                continue
            path = out / FACADE_FOLDER / f"{int(e['id'])}.png"
            try:
                with Image.open(path) as img:
                    save(int(e["id"]), np.asarray(img.convert("RGBA")))
            except (OSError, ValueError, Image.DecompressionBombError) as exc:
                problems.append(f"qa: {path.relative_to(out)}: cannot read ({exc}); no thumbnail")
        while jobs:
            done_fid, job = jobs.popleft()
            written[done_fid] = job.result()
    for p in problems:
        log.warning("%s", p)
    return written
