"""The QA report of an output folder: ``write_qa_report(out)`` writes ``OUT/report.html``.

A static page a reviewer opens after a run, from ``OUT/report.json`` and the atlas pages only:

    report.html                  overall figures, warnings, a table of buildings (sortable by coverage
                                 and by their worst facade), per-stage timings, photos, settings
    qa/thumbs/<id // 1000>/<id>.png
                                 each baked facade's texture, cut from its atlas page at the chart
                                 position in report.json (facades/<id>.png when there is no chart),
                                 at most THUMB_MAX_PX on its longer side, RGBA: alpha 0 where no photo
                                 supplied the texel; the page shows alpha 0 as magenta checks
    qa/detail/<k>.js             the facades of buildings k * DETAIL_CHUNK_BUILDINGS ... (building
                                 index order): kind, coverage, photos used, incidence, GSD, chart

Scaling (100k buildings, a million facades): the page embeds one compact JSON row per building and
per photo, and its inline script renders the tables ROWS_PER_PAGE rows at a time (sort, filter and
page in the browser); a building's facades are loaded from their qa/detail chunk (a local script,
so it works from file://) only when its row is opened. Thumbnails load lazily. Nothing is fetched
from the network; the page needs only OUT itself.
"""
from __future__ import annotations

import gc
import html
import json
import logging
import math
import os
import shutil
from pathlib import Path

import numpy as np
from PIL import Image

from ..errors import OutputError
from .qa_page import PAGE_CSS, PAGE_HTML, PAGE_JS

log = logging.getLogger(__name__)


REPORT_JSON = "report.json"      # export.REPORT_FILE (not imported: export calls this module)
REPORT_HTML = "report.html"
FACADE_FOLDER = "facades"        # export.FACADE_FOLDER
QA_FOLDER = "qa"
THUMB_FOLDER = "qa/thumbs"
DETAIL_FOLDER = "qa/detail"
#: Longest side of a facade thumbnail, pixels (smaller facades keep their own size).
THUMB_MAX_PX = 128
#: zlib level of thumbnail PNGs (1: five times faster than 6, ~15 % larger; a city has a million).
THUMB_PNG_COMPRESS_LEVEL = 1
#: Thumbnails per sub-folder of qa/thumbs (a million facades make 1000 folders, not one huge one).
THUMBS_PER_FOLDER = 1000
#: Table rows rendered at a time by the page's script.
ROWS_PER_PAGE = 500
#: Buildings per qa/detail chunk file.
DETAIL_CHUNK_BUILDINGS = 500
#: Coverage (fraction of a polygon's texels a photo supplied) below which a value is flagged.
COVERAGE_WARN = 0.95
COVERAGE_BAD = 0.80
#: Keys of report.json that list problems of the run (strings or objects), shown as warnings.
WARNING_KEYS = ("warnings", "skipped")
#: One building of the embedded table, in this order (the script indexes rows by these names).
BUILDING_FIELDS = ("index", "name", "facades", "baked", "texels", "covered", "coverage", "worst_coverage",
                   "worst_facade", "worst_kind", "worst_thumb", "photos", "incidence_deg", "gsd_m", "chunk")
#: One facade of a qa/detail chunk, in this order.
FACADE_FIELDS = ("id", "kind", "area_m2", "texel_size_m", "size_texels", "baked", "polygon_texels",
                 "covered_texels", "coverage", "master_photo", "photos_used", "incidence_deg", "gsd_m",
                 "chart", "thumb")
#: One photo of the embedded photo table.
PHOTO_FIELDS = ("id", "facades_visible", "facades_served", "facades_used", "texels_supplied", "seconds")


def write_qa_report(out: Path) -> Path:
    """Write ``out/report.html`` and ``out/qa/`` (thumbnails, facade details) from ``out/report.json``
    and the atlas pages it names; returns the page's path. An existing ``out/qa`` is replaced.

    out : an output folder as ``export.write_output`` writes it (or its temporary folder). A missing
    or unreadable report.json raises OutputError; a missing or unreadable atlas page only costs the
    thumbnails of its facades (listed as a warning on the page and in the log)."""
    out = Path(out)
    collecting = gc.isenabled()
    gc.disable()   # millions of small acyclic rows: the cyclic collector would cost ~40 % of the time
    try:
        return _write_qa_report(out)
    finally:
        if collecting:
            gc.enable()


