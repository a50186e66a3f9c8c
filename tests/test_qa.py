"""The QA page (OUT/report.html): thumbnails cut from the atlas, building rows, escaping, scaling,
and the page as headless Chromium renders it (screenshot and DOM after the inline script ran).

Two kinds of OUT: the demo scene baked for real (GL), and small folders written by hand (report.json
plus an atlas page) for the cases a bake does not produce (hostile names, missing pages, no charts)."""
import json
import os
import re
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fxtex.errors import OutputError
from fxtex.output import qa
from fxtex.pipeline import bake
from fxtex.scene.load import load_scene

DEMO = Path(__file__).resolve().parent.parent / "scenes" / "demo"
CHROMIUM = Path("/usr/bin/chromium")
#: Chromium's virtual time for scripts and local loads (qa/detail chunks, thumbnails), ms.
VIRTUAL_TIME_MS = 10000
CHROMIUM_TIMEOUT_S = 120
WINDOW = (1280, 1600)


# --------------------------------------------------------------------------- fixtures and helpers


@pytest.fixture(scope="module")
def demo_out(tmp_path_factory, gl):
    out = tmp_path_factory.mktemp("qa") / "out"
    bake(load_scene(DEMO), out=out, write_facade_pngs=True, gl=gl)
    return out


@pytest.fixture(scope="module")
def demo_report(demo_out):
    return json.loads((demo_out / "report.json").read_text(encoding="utf-8"))


@pytest.fixture
def chromium(tmp_path):
    if not CHROMIUM.exists():
        pytest.skip(f"{CHROMIUM} is missing (apt-get install chromium): the page cannot be rendered headless")

    def run(page: Path, *, fragment: str = "", screenshot: Path | None = None, window=WINDOW) -> str:
        args = [str(CHROMIUM), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                f"--user-data-dir={tmp_path / 'chromium-profile'}", f"--window-size={window[0]},{window[1]}",
                f"--virtual-time-budget={VIRTUAL_TIME_MS}"]
        args.append(f"--screenshot={screenshot}" if screenshot else "--dump-dom")
        done = subprocess.run(args + [page.resolve().as_uri() + fragment], capture_output=True, text=True, check=False,
                              timeout=CHROMIUM_TIMEOUT_S, env={**os.environ, "HOME": str(tmp_path)})
        assert done.returncode == 0, done.stderr[-2000:]
        return done.stdout

    return run


class Dom(HTMLParser):
    """What the tests look for in a dumped DOM: rows and thumbnails per table (by its class)."""

    def __init__(self, text: str):
        super().__init__()
        self.tables: list[str] = []           # open tables' classes, innermost last
        self.rows: dict[str, int] = {}        # table class -> <tr class="row"> / plain <tr> count
        self.thumbs: dict[str, list[str]] = {}   # table class -> thumbnail src
        self.cells: list[str] = []            # text of every <td>
        self._td = None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        cls = a.get("class") or ""
        if tag == "table":
            self.tables.append(cls)
        elif tag == "tr" and self.tables:
            self.rows[self.tables[-1]] = self.rows.get(self.tables[-1], 0) + 1
        elif tag == "img" and "thumb" in cls.split() and self.tables:
            self.thumbs.setdefault(self.tables[-1], []).append(a.get("src"))
        elif tag == "td":
            self._td = []

    def handle_endtag(self, tag):
        if tag == "table" and self.tables:
            self.tables.pop()
        elif tag == "td" and self._td is not None:
            self.cells.append("".join(self._td))
            self._td = None

    def handle_data(self, data):
        if self._td is not None:
            self._td.append(data)


def embedded(page: Path) -> dict:
    text = page.read_text(encoding="utf-8")
    m = re.search(r'<script type="application/json" id="qa-data">(.*?)</script>', text, re.DOTALL)
    return json.loads(m.group(1))


def facade_entry(fid, building_index, building, *, chart=None, kind="wall", polygon=100, covered=100,
                 photos=(("P1", 100),)):
    used = [p for p, n in photos if n > 0]
    return {"id": fid, "building": building, "building_index": building_index, "kind": kind, "area_m2": 25.0,
            "texel_size_m": 0.5, "size_texels": [chart["w"], chart["h"]] if chart else [10, 10],
            "baked": chart is not None or kind != "floor", "chart": chart, "polygon_texels": polygon,
            "covered_texels": covered, "coverage": covered / polygon if polygon else 0.0,
            "master_photo": used[0] if used else None, "photos_used": used,
            "texels_by_photo": {p: n for p, n in photos if n > 0}, "mean_incidence_deg": 40.0, "mean_gsd_m": 0.2}


