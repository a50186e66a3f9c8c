"""Render farm, one chunk: bake it, or compute its colour statistics, into OUT/chunks and OUT/balance.

Takes a Plan (plan.py), a chunk index k (1-based) and the work folder. Gives
OUT/chunks/K-of-N/{chunk.json, textures.npz} (written under a temporary name, renamed into place
when complete) and the chunk's summary dict; for a balanced city (N > 1) phase 1 gives
OUT/balance/K-of-N.npz (overlap statistics) and solve_city_gains the city's colour gains; it also
keeps what it resampled (OUT/balance/K-of-N.samples/, when within the photo cache budget), so that
phase 2 runs only the passes from balance on and no photo is resampled twice. Several chunks in one
process measure their statistics in one bake of their union (chunk_stats_group): each photo is
resampled once for all of them, not once per chunk that it sees.
"""
from __future__ import annotations

import dataclasses
import json
import os
import socket
import time
from pathlib import Path

import numpy as np

from ..errors import OutputError, SceneError
from ..output.outdir import remove_path
from ..output.report import facade_report, fxtex_version
from ..output.result import PhotoReport
from ..pipeline import Resampled, bake
from ..stages.atlas import AtlasLayout, build_pages
from ..stages.balance import OverlapStats, overlap_statistics, solve_gains
from ..stages.mosaic import FacadeSample
from .cache import DEFAULT_BUDGET, PhotoCache, parse_bytes
from .plan import MANIFEST_FORMAT, Chunk, Plan, Progress

CHUNK_DIR = "chunks"
CHUNK_FILE = "chunk.json"
TEXTURES_FILE = "textures.npz"
#: A chunk whose task raises (or whose worker dies) is tried again this many times, then reported.
CHUNK_RETRIES = 2


# --------------------------------------------------------------------------- one chunk


def chunk_is_current(work: Path, chunk: Chunk, digest: str) -> bool:
    """True when OUT/chunks/K-of-N holds a finished chunk baked from inputs of hash ``digest``
    and every photo it had to go without (chunk.json's "skipped_stamps": unreadable or missing
    when the bake reached it) is still as it was then: a photo put back, or replaced, makes the
    chunk stale, so the next run bakes it with that photo."""
    info = _read_chunk_info(Path(work) / CHUNK_DIR / chunk.name)
    if info is None or info.get("hash") != digest or not (Path(work) / CHUNK_DIR / chunk.name / TEXTURES_FILE).is_file():
        return False
    return all(file_stamp(s.get("file")) == s.get("stamp") for s in info.get("skipped_stamps", {}).values())


def file_stamp(path) -> list:
    """What the resume trusts of a photo file: [size in bytes, modification time in ns], or
    ["missing"] when it cannot be stat'ed (["array"] for an in-memory image: nothing to recheck)."""
    if path is None or isinstance(path, np.ndarray):
        return ["array"]
    try:
        st = os.stat(path)
    except OSError:
        return ["missing"]
    return [int(st.st_size), int(st.st_mtime_ns)]


class StampingLoader:
    """``get(photo)`` as the photo cache's (or Photo.load), noting for every photo that cannot be
    decoded the stamp (``file_stamp``) its file had just before the attempt — ["changed"] when it
    changed during the attempt (it vanished or was replaced meanwhile): {photo id: {"file",
    "stamp"}} in ``skipped``. A chunk records them, so that it is stale once the photo is back."""

    def __init__(self, photo_cache=None):
        self.cache = photo_cache
        self.skipped: dict[str, dict] = {}

    def get(self, photo):
        path = photo.image if not isinstance(photo.image, np.ndarray) else None
        before = file_stamp(path)
        try:
            return self.cache.get(photo) if self.cache is not None else photo.load()
        except SceneError:
            after = file_stamp(path)
            self.skipped[photo.id] = {"file": None if path is None else str(path),
                                      "stamp": before if before == after else ["changed"]}
            raise


