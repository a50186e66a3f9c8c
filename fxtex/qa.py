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

from .errors import OutputError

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


# --------------------------------------------------------------------------- thumbnails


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
    from PIL import Image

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
    from PIL import Image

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


# --------------------------------------------------------------------------- table data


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


# --------------------------------------------------------------------------- page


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
    return (_PAGE.replace("@VERSION@", version).replace("@CSS@", _CSS).replace("@CARDS@", cards_html)
            .replace("@WARNINGS@", warn_html).replace("@TIMINGS@", timing_html).replace("@SETTINGS@", settings_html)
            .replace("@ATLAS@", atlas_html).replace("@THUMB@", str(THUMB_MAX_PX))
            .replace("@ROWS@", str(ROWS_PER_PAGE)).replace("@JS@", _JS).replace("@DATA@", _script_json(data)))


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>fxtex QA report</title>
<style>@CSS@</style>
</head>
<body>
<header><h1>fxtex QA report</h1><span class="muted">fxtex @VERSION@ · report.json, atlas pages and model files in this folder</span></header>
<section id="summary" class="cards">@CARDS@</section>
@WARNINGS@
<section id="buildings-section">
<h2>Buildings</h2>
<p class="muted">Click a column title to sort (again to reverse), a row to show its facades.
Thumbnails (at most @THUMB@ px) show
<span class="legend"></span> where no photo supplied a texel: holes, and the parts of a facade's
rectangle outside its polygon. @ROWS@ rows at a time.</p>
<div id="buildings"></div>
</section>
<section id="photos-section"><h2>Photos</h2><div id="photos"></div></section>
<section class="cols">
<details open><summary>Timings</summary>@TIMINGS@</details>
<details><summary>Settings</summary>@SETTINGS@</details>
<details><summary>Atlas pages</summary><ul>@ATLAS@</ul></details>
</section>
<noscript><p class="warn">The building and photo tables need JavaScript (inline, no network).</p></noscript>
<script type="application/json" id="qa-data">@DATA@</script>
<script>@JS@</script>
</body>
</html>
"""

_CSS = """
body{font:14px/1.4 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0 24px 40px;color:#1d2329;background:#fff}
header{display:flex;align-items:baseline;gap:16px;flex-wrap:wrap}h1{font-size:22px;margin:18px 0 8px}
h2{font-size:17px;margin:22px 0 6px}.muted{color:#667}
.cards{display:flex;flex-wrap:wrap;gap:10px}.card{border:1px solid #d5dae0;border-radius:6px;padding:8px 14px;min-width:120px}
.card .v{font-size:20px;font-weight:600}.card .k{color:#667;font-size:12px}.card.warn{border-color:#d08a00;background:#fff6e0}
#warnings ul{margin:4px 0;padding-left:20px}#warnings li{color:#8a4b00}
.legend,.thumb{background:repeating-conic-gradient(#ff00ff 0 25%,#a000a0 0 50%) 0 0/10px 10px}
.legend{display:inline-block;width:20px;height:12px;vertical-align:middle;border:1px solid #888}
.thumb{display:block;image-rendering:pixelated;border:1px solid #999}
.nothumb{display:inline-block;color:#778;font-size:11px;padding:2px 6px;border:1px dashed #bbb}
table.grid{border-collapse:collapse;width:100%;margin-top:6px}
.grid th,.grid td{border-bottom:1px solid #e3e6ea;padding:3px 8px;text-align:right;vertical-align:middle;white-space:nowrap}
.grid th{background:#f3f5f7;position:sticky;top:0;z-index:1}.grid .l{text-align:left}
.grid th.sortable{cursor:pointer;user-select:none}.grid th.sortable:hover{background:#e4e9ee}
.grid th[data-sort=asc]::after{content:" \\25B2"}.grid th[data-sort=desc]::after{content:" \\25BC"}
.grid tr.row{cursor:pointer;scroll-margin-top:32px}.grid tr.row:hover{background:#f6f9fc}.grid tr.open{background:#eef4fb}
.grid td.detail{background:#fafbfc;padding:6px 8px 10px 28px}.grid td.detail table{width:auto}
.detail-wrap{overflow-x:auto;max-width:calc(100vw - 110px)}
.cov-ok{color:#116d2a}.cov-warn{color:#9a6200;font-weight:600}.cov-bad{color:#b3001b;font-weight:700}.cov-none{color:#999}
.bar{display:inline-block;width:50px;height:7px;background:#e6e6e6;margin-left:6px;vertical-align:middle}
.bar i{display:block;height:100%;background:currentColor}
.pager{display:flex;gap:8px;align-items:center;margin:6px 0}.pager input{width:220px}
.grid td.photos-used{white-space:normal;text-align:left;min-width:200px;max-width:320px}
.cols{display:flex;gap:24px;flex-wrap:wrap;align-items:flex-start}.kv th{text-align:left;padding-right:12px;font-weight:500}
.kv td{text-align:right}details{margin-top:18px}summary{font-weight:600;cursor:pointer}.warn{color:#b3001b}
"""

_JS = r"""
"use strict";
(function () {
  var D = JSON.parse(document.getElementById("qa-data").textContent);
  function index(names) { var m = {}; names.forEach(function (n, i) { m[n] = i; }); return m; }
  var B = index(D.building_fields), F = index(D.facade_fields), P = index(D.photo_fields);
  function el(tag, cls, text) {
    var e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text != null) e.textContent = String(text);
    return e;
  }
  function fmt(x, d) {
    return x == null ? "\u2013" : Number(x).toLocaleString("en-US", {minimumFractionDigits: d, maximumFractionDigits: d});
  }
  function covClass(x) {
    return x == null ? "cov-none" : x < D.coverage_bad ? "cov-bad" : x < D.coverage_warn ? "cov-warn" : "cov-ok";
  }
  function coverage(td, x) {
    td.className = covClass(x);
    td.textContent = x == null ? "\u2013" : (100 * x).toFixed(1) + " %";
    if (x != null) { var bar = el("span", "bar"), fill = el("i"); fill.style.width = (100 * x) + "%"; bar.appendChild(fill); td.appendChild(bar); }
  }
  function thumb(fid, wh, boxW, boxH) {
    if (!wh) return el("span", "nothumb", "no texture");
    var s = Math.min(boxW / wh[0], boxH / wh[1]);
    var img = el("img", "thumb");
    img.loading = "lazy";
    img.alt = "facade " + fid;
    img.width = Math.max(1, Math.round(wh[0] * s));
    img.height = Math.max(1, Math.round(wh[1] * s));
    img.src = D.thumb_folder + "/" + Math.floor(fid / D.thumbs_per_folder) + "/" + fid + ".png";
    return img;
  }

  // A table over rows (arrays): sortable columns, a name filter, ROWS_PER_PAGE rows rendered at a time.
  function makeTable(root, o) {
    var order = o.rows.map(function (_, i) { return i; }), view = order, page = 0;
    var sortCol = o.sort, asc = o.asc, open = {};
    var pager = el("div", "pager"), filter = el("input"), info = el("span", "muted");
    var first = el("button", null, "\u00ab"), prev = el("button", null, "\u2039 prev"), next = el("button", null, "next \u203a"), last = el("button", null, "\u00bb");
    filter.type = "search"; filter.placeholder = o.filterHint;
    [filter, first, prev, info, next, last].forEach(function (e) { pager.appendChild(e); });
    var table = el("table", "grid " + o.cls), head = el("tr"), body = el("tbody"), thead = el("thead");
    var ths = o.columns.map(function (c, ci) {
      var th = el("th", (c.key ? "sortable " : "") + (c.left ? "l" : ""), c.title);
      if (c.tip) th.title = c.tip;
      if (c.key) th.addEventListener("click", function () {
        if (sortCol === ci) asc = !asc; else { sortCol = ci; asc = c.asc !== false; }
        sort(); page = 0; render();
      });
      head.appendChild(th);
      return th;
    });
    thead.appendChild(head); table.appendChild(thead); table.appendChild(body);
    root.appendChild(pager); root.appendChild(table);
    function sort() {
      var k = o.rows.map(o.columns[sortCol].key), dir = asc ? 1 : -1;
      order.sort(function (a, b) {
        var x = k[a], y = k[b];
        if (x == null || y == null) return ((x == null) - (y == null)) || a - b;   // unknown values last
        return x < y ? -dir : x > y ? dir : a - b;
      });
      applyFilter();
    }
    function applyFilter() {
      var t = filter.value.trim().toLowerCase();
      view = t ? order.filter(function (i) { return o.text(o.rows[i]).toLowerCase().indexOf(t) >= 0; }) : order;
    }
    function pages() { return Math.max(1, Math.ceil(view.length / D.rows_per_page)); }
    function render() {
      ths.forEach(function (th, ci) { if (ci === sortCol) th.dataset.sort = asc ? "asc" : "desc"; else delete th.dataset.sort; });
      page = Math.min(page, pages() - 1);
      var a = page * D.rows_per_page, b = Math.min(view.length, a + D.rows_per_page);
      info.textContent = view.length ? "rows " + (a + 1).toLocaleString("en-US") + "\u2013" + b.toLocaleString("en-US") +
        " of " + view.length.toLocaleString("en-US") : "no rows";
      first.disabled = prev.disabled = page === 0; next.disabled = last.disabled = page >= pages() - 1;
      var frag = document.createDocumentFragment();
      view.slice(a, b).forEach(function (i) {
        var row = o.rows[i], tr = el("tr", "row");
        o.columns.forEach(function (c) { var td = el("td", c.left ? "l" : ""); c.cell(row, td); tr.appendChild(td); });
        frag.appendChild(tr);
        if (o.detail) {
          var key = o.id(row);
          tr.dataset.key = key;
          tr.addEventListener("click", function () { toggle(tr, row, key); });
          if (open[key]) showDetail(tr, row);
        }
      });
      body.textContent = "";
      body.appendChild(frag);
    }
    function showDetail(tr, row) {
      var d = el("tr", "detail-row"), td = el("td", "detail");
      td.colSpan = o.columns.length; d.appendChild(td);
      tr.classList.add("open"); tr.after(d);
      o.detail(row, td);
    }
    function toggle(tr, row, key) {
      if (open[key]) { delete open[key]; tr.classList.remove("open"); if (tr.nextSibling && tr.nextSibling.className === "detail-row") tr.nextSibling.remove(); }
      else { open[key] = true; showDetail(tr, row); }
    }
    filter.addEventListener("input", function () { applyFilter(); page = 0; render(); });
    first.onclick = function () { page = 0; render(); };
    prev.onclick = function () { page = Math.max(0, page - 1); render(); };
    next.onclick = function () { page = Math.min(pages() - 1, page + 1); render(); };
    last.onclick = function () { page = pages() - 1; render(); };
    sort(); render();
    return { reveal: function (key) {   // open the row with this key and scroll to it
      var at = view.findIndex(function (i) { return String(o.id(o.rows[i])) === String(key); });
      if (at < 0) return;
      open[key] = true; page = Math.floor(at / D.rows_per_page); render();
      var tr = body.querySelector("tr[data-key='" + CSS.escape(String(key)) + "']");
      if (tr) tr.scrollIntoView();
    } };
  }

  // A building's facades live in qa/detail/<chunk>.js, loaded the first time one of them is opened.
  var chunks = {}, waiting = {};
  window.fxtexQA = { detail: function (k, rows) { chunks[k] = rows; (waiting[k] || []).forEach(function (f) { f(); }); delete waiting[k]; } };
  function withChunk(k, done, failed) {
    if (chunks[k]) return done(chunks[k]);
    if (!waiting[k]) {
      waiting[k] = [];
      var s = document.createElement("script");
      s.src = D.detail_folder + "/" + k + ".js";
      s.onerror = function () { delete waiting[k]; failed(s.src); };
      document.head.appendChild(s);
    }
    waiting[k].push(function () { done(chunks[k]); });
  }
  var photoName = function (p) { return p == null ? "\u2013" : D.photo_ids[p]; };
  var facadeColumns = [
    {title: "texture", cell: function (f, td) { td.appendChild(thumb(f[F.id], f[F.thumb], D.thumb_max_px, D.thumb_max_px)); }},
    {title: "facade", cell: function (f, td) { td.textContent = f[F.id]; }},
    {title: "kind", left: true, cell: function (f, td) { td.textContent = f[F.kind] + (f[F.baked] ? "" : " (not baked)"); }},
    {title: "area m\u00b2", cell: function (f, td) { td.textContent = fmt(f[F.area_m2], 1); }},
    {title: "texels", cell: function (f, td) { var s = f[F.size_texels]; td.textContent = s.length ? s[0] + " \u00d7 " + s[1] + " @ " + fmt(100 * f[F.texel_size_m], 1) + " cm" : "\u2013"; }},
    {title: "coverage", cell: function (f, td) { if (f[F.baked]) { coverage(td, f[F.coverage]); td.title = fmt(f[F.covered_texels], 0) + " of " + fmt(f[F.polygon_texels], 0) + " polygon texels"; } else td.textContent = "\u2013"; }},
    {title: "master photo", left: true, cell: function (f, td) { td.textContent = photoName(f[F.master_photo]); }},
    {title: "incidence", cell: function (f, td) { td.textContent = f[F.incidence_deg] == null ? "\u2013" : fmt(f[F.incidence_deg], 1) + "\u00b0"; }},
    {title: "GSD", cell: function (f, td) { td.textContent = f[F.gsd_m] == null ? "\u2013" : fmt(100 * f[F.gsd_m], 1) + " cm"; }},
    {title: "photos used (texels)", left: true, cell: function (f, td) {
      td.className = "photos-used";
      td.textContent = f[F.photos_used].map(function (u) { return photoName(u[0]) + " " + fmt(u[1], 0); }).join(" \u00b7 ") || "none";
    }},
    {title: "chart", left: true, cell: function (f, td) { var c = f[F.chart]; td.textContent = c ? "p" + c[0] + " " + c[1] + "," + c[2] : "\u2013"; if (c) td.title = "atlas page " + c[0] + ", top-left texel (x, y) " + c[1] + "," + c[2] + ", " + c[3] + " \u00d7 " + c[4]; }}
  ];
  function facadeTable(facades, td) {
    var t = el("table", "grid facades"), h = el("tr");
    facadeColumns.forEach(function (c) { h.appendChild(el("th", c.left ? "l" : "", c.title)); });
    t.appendChild(h);
    facades.forEach(function (f) {
      var tr = el("tr");
      facadeColumns.forEach(function (c) { var cell = el("td", c.left ? "l" : ""); c.cell(f, cell); tr.appendChild(cell); });
      t.appendChild(tr);
    });
    var wrap = el("div", "detail-wrap");
    wrap.appendChild(t);
    td.appendChild(wrap);
  }
  var buildingTable = makeTable(document.getElementById("buildings"), {
    cls: "buildings", rows: D.buildings, sort: 5, asc: true, filterHint: "filter by building name or index",
    id: function (b) { return b[B.index]; },
    text: function (b) { return b[B.name] + " #" + b[B.index]; },
    columns: [
      {title: "#", key: function (b) { return b[B.index]; }, cell: function (b, td) { td.textContent = b[B.index]; }},
      {title: "building", left: true, key: function (b) { return b[B.name]; }, cell: function (b, td) { td.textContent = b[B.name]; }},
      {title: "facades", tip: "baked / in the model", key: function (b) { return b[B.baked]; }, cell: function (b, td) { td.textContent = b[B.baked] + " / " + b[B.facades]; }},
      {title: "texels", key: function (b) { return b[B.texels]; }, asc: false, cell: function (b, td) { td.textContent = fmt(b[B.texels], 0); }},
      {title: "coverage", tip: "covered / polygon texels of the baked facades", key: function (b) { return b[B.coverage]; },
       cell: function (b, td) { coverage(td, b[B.coverage]); }},
      {title: "worst facade", tip: "the baked facade with the lowest coverage", key: function (b) { return b[B.worst_coverage]; },
       cell: function (b, td) {
         coverage(td, b[B.worst_coverage]);
         if (b[B.worst_facade] != null) td.insertBefore(document.createTextNode(b[B.worst_kind] + " " + b[B.worst_facade] + ": "), td.firstChild);
       }},
      {title: "worst texture", cell: function (b, td) { if (b[B.worst_facade] != null) td.appendChild(thumb(b[B.worst_facade], b[B.worst_thumb], 128, 56)); }},
      {title: "photos", key: function (b) { return b[B.photos]; }, cell: function (b, td) { td.textContent = b[B.photos]; }},
      {title: "incidence", tip: "mean over covered texels", key: function (b) { return b[B.incidence_deg]; }, asc: false,
       cell: function (b, td) { td.textContent = b[B.incidence_deg] == null ? "\u2013" : fmt(b[B.incidence_deg], 1) + "\u00b0"; }},
      {title: "GSD", tip: "mean ground sampling distance over covered texels", key: function (b) { return b[B.gsd_m]; }, asc: false,
       cell: function (b, td) { td.textContent = b[B.gsd_m] == null ? "\u2013" : fmt(100 * b[B.gsd_m], 1) + " cm"; }}
    ],
    detail: function (b, td) {
      td.textContent = "loading\u2026";
      withChunk(b[B.chunk], function (rows) { td.textContent = ""; facadeTable(rows[String(b[B.index])] || [], td); },
                function (src) { td.textContent = "cannot load " + src; });
    }
  });
  makeTable(document.getElementById("photos"), {
    cls: "photos", rows: D.photos, sort: 4, asc: false, filterHint: "filter by photo id",
    id: function (p) { return p[P.id]; }, text: function (p) { return p[P.id]; },
    columns: [
      {title: "photo", left: true, key: function (p) { return p[P.id]; }, cell: function (p, td) { td.textContent = p[P.id]; }},
      {title: "facades visible", key: function (p) { return p[P.facades_visible]; }, asc: false, cell: function (p, td) { td.textContent = fmt(p[P.facades_visible], 0); }},
      {title: "served", key: function (p) { return p[P.facades_served]; }, asc: false, cell: function (p, td) { td.textContent = fmt(p[P.facades_served], 0); }},
      {title: "used", key: function (p) { return p[P.facades_used]; }, asc: false, cell: function (p, td) { td.textContent = fmt(p[P.facades_used], 0); }},
      {title: "texels supplied", key: function (p) { return p[P.texels_supplied]; }, asc: false, cell: function (p, td) { td.textContent = fmt(p[P.texels_supplied], 0); }},
      {title: "seconds", key: function (p) { return p[P.seconds]; }, asc: false, cell: function (p, td) { td.textContent = fmt(p[P.seconds], 2); }}
    ]
  });
  var m = /^#building=(.+)$/.exec(decodeURIComponent(location.hash));   // report.html#building=<index> opens one
  if (m) buildingTable.reveal(m[1]);
}());
"""
