"""Render farm: a city baked as chunks of nearby buildings, resumable, in one process or on Dask.

    partition     buildings sorted by the Morton key of their footprint centre, cut into N runs of
                  balanced facade texel counts (whole buildings; same scene and N, same chunks)
    photo index   per photo the facades it may see (visibility.visible_facades, the bake's own
                  test), so a chunk opens only the photos that can serve it
    bake_chunk    pipeline.bake of one chunk's facades, resampled at their charts' places in the
                  whole city's atlas layout -> OUT/chunks/K-of-N/ (temporary name, then renamed)
    merge         the chunks' charts pasted into the atlas a page at a time; model.obj/glb and
                  report.json through export.write_model_files / report_from_entries

Every facade is resampled at the same page position whether it is baked alone, in a chunk or in
one unchunked run, and the depth pass always draws every building: a chunk's textures are the
unchunked bake's, bit for bit, so "--chunk 1/3, 2/3, 3/3 then merge" equals one run.

OUT of a farm run:
    manifest.json              scene, N, settings, per finished chunk the hash of its inputs
    chunks/K-of-N/chunk.json   the chunk's facades, photos, report entries, skipped photos, hash
    chunks/K-of-N/textures.npz per facade id: rgba_<id>, source_<id>, mask_<id> (FacadeTexture)
                               and chart_<id> (the chart with its filled gutter, as on its page)
    model.obj, model.mtl, atlas_<k>.png, model.glb, report.json   (written by merge)

A chunk's hash covers what its texels depend on: its buildings and every building its photos may
see (occluders), its charts' places in the atlas, its photos (file path, size, modification
time, calibration, orientation), the settings, the local origin and fxtex's version.
"""
from __future__ import annotations

import dataclasses
import fcntl
import hashlib
import json
import logging
import os
import socket
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from .atlas import AtlasLayout, build_pages, pack_charts
from .errors import FxtexError, OutputError, SceneError
from .export import remove_path
from .facades import Facade, extract_facades
from .scene import SCENE_FILE, Scene, load_scene
from .settings import BakeSettings
from .visibility import facade_corners, visible_facades

log = logging.getLogger(__name__)

MANIFEST_FILE = "manifest.json"
MANIFEST_FORMAT = "fxtex-farm 1"
CHUNK_DIR = "chunks"
CHUNK_FILE = "chunk.json"
TEXTURES_FILE = "textures.npz"
LOCK_FILE = ".manifest.lock"
#: Texels per chunk when N is not given (about 1 GB of bake state per process).
AUTO_CHUNK_TEXELS = 1 << 24
#: A chunk whose task raises (or whose worker dies) is tried again this many times, then reported.
CHUNK_RETRIES = 2
#: Bits per axis of the Morton key of a building's footprint centre.
MORTON_BITS = 16

#: say(line): one log line for the user (the CLI prints it; default: logging)
Say = Callable[[str], None]
#: progress(stage, done, total, detail), as pipeline.bake's
Progress = Callable[[str, int, int, str], None]


# --------------------------------------------------------------------------- scene, leniently


def load_scene_lenient(path: str | Path) -> tuple[Scene, list[dict]]:
    """``load_scene``, but a photo whose image is missing or whose header is unreadable is
    skipped instead of failing the run: returns (scene, [{"photo", "file", "reason"}])."""
    scene = load_scene(path, skip_unusable_photos=True)
    for b in scene.skipped:
        log.warning("skipped photo %s: %s: %s", b["photo"], b["file"], b["reason"])
    return scene, [{k: b[k] for k in ("photo", "file", "reason")} for b in scene.skipped]


# --------------------------------------------------------------------------- partition


@dataclass(frozen=True)
class Chunk:
    """One piece of the city. k : 1-based index of n. buildings : scene building indices (Morton
    order). facades : the facade ids it bakes (ascending). texels : their texel count."""

    k: int
    n: int
    buildings: tuple[int, ...]
    facades: tuple[int, ...]
    texels: int

    @property
    def name(self) -> str:
        """Folder name under OUT/chunks: ``K-of-N``."""
        return f"{self.k}-of-{self.n}"

    @property
    def label(self) -> str:
        return f"{self.k}/{self.n}"


