"""Render farm, merge: OUT's finished chunks -> model.obj/mtl, atlas pages, model.glb, report.json, QA page.

Takes OUT (its manifest and chunks; a Plan when the caller has one). Gives the same files as one
unchunked bake (the chunks' charts pasted into the atlas a page at a time), written in
OUT/.merge.tmp-HOST-PID/ and moved into OUT, report.json last; returns report.json's totals.
"""
from __future__ import annotations

import hashlib
import json
import logging
import os
import time
from pathlib import Path

import numpy as np

from ..errors import OutputError, write_error
from ..heap import release_free_heap
from ..output import outdir, qa
from ..output.encode import encode_pages, png_bytes
from ..output.export import (
    REPORT_FILE,
    model_file_names,
    page_files,
    report_from_entries,
    write_model_files,
    write_report,
)
from ..output.outdir import remove_path
from ..output.quality import write_quality_pages
from ..output.report import facade_report
from ..output.result import BakeResult, PhotoReport
from ..settings import BakeSettings
from ..stages.holes import REASON_SEEN
from .chunks import (
    CHUNK_DIR,
    TEXTURES_FILE,
    _read_chunk_info,
    bake_pending,
    chunk_is_current,
    solve_city_gains,
    stats_are_current,
)
from .manifest import (
    MANIFEST_FILE,
    _record_chunk,
    merge_lock,
    read_manifest,
    update_manifest,
)
from .plan import Plan, Say, load_scene_lenient, plan_bake
from .registration import stored_scene

log = logging.getLogger(__name__)


def merge(out: str | Path, *, plan: Plan | None = None, say: Say = log.info, _locked: bool = False) -> dict:
    """``fxtex merge OUT``: assemble OUT's chunks into model.obj/mtl, atlas pages, model.glb and
    report.json (same packing and texels as one unchunked bake). Every chunk must be present and
    current (OutputError naming those that are not). Pages are built and written one at a time,
    under OUT's merge lock (two merges at once: the second finds OUT up to date). Returns
    report.json's totals plus "skipped" (the photos skipped as unreadable). A full disk: WriteError
    (exit 1), OUT's files as they were."""
    out = Path(out)
    if _locked:
        return _merge(out, plan, say)
    plan = _plan_of(out, plan)
    outdir.check_out(out, plan.scene)      # before the lock file: nothing is written into a scene
    with merge_lock(out):
        return _merge(out, plan, say)


def _plan_of(out: Path, plan: Plan | None) -> Plan:
    """``plan``, else the plan OUT's manifest records (OutputError: OUT has no manifest)."""
    manifest = read_manifest(out)
    if manifest is None:
        raise OutputError(f"{out}: no fxtex farm manifest ({MANIFEST_FILE}); bake into it with --chunk K/N first")
    if plan is None:
        settings = BakeSettings(**manifest["settings"])
        scene, skipped = load_scene_lenient(manifest["scene"])
        scene = stored_scene(scene, settings, out)      # the orientations the chunks were baked from
        plan = plan_bake(manifest["scene"], settings, manifest["chunks"], facade_ids=manifest.get("facades"),
                         photo_ids=manifest.get("photos"), scene=scene, load_skipped=skipped)
    return plan