def write_out(folder: Path, facades: list[dict], pages: list[np.ndarray] | None = None, **extra) -> Path:
    """A hand-made output folder: report.json as export writes it, and the given atlas pages."""
    folder.mkdir(parents=True, exist_ok=True)
    pages = pages or []
    for k, page in enumerate(pages):
        Image.fromarray(page, "RGBA").save(folder / f"atlas_{k}.png")
    baked = [e for e in facades if e["baked"]]
    texels = sum(e["polygon_texels"] for e in baked)
    covered = sum(e["covered_texels"] for e in baked)
    report = {"fxtex_version": "test", "settings": {"texel_size": 0.5}, "local_origin": [0.0, 0.0, 0.0],
              "files": {"atlas": [{"file": f"atlas_{k}.png", "width": p.shape[1], "height": p.shape[0]}
                                  for k, p in enumerate(pages)]},
              "totals": {"facades": len(baked), "facades_in_scene": len(facades), "texels": texels,
                         "covered_texels": covered, "coverage": covered / texels if texels else 0.0,
                         "photos": 1, "atlas_pages": len(pages)},
              "timings": {"total": 1.5}, "facades": facades,
              "photos": [{"id": "P1", "facades_visible": 1, "facades_served": 1, "facades_used": 1,
                          "texels_supplied": covered, "seconds": 0.1}], **extra}
    (folder / "report.json").write_text(json.dumps(report), encoding="utf-8")
    return folder


def two_chart_page():
    """A 40 x 64 page: chart A (x 2, y 3, 20 x 10) opaque red with a 5 x 4 hole at its (4, 2);
    chart B (x 30, y 2, 8 x 30) opaque blue. The gutter around them is green, alpha 0."""
    page = np.zeros((40, 64, 4), np.uint8)
    page[..., 1] = 200
    page[3:13, 2:22] = (220, 30, 30, 255)
    page[3 + 2:3 + 6, 2 + 4:2 + 9, 3] = 0
    page[2:32, 30:38] = (30, 30, 220, 255)
    charts = [{"page": 0, "x": 2, "y": 3, "w": 20, "h": 10}, {"page": 0, "x": 30, "y": 2, "w": 8, "h": 30}]
    return page, charts


# --------------------------------------------------------------------------- thumbnails and data


def test_thumbnails_are_the_baked_facade_textures(demo_out, demo_report):
    baked = [e for e in demo_report["facades"] if e["baked"]]
    assert baked and all(e["chart"] for e in baked)
    for e in baked:
        own = np.asarray(Image.open(demo_out / "facades" / f"{e['id']}.png").convert("RGBA"))
        thumb = np.asarray(Image.open(demo_out / qa.thumb_path(e["id"])))
        assert thumb.shape[2] == 4 and max(thumb.shape[:2]) <= qa.THUMB_MAX_PX
        np.testing.assert_array_equal(thumb, qa.thumbnail(own), err_msg=f"facade {e['id']}")


def test_every_baked_facade_has_a_thumbnail_and_every_building_a_row(demo_out, demo_report):
    data = embedded(demo_out / "report.html")
    B = {n: i for i, n in enumerate(data["building_fields"])}
    buildings = {e["building_index"] for e in demo_report["facades"]}
    assert [row[B["index"]] for row in data["buildings"]] == sorted(buildings)
    for row in data["buildings"]:
        mine = [e for e in demo_report["facades"] if e["building_index"] == row[B["index"]] and e["baked"]]
        worst = min(mine, key=lambda e: (e["coverage"], e["id"]))
        assert row[B["worst_facade"]] == worst["id"]
        assert row[B["coverage"]] == pytest.approx(sum(e["covered_texels"] for e in mine) /
                                                   sum(e["polygon_texels"] for e in mine), abs=1e-4)
    for e in demo_report["facades"]:
        assert (demo_out / qa.thumb_path(e["id"])).exists() == e["baked"]


def test_thumbnail_keeps_holes_transparent_and_colours_out_of_them():
    page, charts = two_chart_page()
    chart = qa.chart_rgba(page, charts[0])
    assert chart.shape == (10, 20, 4)
    np.testing.assert_array_equal(chart[2:6, 4:9, 3], 0)
    small = qa.thumbnail(chart, max_px=10)                     # 20 x 10 -> 10 x 5, 2 x 2 boxes
    assert small.shape == (5, 10, 4)
    np.testing.assert_array_equal(small[1:3, 2:4, 3], 0)      # the hole survives shrinking ...
    assert 0 < small[1, 4, 3] < 255                             # ... and half-covered boxes stay half clear
    opaque = small[..., 3] == 255
    assert opaque.sum() > 0
    np.testing.assert_array_equal(small[opaque][:, :3], [[220, 30, 30]] * int(opaque.sum()))  # no green gutter, no dark fringe
    np.testing.assert_array_equal(small[small[..., 3] == 0][:, :3], 0)
    assert qa.thumbnail(chart).shape == chart.shape             # small facades are never enlarged


