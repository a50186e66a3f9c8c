"""Render farm, runs: ``fxtex bake`` (every chunk, then merge) and ``fxtex bake --chunk K/N`` (one chunk).

Takes the scene path, OUT, BakeSettings and the farm options (N, Dask workers or scheduler,
--overwrite, photo-cache budget). Gives OUT (new, resumed or replaced) and a FarmSummary for the
CLI's summary line and exit status; chunks run in this process (_bake_here) or on Dask
(dask_runner).
"""
from __future__ import annotations

import contextlib
import logging
import os
import time
from pathlib import Path
from typing import Iterator

from ..errors import FxtexError, OutputError, create_error, is_permanent, permanent_error, write_error
from ..output import outdir
from ..output.outdir import remove_path
from ..registration.apply import exterior_from_file
from ..scene.model import Scene
from ..settings import BakeSettings
from .cache import PhotoCache
from .chunks import (
    BALANCE_DIR,
    CHUNK_DIR,
    CHUNK_RETRIES,
    STATS_WAIT_S,
    _read_chunk_info,
    bake_chunk,
    chunk_is_current,
    chunk_stats,
    chunk_stats_group,
    group_photos,
    solve_city_gains,
    stats_are_current,
    stats_groups,
    wait_for_stats,
)
from .dask_runner import _bake_on_dask, _close_client, _dask_client
from .manifest import (
    LOCKS_DIR,
    _claim,
    _init_manifest,
    _record_chunk,
    claim,
    describe_holder,
    holder_of,
    live_runs,
    merge_lock,
    read_manifest,
    register_run,
    release,
    update_manifest,
)
from .merge import merge
from .plan import MANIFEST_FORMAT, Plan, Progress, Say, load_scene_lenient, plan_bake, scene_file_of
from .registration import prepare_scene
from .summary import FarmSummary

log = logging.getLogger(__name__)


def run_chunk(scene_path: str | Path, out: str | Path, k: int, n: int, settings: BakeSettings | None = None, *,
              facade_ids=None, photo_ids=None, overwrite: bool = False, photo_cache_bytes: int | str = "2GB",
              facade_pngs: bool = False, progress: Progress | None = None, say: Say = log.info,
              scene: Scene | None = None, load_skipped: list[dict] | None = None,
              stats_wait: float | None = None, exterior: str | Path | None = None) -> FarmSummary:
    """``fxtex bake SCENE -o OUT --chunk K/N``: bake one chunk into OUT (for a scheduler's array
    job); ``merge(OUT)`` once all are done. Resumes like a whole run: a current chunk is skipped.

    With colour balance on (N > 1) the task writes its chunk's statistics (and keeps its samples),
    waits for every other chunk's in OUT (the array's other tasks; at most ``stats_wait`` seconds,
    default STATS_WAIT_S, logged), solves the city's gains and bakes. When the wait runs out it
    returns with ``pending`` set (exit 0): ``fxtex merge`` bakes such chunks itself, from the kept
    samples, once every chunk's statistics are there; no task needs to run twice.

    Registration (settings.register) runs first, once for the whole array: the first task fits and
    writes OUT/registration.json, the others wait for it (farm.registration.prepare_scene).
    exterior : an Omega-Phi-Kappa file whose orientations replace the scene's (``--exterior``)."""

    t0 = time.perf_counter()
    if not 1 <= k <= n:
        raise FxtexError(f"--chunk {k}/{n}: K must be between 1 and N")
    out = _real_out(out)
    if scene is None:
        scene, load_skipped = load_scene_lenient(scene_path)
    scene_file = scene_file_of(scene_path)
    state, manifest = _claim(out, scene_file, overwrite, scene)
    same_scene = manifest is not None and manifest.get("scene") == str(scene_file)
    if same_scene and manifest.get("chunks") != n and not overwrite:
        raise OutputError(f"{out}: was split into {manifest.get('chunks')} chunks, not {n}; pass --overwrite "
                          "to start again with the new split")
    if state == "replace" and not same_scene:
        outdir.remove_fxtex_entries(out)    # another scene's fxtex OUT (_claim refused one with others' files)

    if exterior is not None:
        exterior_from_file(scene, exterior)     # a bad --exterior file fails before OUT is made

    def mark(m: dict) -> None:  # OUT made now, as the array's other tasks expect it (joined, not refused)
        if not m:
            m.update(format=MANIFEST_FORMAT, scene=str(scene_file), chunks=n)
    update_manifest(out, mark, create=True)
    settings = settings or scene.settings
    scene = prepare_scene(scene, settings, out, exterior=exterior, say=say, progress=progress)
    plan = plan_bake(scene_path, settings, n, facade_ids=facade_ids, photo_ids=photo_ids, scene=scene,
                     load_skipped=load_skipped)
    update_manifest(out, _init_manifest(plan, facade_pngs), create=True)
    _clean_work(out)
    if same_scene and manifest.get("chunks") != n:
        for old in (out / CHUNK_DIR).glob("*-of-*"):
            if not old.name.endswith(f"-of-{n}"):
                remove_path(old, missing_ok=True)
    summary = FarmSummary(out, n, skipped_photos=list(plan.load_skipped), registration=scene.registration)
    cache = PhotoCache(photo_cache_bytes)
    if plan.needs_gains:
        if overwrite or not stats_are_current(plan, k, out):
            with _claimed(plan, k, out, "stats", say):
                if overwrite or not stats_are_current(plan, k, out):     # not measured meanwhile by the holder
                    st = chunk_stats(plan, k, out, photo_cache=cache, progress=progress)
                    say(f"chunk {k}/{n}: colour statistics written ({st['rows']} overlaps)")
        waiting = wait_for_stats(plan, k, out, STATS_WAIT_S if stats_wait is None else float(stats_wait), say)
        if waiting:
            say(f"chunk {k}/{n}: no colour statistics of chunk{'s' * (len(waiting) > 1)} "
                f"{', '.join(waiting[:10])}{' ...' if len(waiting) > 10 else ''} after "
                f"{STATS_WAIT_S if stats_wait is None else float(stats_wait):g} s (--stats-wait); "
                f"this chunk's bake is left to `fxtex merge {out}`, which bakes it from its kept samples")
            summary.seconds = time.perf_counter() - t0
            summary.pending = True
            return summary
        solve_city_gains(plan, out)
    with _claimed(plan, k, out, "bake", say):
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


