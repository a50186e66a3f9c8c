"""Render farm, runs: ``fxtex bake`` (every chunk, then merge) and ``fxtex bake --chunk K/N`` (one chunk).

Takes the scene path, OUT, BakeSettings and the farm options (N, Dask workers or scheduler,
--overwrite, photo-cache budget). Gives OUT (new, resumed or replaced) and a FarmSummary for the
CLI's summary line and exit status; chunks run in this process (_bake_here) or on Dask
(dask_runner).
"""
from __future__ import annotations

import logging
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import FxtexError, OutputError
from ..export import remove_path
from ..scene import Scene
from ..settings import BakeSettings
from .chunks import (CHUNK_DIR, CHUNK_RETRIES, _read_chunk_info, bake_chunk, chunk_is_current, chunk_stats,
                     solve_city_gains, stats_are_current)
from .dask_runner import _bake_on_dask, _close_client, _dask_client
from .manifest import _claim, _init_manifest, _record_chunk, update_manifest
from .merge import merge
from .plan import Plan, Progress, Say, plan_bake, scene_file_of

log = logging.getLogger(__name__)


@dataclass
class FarmSummary:
    """The outcome of a farm command, for its summary line and exit status."""

    out: Path
    chunks: int
    baked: list[str] = field(default_factory=list)
    up_to_date: list[str] = field(default_factory=list)
    failed: list[tuple[str, str]] = field(default_factory=list)
    facades: int = 0
    texels: int = 0
    covered: int = 0
    photos: int = 0
    skipped_photos: list[dict] = field(default_factory=list)
    seconds: float = 0.0
    merged: bool = False
    #: a --chunk run of a balanced city that wrote its statistics and waits for the others'
    pending: bool = False

    @property
    def coverage(self) -> float:
        return self.covered / self.texels if self.texels else 0.0

    @property
    def warnings(self) -> list[str]:
        return [f"{s['file']}: {s['reason']} (photo {s['photo']} skipped)" for s in self.skipped_photos]

    def add(self, s: dict) -> None:
        """Count a baked or skipped chunk's summary ``s`` (bake_chunk's) in."""
        self.facades += s["facades"]
        self.texels += s["texels"]
        self.covered += s["covered"]
        self.photos += s["photos"]
        self.add_skipped(s)

    def add_skipped(self, s: dict) -> None:
        """Add the photos a chunk skipped (``s["skipped_photos"]``), each photo once."""
        seen = {x["photo"] for x in self.skipped_photos}
        self.skipped_photos += [x for x in s["skipped_photos"] if x["photo"] not in seen]

    def line(self) -> str:
        """The final summary line."""
        n_warn = len(self.skipped_photos) + len(self.failed)
        return (f"baked {self.facades} facades from {self.photos} photos: {self.covered}/{self.texels} texels covered "
                f"({100.0 * self.coverage:.1f}%) in {self.seconds:.1f} s, {n_warn} warning{'s' * (n_warn != 1)}"
                f" -> {self.out}")


def run_chunk(scene_path: str | Path, out: str | Path, k: int, n: int, settings: BakeSettings | None = None, *,
              facade_ids=None, photo_ids=None, overwrite: bool = False, photo_cache_bytes: int | str = "2GB",
              facade_pngs: bool = False, progress: Progress | None = None, say: Say = log.info,
              scene: Scene | None = None, load_skipped: list[dict] | None = None) -> FarmSummary:
    """``fxtex bake SCENE -o OUT --chunk K/N``: bake one chunk into OUT (for a scheduler's array
    job); ``merge(OUT)`` once all are done. Resumes like a whole run: a current chunk is skipped."""
    from ..cache import PhotoCache

    t0 = time.perf_counter()
    if not 1 <= k <= n:
        raise FxtexError(f"--chunk {k}/{n}: K must be between 1 and N")
    out = Path(out)
    scene_file = scene_file_of(scene_path)
    state, manifest = _claim(out, scene_file, overwrite)
    same_scene = manifest is not None and manifest.get("scene") == str(scene_file)
    if same_scene and manifest.get("chunks") != n and not overwrite:
        raise OutputError(f"{out}: was split into {manifest.get('chunks')} chunks, not {n}; pass --overwrite "
                          "to start again with the new split")
    if state == "replace" and not same_scene:
        remove_path(out)        # another scene's or a foreign OUT: give --overwrite to one task only
    plan = plan_bake(scene_path, settings, n, facade_ids=facade_ids, photo_ids=photo_ids, scene=scene,
                     load_skipped=load_skipped)
    update_manifest(out, _init_manifest(plan, facade_pngs))
    if same_scene and manifest.get("chunks") != n:
        for old in (out / CHUNK_DIR).glob("*-of-*"):
            if not old.name.endswith(f"-of-{n}"):
                remove_path(old, missing_ok=True)
    summary = FarmSummary(out, n, skipped_photos=list(plan.load_skipped))
    cache = PhotoCache(photo_cache_bytes)
    if plan.needs_gains:
        if overwrite or not stats_are_current(plan, k, out):
            st = chunk_stats(plan, k, out, photo_cache=cache, progress=progress)
            say(f"chunk {k}/{n}: colour statistics written ({st['rows']} overlaps)")
        waiting = [c.label for c in plan.chunks if not stats_are_current(plan, c.k, out)]
        if waiting:
            say(f"chunk {k}/{n}: waiting for the colour statistics of chunk{'s' * (len(waiting) > 1)} "
                f"{', '.join(waiting[:10])}{' ...' if len(waiting) > 10 else ''}: the city's gains are solved from "
                "all of them; run this command again once every chunk has run once")
            summary.seconds = time.perf_counter() - t0
            summary.pending = True
            return summary
        solve_city_gains(plan, out)
    s = bake_chunk(plan, k, out, photo_cache=cache, progress=progress, force=overwrite)
    if s["status"] == "skipped":
        say(f"chunk {k}/{n}: up to date, skipped")
        summary.up_to_date.append(s["chunk"])
    else:
        summary.baked.append(s["chunk"])
    update_manifest(out, _record_chunk(s))
    _add(summary, s)
    summary.seconds = time.perf_counter() - t0
    return summary