def test_chart_outside_its_page_is_refused():
    page, _ = two_chart_page()
    with pytest.raises(ValueError, match="does not lie on"):
        qa.chart_rgba(page, {"page": 0, "x": 60, "y": 0, "w": 8, "h": 8})


def test_missing_atlas_page_costs_thumbnails_not_the_page(tmp_path):
    page, charts = two_chart_page()
    out = write_out(tmp_path / "out", [facade_entry(0, 0, "a", chart=charts[0]), facade_entry(1, 1, "b", chart=charts[1])],
                    [page])
    (out / "atlas_0.png").unlink()
    html_text = qa.write_qa_report(out).read_text(encoding="utf-8")
    assert "atlas_0.png: cannot read the atlas page" in html_text
    assert not any((out / "qa" / "thumbs").rglob("*.png"))
    assert len(embedded(out / "report.html")["buildings"]) == 2


def test_facade_png_serves_when_the_report_has_no_chart(tmp_path):
    folder = tmp_path / "out"
    (folder / "facades").mkdir(parents=True)
    rgba = np.full((6, 9, 4), 255, np.uint8)
    Image.fromarray(rgba, "RGBA").save(folder / "facades" / "4.png")
    write_out(folder, [facade_entry(4, 0, "a")])
    qa.write_qa_report(folder)
    np.testing.assert_array_equal(np.asarray(Image.open(folder / qa.thumb_path(4))), rgba)


def test_run_warnings_are_listed(tmp_path):
    out = write_out(tmp_path / "out", [facade_entry(0, 0, "a")],
                    skipped=[{"file": "images/IMG_7.jpg", "reason": "corrupt JPEG"}], warnings=["photo IMG_9 missing"])
    text = qa.write_qa_report(out).read_text(encoding="utf-8")
    assert "file: images/IMG_7.jpg, reason: corrupt JPEG" in text and "photo IMG_9 missing" in text


def test_rewriting_replaces_the_old_qa_folder(tmp_path):
    page, charts = two_chart_page()
    out = write_out(tmp_path / "out", [facade_entry(0, 0, "a", chart=charts[0])], [page])
    qa.write_qa_report(out)
    stale = out / "qa" / "thumbs" / "0" / "999.png"
    stale.write_bytes(b"old")
    qa.write_qa_report(out)
    assert not stale.exists() and (out / qa.thumb_path(0)).exists()


def test_missing_report_is_an_output_error(tmp_path):
    with pytest.raises(OutputError, match="report.json"):
        qa.write_qa_report(tmp_path)


HOSTILE = '</script><img src=x onerror="document.title=1">&amp;'


def test_names_cannot_break_out_of_the_page(tmp_path):
    out = write_out(tmp_path / "out", [facade_entry(0, 0, HOSTILE)], warnings=[HOSTILE])
    text = qa.write_qa_report(out).read_text(encoding="utf-8")
    assert "<img src=x" not in text and text.count("</script>") == 2   # the data element's and the script's
    assert embedded(out / "report.html")["buildings"][0][1] == HOSTILE


def test_page_size_grows_by_a_bounded_amount_per_building(tmp_path):
    n = 100_000
    facades = [facade_entry(i, i, f"building_{i:06d}", covered=90 + i % 11) for i in range(n)]
    out = write_out(tmp_path / "out", facades)
    page = qa.write_qa_report(out)
    assert page.stat().st_size < 200 * n      # bytes per building, all in (rows are rendered by script)
    assert len(list((out / "qa" / "detail").glob("*.js"))) == n // qa.DETAIL_CHUNK_BUILDINGS


# --------------------------------------------------------------------------- rendered by Chromium


def test_chromium_renders_figures_table_and_thumbnails(demo_out, demo_report, chromium, tmp_path):
    shot = tmp_path / "page.png"
    chromium(demo_out / "report.html", screenshot=shot)
    img = np.asarray(Image.open(shot).convert("RGB")).astype(np.int16)
    assert img.shape[:2] == (WINDOW[1], WINDOW[0])
    assert img.std() > 20, "screenshot is blank"
    magenta = (img[..., 0] > 200) & (img[..., 1] < 60) & (img[..., 2] > 200)
    assert magenta.sum() > 200, "no hole is visible (the demo's worst wall is 22 % covered)"
    dom = Dom(chromium(demo_out / "report.html"))
    buildings = {e["building_index"] for e in demo_report["facades"]}
    assert dom.rows["grid buildings"] == 1 + len(buildings)       # header + one row per building
    assert dom.rows["grid photos"] == 1 + len(demo_report["photos"])
    holes = [src for src in dom.thumbs["grid buildings"] if src.startswith(qa.THUMB_FOLDER + "/")]
    delivered = [src for src in dom.thumbs["grid buildings"] if src.startswith(qa.DELIVERED_FOLDER + "/")]
    assert len(holes) == len(delivered) == len(buildings)         # the worst facade: delivered beside its hole map
    assert all((demo_out / src).exists() for src in dom.thumbs["grid buildings"])
    coverage = f"{100 * demo_report['totals']['coverage']:.1f} %"
    assert coverage in chromium(demo_out / "report.html")            # overall coverage of the demo