def _merge(out: Path, plan: Plan | None, say: Say) -> dict:
    out = Path(out)
    t0 = time.perf_counter()
    release_free_heap()     # what the bake freed: the merge's page-sized arrays are mapped anew
    plan = _plan_of(out, plan)      # read again under the lock: another merge may have changed OUT
    manifest = read_manifest(out)
    outdir.check_out(out, plan.scene)
    outdir.clean_leftovers(out, base="merge", whole=True)      # a killed merge's temporary folder
    problems = []
    infos = []
    if plan.needs_gains and plan.gains is None:
        missing = [c.label for c in plan.chunks if not stats_are_current(plan, c.k, out)]
        if missing:
            raise OutputError(f"{out}: cannot merge: no current colour statistics of chunk{'s' * (len(missing) > 1)} "
                              f"{', '.join(missing[:5])} (bake them with --chunk K/N)")
        solve_city_gains(plan, out)
    if plan.needs_gains:        # chunks whose --chunk task gave up waiting for the others' statistics
        for s in bake_pending(plan, out, say):
            update_manifest(out, _record_chunk(s))
    for chunk in plan.chunks:
        digest = plan.digest(chunk.k)
        info = _read_chunk_info(out / CHUNK_DIR / chunk.name)
        if info is None or not chunk_is_current(out, chunk, digest):
            problems.append(f"chunk {chunk.label} " + ("is missing" if info is None else "is out of date"))
        infos.append(info)
    if problems:
        raise OutputError(f"{out}: cannot merge: {'; '.join(problems[:5])}"
                          f"{' ...' if len(problems) > 5 else ''} (bake them with --chunk K/N)")
    # the chunks' inputs, and the photos each went without (a chunk re-baked once one is back)
    merged = hashlib.sha256("".join(plan.digest(c.k) + json.dumps(i.get("skipped_stamps", {}), sort_keys=True)
                                    for c, i in zip(plan.chunks, infos)).encode()).hexdigest()
    models = model_file_names(plan.settings, plan.scene)      # obj, glb, the city model (settings.formats)
    if manifest.get("merged") == merged and all((out / f).is_file() for f in (*models, REPORT_FILE, qa.REPORT_HTML)):
        say("merge: up to date")
        report = json.loads((out / REPORT_FILE).read_text(encoding="utf-8"))
        return dict(report["totals"], skipped=report.get("skipped", []))

    # per facade: its report entry and the chunk holding its texture
    entries: dict[int, dict] = {}
    where: dict[int, int] = {}
    photo_sums: dict[str, list] = {}
    skipped = {s["photo"]: s for s in plan.load_skipped}
    timings: dict[str, float] = {}
    for j, info in enumerate(infos):
        for e in info["facade_reports"]:
            entries[e["id"]] = e
            where[e["id"]] = j
        for p in info["photo_reports"]:
            acc = photo_sums.setdefault(p["id"], [0, 0, 0.0])
            acc[0] += p["facades_visible"]
            acc[1] += p["facades_served"]
            acc[2] += p["seconds"]
        for s in info["skipped"]:
            skipped.setdefault(s["photo"], s)
        for k, v in info["timings"].items():
            timings[k] = timings.get(k, 0.0) + v
    photo_ids = plan.photo_filter if plan.photo_filter is not None else [p.id for p in plan.scene.photos]
    photos = [PhotoReport(pid, *photo_sums.get(pid, [0, 0, 0.0])) for pid in photo_ids if pid not in skipped]
    result = BakeResult(plan.scene, plan.settings, plan.facades, {}, plan.layout, list(plan.targets), photos, timings)
    facade_entries = [entries.get(f.id) or facade_report(result, f, -1) for f in sorted(plan.facades, key=lambda f: f.id)]

    npz = [np.load(out / CHUNK_DIR / c.name / TEXTURES_FILE) for c in plan.chunks]
    try:
        tmp = out / f".merge.tmp-{outdir.owner_tag()}"
        try:
            remove_path(tmp, missing_ok=True)
            tmp.mkdir()
            lay = plan.layout
            g = int(lay.gutter)
            fmt = plan.settings.texture_format
            # {facade: [chart texels, quality "seen"]} as the pages and quality layers get them, for the
            # QA thumbnails (lossless pages only): each chunk member is read once
            kept: dict[int, list] | None = {} if fmt == "png" else None

            def pages():
                for page, (pw, ph) in enumerate(lay.page_sizes):
                    img = np.zeros((int(ph), int(pw), 4), np.uint8)
                    for c in np.flatnonzero(lay.page == page).tolist():
                        fid = plan.targets[c]
                        block = npz[where[fid]][f"chart_{fid}"]
                        if kept is not None:
                            kept[fid] = [block[g:block.shape[0] - g, g:block.shape[1] - g], None]
                        y0, x0 = int(lay.y[c]) - g, int(lay.x[c]) - g
                        py0, px0 = max(y0, 0), max(x0, 0)
                        py1, px1 = min(y0 + block.shape[0], img.shape[0]), min(x0 + block.shape[1], img.shape[1])
                        if py1 > py0 and px1 > px0:     # clipped to the page, as build_pages does
                            img[py0:py1, px0:px1] = block[py0 - y0:py1 - y0, px0 - x0:px1 - x0]
                    yield img

            def quality_block(c: int) -> np.ndarray:
                fid = plan.targets[c]
                block = npz[where[fid]][f"quality_{fid}"]
                if kept is not None and fid in kept:
                    kept[fid][1] = (block[..., 3] & 255) == REASON_SEEN
                return block

            def chart_texels(fid: int) -> tuple[np.ndarray, np.ndarray]:
                """A facade's chart as its page holds it (the block's inside) and its quality "seen"."""
                rgba, seen = kept.pop(fid, (None, None))
                if rgba is None or seen is None:
                    quality = npz[where[fid]][f"quality_{fid}"]
                    rgba = npz[where[fid]][f"chart_{fid}"][g:g + quality.shape[0], g:g + quality.shape[1]]
                    seen = (quality[..., 3] & 255) == REASON_SEEN
                return rgba, seen

            # pasted here, encoded in threads (export.encode_pages) as the next page is pasted
            encoded = encode_pages(pages(), fmt, encode=png_bytes if fmt == "png" else None)
            # the quality layer (issue 15) while the first pages encode: each chart's block as its chunk computed it
            write_quality_pages(tmp, lay, quality_block)
            write_model_files(result, tmp, encoded)
            if manifest.get("facade_pngs"):
                (tmp / "facades").mkdir()
                for fid in plan.targets:
                    (tmp / "facades" / f"{fid}.png").write_bytes(png_bytes(npz[where[fid]][f"rgba_{fid}"]))
            timings["merge"] = time.perf_counter() - t0
            content = report_from_entries(result, facade_entries, photos, sorted(skipped.values(), key=lambda s: s["photo"]))
            content["chunks"] = {"n": len(plan.chunks), "hashes": [plan.digest(c.k) for c in plan.chunks],
                                 "facades": [len(c.facades) for c in plan.chunks],
                                 "buildings": [[int(b) for b in c.buildings] for c in plan.chunks],
                                 "photos": [len(p) for p in plan.chunk_photos]}
            content["warnings"] = list(plan.scene.warnings)     # the skipped photos are in "skipped"
            write_report(tmp, content)
            # thumbnails from the chunks' blocks, as the lossless pages and quality layers hold them
            # (no page decoded again); lossy pages are read back as a viewer shows them
            qa.write_qa_report(tmp, chart_texels if kept is not None else None)
            kept = None
            # into OUT: the model files, the pages (and no stale page of an earlier merge), report.json last
            n_pages = len(lay.page_sizes)
            page_names = page_files(plan.settings, n_pages)        # atlas_<k>.png / .jpg / .webp
            extras = sorted(p.name for p in tmp.glob("atlas_*_*.png"))     # quality layers, alpha masks
            for old in out.glob("atlas_*"):     # an earlier merge's pages: more of them, or in another format
                if outdir.FXTEX_ENTRY.fullmatch(old.name) and old.name not in page_names and old.name not in extras:
                    old.unlink()
            # tiles/ (fxtex tiles OUT) show the old model: gone with it (bake --tiles writes them anew)
            for folder in ("facades", qa.QA_FOLDER, "tiles"):
                remove_path(out / folder, missing_ok=True)
                if (tmp / folder).exists():
                    os.rename(tmp / folder, out / folder)
            for name in models + page_names + extras + [qa.REPORT_HTML]:
                os.replace(tmp / name, out / name)
            os.replace(tmp / REPORT_FILE, out / REPORT_FILE)
        except OSError as exc:
            if isinstance(exc, OutputError):
                raise
            raise write_error(getattr(exc, "filename", None) or _being_written(tmp, out), exc,
                              "cannot write the merged output") from exc
        finally:
            remove_path(tmp, missing_ok=True)
    finally:
        for z in npz:
            z.close()

    written = (models + page_names + extras + [REPORT_FILE, qa.REPORT_HTML, qa.QA_FOLDER]
               + (["facades"] if manifest.get("facade_pngs") else []))

    def done(m: dict) -> None:
        m["merged"] = merged
        for chunk, info in zip(plan.chunks, infos):     # a concurrent run's chunk may not be recorded yet
            m.setdefault("entries", {}).setdefault(chunk.name, {
                "hash": info["hash"], "facades": len(chunk.facades), "photos": len(info["photos"]), "finished": None})
        m["files"] = written        # what fxtex wrote here: --overwrite deletes these, nothing else
    update_manifest(out, done)
    say(f"merge: {len(plan.chunks)} chunks -> {out} ({len(lay.page_sizes)} atlas pages) in "
        f"{time.perf_counter() - t0:.1f} s")
    return dict(content["totals"], skipped=content["skipped"])


def _being_written(tmp: Path, out: Path) -> Path:
    """The file of OUT whose write failed: the newest in the merge's temporary folder (a write
    error of a file object names no file), else OUT."""
    try:
        newest = max((p for p in tmp.rglob("*") if p.is_file()), key=lambda p: p.stat().st_mtime_ns, default=None)
    except OSError:
        newest = None
    return out if newest is None else out / newest.relative_to(tmp)