def _read_chunk_info(folder: Path) -> dict | None:
    try:
        return json.loads((folder / CHUNK_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def chart_block(rgba: np.ndarray, gutter: int) -> np.ndarray:
    """(h + 2 g, w + 2 g, 4) uint8: a facade texture as ``atlas.build_pages`` lays it on its page
    (holes filled by pull-push, gutter repeating the edge, alpha kept), so merge only pastes."""
    h, w = rgba.shape[:2]
    g = int(gutter)
    one = AtlasLayout(np.zeros(1, np.int64), np.array([g]), np.array([g]), np.array([w]), np.array([h]),
                      [(w + 2 * g, h + 2 * g)], g)
    return build_pages(one, [rgba])[0]


def bake_chunk(plan: Plan, k: int, work: str | Path, *, photo_cache=None, progress: Progress | None = None,
               gl=None, force: bool = False) -> dict:
    """Bake chunk ``k`` (1-based) of ``plan`` into ``work``/chunks/K-of-N (a temporary folder
    renamed into place when complete). Skipped when it is current, unless ``force``. With the
    city's gains (phase 2), from the samples phase 1 kept when they are there and current (no
    photo opened; removed once the chunk is written), else from the photos. Returns the chunk's
    summary (status "baked" or "skipped", facades, texels, covered, photos, skipped photos,
    seconds)."""

    chunk = plan.chunks[k - 1]
    digest = plan.digest(k)
    work = Path(work)
    folder = work / CHUNK_DIR
    final = folder / chunk.name
    if not force and chunk_is_current(work, chunk, digest):
        info = _read_chunk_info(final)
        return dict(info["summary"], status="skipped")
    t0 = time.perf_counter()
    folder.mkdir(parents=True, exist_ok=True)
    for stale in folder.glob(f".{chunk.name}.*"):    # left by a process killed while writing this chunk
        remove_path(stale)
    photos = plan.chunk_photos[k - 1]
    kept = load_samples(plan, k, work) if plan.needs_gains and chunk.facades else None
    loader = StampingLoader(photo_cache)
    if kept is not None:
        kept, loader.skipped = kept
    if chunk.facades:
        result = bake(plan.scene, plan.settings, facade_ids=list(chunk.facades), photo_ids=photos,
                      layout=plan.chunk_layout(chunk), photo_cache=loader, progress=progress, gl=gl,
                      prune_samples=True, gains=plan.gains, resampled=kept)
        del kept
        entries = [facade_report(result, plan.facades[fid], i) for i, fid in enumerate(chunk.facades)]
        photo_reports = [{"id": p.id, "facades_visible": p.facades_visible, "facades_served": p.facades_served,
                          "seconds": p.seconds} for p in result.photos]
        skipped, timings = result.skipped_photos, result.timings
    else:
        result, entries, photo_reports, skipped, timings = None, [], [], [], {}
    tmp = folder / f".{chunk.name}.tmp-{socket.gethostname()}-{os.getpid()}"
    try:
        tmp.mkdir()
        arrays = {}
        for fid in chunk.facades:
            tex = result.textures[fid]
            arrays.update({f"rgba_{fid}": tex.rgba, f"source_{fid}": tex.source, f"mask_{fid}": tex.mask,
                           f"chart_{fid}": chart_block(tex.rgba, plan.layout.gutter),
                           f"quality_{fid}": tex.quality})      # the quality layer's chart (issue 15)
        # stored, not deflated (issue 14.5): zip-deflate cost more than the bake's passes to write and
        # the merge's reads inflate it again; an uncompressed member is a plain copy each way
        np.savez(tmp / TEXTURES_FILE, **arrays)
        del arrays
        summary = {"chunk": chunk.name, "k": chunk.k, "n": chunk.n, "hash": digest, "facades": len(chunk.facades),
                   "texels": sum(e["polygon_texels"] for e in entries),
                   "covered": sum(e["covered_texels"] for e in entries), "photos": len(photos),
                   "skipped_photos": skipped, "seconds": time.perf_counter() - t0}
        info = {"format": MANIFEST_FORMAT, "fxtex_version": fxtex_version(), "hash": digest, "summary": summary,
                "buildings": list(chunk.buildings), "facades": list(chunk.facades), "photos": photos,
                "facade_reports": entries, "photo_reports": photo_reports, "skipped": skipped,
                # what this chunk went without, as the files were then (chunk_is_current rechecks)
                "skipped_stamps": {s["photo"]: loader.skipped.get(s["photo"], {"file": s.get("file"),
                                                                                "stamp": ["changed"]})
                                   for s in skipped},
                "timings": {k: float(v) for k, v in timings.items()},
                "rankings": {str(fid): [result.textures[fid].ranking, result.textures[fid].scores]
                             for fid in chunk.facades}}
        (tmp / CHUNK_FILE).write_text(json.dumps(info, indent=1, allow_nan=False) + "\n", encoding="utf-8")
        _swap_in(tmp, final)
    except BaseException as exc:
        remove_path(tmp, missing_ok=True)
        if isinstance(exc, OSError):
            raise OutputError(f"{final}: cannot write the chunk: {exc}") from exc
        raise
    remove_path(_samples_path(work, chunk), missing_ok=True)     # served its purpose: free the disk
    return dict(summary, status="baked")


def _swap_in(tmp: Path, final: Path) -> None:
    """Rename the finished folder ``tmp`` to ``final``, replacing an old ``final``."""
    if final.exists():
        aside = final.parent / f".{final.name}.old-{socket.gethostname()}-{os.getpid()}"
        os.rename(final, aside)
        os.rename(tmp, final)
        remove_path(aside, missing_ok=True)
    else:
        os.rename(tmp, final)


# --------------------------------------------------------------------------- city-wide colour gains

BALANCE_DIR = "balance"


#: phase 1's samples of a chunk: OUT/balance/K-of-N.samples/{rgba.npy, samples.json}
SAMPLES_SUFFIX = ".samples"
SAMPLES_FORMAT = "fxtex-samples 1"


def _stats_path(work: Path, chunk: Chunk) -> Path:
    return Path(work) / BALANCE_DIR / f"{chunk.name}.npz"


def _samples_path(work: Path, chunk: Chunk) -> Path:
    return Path(work) / BALANCE_DIR / f"{chunk.name}{SAMPLES_SUFFIX}"


def samples_nbytes(samples: dict) -> int:
    """Bytes of the rgba arrays of {facade: [FacadeSample]}."""
    return sum(int(x.rgba.nbytes) for v in samples.values() for x in v)


def save_samples(path: Path, digest: str, kept, skipped_stamps: dict | None = None) -> None:
    """Write ``kept`` (pipeline.Resampled, samples by scene facade id) to the folder ``path``:
    rgba.npy, every sample's rgba one after the other (uint8, plain .npy: written and read at disk
    speed), and samples.json (per sample: facade, photo, shape, offset, coverage, mean incidence,
    mean GSD, score, in the kept order; the photo reports, skipped photos and their stamps
    (StampingLoader.skipped), timings; ``digest``).
    Written under a temporary name and renamed: a folder at ``path`` is complete."""
    path = Path(path)
    tmp = path.parent / f".{path.name}.tmp-{socket.gethostname()}-{os.getpid()}"
    remove_path(tmp, missing_ok=True)
    tmp.mkdir(parents=True)
    try:
        rows, offset = [], 0
        order = [(fid, x) for fid in sorted(kept.samples) for x in kept.samples[fid]]
        for fid, x in order:
            h, w = x.rgba.shape[:2]
            rows.append([int(fid), int(x.photo), h, w, offset, float(x.coverage), float(x.mean_incidence_deg),
                         float(x.mean_gsd_m), float(x.score)])
            offset += h * w * 4
        # plain writes, not a memmap: a full disk is an OSError (ENOSPC) here, not a SIGBUS later
        with open(tmp / "rgba.npy", "wb") as f:
            np.lib.format.write_array_header_1_0(f, {"descr": "|u1", "fortran_order": False, "shape": (max(offset, 1),)})
            for _, x in order:
                f.write(np.ascontiguousarray(x.rgba).data)
            if not offset:
                f.write(b"\0")
        photos = [dataclasses.asdict(p) for p in kept.photos]
        # floats through json's repr: every value read back is the one written
        (tmp / "samples.json").write_text(json.dumps({
            "format": SAMPLES_FORMAT, "hash": digest, "samples": rows, "photos": photos, "skipped": kept.skipped,
            "skipped_stamps": skipped_stamps or {},
            "timings": {k: float(v) for k, v in kept.timings.items()}}) + "\n", encoding="utf-8")
        remove_path(path, missing_ok=True)
        os.rename(tmp, path)
    except BaseException:
        remove_path(tmp, missing_ok=True)
        raise


def read_samples(path: Path, digest: str):
    """(pipeline.Resampled, skipped stamps) that ``save_samples`` wrote to ``path`` if it holds
    ``digest``, else None. The rgba arrays are read-only views of the memory-mapped rgba.npy."""

    path = Path(path)
    try:
        meta = json.loads((path / "samples.json").read_text(encoding="utf-8"))
        if meta.get("format") != SAMPLES_FORMAT or meta.get("hash") != digest:
            return None
        flat = np.load(path / "rgba.npy", mmap_mode="r")
    except (OSError, ValueError):
        return None
    samples: dict[int, list] = {}
    for fid, photo, h, w, offset, cov, inc, gsd, score in meta["samples"]:
        rgba = flat[offset:offset + h * w * 4].reshape(h, w, 4)
        samples.setdefault(int(fid), []).append(FacadeSample(int(photo), rgba, cov, inc, gsd, score))
    return (Resampled(samples, [PhotoReport(**p) for p in meta["photos"]], meta["skipped"], meta["timings"]),
            meta.get("skipped_stamps", {}))


def load_samples(plan: Plan, k: int, work: Path):
    """Phase 1's samples of chunk ``k`` when kept and current: (pipeline.Resampled, skipped
    stamps), else None. Every facade of the chunk has its list (no photo serves it: an empty one)."""
    kept = read_samples(_samples_path(Path(work), plan.chunks[k - 1]), plan.hashes[k - 1])
    if kept is not None:
        for fid in plan.chunks[k - 1].facades:
            kept[0].samples.setdefault(int(fid), [])
    return kept


def stats_are_current(plan: Plan, k: int, work: Path) -> bool:
    try:
        with np.load(_stats_path(work, plan.chunks[k - 1])) as z:
            return str(z["hash"]) == plan.hashes[k - 1]
    except (OSError, KeyError, ValueError):
        return False


def chunk_stats(plan: Plan, k: int, work: str | Path, *, photo_cache=None, progress: Progress | None = None,
                gl=None, keep_bytes: int | None = None) -> dict:
    """Phase 1 of a balanced city: chunk ``k``'s overlap statistics (balance.overlap_statistics of
    its samples after the passes that run before balance) -> OUT/balance/K-of-N.npz; the samples
    themselves -> OUT/balance/K-of-N.samples/ (``save_samples``) when they take at most
    ``keep_bytes`` (default: the photo cache's budget), so that phase 2 need not resample.
    The samples are written before the statistics: current statistics come with current samples
    (unless they did not fit)."""

    chunk = plan.chunks[k - 1]
    t0 = time.perf_counter()
    skipped: list[dict] = []
    kept_bytes = 0
    samples_path = _samples_path(Path(work), chunk)
    remove_path(samples_path, missing_ok=True)
    if keep_bytes is None:
        keep_bytes = photo_cache.budget if photo_cache is not None else parse_bytes(DEFAULT_BUDGET)
    if chunk.facades:
        before = dataclasses.replace(plan.settings, balance=False, consensus=False, blend=False)
        loader = StampingLoader(photo_cache)
        result = bake(plan.scene, before, facade_ids=list(chunk.facades), photo_ids=plan.chunk_photos[k - 1],
                      layout=plan.chunk_layout(chunk), photo_cache=loader, progress=progress, gl=gl,
                      keep_samples=True)
        stats = overlap_statistics(result.samples, {fid: t.mask for fid, t in result.textures.items()})
        skipped = result.skipped_photos
        if samples_nbytes(result.samples) <= keep_bytes:
            save_samples(samples_path, plan.hashes[k - 1],
                         Resampled(result.samples, result.photos, result.skipped_photos, result.timings), loader.skipped)
            kept_bytes = samples_nbytes(result.samples)
        del result
    else:
        stats = OverlapStats.empty()
    _write_stats(plan, k, Path(work), stats)
    return {"chunk": chunk.name, "k": k, "phase": "stats", "rows": int(len(stats.pairs)), "skipped_photos": skipped,
            "kept_bytes": kept_bytes, "seconds": time.perf_counter() - t0}


def _write_stats(plan: Plan, k: int, work: Path, stats: OverlapStats) -> None:
    """OUT/balance/K-of-N.npz: chunk ``k``'s overlap statistics and input hash, written under a
    temporary name and renamed (a file there is complete)."""
    path = _stats_path(work, plan.chunks[k - 1])
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.parent / f".{path.stem}.tmp-{socket.gethostname()}-{os.getpid()}.npz"
    try:
        np.savez(tmp, pairs=stats.pairs, log_ratio=stats.log_ratio, weight=stats.weight, facade=stats.facade,
                 hash=np.array(plan.hashes[k - 1]))
        os.replace(tmp, path)
    except BaseException:
        remove_path(tmp, missing_ok=True)
        raise


def samples_estimate(plan: Plan, k: int) -> int:
    """Bytes that chunk ``k``'s kept samples take at most: chart texels x 4 (RGBA uint8) x
    max_photos_per_facade (the samples a facade keeps)."""
    return int(plan.chunks[k - 1].texels) * 4 * int(plan.settings.max_photos_per_facade)


def group_photos(plan: Plan, ks) -> list[str]:
    """The PhotoIDs (scene order) that see a facade of one of the chunks ``ks``."""
    wanted = set().union(*(plan.chunk_photos[k - 1] for k in ks))
    return [p.id for p in plan.scene.photos if p.id in wanted]


def stats_groups(plan: Plan, ks, budget: int) -> list[list[int]]:
    """Phase 1's chunks ``ks`` in the groups that chunk_stats_group measures in one bake each:
    consecutive chunks while the estimate of their kept samples (``samples_estimate``, held in
    memory together) stays within ``budget`` bytes (the photo cache's). A chunk over the budget
    alone, or without facades, is a group of its own (chunk_stats)."""
    groups: list[list[int]] = []
    group, size = [], 0
    for k in ks:
        est = samples_estimate(plan, k)
        alone = not plan.chunks[k - 1].facades or est > budget
        if group and (alone or size + est > budget):
            groups.append(group)
            group, size = [], 0
        if alone:
            groups.append([k])
        else:
            group.append(k)
            size += est
    if group:
        groups.append(group)
    return groups


def chunk_stats_group(plan: Plan, ks, work: str | Path, *, photo_cache=None, progress: Progress | None = None,
                      gl=None, keep_bytes: int | None = None) -> list[dict]:
    """Phase 1 of the chunks ``ks`` in one bake: chunk_stats of each, as it writes them (the same
    statistics, samples, photo reports, skipped photos and stamps, hashes), from one bake of their
    union of facades at their places in the city's atlas, over the union of their photos: each
    photo is decoded, uploaded, depth-rendered and read back once, not once per chunk. A facade's
    samples do not depend on the other facades baked with it (resampling, ranking and trim are per
    chart), so they are those of its chunk's own bake. Per chunk, the photo reports count that
    chunk's charts (pipeline.bake's ``trace``), a photo that could not be decoded is skipped where
    it was to serve one of its charts, and the seconds are the bake's shares (a photo's by the
    charts it served there, the stages' by chart texels). Each chunk's files are written as
    chunk_stats writes them (temporary names, renamed): a failure leaves the chunks written before
    it complete and the others without current statistics. Returns chunk_stats's summaries."""

    t0 = time.perf_counter()
    work = Path(work)
    chunks = [plan.chunks[k - 1] for k in ks]
    for chunk in chunks:
        remove_path(_samples_path(work, chunk), missing_ok=True)
    if keep_bytes is None:
        keep_bytes = photo_cache.budget if photo_cache is not None else parse_bytes(DEFAULT_BUDGET)
    facades = sorted(fid for chunk in chunks for fid in chunk.facades)
    union = Chunk(0, chunks[0].n, (), tuple(facades), 0)
    before = dataclasses.replace(plan.settings, balance=False, consensus=False, blend=False)
    loader = StampingLoader(photo_cache)
    trace: dict[str, dict] = {}
    result = bake(plan.scene, before, facade_ids=facades, photo_ids=group_photos(plan, ks),
                  layout=plan.chunk_layout(union), photo_cache=loader, progress=progress, gl=gl,
                  keep_samples=True, trace=trace)
    seconds = time.perf_counter() - t0
    chart_of = {fid: i for i, fid in enumerate(facades)}
    failed = {s["photo"]: s for s in result.skipped_photos}
    reports = {p.id: p for p in result.photos}
    texels = sum(c.texels for c in chunks) or 1
    out = []
    for k, chunk in zip(ks, chunks):
        t1 = time.perf_counter()
        share = chunk.texels / texels
        mine = np.zeros(len(facades), bool)
        mine[[chart_of[fid] for fid in chunk.facades]] = True

        def count(charts, mine=mine) -> int:      # how many of ``charts`` are this chunk's
            return int(mine[np.asarray(charts, np.int64)].sum()) if charts is not None and len(charts) else 0

        photos, skipped = [], []
        for pid in plan.chunk_photos[k - 1]:
            t = trace.get(pid, {})
            if pid in failed and (t.get("tried") is None or count(t["tried"])):
                skipped.append(failed[pid])     # its own bake would have decoded it for one of its charts
                continue
            served, rep = count(t.get("served")), reports.get(pid)
            photos.append(PhotoReport(pid, facades_served=served, facades_visible=count(t.get("seen")),
                                      seconds=rep.seconds * served / len(t["served"]) if rep and served else 0.0))
        samples = {fid: result.samples[fid] for fid in chunk.facades}
        stats = overlap_statistics(samples, {fid: result.textures[fid].mask for fid in chunk.facades})
        kept_bytes = 0
        if samples_nbytes(samples) <= keep_bytes:
            stamps = {s["photo"]: loader.skipped[s["photo"]] for s in skipped if s["photo"] in loader.skipped}
            save_samples(_samples_path(work, chunk), plan.hashes[k - 1],
                         Resampled(samples, photos, skipped, {n: v * share for n, v in result.timings.items()}),
                         stamps)
            kept_bytes = samples_nbytes(samples)
        _write_stats(plan, k, work, stats)
        for fid in chunk.facades:       # written: free them
            result.samples[fid] = []
        out.append({"chunk": chunk.name, "k": k, "phase": "stats", "rows": int(len(stats.pairs)),
                    "skipped_photos": skipped, "kept_bytes": kept_bytes,
                    "seconds": seconds * share + time.perf_counter() - t1})
    return out


#: default of ``--stats-wait``: how long a ``--chunk K/N`` task of a balanced city waits for the
#: other tasks' colour statistics before it leaves its bake to ``fxtex merge`` (seconds)
STATS_WAIT_S = 1800.0
#: a waiting task logs what it waits for this often (seconds)
STATS_WAIT_LOG_S = 60.0


def wait_for_stats(plan: Plan, k: int, work: str | Path, timeout_s: float, say, poll_s: float = 1.0) -> list[str]:
    """Wait, at most ``timeout_s`` seconds, until every chunk's colour statistics in ``work`` are
    current (written by the other tasks of an array job), polling the shared folder every
    ``poll_s`` and saying what it waits for at the start and every STATS_WAIT_LOG_S. Returns the
    labels of the chunks still without them (empty: the city's gains can be solved)."""
    t0 = time.monotonic()
    last_log = None
    while True:
        missing = [c.label for c in plan.chunks if not stats_are_current(plan, c.k, work)]
        waited = time.monotonic() - t0
        if not missing or waited >= timeout_s:
            return missing
        if last_log is None or waited - last_log >= STATS_WAIT_LOG_S:
            last_log = waited
            say(f"chunk {plan.chunks[k - 1].label}: waiting for the colour statistics of "
                f"chunk{'s' * (len(missing) > 1)} {', '.join(missing[:10])}{' ...' if len(missing) > 10 else ''} "
                f"({waited:.0f} of {timeout_s:g} s, --stats-wait): the city's gains are solved from all of them")
        time.sleep(max(0.0, min(poll_s, timeout_s - waited)))


def bake_pending(plan: Plan, work: str | Path, say, photo_cache=None) -> list[dict]:
    """The chunks whose ``--chunk K/N`` task wrote its colour statistics but gave up waiting for
    the others' (``wait_for_stats``): baked now, with the city's gains (``plan.gains``), from the
    samples their phase 1 kept (else from the photos). For ``fxtex merge``. Returns their
    summaries (bake_chunk's), for the manifest."""

    out = []
    for chunk in plan.chunks:
        if chunk_is_current(Path(work), chunk, plan.digest(chunk.k)) or not stats_are_current(plan, chunk.k, work):
            continue
        if photo_cache is None:
            photo_cache = PhotoCache()
        s = bake_chunk(plan, chunk.k, work, photo_cache=photo_cache, force=True)
        say(f"merge: chunk {chunk.label} baked ({s['facades']} facades from {s['photos']} photos in {s['seconds']:.1f} s):"
            " its task left it to the merge")
        out.append(s)
    return out


def solve_city_gains(plan: Plan, work: str | Path) -> np.ndarray:
    """The gains of one unchunked bake, from every chunk's statistics: rows in facade order as
    overlap_statistics gives them for the whole scene, then balance.solve_gains. Sets plan.gains."""

    parts = []
    for chunk in plan.chunks:
        with np.load(_stats_path(Path(work), chunk)) as z:
            parts.append(OverlapStats(z["pairs"], z["log_ratio"], z["weight"], z["facade"]))
    stats = OverlapStats.concatenate(parts)
    order = np.argsort(stats.facade, kind="stable")
    stats = OverlapStats(stats.pairs[order], stats.log_ratio[order], stats.weight[order], stats.facade[order])
    plan.gains = solve_gains(stats, len(plan.scene.photos))
    return plan.gains