def test_chromium_opens_a_buildings_facades_from_its_chunk(demo_out, demo_report, chromium):
    mine = [e for e in demo_report["facades"] if e["building_index"] == 1]
    dom = Dom(chromium(demo_out / "report.html", fragment="#building=1"))
    assert dom.rows["grid facades"] == 1 + len(mine)
    assert len(dom.thumbs["grid facades"]) == 2 * sum(e["baked"] for e in mine)   # delivered + hole map
    for e in mine:
        for pid in e["photos_used"]:
            assert any(pid in c for c in dom.cells)


def test_chromium_shows_hostile_names_as_text(tmp_path, chromium):
    out = write_out(tmp_path / "out", [facade_entry(0, 0, HOSTILE)])
    dom_text = chromium(qa.write_qa_report(out))
    dom = Dom(dom_text)
    assert HOSTILE in dom.cells and "<title>fxtex QA report</title>" in dom_text


def test_chromium_renders_one_page_of_a_city(tmp_path, chromium):
    n = 20_000
    facades = [facade_entry(i, i, f"building_{i:06d}", covered=50 + i % 51) for i in range(n)]
    dom_text = chromium(qa.write_qa_report(write_out(tmp_path / "out", facades)))
    dom = Dom(dom_text)
    assert dom.rows["grid buildings"] == 1 + qa.ROWS_PER_PAGE
    assert f"rows 1\u2013{qa.ROWS_PER_PAGE} of {n:,}" in dom_text
    assert "50.0 %" in dom.cells[2:12]                          # worst facades first


# --------------------------------------------------------------------------- issue 15 point 4
#: a probe script appended to a copy of the page: after the page's own script (and the local
#: scripts it loads) ran, ``BODY`` (JavaScript with ``out`` to fill) runs and its JSON lands in
#: <pre id="probe">, which the dumped DOM carries back
PROBE = """<script>
setTimeout(function () {
  var out = {};
  try { BODY } catch (e) { out.error = String(e); }
  var pre = document.createElement("pre"); pre.id = "probe"; pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
}, 2500);
</script>"""


def probe(chromium, page: Path, body: str, *, fragment: str = "", window=WINDOW) -> dict:
    """Run ``body`` in the rendered page (a copy beside it, so its relative paths hold)."""
    text = page.read_text(encoding="utf-8")
    copy = page.with_name("probe.html")
    copy.write_text(text.replace("</body>", PROBE.replace("BODY", body) + "</body>"), encoding="utf-8")
    dom = chromium(copy, fragment=fragment, window=window)
    m = re.search(r'<pre id="probe">(.*?)</pre>', dom, re.DOTALL)
    assert m, "the probe did not run"
    import html as _html
    got = json.loads(_html.unescape(m.group(1)))
    assert "error" not in got, got
    return got


FLAT_ROWS = """
  var rows = Array.prototype.slice.call(document.querySelectorAll("table.flat tbody tr.row"));
  function cells(tr) { return Array.prototype.map.call(tr.children, function (td) { return {text: td.textContent, cls: td.className}; }); }
"""


def test_chromium_plots_have_data(demo_out, demo_report, chromium):
    """The coverage histogram and both scatter plots are in the page (inline SVG), and each holds
    data: the histogram's bars count every baked facade, the scatters draw a dot per facade."""
    baked = [e for e in demo_report["facades"] if e["baked"]]
    got = probe(chromium, demo_out / "report.html", """
      out.plots = Array.prototype.map.call(document.querySelectorAll("svg.plot"), function (svg) {
        var bars = svg.querySelectorAll("rect.col"), dots = svg.querySelectorAll("circle.dot"), counted = 0, tall = 0, top = 0;
        bars.forEach(function (r) { counted += +r.dataset.count; var h = r.getBoundingClientRect().height; if (h > 0.5) tall++; top = Math.max(top, h); });
        var box = svg.getBoundingClientRect();
        return {id: svg.id, points: +svg.dataset.points, bars: bars.length, counted: counted, tall: tall,
                dots: dots.length, w: box.width, h: box.height, top: top};
      });
      out.external = Array.prototype.filter.call(document.querySelectorAll("[src],[href]"), function (e) {
        return /^(https?:)?\\/\\//.test(e.getAttribute("src") || e.getAttribute("href") || ""); }).length;
    """)
    plots = {p["id"]: p for p in got["plots"]}
    assert set(plots) == {"plot-coverage-histogram", "plot-coverage-incidence", "plot-coverage-gsd"}
    for p in plots.values():
        assert p["points"] > 0 and p["w"] > 100 and p["h"] > 100, p
    hist = plots["plot-coverage-histogram"]
    assert hist["bars"] == qa.HISTOGRAM_BINS and hist["counted"] == len(baked) and hist["tall"] >= 2
    assert hist["top"] > 0.5 * hist["h"]        # the fullest bin drawn as tall as the plot (as rendered, CSS included)
    for key in ("plot-coverage-incidence", "plot-coverage-gsd"):
        assert plots[key]["dots"] == plots[key]["points"] == len(baked)
    assert got["external"] == 0     # self-contained: nothing from the network