def morton_keys(xy: np.ndarray) -> np.ndarray:
    """(n, 2) float64 footprint centres (E, N metres) -> (n,) uint64 Morton (Z-order) keys of
    their positions quantised to MORTON_BITS bits per axis over the points' bounding box."""
    xy = np.asarray(xy, np.float64).reshape(-1, 2)
    if len(xy) == 0:
        return np.zeros(0, np.uint64)
    lo, span = xy.min(axis=0), np.ptp(xy, axis=0)
    top = (1 << MORTON_BITS) - 1
    q = np.floor((xy - lo) / np.where(span > 0, span, 1.0) * top)
    q = np.clip(q, 0, top).astype(np.uint64)

    def spread(v):      # bit i -> bit 2 i
        v = v & np.uint64(0xFFFF)
        for shift, mask in ((8, 0x00FF00FF), (4, 0x0F0F0F0F), (2, 0x33333333), (1, 0x55555555)):
            v = (v | (v << np.uint64(shift))) & np.uint64(mask)
        return v

    return spread(q[:, 0]) | (spread(q[:, 1]) << np.uint64(1))


def partition(buildings: Sequence, facades: Sequence[Facade], targets: Sequence[int], n: int) -> list[Chunk]:
    """Split the facades ``targets`` (ids) into ``n`` chunks of nearby whole buildings.

    Buildings are ordered by the Morton key of their bounding-box centre (ties by index) and cut
    into n contiguous runs whose target texel counts are as equal as the buildings allow (the
    j-th cut lies where the running count is nearest j / n of the total). Deterministic: the
    same buildings, facades and n give the same chunks. A chunk may be empty when n exceeds the
    buildings that have texels."""
    if n < 1:
        raise FxtexError(f"number of chunks must be at least 1, got {n}")
    wanted = set(int(t) for t in targets)
    weight = np.zeros(len(buildings), np.int64)
    own: dict[int, list[int]] = {}
    for f in facades:
        if f.id in wanted:
            own.setdefault(f.building, []).append(f.id)
            weight[f.building] += int(f.size[0]) * int(f.size[1])
    centres = np.array([(np.asarray(b.vertices, np.float64)[:, :2].min(axis=0)
                         + np.asarray(b.vertices, np.float64)[:, :2].max(axis=0)) / 2 if len(b.vertices) else (0.0, 0.0)
                        for b in buildings]).reshape(-1, 2)
    keys = morton_keys(centres)
    order = sorted(range(len(buildings)), key=lambda i: (int(keys[i]), i))
    w = weight[order].astype(np.float64) if len(order) else np.zeros(0)
    if w.sum() == 0:
        w = np.ones(len(order))
    cum = np.concatenate([[0.0], np.cumsum(w)])        # cum[i]: weight of the first i buildings
    cuts = [0]
    for j in range(1, n):
        i = int(np.argmin(np.abs(cum - cum[-1] * j / n)))
        cuts.append(max(i, cuts[-1]))
    cuts.append(len(order))
    chunks = []
    for j in range(n):
        blds = tuple(order[cuts[j]:cuts[j + 1]])
        fids = tuple(sorted(fid for b in blds for fid in own.get(b, [])))
        chunks.append(Chunk(j + 1, n, blds, fids, int(weight[list(blds)].sum()) if blds else 0))
    return chunks


# --------------------------------------------------------------------------- plan


@dataclass
class Plan:
    """What every process of a farm run derives from the same inputs, deterministically.

    facades : all of the scene's at settings.texel_size. targets : facade ids baked, ascending;
    chart i of ``layout`` (the city's atlas) is facade targets[i]. chunk_photos[j] : PhotoIDs
    (scene order) that see a facade of chunks[j]; hashes[j] : that chunk's input hash."""

    scene: Scene
    scene_file: Path
    settings: BakeSettings
    facade_filter: list[int] | None
    photo_filter: list[str] | None
    facades: list[Facade]
    targets: list[int]
    layout: AtlasLayout
    chunks: list[Chunk]
    chunk_photos: list[list[str]]
    hashes: list[str]
    load_skipped: list[dict] = field(default_factory=list)
    #: (n_photos, 3) float64 colour gains solved over the whole city (balance with N > 1), else None
    gains: np.ndarray | None = None

    @property
    def needs_gains(self) -> bool:
        """Balance solves its gains over the scene: with several chunks, over all of their
        statistics first (phase 1), then every chunk is baked with those gains (phase 2)."""
        return bool(self.settings.balance) and len(self.chunks) > 1

    def digest(self, k: int) -> str:
        """The hash a finished chunk ``k`` holds: its inputs', and the city's gains when used."""
        if not self.needs_gains:
            return self.hashes[k - 1]
        if self.gains is None:
            raise RuntimeError("the city's colour gains are not solved yet")
        return hashlib.sha256(self.hashes[k - 1].encode() + np.ascontiguousarray(self.gains, "<f8").tobytes()).hexdigest()

    def chunk_layout(self, chunk: Chunk) -> AtlasLayout:
        """The city layout's charts of ``chunk``'s facades, chart i = chunk.facades[i]."""
        chart_of = {fid: i for i, fid in enumerate(self.targets)}
        idx = np.array([chart_of[f] for f in chunk.facades], np.int64)
        lay = self.layout
        return AtlasLayout(lay.page[idx], lay.x[idx], lay.y[idx], lay.w[idx], lay.h[idx], lay.page_sizes, lay.gutter)


