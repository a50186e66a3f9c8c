"""Render farm, planning: what every process of a farm run derives from the same inputs, deterministically.

Takes a scene (loaded leniently: unusable photos skipped), BakeSettings, the chunk count N and the
optional facade / photo filters. Gives a Plan: the facades, the city's atlas layout, the chunks
(Morton-ordered runs of whole buildings, balanced by texel count), per chunk the photos that may
see it, and per chunk the hash of its inputs (buildings and occluders, chart places, photos'
path/size/mtime/calibration/orientation, settings, origin, fxtex's version).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..errors import FxtexError, SceneError
from ..output.report import fxtex_version
from ..scene.facades import Facade, extract_facades
from ..scene.load import SCENE_FILE, load_scene
from ..scene.model import Scene
from ..settings import BakeSettings
from ..stages.atlas import AtlasLayout, pack_charts
from ..stages.visibility import facade_corners, visible_facades

log = logging.getLogger(__name__)

MANIFEST_FORMAT = "fxtex-farm 1"
#: Texels per chunk when N is not given (about 1 GB of bake state per process).
AUTO_CHUNK_TEXELS = 1 << 24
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


#: settings that decide whether a bake runs, never what it writes: left out of the chunk hash, so
#: a resumed run with another value (e.g. --max-texels) keeps the finished chunks
UNHASHED_SETTINGS = frozenset({"max_texels", "formats", "theme"})


def _chunk_hashes(plan: Plan, occluders: list[set[int]]) -> list[str]:
    buildings = {}
    photos = {p.id: p for p in plan.scene.photos}
    chart_of = {fid: i for i, fid in enumerate(plan.targets)}
    lay = plan.layout
    settings = {k: v for k, v in dataclasses.asdict(plan.settings).items() if k not in UNHASHED_SETTINGS}
    common = json.dumps({"format": MANIFEST_FORMAT, "fxtex": fxtex_version(), "settings": settings,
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