def _add(summary: FarmSummary, s: dict) -> None:
    summary.add(s)


def _add_skipped(summary: FarmSummary, s: dict) -> None:
    summary.add_skipped(s)


def run_bake(scene_path: str | Path, out: str | Path, settings: BakeSettings | None = None, *,
             chunks: int | None = None, workers: int | None = None, scheduler: str | None = None,
             facade_ids=None, photo_ids=None, overwrite: bool = False, photo_cache_bytes: int | str = "2GB",
             facade_pngs: bool = False, progress: Progress | None = None, say: Say = log.info,
             scene: Scene | None = None, load_skipped: list[dict] | None = None) -> FarmSummary:
    """``fxtex bake SCENE -o OUT``: every chunk (in this process, or as Dask tasks with
    ``workers`` local processes or on the cluster at ``scheduler``), then ``merge``.

    OUT is new, or a farm OUT of this scene (resumed: chunks whose inputs are unchanged are
    skipped), or anything else with ``overwrite`` (built beside it and swapped in at the end).
    chunks : N (default: the resumed OUT's, else one per AUTO_CHUNK_TEXELS texels, at least one
    per Dask worker). A chunk that still fails after CHUNK_RETRIES retries is reported in
    ``failed``; the others complete, and OUT is not merged (a replaced OUT is left as it was)."""
    t0 = time.perf_counter()
    out = Path(out)
    scene_file = scene_file_of(scene_path)
    state, manifest = _claim(out, scene_file, overwrite)
    work = out
    if state == "replace":
        work = out.parent / f".{out.name}.tmp-{os.getpid()}"
        remove_path(work, missing_ok=True)
    if chunks is None and state == "resume":
        chunks = manifest.get("chunks")
    client = cluster = None
    try:
        slots = 1
        if scheduler:       # an existing cluster: at least one chunk per worker thread
            client, cluster = _dask_client(None, scheduler, say)
            slots = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values())
        elif workers:
            slots = workers
        plan = plan_bake(scene_path, settings, chunks, facade_ids=facade_ids, photo_ids=photo_ids, scene=scene,
                         load_skipped=load_skipped, min_chunks=slots)
        n = len(plan.chunks)
        update_manifest(work, _init_manifest(plan, facade_pngs))
        for old in (work / CHUNK_DIR).glob("*") if (work / CHUNK_DIR).is_dir() else ():
            if not old.name.endswith(f"-of-{n}") or old.name.startswith("."):
                remove_path(old, missing_ok=True)       # another split's chunks, or left by a killed run
        summary = FarmSummary(out, n, skipped_photos=list(plan.load_skipped))
        if plan.needs_gains:        # phase 1: every chunk's colour statistics, then the city's gains
            todo = [c.k for c in plan.chunks if not stats_are_current(plan, c.k, work)]
            if todo:
                say(f"colour balance: statistics of {len(todo)} chunk{'s' * (len(todo) > 1)} first")
                client, cluster = _run_chunks(plan, todo, work, workers, scheduler, client, cluster,
                                              photo_cache_bytes, summary, progress, say, phase="stats")
            if summary.failed:
                if work != out:
                    remove_path(work, missing_ok=True)
                summary.seconds = time.perf_counter() - t0
                return summary
            solve_city_gains(plan, work)
            summary.skipped_photos = list(plan.load_skipped)    # phase 2 reports them again
        stale = []
        for chunk in plan.chunks:
            if chunk_is_current(work, chunk, plan.digest(chunk.k)):
                say(f"chunk {chunk.label}: up to date, skipped")
                summary.up_to_date.append(chunk.name)
                update_manifest(work, _record_chunk(dict(_read_chunk_info(work / CHUNK_DIR / chunk.name)["summary"])))
            else:
                stale.append(chunk.k)
        if stale:
            client, cluster = _run_chunks(plan, stale, work, workers, scheduler, client, cluster, photo_cache_bytes,
                                          summary, progress, say, phase="bake")
        if summary.failed:      # not merged; the finished chunks stay for a rerun (unless OUT was to be replaced)
            if work != out:
                remove_path(work, missing_ok=True)
            summary.seconds = time.perf_counter() - t0
            return summary
        totals = merge(work, plan=plan, say=say)
        summary.facades, summary.texels = totals["facades"], totals["texels"]
        summary.covered, summary.photos = totals["covered_texels"], totals["photos"]
        summary.skipped_photos = totals["skipped"]
        summary.merged = True
        if work != out:
            _replace(work, out)
    except BaseException:
        if work != out:
            remove_path(work, missing_ok=True)
        raise
    finally:
        if client is not None:
            _close_client(client, cluster)
    summary.seconds = time.perf_counter() - t0
    return summary