def test_histogram_and_scatter_counts():
    svg = qa.coverage_histogram([0.0, 0.04, 0.5, 1.0, 1.0], bins=10)
    counts = [int(c) for c in re.findall(r"data-count='(\d+)'", svg)]
    assert counts == [2, 0, 0, 0, 0, 1, 0, 0, 0, 2]
    pick = qa._scatter_pick(np.linspace(1, 0, 10_000), 100)
    assert len(pick) == 100 and len(set(pick.tolist())) == 100
    assert set(range(9_950, 10_000)) <= set(pick.tolist())     # the lowest coverage half of the limit, all in


def test_chromium_flat_table_lists_sorts_and_filters_every_facade(demo_out, demo_report, chromium):
    facades = demo_report["facades"]
    got = probe(chromium, demo_out / "report.html", FLAT_ROWS + """
      out.n = rows.length;
      out.first = rows.map(function (tr) { return +tr.children[1].textContent; });
      var ths = document.querySelectorAll("table.flat thead th");
      ths[1].click();                                     // sort by facade id
      out.byId = Array.prototype.map.call(document.querySelectorAll("table.flat tbody tr.row"), function (tr) { return +tr.children[1].textContent; });
      var f = document.querySelector("#facades input[type=search]");
      f.value = "grazing"; f.dispatchEvent(new Event("input"));
      out.grazing = Array.prototype.map.call(document.querySelectorAll("table.flat tbody tr.row"), function (tr) { return +tr.children[1].textContent; });
      f.value = "roof"; f.dispatchEvent(new Event("input"));
      out.roofs = document.querySelectorAll("table.flat tbody tr.row").length;
    """)
    assert got["n"] == len(facades)                        # every facade, not only each building's worst
    cov = {e["id"]: (e["coverage"] if e["baked"] else 2.0) for e in facades}
    assert [cov[i] for i in got["first"]] == sorted(cov[i] for i in got["first"])   # worst coverage first
    assert got["byId"] == sorted(e["id"] for e in facades)
    grazing = sorted(e["id"] for e in facades if e["baked"] and e["mean_incidence_deg"] is not None
                     and e["mean_incidence_deg"] >= qa.INCIDENCE_WARN_DEG)
    assert grazing and got["grazing"] == grazing
    assert got["roofs"] == sum(e["kind"] == "roof" for e in facades)


def test_chromium_colours_grazing_incidence_and_coarse_gsd(demo_out, demo_report, chromium):
    got = probe(chromium, demo_out / "report.html", FLAT_ROWS + """
      out.rows = rows.map(function (tr) { var c = cells(tr); return {id: +c[1].text, inc: c[7].cls, gsd: c[8].cls}; });
      out.buildings = Array.prototype.map.call(document.querySelectorAll("table.buildings tbody tr.row"), function (tr) {
        var c = cells(tr); return {index: +c[0].text, gsd: c[9].cls}; });
    """)
    by_id = {e["id"]: e for e in demo_report["facades"]}

    def want(x, warn, bad):
        return "cov-bad" if x >= bad else "cov-warn" if x >= warn else ""

    seen = set()
    for r in got["rows"]:
        e = by_id[r["id"]]
        if not e["baked"]:
            continue
        w_inc = want(e["mean_incidence_deg"], qa.INCIDENCE_WARN_DEG, qa.INCIDENCE_BAD_DEG)
        w_gsd = want(e["mean_gsd_m"] / e["texel_size_m"], qa.GSD_WARN_RATIO, qa.GSD_BAD_RATIO)
        assert r["inc"].split()[-1:] == ([w_inc] if w_inc else []) or (not w_inc and "cov-" not in r["inc"]), (r, e)
        assert (w_gsd in r["gsd"].split()) if w_gsd else "cov-" not in r["gsd"], (r, e)
        seen |= {w_inc, w_gsd}
    assert {"cov-warn", "cov-bad"} <= seen          # the demo has grazing and coarse facades
    assert any("cov-" in b["gsd"] for b in got["buildings"])   # the building table too