@contextlib.contextmanager
def _claimed(plan: Plan, k: int, work: Path, phase: str, say: Say, poll_s: float = 0.5) -> Iterator[None]:
    """Hold chunk ``k``'s claim for ``phase`` (the lock file a whole run's chunks take) while the
    block runs; while another live process holds it (a whole ``fxtex bake`` of the same OUT, a
    requeued task of the array), wait until it ends or gives it up. One process writes a chunk's
    statistics or textures at a time: bake_chunk removes the chunk's temporaries it finds, which
    are then a killed run's, never a live one's."""
    name = _claim_name(plan, k, phase)
    told = False
    while (holder := claim(work, name)) is not None:
        if not told:
            told = True
            say(f"chunk {plan.chunks[k - 1].label}: {'baked' if phase == 'bake' else 'measured'} by another run "
                f"({describe_holder(holder)}); waiting for it")
        while holder_of(work / LOCKS_DIR / f"{name}.lock") is not None:
            time.sleep(poll_s)
    try:
        yield
    finally:
        release(work, name)


def _add(summary: FarmSummary, s: dict) -> None:
    summary.add(s)


def _add_skipped(summary: FarmSummary, s: dict) -> None:
    summary.add_skipped(s)


def run_bake(scene_path: str | Path, out: str | Path, settings: BakeSettings | None = None, *,
             chunks: int | None = None, workers: int | None = None, scheduler: str | None = None,
             facade_ids=None, photo_ids=None, overwrite: bool = False, photo_cache_bytes: int | str = "2GB",
             facade_pngs: bool = False, progress: Progress | None = None, say: Say = log.info,
             scene: Scene | None = None, load_skipped: list[dict] | None = None,
             exterior: str | Path | None = None) -> FarmSummary:
    """``fxtex bake SCENE -o OUT``: every chunk (in this process, or as Dask tasks with
    ``workers`` local processes or on the cluster at ``scheduler``), then ``merge``.

    OUT is new, or a farm OUT of this scene (resumed: chunks whose inputs are unchanged are
    skipped), or anything else with ``overwrite`` (built beside it and swapped in at the end).
    chunks : N (default: the resumed OUT's, else one per AUTO_CHUNK_TEXELS texels, at least one
    per Dask worker). A chunk that still fails after CHUNK_RETRIES retries is reported in
    ``failed``; the others complete, and OUT is not merged (a replaced OUT is left as it was).
    Registration (settings.register) runs first, once, over the whole city (reused from
    OUT/registration.json while its inputs are unchanged); exterior : an Omega-Phi-Kappa file whose
    orientations replace the scene's (``--exterior``)."""
    t0 = time.perf_counter()
    out = _real_out(out)
    if scene is None:
        scene, load_skipped = load_scene_lenient(scene_path)
    scene_file = scene_file_of(scene_path)
    state, manifest = _claim(out, scene_file, overwrite, scene)
    work = out
    client = cluster = None
    run_name = None
    partial = partial_path(out) if state != "resume" else None     # cleaned up however early the run stops
    try:
        if state != "resume":   # a new or replaced OUT is built beside it and renamed at the end
            work, manifest = _open_partial(out, scene_file)
        if chunks is None and manifest is not None:
            chunks = manifest.get("chunks")
        run_name = register_run(work)
        settings = settings or scene.settings
        scene = prepare_scene(scene, settings, work, exterior=exterior, say=say, progress=progress)
        slots = 1
        if scheduler:       # an existing cluster: at least one chunk per worker thread
            client, cluster = _dask_client(None, scheduler, say)
            slots = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values())
        elif workers:
            slots = workers
        plan = plan_bake(scene_path, settings, chunks, facade_ids=facade_ids, photo_ids=photo_ids, scene=scene,
                         load_skipped=load_skipped, min_chunks=slots)
        n = len(plan.chunks)
        update_manifest(work, _init_manifest(plan, facade_pngs), create=True)
        _clean_work(work, n)
        summary = FarmSummary(out, n, skipped_photos=list(plan.load_skipped), registration=scene.registration)
        if plan.needs_gains:        # phase 1: every chunk's colour statistics, then the city's gains
            todo = [c.k for c in plan.chunks if not stats_are_current(plan, c.k, work)]
            if todo:
                say(f"colour balance: statistics of {len(todo)} chunk{'s' * (len(todo) > 1)} first")
                client, cluster = _run_chunks(plan, todo, work, workers, scheduler, client, cluster,
                                              photo_cache_bytes, summary, progress, say, phase="stats")
            if summary.failed:
                _keep_partial(work, out, say)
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
        if summary.failed:      # not merged; the finished chunks stay for a rerun of the same command
            _keep_partial(work, out, say)
            summary.seconds = time.perf_counter() - t0
            return summary
        totals = _merge_into(plan, work, out, say)
        summary.facades, summary.texels = totals["facades"], totals["texels"]
        summary.covered, summary.photos = totals["covered_texels"], totals["photos"]
        summary.skipped_photos = totals["skipped"]
        summary.merged = True
    except BaseException as exc:
        if not (isinstance(exc, Exception) and _finished_elsewhere(partial or out, out, scene_file)):
            if partial is not None:
                _abandon_partial(partial, out, say)
            raise
        # another run of the same command completed the partial folder and renamed it to OUT under us
        say(f"{out}: finished by another run of the same command")
        totals = merge(out, say=say)
        summary = FarmSummary(out, int(read_manifest(out)["chunks"]), facades=totals["facades"], texels=totals["texels"],
                              covered=totals["covered_texels"], photos=totals["photos"], skipped_photos=totals["skipped"],
                              merged=True)
    finally:
        if run_name is not None:
            release(work, run_name)
            if work != out:
                release(out, run_name)      # the partial was renamed to OUT with our run's lock file in it
        if client is not None:
            _close_client(client, cluster)
    summary.seconds = time.perf_counter() - t0
    return summary