def scene_file_of(path: str | Path) -> Path:
    path = Path(path)
    return (path / SCENE_FILE if path.is_dir() else path).resolve()


def plan_bake(scene_path: str | Path, settings: BakeSettings | None = None, n_chunks: int | None = None, *,
              facade_ids: Sequence[int] | None = None, photo_ids: Sequence[str] | None = None,
              scene: Scene | None = None, load_skipped: list[dict] | None = None, min_chunks: int = 1) -> Plan:
    """Partition, atlas layout, photo index and chunk hashes of a bake of the scene at
    ``scene_path`` (loaded leniently unless ``scene`` is given). n_chunks : None = one per
    AUTO_CHUNK_TEXELS texels, at least ``min_chunks``. facade_ids / photo_ids : bake only these
    (as pipeline.bake). scene / load_skipped : what ``load_scene_lenient`` returned, if loaded."""
    if scene is None:
        scene, load_skipped = load_scene_lenient(scene_path)
    settings = settings or scene.settings
    facades = extract_facades(scene.buildings, settings.texel_size)
    by_id = {f.id: f for f in facades}
    if facade_ids is not None:
        unknown = [i for i in facade_ids if i not in by_id]
        if unknown:
            raise SceneError(f"unknown facade id: {', '.join(map(str, unknown[:5]))}")
        targets = sorted(set(int(i) for i in facade_ids))
    else:
        targets = [f.id for f in facades if f.kind != "floor"]
    photo_by_id = {p.id: p for p in scene.photos}
    if photo_ids is not None:
        unknown = [p for p in photo_ids if p not in photo_by_id]
        if unknown:
            raise SceneError(f"unknown photo: {', '.join(unknown[:5])}")
        chosen = set(photo_ids)
        photos = [p for p in scene.photos if p.id in chosen]
    else:
        photos = list(scene.photos)
    layout = pack_charts(np.array([by_id[f].size for f in targets], np.int64).reshape(-1, 2))
    texels = sum(int(by_id[f].size[0]) * int(by_id[f].size[1]) for f in targets)
    n = int(n_chunks) if n_chunks else max(1, int(min_chunks), -(-texels // AUTO_CHUNK_TEXELS))
    chunks = partition(scene.buildings, facades, targets, n)

    # photo index: the facades each photo may see, by the bake's own per-photo test
    corners = np.stack([facade_corners(f) for f in facades]) if facades else np.zeros((0, 5, 3))
    chunk_of = {fid: j for j, c in enumerate(chunks) for fid in c.facades}
    chunk_photos: list[list[str]] = [[] for _ in chunks]
    occluders: list[set[int]] = [set() for _ in chunks]
    for p in photos:
        seen = visible_facades(facades, p.camera, corners)
        hit = {chunk_of[facades[i].id] for i in seen.tolist() if facades[i].id in chunk_of}
        buildings = {facades[i].building for i in seen.tolist()}
        for j in sorted(hit):
            chunk_photos[j].append(p.id)
            occluders[j] |= buildings
    plan = Plan(scene, scene_file_of(scene_path), settings, None if facade_ids is None else targets,
                None if photo_ids is None else [p.id for p in photos], facades, targets, layout, chunks,
                chunk_photos, [], list(load_skipped or []))
    plan.hashes = _chunk_hashes(plan, occluders)
    return plan


def _building_digest(b) -> bytes:
    h = hashlib.sha256(str(b.name).encode("utf-8"))
    h.update(np.ascontiguousarray(b.vertices, np.float64).tobytes())
    h.update(np.ascontiguousarray(b.faces, np.int64).tobytes())
    return h.digest()


def _photo_digest(photo) -> bytes:
    image = photo.image
    if isinstance(image, np.ndarray):
        stamp = ["array", hashlib.sha256(np.ascontiguousarray(image).tobytes()).hexdigest()]
    else:
        try:
            st = os.stat(image)
            stamp = [str(Path(image).resolve()), st.st_size, st.st_mtime_ns]
        except OSError:
            stamp = [str(image), -1, -1]
    h = hashlib.sha256(json.dumps([photo.id, stamp, dataclasses.astuple(photo.calibration)]).encode("utf-8"))
    h.update(np.ascontiguousarray(photo.exterior.position, np.float64).tobytes())
    h.update(np.ascontiguousarray(photo.exterior.rotation, np.float64).tobytes())
    return h.digest()


def _chunk_hashes(plan: Plan, occluders: list[set[int]]) -> list[str]:
    from .export import _version

    buildings = {}
    photos = {p.id: p for p in plan.scene.photos}
    chart_of = {fid: i for i, fid in enumerate(plan.targets)}
    lay = plan.layout
    common = json.dumps({"format": MANIFEST_FORMAT, "fxtex": _version(), "settings": dataclasses.asdict(plan.settings),
                         "origin": [float(x) for x in plan.scene.origin]}, sort_keys=True).encode("utf-8")
    out = []
    for chunk, names, occ in zip(plan.chunks, plan.chunk_photos, occluders):
        h = hashlib.sha256(common)
        h.update(json.dumps([chunk.k, chunk.n, list(chunk.buildings)]).encode("utf-8"))
        for b in sorted(set(chunk.buildings) | occ):
            if b not in buildings:
                buildings[b] = _building_digest(plan.scene.buildings[b])
            h.update(buildings[b])
        charts = [[fid, int(lay.page[c]), int(lay.x[c]), int(lay.y[c]), int(lay.w[c]), int(lay.h[c]),
                   list(lay.page_sizes[int(lay.page[c])])] for fid in chunk.facades for c in [chart_of[fid]]]
        h.update(json.dumps([charts, lay.gutter]).encode("utf-8"))
        for name in names:
            h.update(_photo_digest(photos[name]))
        out.append(h.hexdigest())
    return out


# --------------------------------------------------------------------------- one chunk


def chunk_is_current(work: Path, chunk: Chunk, digest: str) -> bool:
    """True when OUT/chunks/K-of-N holds a finished chunk baked from inputs of hash ``digest``."""
    info = _read_chunk_info(Path(work) / CHUNK_DIR / chunk.name)
    return info is not None and info.get("hash") == digest and (Path(work) / CHUNK_DIR / chunk.name / TEXTURES_FILE).is_file()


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
    renamed into place when complete). Skipped when it is current, unless ``force``. Returns the
    chunk's summary (status "baked" or "skipped", facades, texels, covered, photos, skipped
    photos, seconds)."""
    from .export import _version, facade_report
    from .pipeline import bake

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
    if chunk.facades:
        result = bake(plan.scene, plan.settings, facade_ids=list(chunk.facades), photo_ids=photos,
                      layout=plan.chunk_layout(chunk), photo_cache=photo_cache, progress=progress, gl=gl,
                      prune_samples=True, gains=plan.gains)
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
                           f"chart_{fid}": chart_block(tex.rgba, plan.layout.gutter)})
        np.savez_compressed(tmp / TEXTURES_FILE, **arrays)
        del arrays
        summary = {"chunk": chunk.name, "k": chunk.k, "n": chunk.n, "hash": digest, "facades": len(chunk.facades),
                   "texels": sum(e["polygon_texels"] for e in entries),
                   "covered": sum(e["covered_texels"] for e in entries), "photos": len(photos),
                   "skipped_photos": skipped, "seconds": time.perf_counter() - t0}
        info = {"format": MANIFEST_FORMAT, "fxtex_version": _version(), "hash": digest, "summary": summary,
                "buildings": list(chunk.buildings), "facades": list(chunk.facades), "photos": photos,
                "facade_reports": entries, "photo_reports": photo_reports, "skipped": skipped,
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


def _stats_path(work: Path, chunk: Chunk) -> Path:
    return Path(work) / BALANCE_DIR / f"{chunk.name}.npz"


def stats_are_current(plan: Plan, k: int, work: Path) -> bool:
    try:
        with np.load(_stats_path(work, plan.chunks[k - 1])) as z:
            return str(z["hash"]) == plan.hashes[k - 1]
    except (OSError, KeyError, ValueError):
        return False


def chunk_stats(plan: Plan, k: int, work: str | Path, *, photo_cache=None, progress: Progress | None = None,
                gl=None) -> dict:
    """Phase 1 of a balanced city: chunk ``k``'s overlap statistics (balance.overlap_statistics of
    its samples after the passes that run before balance) -> OUT/balance/K-of-N.npz."""
    from .balance import OverlapStats, overlap_statistics
    from .pipeline import bake

    chunk = plan.chunks[k - 1]
    t0 = time.perf_counter()
    skipped: list[dict] = []
    if chunk.facades:
        before = dataclasses.replace(plan.settings, balance=False, consensus=False, blend=False)
        result = bake(plan.scene, before, facade_ids=list(chunk.facades), photo_ids=plan.chunk_photos[k - 1],
                      layout=plan.chunk_layout(chunk), photo_cache=photo_cache, progress=progress, gl=gl,
                      keep_samples=True)
        stats = overlap_statistics(result.samples, {fid: t.mask for fid, t in result.textures.items()})
        skipped = result.skipped_photos
        del result
    else:
        stats = OverlapStats.empty()
    path = _stats_path(Path(work), chunk)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.parent / f".{path.stem}.tmp-{socket.gethostname()}-{os.getpid()}.npz"
    np.savez(tmp, pairs=stats.pairs, log_ratio=stats.log_ratio, weight=stats.weight, facade=stats.facade,
             hash=np.array(plan.hashes[k - 1]))
    os.replace(tmp, path)
    return {"chunk": chunk.name, "k": k, "phase": "stats", "rows": int(len(stats.pairs)), "skipped_photos": skipped,
            "seconds": time.perf_counter() - t0}


def solve_city_gains(plan: Plan, work: str | Path) -> np.ndarray:
    """The gains of one unchunked bake, from every chunk's statistics: rows in facade order as
    overlap_statistics gives them for the whole scene, then balance.solve_gains. Sets plan.gains."""
    from .balance import OverlapStats, solve_gains

    parts = []
    for chunk in plan.chunks:
        with np.load(_stats_path(Path(work), chunk)) as z:
            parts.append(OverlapStats(z["pairs"], z["log_ratio"], z["weight"], z["facade"]))
    stats = OverlapStats.concatenate(parts)
    order = np.argsort(stats.facade, kind="stable")
    stats = OverlapStats(stats.pairs[order], stats.log_ratio[order], stats.weight[order], stats.facade[order])
    plan.gains = solve_gains(stats, len(plan.scene.photos))
    return plan.gains


# --------------------------------------------------------------------------- manifest and OUT


def read_manifest(out: Path) -> dict | None:
    """OUT/manifest.json when it is an fxtex farm manifest, else None."""
    try:
        m = json.loads((Path(out) / MANIFEST_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return m if isinstance(m, dict) and m.get("format") == MANIFEST_FORMAT else None


def update_manifest(work: Path, change: Callable[[dict], None]) -> dict:
    """Read, ``change`` and atomically rewrite OUT/manifest.json under an exclusive lock (farm
    tasks of one OUT may finish at once on several nodes)."""
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    with open(work / LOCK_FILE, "a+") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            m = read_manifest(work) or {}
            change(m)
            tmp = work / f".{MANIFEST_FILE}.tmp-{socket.gethostname()}-{os.getpid()}"
            tmp.write_text(json.dumps(m, indent=1, allow_nan=False) + "\n", encoding="utf-8")
            os.replace(tmp, work / MANIFEST_FILE)
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
    return m


def _init_manifest(plan: Plan, facade_pngs: bool) -> Callable[[dict], None]:
    from .export import _version

    def change(m: dict) -> None:
        same = m.get("chunks") == len(plan.chunks)
        m.update({"format": MANIFEST_FORMAT, "fxtex_version": _version(), "scene": str(plan.scene_file),
                  "chunks": len(plan.chunks), "settings": dataclasses.asdict(plan.settings),
                  "facades": plan.facade_filter, "photos": plan.photo_filter, "facade_pngs": bool(facade_pngs)})
        m["entries"] = m.get("entries", {}) if same else {}
        m.setdefault("merged", None)
    return change


def _record_chunk(summary: dict) -> Callable[[dict], None]:
    def change(m: dict) -> None:
        m.setdefault("entries", {})[summary["chunk"]] = {
            "hash": summary["hash"], "facades": summary["facades"], "photos": summary["photos"],
            "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    return change


def _claim(out: Path, scene_file: Path, overwrite: bool) -> tuple[str, dict | None]:
    """What OUT is: ("new", None), ("resume", manifest) for a farm OUT of this scene, or
    ("replace", manifest or None) for anything else when overwrite (else OutputError)."""
    if not (out.exists() or out.is_symlink()):
        return "new", None
    manifest = read_manifest(out) if out.is_dir() else None
    if manifest is not None and manifest.get("scene") == str(scene_file):
        return ("replace" if overwrite else "resume"), manifest
    if manifest is None and out.is_dir() and not any(out.iterdir()):
        return "new", None
    if not overwrite:
        what = (f"holds the farm manifest of another scene ({manifest.get('scene')})" if manifest is not None
                else "exists and holds no fxtex manifest")
        raise OutputError(f"{out}: output folder {what}; pass --overwrite to replace it")
    return "replace", manifest


# --------------------------------------------------------------------------- runs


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
    from .cache import PhotoCache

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
    summary.facades += s["facades"]
    summary.texels += s["texels"]
    summary.covered += s["covered"]
    summary.photos += s["photos"]
    _add_skipped(summary, s)


def _add_skipped(summary: FarmSummary, s: dict) -> None:
    seen = {x["photo"] for x in summary.skipped_photos}
    summary.skipped_photos += [x for x in s["skipped_photos"] if x["photo"] not in seen]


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
    from .cache import PhotoCache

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


# --------------------------------------------------------------------------- Dask


def _dask():
    try:
        import dask
        import distributed
    except ImportError as exc:
        raise FxtexError(f'--workers and --scheduler need Dask ({exc.name} is not installed): '
                         'pip install "fxtex[farm]"') from None
    return dask, distributed


def _dask_client(workers: int | None, scheduler: str | None, say: Say):
    """A Dask client of the cluster at ``scheduler``, or of a new local cluster of ``workers``
    processes with one thread each (one task, one GL context per process). A task whose worker
    dies is tried CHUNK_RETRIES more times (the local scheduler's allowed-failures)."""
    dask, distributed = _dask()
    cluster = None
    if scheduler:
        client = distributed.Client(scheduler)
    else:
        with dask.config.set({"distributed.scheduler.allowed-failures": CHUNK_RETRIES}):
            cluster = distributed.LocalCluster(n_workers=int(workers), processes=True, threads_per_worker=1,
                                               dashboard_address=":0")
        client = distributed.Client(cluster)
    say(f"dask: {len(client.scheduler_info()['workers'])} workers at {client.scheduler.address}, "
        f"dashboard {client.dashboard_link}")
    return client, cluster


def _close_client(client, cluster) -> None:
    client.close()
    if cluster is not None:     # the local cluster this run started
        cluster.close()


def _bake_on_dask(client, plan: Plan, stale: list[int], work: Path, cache_bytes, summary: FarmSummary,
                  say: Say, phase: str = "bake") -> None:
    """The stale chunks as Dask tasks: each worker process loads the scene, keeps one GL context
    and one photo cache across its tasks and writes its chunks into ``work`` itself; only small
    summaries travel back. A task that raises is retried CHUNK_RETRIES times."""
    _, distributed = _dask()
    spec = {"scene": str(plan.scene_file), "settings": dataclasses.asdict(plan.settings), "n": len(plan.chunks),
            "facades": plan.facade_filter, "photos": plan.photo_filter, "work": str(Path(work).resolve()),
            "cache_bytes": cache_bytes, "phase": phase,
            "gains": None if plan.gains is None or phase == "stats" else plan.gains.tolist()}
    futures = {}
    for k in stale:
        digest = plan.hashes[k - 1] if phase == "stats" else plan.digest(k)
        f = client.submit(_chunk_task, dict(spec, k=k, hash=digest), retries=CHUNK_RETRIES,
                          pure=False, key=f"fxtex-{phase}-{k}-of-{len(plan.chunks)}-{digest[:12]}")
        futures[f] = plan.chunks[k - 1]
    for f in distributed.as_completed(list(futures)):
        chunk = futures[f]
        if f.status == "finished" and phase == "stats":
            s = f.result()
            _add_skipped(summary, s)
            say(f"chunk {chunk.label}: colour statistics ({s['rows']} overlaps) in {s['seconds']:.1f} s "
                f"({s.get('worker', '?')})")
        elif f.status == "finished":
            s = f.result()
            update_manifest(work, _record_chunk(s))
            summary.baked.append(s["chunk"])
            _add(summary, s)
            say(f"chunk {chunk.label}: baked {s['facades']} facades from {s['photos']} photos in "
                f"{s['seconds']:.1f} s ({s.get('worker', '?')})")
        else:
            exc = f.exception()
            summary.failed.append((chunk.name, f"{type(exc).__name__}: {exc}"))
            say(f"chunk {chunk.label}: failed after {CHUNK_RETRIES + 1} tries: {type(exc).__name__}: {exc}")


#: per worker process: the plan of the job it last ran and its photo cache
_WORKER: dict = {}


def _chunk_task(spec: dict) -> dict:
    """One Dask task: bake chunk spec["k"] into spec["work"] (runs in a worker process)."""
    from .cache import PhotoCache, parse_bytes

    key = json.dumps({k: spec[k] for k in ("scene", "settings", "n", "facades", "photos")}, sort_keys=True)
    for fresh in (False, True):
        if fresh or _WORKER.get("key") != key:
            _WORKER["plan"] = plan_bake(spec["scene"], BakeSettings(**spec["settings"]), spec["n"],
                                        facade_ids=spec["facades"], photo_ids=spec["photos"])
            _WORKER["key"] = key
        plan = _WORKER["plan"]
        plan.gains = None if spec.get("gains") is None else np.asarray(spec["gains"], np.float64)
        if (plan.hashes[spec["k"] - 1] if spec["phase"] == "stats" else plan.digest(spec["k"])) == spec["hash"]:
            break
    else:
        raise FxtexError(f"chunk {spec['k']}/{spec['n']}: the inputs changed while the run was going on")
    cache = _WORKER.get("cache")
    if cache is None or cache.budget != parse_bytes(spec["cache_bytes"]):
        cache = _WORKER["cache"] = PhotoCache(spec["cache_bytes"])
    if spec["phase"] == "stats":
        s = chunk_stats(plan, spec["k"], spec["work"], photo_cache=cache)
    else:
        s = bake_chunk(plan, spec["k"], spec["work"], photo_cache=cache, force=True)
    return dict(s, worker=f"{socket.gethostname()}:{os.getpid()}")


# --------------------------------------------------------------------------- merge


def merge(out: str | Path, *, plan: Plan | None = None, say: Say = log.info) -> dict:
    """``fxtex merge OUT``: assemble OUT's chunks into model.obj/mtl, atlas pages, model.glb and
    report.json (same packing and texels as one unchunked bake). Every chunk must be present and
    current (OutputError naming those that are not). Pages are built and written one at a time.
    Returns report.json's totals plus "skipped" (the photos skipped as unreadable)."""
    from . import qa
    from .export import (GLB_FILE, MTL_FILE, OBJ_FILE, REPORT_FILE, _png_bytes, facade_report,
                         report_from_entries, write_model_files, write_report)
    from .pipeline import BakeResult, PhotoReport

    out = Path(out)
    t0 = time.perf_counter()
    manifest = read_manifest(out)
    if manifest is None:
        raise OutputError(f"{out}: no fxtex farm manifest ({MANIFEST_FILE}); bake into it with --chunk K/N first")
    if plan is None:
        plan = plan_bake(manifest["scene"], BakeSettings(**manifest["settings"]), manifest["chunks"],
                         facade_ids=manifest.get("facades"), photo_ids=manifest.get("photos"))
    problems = []
    infos = []
    if plan.needs_gains and plan.gains is None:
        missing = [c.label for c in plan.chunks if not stats_are_current(plan, c.k, out)]
        if missing:
            raise OutputError(f"{out}: cannot merge: no current colour statistics of chunk{'s' * (len(missing) > 1)} "
                              f"{', '.join(missing[:5])} (bake them with --chunk K/N)")
        solve_city_gains(plan, out)
    for chunk in plan.chunks:
        digest = plan.digest(chunk.k)
        info = _read_chunk_info(out / CHUNK_DIR / chunk.name)
        if info is None or not chunk_is_current(out, chunk, digest):
            problems.append(f"chunk {chunk.label} " + ("is missing" if info is None else "is out of date"))
        infos.append(info)
    if problems:
        raise OutputError(f"{out}: cannot merge: {'; '.join(problems[:5])}"
                          f"{' ...' if len(problems) > 5 else ''} (bake them with --chunk K/N)")
    merged = hashlib.sha256("".join(plan.digest(c.k) for c in plan.chunks).encode()).hexdigest()
    if manifest.get("merged") == merged and all((out / f).is_file() for f in (OBJ_FILE, GLB_FILE, REPORT_FILE,
                                                                                qa.REPORT_HTML)):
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
        tmp = out / f".merge.tmp-{socket.gethostname()}-{os.getpid()}"
        remove_path(tmp, missing_ok=True)
        tmp.mkdir()
        try:
            lay = plan.layout
            g = int(lay.gutter)

            def pages():
                for page, (pw, ph) in enumerate(lay.page_sizes):
                    img = np.zeros((int(ph), int(pw), 4), np.uint8)
                    for c in np.flatnonzero(lay.page == page).tolist():
                        fid = plan.targets[c]
                        block = npz[where[fid]][f"chart_{fid}"]
                        y0, x0 = int(lay.y[c]) - g, int(lay.x[c]) - g
                        py0, px0 = max(y0, 0), max(x0, 0)
                        py1, px1 = min(y0 + block.shape[0], img.shape[0]), min(x0 + block.shape[1], img.shape[1])
                        if py1 > py0 and px1 > px0:     # clipped to the page, as build_pages does
                            img[py0:py1, px0:px1] = block[py0 - y0:py1 - y0, px0 - x0:px1 - x0]
                    yield _png_bytes(img)

            write_model_files(result, tmp, pages())
            if manifest.get("facade_pngs"):
                (tmp / "facades").mkdir()
                for fid in plan.targets:
                    (tmp / "facades" / f"{fid}.png").write_bytes(_png_bytes(npz[where[fid]][f"rgba_{fid}"]))
            timings["merge"] = time.perf_counter() - t0
            content = report_from_entries(result, facade_entries, photos, sorted(skipped.values(), key=lambda s: s["photo"]))
            content["chunks"] = {"n": len(plan.chunks), "hashes": [plan.digest(c.k) for c in plan.chunks],
                                 "facades": [len(c.facades) for c in plan.chunks],
                                 "photos": [len(p) for p in plan.chunk_photos]}
            content["warnings"] = list(plan.scene.warnings)     # the skipped photos are in "skipped"
            write_report(tmp, content)
            qa.write_qa_report(tmp)
            # into OUT: the model files, the pages (and no stale page of an earlier merge), report.json last
            n_pages = len(lay.page_sizes)
            for old in out.glob("atlas_*.png"):
                if old.stem.split("_")[-1].isdigit() and int(old.stem.split("_")[-1]) >= n_pages:
                    old.unlink()
            for folder in ("facades", qa.QA_FOLDER):
                remove_path(out / folder, missing_ok=True)
                if (tmp / folder).exists():
                    os.rename(tmp / folder, out / folder)
            for name in [OBJ_FILE, MTL_FILE] + [f"atlas_{k}.png" for k in range(n_pages)] + [GLB_FILE, qa.REPORT_HTML]:
                os.replace(tmp / name, out / name)
            os.replace(tmp / REPORT_FILE, out / REPORT_FILE)
        finally:
            remove_path(tmp, missing_ok=True)
    finally:
        for z in npz:
            z.close()

    def done(m: dict) -> None:
        m["merged"] = merged
    update_manifest(out, done)
    say(f"merge: {len(plan.chunks)} chunks -> {out} ({len(lay.page_sizes)} atlas pages) in "
        f"{time.perf_counter() - t0:.1f} s")
    return dict(content["totals"], skipped=content["skipped"])


def register_cli(sub) -> None:
    """Adds ``fxtex merge`` (see cli_bake.py)."""
    from . import cli_bake

    cli_bake.register_merge(sub)
