"""The QA page fixed parts: the HTML skeleton, its CSS and its script (no network: everything the
page needs is in report.html and OUT/qa/). ``fxtex.output.qa`` fills them in.
"""
from __future__ import annotations

import logging

log = logging.getLogger(__name__)


PAGE_HTML = """<!DOCTYPE html>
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
<section id="plots-section">
<h2>Coverage</h2>
@PLOTS@
<p class="muted">Coverage: the share of a facade's polygon texels that a photo supplied; the rest
are unseen, and under the hole policy <b>@POLICY@</b> the delivered model shows there what the
"delivered" thumbnails show. Dashed lines: mean incidence or GSD from which a facade is flagged
(amber: grazing or coarse, red: very).</p>
</section>
<section id="buildings-section">
<h2>Buildings</h2>
<p class="muted">Click a column title to sort (again to reverse), a row to show its facades.
Thumbnails (at most @THUMB@ px) show
<span class="legend"></span> where no photo supplied a texel: holes, and the parts of a facade's
rectangle outside its polygon. @ROWS@ rows at a time.</p>
<div id="buildings"></div>
</section>
<section id="facades-section">
<h2>All facades</h2>
<p class="muted" id="master-note">@MASTER@</p>
<p class="muted">Every facade of the model, one row each: click a column title to sort, type in the
filter to keep the rows whose building, facade id, kind, photo or flag (<code>low-coverage</code>,
<code>grazing</code>, <code>coarse</code>, <code>unseen</code>, <code>not-baked</code>) contains it.
"delivered" is the texture as a viewer shows it, "hole map" the same with
<span class="legend"></span> where no photo supplied a texel.</p>
<div id="facades"></div>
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
PAGE_CSS = """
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
.grid td.photos-used{white-space:normal;text-align:left;min-width:140px;max-width:220px}
.grid.facades th{white-space:normal}.grid.facades td,.grid.facades th{padding:2px 5px}
.cols{display:flex;gap:24px;flex-wrap:wrap;align-items:flex-start}.kv th{text-align:left;padding-right:12px;font-weight:500}
.kv td{text-align:right}details{margin-top:18px}summary{font-weight:600;cursor:pointer}.warn{color:#b3001b}
.plots{display:flex;flex-wrap:wrap;gap:12px}.plot{border:1px solid #e3e6ea;border-radius:4px;background:#fff;font-size:10px}
.plot .axis{stroke:#556;stroke-width:1}.plot .tick{stroke:#889}.plot text{fill:#445}.plot .label{font-size:11px;fill:#223}
.plot .col.cov-ok{fill:#3c9a55}.plot .col.cov-warn{fill:#e0a020}.plot .col.cov-bad{fill:#d0303a}
.plot .dot{fill-opacity:.7}.plot .dot.cov-ok{fill:#3c9a55}.plot .dot.cov-warn{fill:#e0a020}.plot .dot.cov-bad{fill:#d0303a}
.plot .limit{stroke-dasharray:4 3}.plot .limit.warn{stroke:#e0a020}.plot .limit.bad{stroke:#d0303a}
.delivered{background:repeating-conic-gradient(#ddd 0 25%,#fff 0 50%) 0 0/10px 10px}
.grid.flat{table-layout:auto}.grid.flat td,.grid.flat th{padding:2px 5px}.grid.flat th{white-space:normal}
.grid td.name{white-space:normal;max-width:220px;overflow-wrap:anywhere;text-align:left}.grid.flat td.name{max-width:150px}
.grid.flat td.flags{white-space:normal;min-width:90px;max-width:120px;text-align:left;font-size:12px}
.grid td.thumbs{white-space:nowrap}.grid td.thumbs img{display:inline-block;margin-right:3px;vertical-align:middle}
#facades .load{margin:6px 0}
"""
PAGE_JS = r"""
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
  function thumb(fid, wh, boxW, boxH, delivered) {
    if (!wh) return el("span", "nothumb", "no texture");
    var s = Math.min(boxW / wh[0], boxH / wh[1]);
    var img = el("img", delivered ? "thumb delivered" : "thumb");
    img.loading = "lazy";
    img.alt = (delivered ? "delivered texture of facade " : "hole map of facade ") + fid;
    img.title = delivered ? "delivered: what a viewer shows (hole policy " + D.hole_policy + ")" : "hole map: magenta where no photo supplied a texel";
    img.width = Math.max(1, Math.round(wh[0] * s));
    img.height = Math.max(1, Math.round(wh[1] * s));
    img.src = (delivered ? D.delivered_folder : D.thumb_folder) + "/" + Math.floor(fid / D.thumbs_per_folder) + "/" + fid + ".png";
    return img;
  }
  function thumbPair(td, fid, wh, boxW, boxH) {   // the delivered texture beside its hole map
    td.classList.add("thumbs");
    if (!wh) { td.appendChild(thumb(fid, wh, boxW, boxH)); return; }
    td.appendChild(thumb(fid, wh, boxW, boxH, true));
    td.appendChild(thumb(fid, wh, boxW, boxH, false));
  }
  function level(x, warn, bad) { return x == null ? "cov-none" : x >= bad ? "cov-bad" : x >= warn ? "cov-warn" : ""; }
  function incidence(td, x) {
    td.textContent = x == null ? "\u2013" : fmt(x, 1) + "\u00b0";
    td.className += " " + level(x, D.incidence_warn, D.incidence_bad);
    if (x != null && x >= D.incidence_warn) td.title = "grazing: mean incidence " + fmt(x, 1) + "\u00b0 (flagged from " + D.incidence_warn + "\u00b0)";
  }
  function gsd(td, x, texel) {
    td.textContent = x == null ? "\u2013" : fmt(100 * x, 1) + " cm";
    var r = x != null && texel ? x / texel : null;
    td.className += " " + level(r, D.gsd_warn, D.gsd_bad);
    if (r != null && r >= D.gsd_warn) td.title = "coarse: a photo pixel spans " + fmt(r, 1) + " texels (flagged from " + D.gsd_warn + ")";
  }
  function buildingLink(name, index) {
    var a = el("a", null, name === "" ? "#" + index : name);
    a.href = "#building=" + encodeURIComponent(name === "" ? String(index) : name);
    a.addEventListener("click", function (ev) { ev.stopPropagation(); });
    return a;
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
  var MASTER = (document.getElementById("master-note") || {}).textContent || "";
  function unseen(f, td) {
    var h = f[F.hole_texels], fi = f[F.filled_texels], c = f[F.completed_texels];
    if (!f[F.baked]) { td.textContent = "\u2013"; return; }
    if (h == null && fi == null && c == null) { td.textContent = fmt(f[F.polygon_texels] - f[F.covered_texels], 0); td.title = "polygon texels no photo supplied"; return; }
    td.textContent = fmt(h, 0) + " / " + fmt(fi, 0) + " / " + fmt(c, 0);
    td.title = "under the hole policy " + D.hole_policy + ": texels left as holes / filled (pull-push or flat colour) / completed from the facade's structure";
  }
  var facadeColumns = [
    {title: "delivered \u00b7 hole map", cell: function (f, td) { thumbPair(td, f[F.id], f[F.thumb], 72, 72); }},
    {title: "facade", cell: function (f, td) {
      td.textContent = f[F.id]; var c = f[F.chart];
      td.title = c ? "atlas page " + c[0] + ", top-left texel (x, y) " + c[1] + "," + c[2] + ", " + c[3] + " \u00d7 " + c[4] : "no chart";
    }},
    {title: "kind", left: true, cell: function (f, td) { td.textContent = f[F.kind] + (f[F.baked] ? "" : " (not baked)"); }},
    {title: "area m\u00b2", cell: function (f, td) { td.textContent = fmt(f[F.area_m2], 1); }},
    {title: "texels", cell: function (f, td) { var s = f[F.size_texels]; td.textContent = s.length ? s[0] + " \u00d7 " + s[1] : "\u2013"; if (s.length) td.title = fmt(100 * f[F.texel_size_m], 1) + " cm texels"; }},
    {title: "coverage", cell: function (f, td) { if (f[F.baked]) { coverage(td, f[F.coverage]); td.title = fmt(f[F.covered_texels], 0) + " of " + fmt(f[F.polygon_texels], 0) + " polygon texels"; } else td.textContent = "\u2013"; }},
    {title: "unseen: holes / filled / completed", cell: function (f, td) { unseen(f, td); }},
    {title: "master photo", left: true, cell: function (f, td) { td.textContent = photoName(f[F.master_photo]); td.title = MASTER; }},
    {title: "most texels", left: true, cell: function (f, td) { td.textContent = photoName(f[F.most_photo]); }},
    {title: "incidence", cell: function (f, td) { incidence(td, f[F.incidence_deg]); }},
    {title: "GSD", cell: function (f, td) { gsd(td, f[F.gsd_m], f[F.texel_size_m]); }},
    {title: "photos used (texels)", left: true, cell: function (f, td) {
      td.className = "photos-used";
      td.textContent = f[F.photos_used].map(function (u) { return photoName(u[0]) + " " + fmt(u[1], 0); }).join(" \u00b7 ") || "none";
    }}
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
      {title: "building", left: true, key: function (b) { return b[B.name]; }, cell: function (b, td) { td.className = "l name"; td.appendChild(buildingLink(b[B.name], b[B.index])); }},
      {title: "facades", tip: "baked / in the model", key: function (b) { return b[B.baked]; }, cell: function (b, td) { td.textContent = b[B.baked] + " / " + b[B.facades]; }},
      {title: "texels", key: function (b) { return b[B.texels]; }, asc: false, cell: function (b, td) { td.textContent = fmt(b[B.texels], 0); }},
      {title: "coverage", tip: "covered / polygon texels of the baked facades", key: function (b) { return b[B.coverage]; },
       cell: function (b, td) { coverage(td, b[B.coverage]); }},
      {title: "worst facade", tip: "the baked facade with the lowest coverage", key: function (b) { return b[B.worst_coverage]; },
       cell: function (b, td) {
         coverage(td, b[B.worst_coverage]);
         if (b[B.worst_facade] != null) td.insertBefore(document.createTextNode(b[B.worst_kind] + " " + b[B.worst_facade] + ": "), td.firstChild);
       }},
      {title: "worst: delivered \u00b7 hole map", cell: function (b, td) { if (b[B.worst_facade] != null) thumbPair(td, b[B.worst_facade], b[B.worst_thumb], 96, 48); }},
      {title: "photos", key: function (b) { return b[B.photos]; }, cell: function (b, td) { td.textContent = b[B.photos]; }},
      {title: "incidence", tip: "mean over covered texels", key: function (b) { return b[B.incidence_deg]; }, asc: false,
       cell: function (b, td) { incidence(td, b[B.incidence_deg]); }},
      {title: "GSD", tip: "mean ground sampling distance over covered texels", key: function (b) { return b[B.gsd_m]; }, asc: false,
       cell: function (b, td) { gsd(td, b[B.gsd_m], D.texel_size); }}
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
    ].concat(!D.registration ? [] : [
      {title: "registration", left: true, tip: "the orientation refined against the model, or why the published one was kept",
       key: function (p) { return p[P.reg_kept] == null ? null : p[P.reg_kept] ? 1 : 0; },
       cell: function (p, td) {
         var k = p[P.reg_kept];
         td.textContent = k == null ? "\u2013" : k ? "refined" : "published kept";
         if (k === false) { td.className += " cov-warn"; }
         if (p[P.reg_reason]) td.title = p[P.reg_reason];
       }},
      {title: "residual px", tip: "reprojection residual of the model's edges, before \u2192 after", key: function (p) { return p[P.reg_residual_after_px]; }, asc: false,
       cell: function (p, td) { td.className += " residual"; td.textContent = p[P.reg_residual_before_px] == null ? "\u2013" : fmt(p[P.reg_residual_before_px], 2) + " \u2192 " + fmt(p[P.reg_residual_after_px], 2); }},
      {title: "shift m", tip: "how far the perspective centre moved", key: function (p) { return p[P.reg_shift_m]; }, asc: false, cell: function (p, td) { td.textContent = fmt(p[P.reg_shift_m], 3); }},
      {title: "turn \u00b0", tip: "the largest of the three angle corrections", key: function (p) { return p[P.reg_turn_deg]; }, asc: false, cell: function (p, td) { td.textContent = fmt(p[P.reg_turn_deg], 3); }},
      {title: "iterations", key: function (p) { return p[P.reg_iterations]; }, asc: false, cell: function (p, td) { td.textContent = fmt(p[P.reg_iterations], 0); }}
    ])
  });

  // The flat table of every facade, from qa/facades.js (a local script: works from file://).
  var nameOf = {};
  D.buildings.forEach(function (b) { nameOf[b[B.index]] = b[B.name]; });
  function flags(f) {
    var out = [], texel = f[F.texel_size_m];
    if (!f[F.baked]) return ["not-baked"];
    if (f[F.coverage] < D.coverage_warn) out.push("low-coverage");
    if (f[F.incidence_deg] != null && f[F.incidence_deg] >= D.incidence_warn) out.push("grazing");
    if (f[F.gsd_m] != null && texel && f[F.gsd_m] / texel >= D.gsd_warn) out.push("coarse");
    if (f[F.covered_texels] < f[F.polygon_texels]) out.push("unseen");
    return out;
  }
  function flatTable(rows) {
    var root = document.getElementById("facades");
    root.textContent = "";
    makeTable(root, {
      cls: "flat", rows: rows, sort: 5, asc: true, filterHint: "filter: building, facade, kind, photo, flag",
      id: function (f) { return f[F.id]; },
      text: function (f) {
        return nameOf[f[F.building_index]] + " #" + f[F.building_index] + " facade " + f[F.id] + " " + f[F.kind] + " " +
          photoName(f[F.master_photo]) + " " + photoName(f[F.most_photo]) + " " + flags(f).join(" ");
      },
      columns: [
        {title: "delivered \u00b7 hole map", cell: function (f, td) { thumbPair(td, f[F.id], f[F.thumb], 56, 36); }},
        {title: "facade", key: function (f) { return f[F.id]; }, cell: function (f, td) { td.textContent = f[F.id]; }},
        {title: "building", left: true, key: function (f) { return nameOf[f[F.building_index]]; },
         cell: function (f, td) { td.className = "name"; td.appendChild(buildingLink(nameOf[f[F.building_index]], f[F.building_index])); }},
        {title: "kind", left: true, key: function (f) { return f[F.kind]; }, cell: function (f, td) { td.textContent = f[F.kind]; }},
        {title: "area m\u00b2", key: function (f) { return f[F.area_m2]; }, asc: false, cell: function (f, td) { td.textContent = fmt(f[F.area_m2], 1); }},
        {title: "coverage", key: function (f) { return f[F.baked] ? f[F.coverage] : null; },
         cell: function (f, td) { if (f[F.baked]) coverage(td, f[F.coverage]); else td.textContent = "not baked"; }},
        {title: "unseen: holes / filled / completed", tip: "polygon texels no photo supplied, by what the hole policy put there", key: function (f) { return f[F.baked] ? f[F.polygon_texels] - f[F.covered_texels] : null; }, asc: false,
         cell: function (f, td) { unseen(f, td); }},
        {title: "incidence", key: function (f) { return f[F.incidence_deg]; }, asc: false, cell: function (f, td) { incidence(td, f[F.incidence_deg]); }},
        {title: "GSD", key: function (f) { return f[F.gsd_m] != null && f[F.texel_size_m] ? f[F.gsd_m] / f[F.texel_size_m] : null; }, asc: false,
         cell: function (f, td) { gsd(td, f[F.gsd_m], f[F.texel_size_m]); }},
        {title: "master", left: true, key: function (f) { return photoName(f[F.master_photo]); }, tip: MASTER,
         cell: function (f, td) { td.textContent = photoName(f[F.master_photo]); }},
        {title: "most texels", left: true, key: function (f) { return photoName(f[F.most_photo]); },
         cell: function (f, td) { td.textContent = photoName(f[F.most_photo]); }},
        {title: "flags", left: true, cell: function (f, td) { td.className = "flags"; td.textContent = flags(f).join(" "); }}
      ]
    });
  }
  window.fxtexQA.facades = flatTable;
  function loadFlat() {
    var s = document.createElement("script");
    s.src = D.flat_file;
    s.onerror = function () { document.getElementById("facades").textContent = "cannot load " + s.src; };
    document.head.appendChild(s);
  }
  if (D.facade_count <= D.flat_autoload) loadFlat();
  else {
    var b = el("button", "load", "load the table of all " + D.facade_count.toLocaleString("en-US") + " facades");
    b.onclick = function () { b.disabled = true; b.textContent = "loading\u2026"; loadFlat(); };
    document.getElementById("facades").appendChild(b);
  }

  // report.html#building=<name> or #building=<index> opens one building's row (a name first
  // when it is no index of a building)
  function openHash() {
    var m = /^#building=(.+)$/.exec(location.hash);
    if (!m) return;
    var key = decodeURIComponent(m[1]), byIndex = null, byName = null;
    D.buildings.forEach(function (b) {
      if (byIndex == null && String(b[B.index]) === key) byIndex = b[B.index];
      if (byName == null && b[B.name] === key) byName = b[B.index];
    });
    var found = byName != null && byIndex == null ? byName : byIndex != null ? byIndex : byName;
    if (found != null) buildingTable.reveal(found);
  }
  window.addEventListener("hashchange", openHash);
  openHash();
}());
"""