def _run_chunks(plan, todo, work, workers, scheduler, client, cluster, cache_bytes, summary, progress, say, phase):
    """One phase ("stats" or "bake") of the chunks ``todo``, here or on Dask (a local cluster is
    started only when there is work for it). Returns the client and cluster, for later phases.

    Each chunk is claimed first (manifest.claim, a lock file per chunk): one that another live run
    of the same OUT holds is left to it and waited for, one whose holder is gone is taken over, so
    concurrent runs bake every chunk once between them."""
    pending = list(todo)
    told: set[int] = set()
    while pending and Path(work).is_dir():
        mine, theirs = [], {}
        for k in pending:
            name = _claim_name(plan, k, phase)
            holder = None if _phase_done(plan, k, work, phase) else claim(work, name)
            if holder is None and _phase_done(plan, k, work, phase):    # finished by another run meanwhile
                release(work, name)
                _done_elsewhere(plan, k, phase, summary, say)
            elif holder is None:
                mine.append(k)
            else:
                theirs[k] = holder
        if mine:
            try:
                if workers or scheduler:
                    if client is None:
                        client, cluster = _dask_client(workers, scheduler, say)
                    _bake_on_dask(client, plan, mine, work, cache_bytes, summary, say, phase)
                else:
                    _bake_here(plan, mine, work, cache_bytes, summary, progress, say, phase)
            finally:
                for k in mine:
                    release(work, _claim_name(plan, k, phase))
        for k, holder in theirs.items():
            if k not in told:
                told.add(k)
                say(f"chunk {plan.chunks[k - 1].label}: {'baked' if phase == 'bake' else 'measured'} by another run "
                    f"({describe_holder(holder)}); waiting for it")
        pending = _wait_for_others(plan, sorted(theirs), work, phase, summary, say)
    return client, cluster