def test_delivered_thumbnail_is_what_the_viewer_shows_beside_the_hole_map(demo_out, demo_report, chromium):
    got = probe(chromium, demo_out / "report.html", FLAT_ROWS + """
      out.rows = rows.map(function (tr) { return Array.prototype.map.call(tr.children[0].querySelectorAll("img"), function (i) { return i.getAttribute("src"); }); });
    """)
    policy = demo_report["holes"]["policy"]
    assert policy == "fill"
    baked = [e for e in demo_report["facades"] if e["baked"]]
    assert sum(1 for r in got["rows"] if r) == len(baked)
    for srcs in got["rows"]:
        if not srcs:
            continue
        assert srcs[0].startswith(qa.DELIVERED_FOLDER + "/") and srcs[1].startswith(qa.THUMB_FOLDER + "/")
        assert srcs[0].split("/")[-1] == srcs[1].split("/")[-1]
    worst = min(baked, key=lambda e: e["coverage"])
    page = np.asarray(Image.open(demo_out / "atlas_0.png").convert("RGBA"))
    chart = qa.chart_rgba(page, worst["chart"])
    delivered = np.asarray(Image.open(demo_out / qa.thumb_path(worst["id"], qa.DELIVERED_FOLDER)))
    holes = np.asarray(Image.open(demo_out / qa.thumb_path(worst["id"])))
    np.testing.assert_array_equal(delivered, qa.thumbnail(qa.delivered_rgba(chart, policy)))
    assert (delivered[..., 3] == 255).all()                      # opaque: the viewer shows the fill
    assert (holes[..., 3] == 0).mean() > 0.3                      # the hole map shows the holes
    rgb_in_holes = delivered[holes[..., 3] == 0, :3]
    assert rgb_in_holes.std() > 0 or rgb_in_holes.mean() > 0     # something (the fill), not black


def test_mask_policy_delivers_transparent_holes(tmp_path):
    page, charts = two_chart_page()
    out = write_out(tmp_path / "out", [facade_entry(0, 0, "a", chart=charts[0])], [page],
                    holes={"policy": "mask", "colour": None})
    qa.write_qa_report(out)
    d = np.asarray(Image.open(out / qa.thumb_path(0, qa.DELIVERED_FOLDER)))
    np.testing.assert_array_equal(d[2:6, 4:9, 3], 0)
    out2 = write_out(tmp_path / "out2", [facade_entry(0, 0, "a", chart=charts[0])], [page],
                     holes={"policy": "colour", "colour": [200, 10, 10]})
    qa.write_qa_report(out2)
    assert (np.asarray(Image.open(out2 / qa.thumb_path(0, qa.DELIVERED_FOLDER)))[..., 3] == 255).all()


def test_chromium_states_what_master_photo_means_and_names_the_top_supplier(tmp_path, chromium):
    page, charts = two_chart_page()
    e = facade_entry(0, 0, "a", chart=charts[0], photos=(("P1", 30), ("P2", 70)))
    out = write_out(tmp_path / "out", [e], [page])
    got = probe(chromium, qa.write_qa_report(out), FLAT_ROWS + """
      out.note = document.getElementById("master-note").textContent;
      out.cells = cells(rows[0]).map(function (c) { return c.text; });
    """)
    assert got["note"] == qa.MASTER_PHOTO_TEXT
    assert got["cells"][9] == "P1" and got["cells"][10] == "P2"     # master P1 (its score), most texels P2


NAMES = ["Rathaus Süd", "3", "x&y <z>"]


def test_chromium_building_links_by_name_and_by_index(tmp_path, chromium):
    page, charts = two_chart_page()
    facades = [facade_entry(0, 0, NAMES[0], chart=charts[0]), facade_entry(1, 1, NAMES[1], chart=charts[1]),
               facade_entry(2, 2, NAMES[2]), facade_entry(3, 3, "b3"), facade_entry(4, 3, "b3", kind="roof")]
    out = write_out(tmp_path / "out", facades, [page])
    html_page = qa.write_qa_report(out)
    body = """
      out.open = Array.prototype.map.call(document.querySelectorAll("table.buildings tr.open"), function (tr) { return +tr.dataset.key; });
      out.facades = document.querySelectorAll("table.facades tr").length;
      out.links = Array.prototype.map.call(document.querySelectorAll("table.buildings a"), function (a) { return a.getAttribute("href"); });
    """
    from urllib.parse import quote
    for fragment, want, n in ((f"#building={quote(NAMES[0])}", 0, 1), ("#building=b3", 3, 2), ("#building=2", 2, 1),
                              (f"#building={quote(NAMES[2])}", 2, 1), ("#building=3", 3, 2)):   # "3": the index wins
        got = probe(chromium, html_page, body, fragment=fragment)
        assert got["open"] == [want], (fragment, got)
        assert got["facades"] == 1 + n, (fragment, got)
    assert f"#building={quote(NAMES[0], safe='')}" in got["links"]