def _write_qa_report(out: Path) -> Path:
    path = out / REPORT_JSON
    try:
        report = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise OutputError(f"{path}: cannot read the report for the QA page: {exc}") from exc
    if not isinstance(report, dict) or not isinstance(report.get("facades"), list):
        raise OutputError(f"{path}: not an fxtex report (no 'facades' list)")
    qa = out / QA_FOLDER
    if qa.is_dir() and not qa.is_symlink():
        shutil.rmtree(qa)
    elif qa.exists() or qa.is_symlink():
        qa.unlink()
    (out / THUMB_FOLDER).mkdir(parents=True)
    (out / DETAIL_FOLDER).mkdir(parents=True)

    problems: list[str] = []
    facades = sorted(report["facades"], key=lambda e: int(e["id"]))
    thumbs = write_thumbnails(out, report, facades, problems)
    photo_ids = [str(p["id"]) for p in report.get("photos", [])]
    photo_index = {pid: i for i, pid in enumerate(photo_ids)}
    for e in facades:   # a photo a facade names but the photo list lacks still gets a name
        for pid in e.get("photos_used") or []:
            if pid not in photo_index:
                photo_index[pid] = len(photo_ids)
                photo_ids.append(pid)
    buildings = building_rows(facades, thumbs)
    _write_details(out, facades, buildings, thumbs, photo_index)
    page = out / REPORT_HTML
    page.write_text(report_html(report, buildings, photo_ids, problems), encoding="utf-8")
    log.info("wrote %s (%d buildings, %d thumbnails)", page, len(buildings), len(thumbs))
    return page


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


def thumb_path(facade_id: int) -> str:
    """A facade thumbnail's path relative to OUT (the page's script builds the same one)."""
    return f"{THUMB_FOLDER}/{facade_id // THUMBS_PER_FOLDER}/{facade_id}.png"


def write_thumbnails(out: Path, report: dict, facades: list[dict], problems: list[str]) -> dict[int, tuple[int, int]]:
    """Write qa/thumbs/ for every baked facade; returns {facade id: (width, height)} of those written.

    Charts are cut from their atlas page (report["files"]["atlas"][page]["file"]), one page decoded
    at a time; a baked facade without a chart uses facades/<id>.png when it exists. Pages or charts
    that cannot be read are appended to ``problems`` and skipped."""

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

    def save(fid: int, rgba: np.ndarray) -> None:
        small = thumbnail(rgba)
        path = out / thumb_path(fid)
        path.parent.mkdir(exist_ok=True)
        Image.fromarray(small, "RGBA").save(path, format="PNG", compress_level=THUMB_PNG_COMPRESS_LEVEL)
        written[fid] = (small.shape[1], small.shape[0])

    for k in sorted(by_page):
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
        for e in by_page[k]:
            try:
                save(int(e["id"]), chart_rgba(page, e["chart"]))
            except ValueError as exc:
                problems.append(f"qa: facade {e['id']}: {exc} ({name}); no thumbnail")
        del page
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
    for p in problems:
        log.warning("%s", p)
    return written


def _num(x, digits: int):
    """A JSON number rounded to ``digits`` decimals (keeps the page small), None if not finite."""
    if x is None:
        return None
    x = float(x)
    return round(x, digits) if math.isfinite(x) else None


def _texel_weighted(entries: list[dict], key: str) -> float | None:
    num = den = 0.0
    for e in entries:
        v, n = e.get(key), e.get("covered_texels") or 0
        if v is not None and n > 0 and math.isfinite(float(v)):
            num += n * float(v)
            den += n
    return num / den if den > 0 else None