def _claim_name(plan: Plan, k: int, phase: str) -> str:
    return f"{phase}-{plan.chunks[k - 1].name}"


def _phase_done(plan: Plan, k: int, work: Path, phase: str) -> bool:
    if phase == "stats":
        return stats_are_current(plan, k, work)
    return chunk_is_current(work, plan.chunks[k - 1], plan.digest(k))


def _done_elsewhere(plan: Plan, k: int, phase: str, summary: FarmSummary, say: Say) -> None:
    if phase == "bake":
        say(f"chunk {plan.chunks[k - 1].label}: baked by another run")
        summary.up_to_date.append(plan.chunks[k - 1].name)


def _wait_for_others(plan: Plan, ks: list[int], work: Path, phase: str, summary: FarmSummary, say: Say,
                     poll_s: float = 0.5) -> list[int]:
    """Wait until each chunk of ``ks`` that another run claimed is done, or its claim is given up
    or gone stale (then it is returned, for this run to take over)."""
    left, again = list(ks), []
    while left and work.is_dir():       # gone: another run finished and renamed it (run_bake sees to it)
        for k in list(left):
            if _phase_done(plan, k, work, phase):
                _done_elsewhere(plan, k, phase, summary, say)
                left.remove(k)
            elif holder_of(work / LOCKS_DIR / f"{_claim_name(plan, k, phase)}.lock") is None:
                left.remove(k)
                again.append(k)
        if left:
            time.sleep(poll_s)
    return again


# --------------------------------------------------------------------------- OUT's folders


PARTIAL_SUFFIX = ".fxtex-partial"


def partial_path(out: Path) -> Path:
    """Where a new or replaced OUT is built: ``.<OUT>.fxtex-partial`` beside it (one per OUT, so
    the same command finds it again after a failure and resumes its finished chunks)."""
    return out.parent / f".{out.name}{PARTIAL_SUFFIX}"


def _real_out(out: str | Path) -> Path:
    out = Path(out)
    return Path(os.path.realpath(out)) if out.is_symlink() else out     # write where a link points


def _open_partial(out: Path, scene_file: Path) -> tuple[Path, dict | None]:
    """The partial folder of ``out``, created; with the manifest of an unfinished run of this
    scene when there is one (resumed). Another scene's or an unreadable one, of no live run, is
    removed (only fxtex's files); the leftovers of killed runs beside OUT are removed."""
    work = partial_path(out)
    outdir.prepare_parent(out)
    for _ in range(100):        # a partial another run has just made: its manifest comes next
        if not (work.is_dir() and read_manifest(work) is None and time.time() - work.stat().st_mtime < 30):
            break
        time.sleep(0.05)
    if work.exists() or work.is_symlink():
        manifest = read_manifest(work) if work.is_dir() else None
        if manifest is not None and manifest.get("scene") == str(scene_file):
            log.info("resuming the unfinished run in %s", work)
            return work, manifest
        others = live_runs(work) if work.is_dir() else []
        if others:
            raise OutputError(f"{work}: another fxtex run ({describe_holder(others[0])}) is building {out} from "
                              "another scene; wait for it to end")
        if work.is_dir() and not work.is_symlink():
            kept = outdir.remove_fxtex_entries(work)
            if kept:
                raise OutputError(f"{work}: holds files fxtex did not write ({outdir.describe(kept)}); "
                                  "move them away")
        else:
            remove_path(work)
    made = False
    try:
        work.mkdir()
        made = True
    except FileExistsError:     # a run of the same command started at the same time
        pass
    except OSError as exc:
        raise create_error(out, exc) from exc

    def mark(m: dict) -> None:  # at once: a run of the same command starting now joins instead of refusing
        if not m:
            m.update(format=MANIFEST_FORMAT, scene=str(scene_file))
    try:
        return work, update_manifest(work, mark)
    except BaseException:       # Ctrl-C right now: no empty partial left behind
        if made:
            outdir.remove_fxtex_entries(work)
        raise


