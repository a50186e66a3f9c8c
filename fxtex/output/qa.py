"""The QA report of an output folder: ``write_qa_report(out)`` writes ``OUT/report.html``.

A static page a reviewer opens after a run, from ``OUT/report.json`` and the atlas pages only:

    report.html                  overall figures (hole policy, registration), warnings, plots (inline
                                 SVG: a histogram of facade coverage, coverage against incidence and
                                 against GSD), a table of buildings (sortable by coverage and by their
                                 worst facade), a flat table of every facade, per-stage timings,
                                 photos (with their registration when there is one), settings
    qa/thumbs/<id // 1000>/<id>.png
                                 the hole map of each baked facade: its texture, cut from its atlas
                                 page at the chart position in report.json (facades/<id>.png when
                                 there is no chart), at most THUMB_MAX_PX on its longer side, RGBA:
                                 alpha 0 where no photo supplied the texel (the quality layer's "seen",
                                 when report.json lists one, else the atlas alpha); the page shows
                                 alpha 0 as magenta checks
    qa/delivered/<id // 1000>/<id>.png
                                 what a viewer shows of it: the same texels with alpha 255 (the hole
                                 policy's fill, flat colour or completion shows), except under the
                                 ``mask`` policy (alpha as in the atlas: holes see through)
    qa/detail/<k>.js             the facades of buildings k * DETAIL_CHUNK_BUILDINGS ... (building
                                 index order): kind, coverage, photos used, incidence, GSD, chart
    qa/facades.js                every facade (FACADE_FIELDS), for the flat facade table; the page
                                 loads it at once up to FLAT_AUTOLOAD_FACADES facades, else on a click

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
import shutil
from pathlib import Path

import numpy as np

from ..errors import OutputError
from .qa_page import PAGE_CSS, PAGE_HTML, PAGE_JS
from .qa_thumbs import (  # noqa: F401 - the thumbnails' names, as qa's (callers and tests use them)
    DELIVERED_FOLDER,
    FACADE_FOLDER,
    THUMB_FOLDER,
    THUMB_MAX_PX,
    THUMB_PNG_COMPRESS_LEVEL,
    THUMBS_PER_FOLDER,
    ChartTexels,
    chart_rgba,
    delivered_rgba,
    hole_policy,
    thumb_path,
    thumbnail,
    write_thumbnails,
)

log = logging.getLogger(__name__)


REPORT_JSON = "report.json"      # export.REPORT_FILE (not imported: export calls this module)
REPORT_HTML = "report.html"
QA_FOLDER = "qa"
FLAT_FILE = "qa/facades.js"
#: the flat facade table loads by itself up to this many facades (a city's million: on a click)
FLAT_AUTOLOAD_FACADES = 50_000
DETAIL_FOLDER = "qa/detail"
#: Table rows rendered at a time by the page's script.
ROWS_PER_PAGE = 500
#: Buildings per qa/detail chunk file.
DETAIL_CHUNK_BUILDINGS = 500
#: Coverage (fraction of a polygon's texels a photo supplied) below which a value is flagged.
COVERAGE_WARN = 0.95
COVERAGE_BAD = 0.80
#: Mean incidence angle (degrees from the facade normal) from which a facade is flagged as seen
#: grazing (textures smear along the facade); the bake's max_incidence_deg is 80 by default.
INCIDENCE_WARN_DEG = 60.0
INCIDENCE_BAD_DEG = 70.0
#: Mean GSD over the texel size from which a facade is flagged as coarse (a photo pixel spreads
#: over this many texels: the texture is blurred by that factor).
GSD_WARN_RATIO = 2.0
GSD_BAD_RATIO = 4.0
#: Scatter plots draw at most this many facades (the lowest coverage half of them, the rest
#: evenly spaced over the others), so a city's page stays light.
SCATTER_MAX_POINTS = 2000
#: Bins of the coverage histogram (equal width over 0..100 %).
HISTOGRAM_BINS = 20
#: Keys of report.json that list problems of the run (strings or objects), shown as warnings.
WARNING_KEYS = ("warnings", "skipped")
#: One building of the embedded table, in this order (the script indexes rows by these names).
BUILDING_FIELDS = ("index", "name", "facades", "baked", "texels", "covered", "coverage", "worst_coverage",
                   "worst_facade", "worst_kind", "worst_thumb", "photos", "incidence_deg", "gsd_m", "chunk")
#: One facade of a qa/detail chunk, in this order.
FACADE_FIELDS = ("id", "kind", "area_m2", "texel_size_m", "size_texels", "baked", "polygon_texels",
                 "covered_texels", "coverage", "master_photo", "photos_used", "incidence_deg", "gsd_m",
                 "chart", "thumb", "building_index", "most_photo", "hole_texels", "filled_texels",
                 "completed_texels")
#: One photo of the embedded photo table (reg_*: its registration, when report.json has one:
#: kept, why, reprojection residual before / after in pixels, |shift| of the perspective centre
#: in metres, the largest of the three angle corrections in degrees, iterations).
PHOTO_FIELDS = ("id", "facades_visible", "facades_served", "facades_used", "texels_supplied", "seconds",
                "reg_kept", "reg_reason", "reg_residual_before_px", "reg_residual_after_px", "reg_shift_m",
                "reg_turn_deg", "reg_iterations")
#: What the page says "master photo" means (mosaic.photo_score, the paper's master + fill).
MASTER_PHOTO_TEXT = ("Master photo: the facade's photo with the highest score, coverage × cos(mean incidence) × "
                     "min(1, texel size / mean GSD); it supplies every texel it sees, and the other photos fill "
                     "the rest in score order. \"Most texels\" is the photo that supplied the most texels of the "
                     "facade (after blending, the photo each texel was taken from).")


def write_qa_report(out: Path, charts: ChartTexels | None = None) -> Path:
    """Write ``out/report.html`` and ``out/qa/`` (thumbnails, facade details) from ``out/report.json``
    and the atlas pages it names; returns the page's path. An existing ``out/qa`` is replaced.

    out : an output folder as ``export.write_output`` writes it (or its temporary folder). A missing
    or unreadable report.json raises OutputError; a missing or unreadable atlas page only costs the
    thumbnails of its facades (listed as a warning on the page and in the log). charts : the
    charted facades' texels and quality "seen" (``ChartTexels``) when the caller holds them, exactly
    as the (lossless) pages and quality layers in ``out`` hold them: no page is decoded again (the
    farm's merge; issue 14.5)."""
    out = Path(out)
    collecting = gc.isenabled()
    gc.disable()   # millions of small acyclic rows: the cyclic collector would cost ~40 % of the time
    try:
        return _write_qa_report(out, charts)
    finally:
        if collecting:
            gc.enable()


def _write_qa_report(out: Path, charts: ChartTexels | None = None) -> Path:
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
    (out / DELIVERED_FOLDER).mkdir(parents=True)
    (out / DETAIL_FOLDER).mkdir(parents=True)

    problems: list[str] = []
    facades = sorted(report["facades"], key=lambda e: int(e["id"]))
    thumbs = write_thumbnails(out, report, facades, problems, charts)
    photo_ids = [str(p["id"]) for p in report.get("photos", [])]
    photo_index = {pid: i for i, pid in enumerate(photo_ids)}
    for e in facades:   # a photo a facade names but the photo list lacks still gets a name
        for pid in e.get("photos_used") or []:
            if pid not in photo_index:
                photo_index[pid] = len(photo_ids)
                photo_ids.append(pid)
    buildings = building_rows(facades, thumbs)
    rows = [facade_row(e, thumbs, photo_index) for e in facades]   # once: the details and the flat table
    _write_details(out, facades, buildings, rows)
    _write_flat(out, rows)
    names = {row[0]: row[1] for row in buildings}
    page = out / REPORT_HTML
    page.write_text(report_html(report, buildings, photo_ids, problems, plots=plots_html(facades, names),
                                n_facades=len(facades)), encoding="utf-8")
    log.info("wrote %s (%d buildings, %d thumbnails)", page, len(buildings), len(thumbs))
    return page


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
    most = max(by_photo.items(), key=lambda kv: (int(kv[1]), kv[0] == master))[0] if by_photo else None

    def count(key):   # hole policy counts (issue 15): absent in older reports
        v = e.get(key)
        return int(v) if isinstance(v, (int, float)) and math.isfinite(v) else None

    return [fid, str(e.get("kind", "")), _num(e.get("area_m2"), 2), _num(e.get("texel_size_m"), 4),
            list(e.get("size_texels") or []), bool(e.get("baked")), int(e.get("polygon_texels") or 0),
            int(e.get("covered_texels") or 0), _num(e.get("coverage") or 0.0, 4),
            photo_index.get(master) if master is not None else None,
            [[photo_index[p], int(by_photo.get(p, 0))] for p in e.get("photos_used") or []],
            _num(e.get("mean_incidence_deg"), 2), _num(e.get("mean_gsd_m"), 4),
            [int(chart[k]) for k in ("page", "x", "y", "w", "h")] if isinstance(chart, dict) else None,
            list(thumbs[fid]) if fid in thumbs else None, int(e["building_index"]),
            photo_index.get(most) if most is not None else None,
            count("hole_texels"), count("filled_texels"), count("completed_texels")]


def _write_details(out: Path, facades: list[dict], buildings: list[list], rows: list[list]) -> None:
    """qa/detail/<k>.js; rows : ``facade_row`` of each of ``facades`` (same order)."""
    by_building: dict[int, list[list]] = {}
    for e, row in zip(facades, rows):
        by_building.setdefault(int(e["building_index"]), []).append(row)
    for start in range(0, len(buildings), DETAIL_CHUNK_BUILDINGS):
        k = start // DETAIL_CHUNK_BUILDINGS
        chunk = {str(row[0]): by_building[row[0]]
                 for row in buildings[start:start + DETAIL_CHUNK_BUILDINGS]}
        text = json.dumps(chunk, separators=(",", ":"), allow_nan=False)
        (out / DETAIL_FOLDER / f"{k}.js").write_text(f"fxtexQA.detail({k},{text});\n", encoding="utf-8")


def _write_flat(out: Path, rows: list[list]) -> None:
    """qa/facades.js: every facade's row (``facade_row``, id order: the flat facade table), a line per 1000."""
    with open(out / FLAT_FILE, "w", encoding="utf-8") as f:
        f.write("fxtexQA.facades([")
        for start in range(0, len(rows), 1000):
            text = json.dumps(rows[start:start + 1000], separators=(",", ":"), allow_nan=False)[1:-1]
            f.write(("," if start else "") + text + "\n")
        f.write("]);\n")


def _registration_fields(record) -> list:
    """PHOTO_FIELDS reg_* of a photo's report.json "registration" (None each when absent)."""
    if not isinstance(record, dict):
        return [None] * 7

    def fin(v, digits):
        return _num(v, digits) if isinstance(v, (int, float)) else None

    dp = record.get("d_position_m")
    da = record.get("d_angles_deg")
    shift = float(np.linalg.norm(np.asarray(dp, np.float64))) if isinstance(dp, list) and len(dp) == 3 else None
    turn = float(np.abs(np.asarray(da, np.float64)).max()) if isinstance(da, list) and len(da) == 3 else None
    kept = record.get("kept")
    return [bool(kept) if kept is not None else None, str(record.get("reason") or ""),
            fin(record.get("residual_before_px"), 3), fin(record.get("residual_after_px"), 3),
            fin(shift, 3), fin(turn, 4), int(record["iterations"]) if isinstance(record.get("iterations"), int) else None]


# --------------------------------------------------------------------------- plots (inline SVG)
PLOT_W, PLOT_H = 420, 240
_PAD_L, _PAD_R, _PAD_T, _PAD_B = 46, 12, 12, 38


def _cov_class(c: float) -> str:
    return "cov-bad" if c < COVERAGE_BAD else "cov-warn" if c < COVERAGE_WARN else "cov-ok"


def _axes(x_label: str, y_label: str, x_ticks: list[tuple[float, str]], y_ticks: list[tuple[float, str]]) -> str:
    """Axis lines, ticks and labels; tick positions in plot pixels."""
    x0, y0, x1, y1 = _PAD_L, PLOT_H - _PAD_B, PLOT_W - _PAD_R, _PAD_T
    parts = [f"<line class='axis' x1='{x0}' y1='{y0}' x2='{x1}' y2='{y0}'/>",
             f"<line class='axis' x1='{x0}' y1='{y0}' x2='{x0}' y2='{y1}'/>"]
    for px, text in x_ticks:
        parts.append(f"<line class='tick' x1='{px:.1f}' y1='{y0}' x2='{px:.1f}' y2='{y0 + 4}'/>"
                     f"<text x='{px:.1f}' y='{y0 + 15}' text-anchor='middle'>{html.escape(text)}</text>")
    for py, text in y_ticks:
        parts.append(f"<line class='tick' x1='{x0 - 4}' y1='{py:.1f}' x2='{x0}' y2='{py:.1f}'/>"
                     f"<text x='{x0 - 6}' y='{py + 4:.1f}' text-anchor='end'>{html.escape(text)}</text>")
    parts.append(f"<text x='{(x0 + x1) / 2:.0f}' y='{PLOT_H - 6}' text-anchor='middle' class='label'>{html.escape(x_label)}</text>")
    parts.append(f"<text transform='translate(12 {(y0 + y1) / 2:.0f}) rotate(-90)' text-anchor='middle' class='label'>"
                 f"{html.escape(y_label)}</text>")
    return "".join(parts)


def _svg(plot_id: str, title: str, points: int, body: str) -> str:
    return (f"<svg id='{plot_id}' class='plot' data-points='{points}' width='{PLOT_W}' height='{PLOT_H}' "
            f"viewBox='0 0 {PLOT_W} {PLOT_H}' role='img' aria-label='{html.escape(title, quote=True)}'>"
            f"<title>{html.escape(title)}</title>{body}</svg>")


def coverage_histogram(coverages: list[float], bins: int = HISTOGRAM_BINS) -> str:
    """Inline SVG: baked facades per coverage bin (``bins`` equal bins over 0..100 %, the last one
    closed), bars coloured by the page's coverage classes; data-points = facades counted."""
    c = np.clip(np.asarray(coverages, np.float64), 0.0, 1.0)
    counts = np.bincount(np.minimum((c * bins).astype(np.int64), bins - 1), minlength=bins) if c.size else np.zeros(bins, int)
    x0, y0, x1, y1 = _PAD_L, PLOT_H - _PAD_B, PLOT_W - _PAD_R, _PAD_T
    top = max(int(counts.max()), 1)
    bw = (x1 - x0) / bins
    bars = []
    for i, n in enumerate(counts):
        h = (y0 - y1) * n / top
        lo, hi = 100 * i / bins, 100 * (i + 1) / bins
        bars.append(f"<rect class='col {_cov_class((i + 0.5) / bins)}' data-count='{int(n)}' x='{x0 + i * bw + 1:.1f}' "
                    f"y='{y0 - h:.1f}' width='{bw - 2:.1f}' height='{h:.1f}'><title>{lo:.0f}–{hi:.0f} %: {int(n)} facades"
                    f"</title></rect>")
    xt = [(x0 + (x1 - x0) * f, f"{100 * f:.0f} %") for f in (0, 0.25, 0.5, 0.75, 1.0)]
    yt = [(y0 - (y0 - y1) * v / top, str(v)) for v in sorted({0, top // 2, top})]
    return _svg("plot-coverage-histogram", "Facades by coverage", int(c.size),
                _axes("coverage of the facade's polygon texels", "facades", xt, yt) + "".join(bars))


def _scatter_pick(coverages: np.ndarray, limit: int) -> np.ndarray:
    """Indices of at most ``limit`` points: all when fewer, else the lowest-coverage half of the
    limit and the rest evenly spaced over the others (deterministic)."""
    n = len(coverages)
    if n <= limit:
        return np.arange(n)
    order = np.argsort(coverages, kind="stable")
    low = order[:limit // 2]
    rest = order[limit // 2:]
    return np.concatenate([low, rest[np.linspace(0, len(rest) - 1, limit - len(low)).astype(np.int64)]])


def coverage_scatter(plot_id: str, x: list[float], coverages: list[float], labels, x_label: str,
                     x_max: float, x_fmt, warn: float, bad: float, limit: int = SCATTER_MAX_POINTS) -> str:
    """Inline SVG: coverage (y, 0..100 %) against ``x`` (0..x_max, clipped) per facade, a circle
    each (title = labels(i), called for the drawn ones only), the warn / bad x thresholds as dashed
    lines; data-points = circles."""
    xs = np.asarray(x, np.float64)
    cs = np.clip(np.asarray(coverages, np.float64), 0.0, 1.0)
    x0, y0, x1, y1 = _PAD_L, PLOT_H - _PAD_B, PLOT_W - _PAD_R, _PAD_T
    pick = _scatter_pick(cs, limit)
    dots = []
    for i in pick:
        px = x0 + (x1 - x0) * min(max(xs[i], 0.0), x_max) / x_max
        py = y0 - (y0 - y1) * cs[i]
        cls = "cov-bad" if xs[i] >= bad else "cov-warn" if xs[i] >= warn else _cov_class(cs[i])
        dots.append(f"<circle class='dot {cls}' cx='{px:.1f}' cy='{py:.1f}' r='2.6'><title>{html.escape(labels(i))}: "
                    f"{100 * cs[i]:.1f} %, {html.escape(x_fmt(xs[i]))}</title></circle>")
    lines = "".join(f"<line class='{c}' x1='{x0 + (x1 - x0) * v / x_max:.1f}' y1='{y0}' x2='{x0 + (x1 - x0) * v / x_max:.1f}' "
                    f"y2='{y1}'/>" for v, c in ((warn, "limit warn"), (bad, "limit bad")) if 0 < v < x_max)
    xt = [(x0 + (x1 - x0) * f, x_fmt(f * x_max)) for f in (0, 0.25, 0.5, 0.75, 1.0)]
    yt = [(y0 - (y0 - y1) * f, f"{100 * f:.0f} %") for f in (0, 0.5, 1.0)]
    note = f"{len(pick)} of {len(xs)} facades" if len(pick) < len(xs) else f"{len(xs)} facades"
    return _svg(plot_id, f"Coverage against {x_label} ({note})", len(pick),
                _axes(x_label, "coverage", xt, yt) + lines + "".join(dots))


def plots_html(facades: list[dict], names: dict[int, str]) -> str:
    """The three plots over the baked facades (those with a mean incidence / GSD in the scatters)."""
    baked = [e for e in facades if e.get("baked")]
    cov = [float(e.get("coverage") or 0.0) for e in baked]

    def label(e):
        return f"facade {e['id']} ({e.get('kind', '')}, {names.get(int(e['building_index']), '')})"

    inc = [e for e in baked if isinstance(e.get("mean_incidence_deg"), (int, float)) and math.isfinite(e["mean_incidence_deg"])]
    gsd = [e for e in baked if isinstance(e.get("mean_gsd_m"), (int, float)) and math.isfinite(e["mean_gsd_m"])
           and float(e.get("texel_size_m") or 0) > 0]
    ratio = [float(e["mean_gsd_m"]) / float(e["texel_size_m"]) for e in gsd]
    r_max = max(2 * GSD_BAD_RATIO, math.ceil(max(ratio, default=0.0)))
    return ("<div class='plots'>" + coverage_histogram(cov) +
            coverage_scatter("plot-coverage-incidence", [float(e["mean_incidence_deg"]) for e in inc],
                             [float(e.get("coverage") or 0.0) for e in inc], lambda i: label(inc[i]),
                             "mean incidence angle", 90.0, lambda v: f"{v:.0f}°", INCIDENCE_WARN_DEG, INCIDENCE_BAD_DEG) +
            coverage_scatter("plot-coverage-gsd", ratio, [float(e.get("coverage") or 0.0) for e in gsd],
                             lambda i: label(gsd[i]), "mean GSD / texel size", float(r_max), lambda v: f"{v:.1f}×",
                             GSD_WARN_RATIO, GSD_BAD_RATIO) + "</div>")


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


def _holes_card(report: dict) -> str:
    holes = report.get("holes") if isinstance(report.get("holes"), dict) else {}
    text = hole_policy(report)
    colour = holes.get("colour")
    if isinstance(colour, list) and len(colour) == 3:
        text += " (" + ", ".join(str(int(c)) for c in colour) + ")"
    return text


def _registration_card(report: dict) -> str | None:
    reg = report.get("registration")
    if not isinstance(reg, dict):
        return None
    if not reg.get("enabled"):
        return "off"
    refused = reg.get("photos_refused")
    n = len(refused) if isinstance(refused, list) else refused if isinstance(refused, int) else None
    seconds = reg.get("seconds")
    return (f"{reg.get('source') or 'on'}" + (f", {n} refused" if n is not None else "") +
            (f", {float(seconds):.1f} s" if isinstance(seconds, (int, float)) else ""))


def report_html(report: dict, buildings: list[list], photo_ids: list[str], problems: list[str],
                plots: str = "", n_facades: int = 0) -> str:
    """The page: figures, warnings, plots, timings and settings rendered here (escaped); the
    building, facade and photo tables rendered by the inline script from the embedded JSON."""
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
        ("hole policy", _holes_card(report)),
    ]
    sums = {k: sum(int(e.get(k) or 0) for e in report.get("facades", []) if isinstance(e.get(k), (int, float)))
            for k in ("hole_texels", "filled_texels", "completed_texels")}
    if any(k in e for e in report.get("facades", [])[:1] for k in sums):
        cards += [("unseen texels (holes)", _fmt_int(sums["hole_texels"])),
                  ("filled / completed texels", f"{_fmt_int(sums['filled_texels'])} / {_fmt_int(sums['completed_texels'])}")]
    reg = _registration_card(report)
    if reg is not None:
        cards.append(("registration", reg))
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
    photos = [[str(p.get("id", "")), *(p.get(k) for k in PHOTO_FIELDS[1:6]), *_registration_fields(p.get("registration"))]
              for p in report.get("photos", [])]
    data = {
        "building_fields": BUILDING_FIELDS, "facade_fields": FACADE_FIELDS, "photo_fields": PHOTO_FIELDS,
        "buildings": buildings, "photos": photos, "photo_ids": photo_ids,
        "rows_per_page": ROWS_PER_PAGE, "thumb_folder": THUMB_FOLDER, "thumbs_per_folder": THUMBS_PER_FOLDER,
        "detail_folder": DETAIL_FOLDER, "thumb_max_px": THUMB_MAX_PX,
        "coverage_warn": COVERAGE_WARN, "coverage_bad": COVERAGE_BAD,
        "incidence_warn": INCIDENCE_WARN_DEG, "incidence_bad": INCIDENCE_BAD_DEG,
        "gsd_warn": GSD_WARN_RATIO, "gsd_bad": GSD_BAD_RATIO, "delivered_folder": DELIVERED_FOLDER,
        "flat_file": FLAT_FILE, "facade_count": int(n_facades), "flat_autoload": FLAT_AUTOLOAD_FACADES,
        "hole_policy": hole_policy(report), "registration": isinstance(report.get("registration"), dict),
        "texel_size": _num((report.get("settings") or {}).get("texel_size"), 4),
        "hole_counts": any("hole_texels" in e for e in report.get("facades", [])[:1]),
    }
    version = html.escape(str(report.get("fxtex_version", "unknown")))
    return (PAGE_HTML.replace("@VERSION@", version).replace("@CSS@", PAGE_CSS).replace("@CARDS@", cards_html)
            .replace("@WARNINGS@", warn_html).replace("@TIMINGS@", timing_html).replace("@SETTINGS@", settings_html)
            .replace("@ATLAS@", atlas_html).replace("@THUMB@", str(THUMB_MAX_PX))
            .replace("@PLOTS@", plots).replace("@MASTER@", html.escape(MASTER_PHOTO_TEXT))
            .replace("@POLICY@", html.escape(hole_policy(report)))
            .replace("@ROWS@", str(ROWS_PER_PAGE)).replace("@JS@", PAGE_JS).replace("@DATA@", _script_json(data)))