def test_chromium_tables_fit_a_1400_px_window(demo_out, chromium, tmp_path):
    """The page (its building, facade and photo tables) needs no horizontal scrolling at 1400 px,
    also with a building's facades open and long names, registration and hole columns."""
    body = """
      out.scroll = document.documentElement.scrollWidth; out.client = document.documentElement.clientWidth;
      out.tables = Array.prototype.map.call(document.querySelectorAll("table.grid"), function (t) { return [t.className, t.getBoundingClientRect().right]; });
    """
    got = probe(chromium, demo_out / "report.html", body, fragment="#building=1", window=(1400, 1200))
    assert got["scroll"] <= got["client"] <= 1400, got
    assert all(right <= got["client"] for _, right in got["tables"]), got
    page, charts = two_chart_page()
    facades = [facade_entry(i, i, "Hauptstraße 12 Hinterhaus Seitenflügel links " * 2 + str(i), chart=charts[i % 2])
               for i in range(30)]
    for e in facades:
        e.update(hole_texels=12345, filled_texels=0, completed_texels=12345)
    out = write_out(tmp_path / "out", facades, [page], holes={"policy": "complete", "colour": None},
                    registration=registration_record())
    report = json.loads((out / "report.json").read_text())
    report["photos"][0]["registration"] = photo_registration()
    (out / "report.json").write_text(json.dumps(report))
    got = probe(chromium, qa.write_qa_report(out), body, fragment="#building=3", window=(1400, 1200))
    assert got["scroll"] <= got["client"] <= 1400, got


def registration_record():
    return {"enabled": True, "source": "fit", "seconds": 4.25, "photos_refused": ["P9"]}


def photo_registration(kept=True):
    return {"kept": kept, "reason": "" if kept else "moved 3.2 m > 3 m", "d_position_m": [0.3, -0.4, 0.0],
            "d_angles_deg": [0.01, -0.05, 0.002], "residual_before_px": 2.5, "residual_after_px": 0.42,
            "iterations": 7}


def test_chromium_shows_registration_residuals_per_photo(tmp_path, chromium, demo_out):
    out = write_out(tmp_path / "out", [facade_entry(0, 0, "a")], registration=registration_record())
    report = json.loads((out / "report.json").read_text())
    report["photos"] = [dict(report["photos"][0], registration=photo_registration()),
                        dict(report["photos"][0], id="P2", registration=photo_registration(kept=False)),
                        dict(report["photos"][0], id="P3")]     # an older record: no registration
    (out / "report.json").write_text(json.dumps(report))
    body = """
      out.head = Array.prototype.map.call(document.querySelectorAll("table.photos thead th"), function (th) { return th.textContent; });
      out.rows = Array.prototype.map.call(document.querySelectorAll("table.photos tbody tr.row"), function (tr) {
        return Array.prototype.map.call(tr.children, function (td) { return td.textContent; }); });
      out.cards = document.getElementById("summary").textContent;
    """
    got = probe(chromium, qa.write_qa_report(out), body)
    h = got["head"]
    for title in ("registration", "residual px", "shift m", "turn \u00b0", "iterations"):
        assert title in h, h
    rows = {r[0]: dict(zip(h, r)) for r in got["rows"]}
    assert rows["P1"]["registration"] == "refined" and rows["P2"]["registration"] == "published kept"
    assert rows["P1"]["residual px"] == "2.50 \u2192 0.42" and rows["P1"]["shift m"] == "0.500"
    assert rows["P1"]["turn \u00b0"] == "0.050" and rows["P1"]["iterations"] == "7"
    assert rows["P3"]["registration"] == "\u2013"
    assert "fit, 1 refused, 4.2 s" in got["cards"] or "fit, 1 refused, 4.3 s" in got["cards"]
    # a report without registration has no such columns (the demo's has "enabled": false or none)
    got = probe(chromium, qa.write_qa_report(write_out(tmp_path / "old", [facade_entry(0, 0, "a")])), body)
    assert "residual px" not in got["head"]