def _clean_work(work: Path, n: int | None = None) -> None:
    """Remove what killed runs left in ``work``: fxtex's temporary names whose owner is gone (a
    merge's, the manifest's, chunks' and statistics'), and with ``n`` another split's chunks."""
    outdir.clean_leftovers(work, whole=True)
    for sub in (CHUNK_DIR, BALANCE_DIR):
        if (work / sub).is_dir():
            outdir.clean_leftovers(work / sub, whole=True)
    if n is not None and (work / CHUNK_DIR).is_dir():
        for old in (work / CHUNK_DIR).glob("*"):
            if not old.name.startswith(".") and not old.name.endswith(f"-of-{n}"):
                remove_path(old, missing_ok=True)       # another split's chunks


def _finished_elsewhere(work: Path, out: Path, scene_file: Path) -> bool:
    """The partial folder ``work`` is gone and OUT is a merged farm output of this scene."""
    m = read_manifest(out) if work != out and not work.exists() else None
    return m is not None and m.get("scene") == str(scene_file) and bool(m.get("merged"))


def _resumable(work: Path) -> int:
    """How many finished chunks (or colour statistics) ``work`` holds."""
    m = read_manifest(work) or {}
    return len(m.get("entries") or {}) + len(list((work / BALANCE_DIR).glob("*.npz")))


def _keep_partial(work: Path, out: Path, say: Say) -> None:
    if work != out and work.is_dir():
        say(f"the finished chunks are kept in {work}; the same command resumes them")


def _abandon_partial(work: Path, out: Path, say: Say) -> None:
    """After an error or Ctrl-C: the partial folder goes unless it holds finished work (resumed by
    the same command) or another live run uses it."""
    if not work.is_dir() or live_runs(work):
        return
    n = _resumable(work)
    if n:
        say(f"stopped: {n} finished chunk{'s' * (n != 1)} kept in {work}; the same command resumes them")
        return
    try:
        outdir.remove_fxtex_entries(work)
    except OSError as exc:
        log.warning("%s: could not remove the unfinished output: %s", work, exc)


def _merge_into(plan: Plan, work: Path, out: Path, say: Say) -> dict:
    """Merge ``work``; a partial folder is then renamed to OUT (replacing an old fxtex OUT), both
    under the merge lock. When another run of the same command did it first, OUT is checked."""
    if work == out:
        return merge(out, plan=plan, say=say)
    try:
        with merge_lock(work):
            if work.is_dir() and read_manifest(work) is not None:
                totals = merge(work, plan=plan, say=lambda line: say(line.replace(str(work), str(out))), _locked=True)
                _replace(work, out)
                return totals
    except OutputError:
        if work.exists():
            raise
    say(f"{out}: finished by another run of the same command")
    return merge(out, plan=plan, say=say)


def _replace(work: Path, out: Path) -> None:
    """Rename the finished ``work`` to ``out``; an existing fxtex ``out`` is set aside and only its
    fxtex files deleted (a file fxtex did not write is never deleted)."""
    try:
        if not (out.exists() or out.is_symlink()) or (out.is_dir() and not os.listdir(out)):
            os.rename(work, out)        # over an empty folder too
            return
        foreign = outdir.foreign_entries(out)
        if foreign:
            raise OutputError(f"{out}: files fxtex did not write appeared during the run "
                              f"({outdir.describe(foreign)}); the new output is in {work}")
        aside = out.parent / f".{out.name}.old-{outdir.owner_tag()}"
        remove_path(aside, missing_ok=True)
        os.rename(out, aside)
        try:
            os.rename(work, out)
        except BaseException:
            os.rename(aside, out)
            raise
    except OSError as exc:
        if isinstance(exc, OutputError):
            raise
        raise write_error(out, exc, "cannot move the finished output into place") from exc
    try:
        outdir.remove_fxtex_entries(aside)
    except OSError as exc:
        log.warning("%s: could not delete the replaced output: %s", aside, exc)