def _run_chunks(plan, todo, work, workers, scheduler, client, cluster, cache_bytes, summary, progress, say, phase):
    """One phase ("stats" or "bake") of the chunks ``todo``, here or on Dask (a local cluster is
    started only when there is work for it). Returns the client and cluster, for later phases."""
    if workers or scheduler:
        if client is None:
            client, cluster = _dask_client(workers, scheduler, say)
        _bake_on_dask(client, plan, todo, work, cache_bytes, summary, say, phase)
    else:
        _bake_here(plan, todo, work, cache_bytes, summary, progress, say, phase)
    return client, cluster


def _replace(work: Path, out: Path) -> None:
    aside = out.parent / f".{out.name}.old-{os.getpid()}"
    remove_path(aside, missing_ok=True)
    os.rename(out, aside)
    try:
        os.rename(work, out)
    except BaseException:
        os.rename(aside, out)
        raise
    remove_path(aside, missing_ok=True)


def _bake_here(plan: Plan, stale: list[int], work: Path, cache_bytes, summary: FarmSummary,
               progress: Progress | None, say: Say, phase: str = "bake") -> None:
    """The stale chunks one after the other in this process (its one GL context, one photo cache)."""
    from ..cache import PhotoCache

    cache = PhotoCache(cache_bytes)
    progress = progress or (lambda *a: None)
    total = sum(len(plan.chunk_photos[k - 1]) for k in stale)
    done = 0
    for i, k in enumerate(stale):
        chunk = plan.chunks[k - 1]
        base = done

        def photos_progress(stage, d, t, detail, base=base):
            progress("photos", base + d, total, detail)

        for attempt in range(CHUNK_RETRIES + 1):
            try:
                if phase == "stats":
                    s = chunk_stats(plan, k, work, photo_cache=cache, progress=photos_progress)
                else:
                    s = bake_chunk(plan, k, work, photo_cache=cache, progress=photos_progress, force=True)
                break
            except (KeyboardInterrupt, SystemExit):
                raise
            except Exception as exc:        # noqa: BLE001 - reported, and the other chunks go on
                log.warning("chunk %s failed (try %d of %d): %s", chunk.label, attempt + 1, CHUNK_RETRIES + 1, exc,
                            exc_info=log.isEnabledFor(logging.DEBUG))
                if attempt == CHUNK_RETRIES:
                    summary.failed.append((chunk.name, f"{type(exc).__name__}: {exc}"))
                    say(f"chunk {chunk.label}: failed after {CHUNK_RETRIES + 1} tries: {type(exc).__name__}: {exc}")
                    s = None
        done = base + len(plan.chunk_photos[k - 1])
        if s is not None and phase == "stats":
            _add_skipped(summary, s)
        elif s is not None:
            update_manifest(work, _record_chunk(s))
            summary.baked.append(s["chunk"])
            _add(summary, s)
        progress("chunks" if phase == "bake" else "colour statistics", i + 1, len(stale), chunk.label)
