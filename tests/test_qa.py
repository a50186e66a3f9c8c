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

    def run(page: Path, *, fragment: str = "", screenshot: Path | None = None) -> str:
        args = [str(CHROMIUM), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                f"--user-data-dir={tmp_path / 'chromium-profile'}", f"--window-size={WINDOW[0]},{WINDOW[1]}",
                f"--virtual-time-budget={VIRTUAL_TIME_MS}"]
        args.append(f"--screenshot={screenshot}" if screenshot else "--dump-dom")
        done = subprocess.run(args + [page.resolve().as_uri() + fragment], capture_output=True, text=True,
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
    m = re.search(r'<script type="application/json" id="qa-data">(.*?)</script>', text, re.S)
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
    assert len(dom.thumbs["grid buildings"]) == len(buildings)
    assert all((demo_out / src).exists() for src in dom.thumbs["grid buildings"])
    coverage = f"{100 * demo_report['totals']['coverage']:.1f} %"
    assert coverage in chromium(demo_out / "report.html")            # overall coverage of the demo


def test_chromium_opens_a_buildings_facades_from_its_chunk(demo_out, demo_report, chromium):
    mine = [e for e in demo_report["facades"] if e["building_index"] == 1]
    dom = Dom(chromium(demo_out / "report.html", fragment="#building=1"))
    assert dom.rows["grid facades"] == 1 + len(mine)
    assert len(dom.thumbs["grid facades"]) == sum(e["baked"] for e in mine)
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