def _bake_here(plan: Plan, stale: list[int], work: Path, cache_bytes, summary: FarmSummary,
               progress: Progress | None, say: Say, phase: str = "bake") -> None:
    """The stale chunks in this process (its one GL context, one photo cache): phase 2 ("bake")
    one after the other; phase 1 ("stats") in groups whose kept samples fit the photo cache's
    budget (chunks.stats_groups), each group measured in one bake (chunk_stats_group: a photo is
    resampled once for the group, not once per chunk that it sees; issue 10.8). A group whose bake
    fails (not for good: a full disk, bad input) is measured again chunk by chunk, with the retries."""

    # one chunk's bake asks for no photo twice (the bake decodes one ahead itself): none is kept
    # (issue 14 point 5: the realistic city's 40 decoded photos were 343 MB of its peak)
    cache = PhotoCache(cache_bytes if phase == "stats" or len(stale) > 1 else 0)
    progress = progress or (lambda *a: None)
    groups = stats_groups(plan, stale, cache.budget) if phase == "stats" else [[k] for k in stale]
    sizes = [len(group_photos(plan, g)) if len(g) > 1 else len(plan.chunk_photos[g[0] - 1]) for g in groups]
    total = sum(sizes)
    done = finished = 0
    for group, size in zip(groups, sizes):
        base = done

        def photos_progress(stage, d, t, detail, base=base):
            progress("photos", base + d, total, detail)

        results = None
        if len(group) > 1:
            try:
                # the only group asks for no photo twice: none is kept (as one chunk's bake, issue 14.5)
                results = dict(zip(group, chunk_stats_group(
                    plan, group, work, photo_cache=cache if len(groups) > 1 else PhotoCache(0),
                    progress=photos_progress, keep_bytes=cache.budget)))
            except (KeyboardInterrupt, SystemExit):
                raise
            except Exception as exc:        # noqa: BLE001 - each chunk alone next, with its retries
                if is_permanent(exc):
                    raise permanent_error(exc, work / BALANCE_DIR) from exc
                log.warning("chunks %s measured in one bake failed: %s; chunk by chunk instead",
                            ", ".join(plan.chunks[k - 1].label for k in group), exc,
                            exc_info=log.isEnabledFor(logging.DEBUG))
        for k in group:
            if results is not None:
                s = results[k]
            elif len(group) > 1 and stats_are_current(plan, k, work):
                s = None        # written by the group's bake before it failed
            else:
                s = _one_chunk(plan, k, work, cache, photos_progress, summary, say, phase)
            chunk = plan.chunks[k - 1]
            if s is not None and phase == "stats":
                _add_skipped(summary, s)
            elif s is not None:
                update_manifest(work, _record_chunk(s))
                summary.baked.append(s["chunk"])
                _add(summary, s)
                say(f"chunk {chunk.label}: baked {s['facades']} facades from {s['photos']} photos in {s['seconds']:.1f} s")
            finished += 1
            progress("chunks" if phase == "bake" else "colour statistics", finished, len(stale), chunk.label)
        done = base + size


def _one_chunk(plan: Plan, k: int, work: Path, cache: PhotoCache, photos_progress, summary: FarmSummary, say: Say,
               phase: str) -> dict | None:
    """One chunk's phase here, tried CHUNK_RETRIES more times when it fails (not for good): its
    summary, or None once it failed every try (then in summary.failed)."""
    chunk = plan.chunks[k - 1]
    for attempt in range(CHUNK_RETRIES + 1):
        try:
            if phase == "stats":
                return chunk_stats(plan, k, work, photo_cache=cache, progress=photos_progress)
            return bake_chunk(plan, k, work, photo_cache=cache, progress=photos_progress, force=True)
        except (KeyboardInterrupt, SystemExit):
            raise
        except Exception as exc:        # noqa: BLE001 - reported, and the other chunks go on
            if is_permanent(exc):       # a full disk, no permission, bad input: trying again cannot help
                raise permanent_error(exc, work / (BALANCE_DIR if phase == "stats" else CHUNK_DIR)) from exc
            log.warning("chunk %s failed (try %d of %d): %s", chunk.label, attempt + 1, CHUNK_RETRIES + 1, exc,
                        exc_info=log.isEnabledFor(logging.DEBUG))
            if attempt == CHUNK_RETRIES:
                summary.failed.append((chunk.name, f"{type(exc).__name__}: {exc}"))
                say(f"chunk {chunk.label}: failed after {CHUNK_RETRIES + 1} tries: {type(exc).__name__}: {exc}")
    return None