def building_rows(facades: list[dict], thumbs: dict[int, tuple[int, int]]) -> list[list]:
    """One row (BUILDING_FIELDS) per building that has facades in the report, in building index order.

    coverage : covered / polygon texels over the building's baked facades (None when none is baked).
    worst_* : the baked facade with the lowest coverage (lowest id on ties). photos : distinct photos
    used. incidence_deg, gsd_m : the facades' means weighted by their covered texels."""
    groups: dict[int, list[dict]] = {}
    for e in facades:
        groups.setdefault(int(e["building_index"]), []).append(e)
    rows = []
    for pos, bi in enumerate(sorted(groups)):
        group = groups[bi]
        baked = [e for e in group if e.get("baked")]
        texels = sum(int(e.get("polygon_texels") or 0) for e in baked)
        covered = sum(int(e.get("covered_texels") or 0) for e in baked)
        worst = min(baked, key=lambda e: (float(e.get("coverage") or 0.0), int(e["id"]))) if baked else None
        photos = {p for e in baked for p in e.get("photos_used") or []}
        wid = int(worst["id"]) if worst else None
        rows.append([bi, str(group[0].get("building", "")), len(group), len(baked), texels, covered,
                     _num(covered / texels, 4) if texels else None,
                     _num(worst.get("coverage") or 0.0, 4) if worst else None, wid,
                     str(worst.get("kind", "")) if worst else None,
                     list(thumbs[wid]) if wid in thumbs else None, len(photos),
                     _num(_texel_weighted(baked, "mean_incidence_deg"), 2),
                     _num(_texel_weighted(baked, "mean_gsd_m"), 4), pos // DETAIL_CHUNK_BUILDINGS])
    return rows


def facade_row(e: dict, thumbs: dict[int, tuple[int, int]], photo_index: dict[str, int]) -> list:
    """One facade of a detail chunk (FACADE_FIELDS); photos as indices into the page's photo list,
    photos_used as [[photo, texels supplied], ...] in the report's order (master first)."""
    fid = int(e["id"])
    by_photo = e.get("texels_by_photo") or {}
    chart = e.get("chart")
    master = e.get("master_photo")
    return [fid, str(e.get("kind", "")), _num(e.get("area_m2"), 2), _num(e.get("texel_size_m"), 4),
            list(e.get("size_texels") or []), bool(e.get("baked")), int(e.get("polygon_texels") or 0),
            int(e.get("covered_texels") or 0), _num(e.get("coverage") or 0.0, 4),
            photo_index.get(master) if master is not None else None,
            [[photo_index[p], int(by_photo.get(p, 0))] for p in e.get("photos_used") or []],
            _num(e.get("mean_incidence_deg"), 2), _num(e.get("mean_gsd_m"), 4),
            [int(chart[k]) for k in ("page", "x", "y", "w", "h")] if isinstance(chart, dict) else None,
            list(thumbs[fid]) if fid in thumbs else None]


def _write_details(out: Path, facades: list[dict], buildings: list[list], thumbs, photo_index) -> None:
    by_building: dict[int, list[dict]] = {}
    for e in facades:
        by_building.setdefault(int(e["building_index"]), []).append(e)
    for start in range(0, len(buildings), DETAIL_CHUNK_BUILDINGS):
        k = start // DETAIL_CHUNK_BUILDINGS
        chunk = {str(row[0]): [facade_row(e, thumbs, photo_index) for e in by_building[row[0]]]
                 for row in buildings[start:start + DETAIL_CHUNK_BUILDINGS]}
        text = json.dumps(chunk, separators=(",", ":"), allow_nan=False)
        (out / DETAIL_FOLDER / f"{k}.js").write_text(f"fxtexQA.detail({k},{text});\n", encoding="utf-8")


def _script_json(data) -> str:
    """JSON safe inside <script type="application/json">: no '<', '>' or '&' can end the element."""
    text = json.dumps(data, separators=(",", ":"), allow_nan=False, ensure_ascii=True)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def _warning_items(report: dict) -> list[str]:
    items = []
    for key in WARNING_KEYS:
        value = report.get(key)
        if not value:
            continue
        for item in value if isinstance(value, list) else [value]:
            if isinstance(item, dict):
                items.append(", ".join(f"{k}: {v}" for k, v in item.items()))
            else:
                items.append(str(item))
    return items


def _fmt_int(x) -> str:
    return f"{int(x):,}" if isinstance(x, (int, float)) and math.isfinite(x) else "–"


def _table(rows: list[tuple[str, str]]) -> str:
    return ("<table class='kv'>" + "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>"
                                          for k, v in rows) + "</table>")


def report_html(report: dict, buildings: list[list], photo_ids: list[str], problems: list[str]) -> str:
    """The page: figures, warnings, timings and settings rendered here (escaped); the building and
    photo tables rendered by the inline script from the embedded JSON."""
    totals = report.get("totals") or {}
    timings = report.get("timings") or {}
    warnings = _warning_items(report) + list(problems)
    baked = [b for b in buildings if b[3]]
    below = sum(1 for b in baked if b[7] is not None and b[7] < COVERAGE_WARN)
    coverage = totals.get("coverage")
    total_s = timings.get("total")
    cards = [
        ("buildings", _fmt_int(len(buildings))),
        ("facades baked", f"{_fmt_int(totals.get('facades'))} of {_fmt_int(totals.get('facades_in_scene'))}"),
        ("texels covered", f"{_fmt_int(totals.get('covered_texels'))} of {_fmt_int(totals.get('texels'))}"),
        ("coverage", f"{100 * coverage:.1f} %" if isinstance(coverage, (int, float)) else "–"),
        (f"buildings with a facade under {100 * COVERAGE_WARN:.0f} %", _fmt_int(below)),
        ("photos", _fmt_int(totals.get("photos", len(report.get("photos", []))))),
        ("atlas pages", _fmt_int(totals.get("atlas_pages"))),
        ("bake time", f"{total_s:.1f} s" if isinstance(total_s, (int, float)) else "–"),
        ("warnings", _fmt_int(len(warnings))),
    ]
    cards_html = "".join(f"<div class='card{' warn' if k == 'warnings' and warnings else ''}'>"
                         f"<div class='v'>{html.escape(v)}</div><div class='k'>{html.escape(k)}</div></div>"
                         for k, v in cards)
    warn_html = ""
    if warnings:
        warn_html = ("<section id='warnings'><h2>Warnings</h2><ul>" +
                     "".join(f"<li>{html.escape(w)}</li>" for w in warnings) + "</ul></section>")
    timing_html = _table([(k, f"{float(v):.3f} s") for k, v in timings.items() if isinstance(v, (int, float))])
    settings_html = _table([(k, json.dumps(v)) for k, v in (report.get("settings") or {}).items()])
    atlas = (report.get("files") or {}).get("atlas") or []
    atlas_html = "".join(
        f"<li><a href='{html.escape(str(p.get('file', '')), quote=True)}'>{html.escape(str(p.get('file', '')))}</a>"
        f" {_fmt_int(p.get('width'))} × {_fmt_int(p.get('height'))}</li>" for p in atlas if isinstance(p, dict))
    photos = [[str(p.get("id", "")), *(p.get(k) for k in PHOTO_FIELDS[1:])] for p in report.get("photos", [])]
    data = {
        "building_fields": BUILDING_FIELDS, "facade_fields": FACADE_FIELDS, "photo_fields": PHOTO_FIELDS,
        "buildings": buildings, "photos": photos, "photo_ids": photo_ids,
        "rows_per_page": ROWS_PER_PAGE, "thumb_folder": THUMB_FOLDER, "thumbs_per_folder": THUMBS_PER_FOLDER,
        "detail_folder": DETAIL_FOLDER, "thumb_max_px": THUMB_MAX_PX,
        "coverage_warn": COVERAGE_WARN, "coverage_bad": COVERAGE_BAD,
    }
    version = html.escape(str(report.get("fxtex_version", "unknown")))
    return (PAGE_HTML.replace("@VERSION@", version).replace("@CSS@", PAGE_CSS).replace("@CARDS@", cards_html)
            .replace("@WARNINGS@", warn_html).replace("@TIMINGS@", timing_html).replace("@SETTINGS@", settings_html)
            .replace("@ATLAS@", atlas_html).replace("@THUMB@", str(THUMB_MAX_PX))
            .replace("@ROWS@", str(ROWS_PER_PAGE)).replace("@JS@", PAGE_JS).replace("@DATA@", _script_json(data)))