def test_chromium_shows_hole_policy_and_per_facade_counts(tmp_path, chromium):
    page, charts = two_chart_page()
    a = facade_entry(0, 0, "a", chart=charts[0], polygon=200, covered=180)
    a.update(hole_texels=0, filled_texels=5, completed_texels=15)
    b = facade_entry(1, 1, "b", chart=charts[1])
    b.update(hole_texels=0, filled_texels=0, completed_texels=0)
    out = write_out(tmp_path / "out", [a, b], [page], holes={"policy": "complete", "colour": None})
    got = probe(chromium, qa.write_qa_report(out), FLAT_ROWS + """
      out.cards = Array.prototype.map.call(document.querySelectorAll("#summary .card"), function (c) {
        return [c.querySelector(".k").textContent, c.querySelector(".v").textContent]; });
      out.unseen = rows.map(function (tr) { return [+tr.children[1].textContent, tr.children[6].textContent]; });
      out.policyNote = document.getElementById("plots-section").textContent;
    """)
    cards = dict(got["cards"])
    assert cards["hole policy"] == "complete"
    assert cards["filled / completed texels"] == "5 / 15"
    assert dict(got["unseen"]) == {0: "0 / 5 / 15", 1: "0 / 0 / 0"}
    assert "complete" in got["policyNote"]
    colour = write_out(tmp_path / "c", [facade_entry(0, 0, "a")], holes={"policy": "colour", "colour": [200, 10, 10]})
    assert "colour (200, 10, 10)" in qa.write_qa_report(colour).read_text(encoding="utf-8")


def test_chromium_loads_a_citys_flat_table_on_a_click(tmp_path, chromium, monkeypatch):
    monkeypatch.setattr(qa, "FLAT_AUTOLOAD_FACADES", 3)
    out = write_out(tmp_path / "out", [facade_entry(i, i // 2, f"b{i // 2}") for i in range(8)])
    got = probe(chromium, qa.write_qa_report(out), """
      out.before = document.querySelectorAll("table.flat tr.row").length;
      var b = document.querySelector("#facades button.load");
      out.button = b ? b.textContent : null;
    """)
    assert got["before"] == 0 and got["button"] == "load the table of all 8 facades"
    # the click loads qa/facades.js (a local script); the rows are there a moment later
    text = (out / "report.html").read_text(encoding="utf-8")
    copy = out / "probe2.html"
    copy.write_text(text.replace("</body>", """<script>
      setTimeout(function () { document.querySelector("#facades button.load").click(); }, 500);
      setTimeout(function () { var p = document.createElement("pre"); p.id = "probe";
        p.textContent = JSON.stringify({rows: document.querySelectorAll("table.flat tr.row").length});
        document.body.appendChild(p); }, 3000);
    </script></body>"""), encoding="utf-8")
    m = re.search(r'<pre id="probe">(.*?)</pre>', chromium(copy), re.DOTALL)
    assert json.loads(m.group(1))["rows"] == 8


def test_hole_map_comes_from_the_quality_layer_when_the_atlas_is_opaque(tmp_path):
    """Under colour / complete the atlas has alpha 255 everywhere; the hole map takes "seen" from
    the quality layer report.json lists, and the delivered texture is the opaque atlas."""
    from fxtex.output.quality import encode, png16_bytes
    from fxtex.stages.holes import CONTENT_COMPLETED, REASON_SEEN, REASON_UNSEEN

    page, charts = two_chart_page()
    hole = page[..., 3] == 0
    page[..., 3] = 255                        # opaque: the policy completed the hole
    reason = np.where(hole, REASON_UNSEEN, REASON_SEEN)
    reason[:, 2:4] = 0                         # a strip of the chart outside its polygon
    content = np.where(hole, CONTENT_COMPLETED, 0)
    none = np.full(page.shape[:2], np.nan)
    out = write_out(tmp_path / "out", [facade_entry(0, 0, "a", chart=charts[0])], [page],
                    holes={"policy": "complete", "colour": None})
    (out / "atlas_0_quality.png").write_bytes(png16_bytes(encode(np.zeros(page.shape[:2], int), none, none, reason, content)))
    report = json.loads((out / "report.json").read_text())
    report["files"]["quality"] = [{"file": "atlas_0_quality.png", "width": 64, "height": 40}]
    (out / "report.json").write_text(json.dumps(report))
    html_text = qa.write_qa_report(out).read_text(encoding="utf-8")
    assert "cannot read the quality layer" not in html_text
    holes = np.asarray(Image.open(out / qa.thumb_path(0)))
    np.testing.assert_array_equal(holes[..., 3] == 0, (reason != REASON_SEEN)[3:13, 2:22])
    delivered = np.asarray(Image.open(out / qa.thumb_path(0, qa.DELIVERED_FOLDER)))
    assert (delivered[..., 3] == 255).all()
    np.testing.assert_array_equal(delivered[..., :3], page[3:13, 2:22, :3])
