"""``bake()``: the whole method, one line and one timer per stage, in the paper's order.

    facades      planar facades, outward normals, texture frames            (facades.py)
    layout       charts packed on atlas pages                               (atlas.py)
    resample_photos, per photo:                                             (resample_photos below)
                 visibility + imaging geometry (paper 2.2, 2.3)             (visibility.py)
                 depth + facade-ID z-buffer (replaces the vector test 2.4)  (render.py)
                 texture-space resampling with occlusion marking            (resample.py)
    post_passes  NCC border trimming (2.5)                                  (trim.py)
                 colour balancing over the scene                            (balance.py)
                 consensus of 3+ photos against unmodelled occluders        (consensus.py)
    mosaic       master + fill in score order, IDW-blended seams (2.6)      (blend.py, mosaic.py)
                 the hole policy, the per-texel quality layer               (holes.py, output/quality.py)
    export       atlas pages, OBJ/MTL, GLB, report.json, report.html        (atlas.py, export.py, qa.py)
"""
from __future__ import annotations

import logging
import time
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from .camera import ground_sampling_distance, incidence_angle, project
from .errors import OutputError, SceneError
from .estimate import check_size
from .gl.context import GLContext
from .heap import release_free_heap
from .output.export import write_output
from .output.quality import facades_quality
from .output.result import BakeResult, PhotoReport
from .passes import pass_groups, post_passes
from .scene.facades import Facade, extract_facades, texel_masks
from .scene.images import ReducedPhoto, decode_shifts
from .scene.model import Photo, Scene
from .scene.topology import orient_faces
from .settings import BakeSettings
from .stages.atlas import AtlasLayout, pack_charts
from .stages.blend import blend_facades
from .stages.holes import deliver
from .stages.mosaic import FacadeSample, mosaic_facade, photo_score
from .stages.render import DepthIdRenderer, facade_mesh
from .stages.resample import STATUS_USABLE, RankProbe, Resampler, probe_texels
from .stages.visibility import facade_corners, visible_facades

log = logging.getLogger(__name__)

#: texels per (facade, photo) sampled for the mean incidence and ground sampling distance
STATS_TEXELS = 256

#: rank each facade's photos before resampling and resample only those that can be kept (issue 14.2;
#: resample_photos). Off: every photo resamples every facade it sees (the reference; benchmarks)
RANK_PHOTOS = True
#: besides its max_photos_per_facade best estimates, a facade resamples every photo whose estimated
#: score is at least (1 - RANK_MARGIN) x the last of them: the estimate is taken at RANK_POINTS probed
#: texels, the kept samples' score over every texel (tests/test_rank.py measures the spread)
RANK_MARGIN = 0.25

#: points per edge of a chart's rectangle projected for the depth pass's scissor box (_depth_box)
BOX_EDGE_POINTS = 33
#: pixels the depth pass's scissor box extends past the projected rectangles: the resample reads
#: the depth at floor(p) and floor(p - 0.5) + (0|1), and GPU and CPU projections differ by far
#: less than a pixel
BOX_MARGIN_PX = 8
#: a scissor box above this share of the frame is not worth it: the whole frame is drawn
BOX_MAX_SHARE = 0.75

#: progress(stage, done, total, detail) — called by bake() as it goes
Progress = Callable[[str, int, int, str], None]


@dataclass
class Resampled:
    """A bake's state after resampling and the passes before colour balance (trim), so that it can
    be finished later without opening a photo again (the render farm's balanced runs: phase 1
    keeps it, phase 2 bakes from it with the city's gains; fxtex.farm.chunks).

    samples : {scene facade id: [FacadeSample]} in the order the bake kept them (score order),
    after trim when settings.trim. photos : the PhotoReports. skipped : the photos that could not
    be decoded ({"photo", "file", "reason"}). timings : {stage: seconds} of the bake that made it."""

    samples: dict[int, list[FacadeSample]]
    photos: list[PhotoReport]
    skipped: list[dict]
    timings: dict[str, float]


class _Timer:
    def __init__(self):
        self.seconds: dict[str, float] = {}

    @contextmanager
    def stage(self, name: str):
        t = time.perf_counter()
        try:
            yield
        finally:
            self.seconds[name] = self.seconds.get(name, 0.0) + time.perf_counter() - t


def texel_mask(facade: Facade, building_vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(h, w) bool: texels whose centre lies inside one of the facade's triangles."""
    w, h = facade.size
    mask = np.zeros((h, w), bool)
    tri = facade.world_to_texel(building_vertices[faces[facade.triangles]].reshape(-1, 3)).reshape(-1, 3, 2)
    for t in tri:  # per triangle (a handful per facade), vectorised over its bounding box
        c0, r0 = np.floor(t.min(axis=0)).astype(int)
        c1, r1 = np.ceil(t.max(axis=0)).astype(int)
        c0, r0, c1, r1 = max(c0, 0), max(r0, 0), min(c1, w), min(r1, h)
        if c1 <= c0 or r1 <= r0:
            continue
        cc, rr = np.meshgrid(np.arange(c0, c1) + 0.5, np.arange(r0, r1) + 0.5)
        d = []
        for i in range(3):
            a, b = t[i], t[(i + 1) % 3]
            d.append((b[0] - a[0]) * (rr - a[1]) - (b[1] - a[1]) * (cc - a[0]))
        eps = 1e-9
        inside = ((d[0] >= -eps) & (d[1] >= -eps) & (d[2] >= -eps)) | ((d[0] <= eps) & (d[1] <= eps) & (d[2] <= eps))
        mask[r0:r1, c0:c1] |= inside
    return mask


def _select(items: Sequence, wanted: Sequence | None, key, what: str) -> list:
    if wanted is None:
        return list(items)
    index = {key(x): x for x in items}
    missing = [w for w in wanted if w not in index]
    if missing:
        raise SceneError(f"unknown {what}: {', '.join(map(str, missing[:5]))}")
    return [index[w] for w in wanted]


def bake(scene: Scene, settings: BakeSettings | None = None, *, facade_ids: Sequence[int] | None = None,
         photo_ids: Sequence[str] | None = None, out: str | Path | None = None, overwrite: bool = False,
         write_facade_pngs: bool = False, keep_samples: bool = False, progress: Progress | None = None,
         gl: GLContext | None = None, layout: AtlasLayout | None = None, photo_cache=None, gains=None,
         prune_samples: bool = False, resampled: Resampled | None = None, trace: dict | None = None) -> BakeResult:
    """Bake facade textures of ``scene`` from its photos.

    settings : overrides scene.settings. facade_ids / photo_ids : bake only these (facade ids as in
    ``extract_facades``; photo ids as PhotoIDs). out : when given, write the output folder there
    (atomically; refused if it exists unless overwrite). Returns the textures as numpy arrays.

    Render-farm hooks (fxtex.farm): layout : the charts to resample in, chart i = facade_ids[i]
    (default: ``pack_charts`` of the baked facades); a chunk resamples at its charts' places in the
    whole city's atlas, so its texels are those of an unchunked bake bit for bit. photo_cache :
    decodes photos (``cache.PhotoCache``; default ``Photo.load``). gains : passed to the balance
    pass (per-photo gains solved over the whole city). prune_samples : drop a photo's sample of a
    facade once higher-ranked samples cover every texel it could supply (it could never fill one),
    so memory does not grow with the photos that see a facade; only with every post-resample pass
    off and not keep_samples, where the result is the same. resampled : the samples of these
    facades as a bake with the same settings, facades and photos kept them after trim
    (``Resampled``, e.g. ``BakeResult.samples`` of a bake with balance, consensus and blend off):
    no photo is opened, the passes from balance on run on them, and the result is that bake's bit
    for bit; its photo reports, skipped photos and stage timings are carried over. A photo that
    cannot be decoded is skipped and named in ``warnings`` / ``skipped_photos``. trace : filled with
    {photo id: {"seen": charts it sees, "served": charts it gave a sample, "tried": charts it was
    decoded for when that failed (None: all)}}, charts as indices into facade_ids (the farm's
    grouped phase 1 splits one bake's photo reports per chunk with it)."""
    settings = settings or scene.settings
    check_size(scene, settings, facade_ids)     # a unit slip in texel_size: refused as by the CLI
    progress = progress or (lambda *a: None)
    if out is not None and Path(out).exists() and not overwrite:
        # refuse before hours of work, not after
        raise OutputError(f"{out}: exists; pass overwrite=True (--overwrite) to replace it")
    timer = _Timer()
    t_all = time.perf_counter()

    with timer.stage("facades"):
        all_facades = extract_facades(scene.buildings, settings.texel_size)
        targets = [f for f in _select(all_facades, facade_ids, lambda f: f.id, "facade id") if f.kind != "floor" or facade_ids]
        # local, dense numbering for the GPU passes: chart i = targets[i]
        local = [replace(f, id=i) for i, f in enumerate(targets)]
        photos = _select(scene.photos, photo_ids, lambda p: p.id, "photo")
    with timer.stage("layout"):
        sizes = np.array([f.size for f in local]).reshape(-1, 2)
        if layout is None:
            layout = pack_charts(sizes)
        elif len(layout.page) != len(local) or not (np.column_stack([layout.w, layout.h]) == sizes).all():
            raise ValueError(f"layout: expected {len(local)} charts of the baked facades' sizes, got {len(layout.page)}")
        oriented = [orient_faces(b) for b in scene.buildings]
        masks = texel_masks(local, [b.vertices for b in scene.buildings], oriented)   # same masks as texel_mask, all at once
        corners = np.stack([facade_corners(f) for f in local]) if local else np.zeros((0, 5, 3))
        centres = _TexelCentres(local, scene.origin)     # computed where asked: the whole grids took 24 B a texel

    gl = gl or GLContext.shared()
    charts = _Charts(all_facades, targets, local, layout, masks, corners, centres)
    prune = prune_samples and not keep_samples and not (settings.trim or settings.balance or settings.consensus
                                                         or settings.blend)
    if resampled is None:
        samples, reports, skipped = resample_photos(gl, scene, settings, photos, charts, timer, progress,
                                                    load=photo_cache.get if photo_cache is not None else _decode,
                                                    prune=prune, trace=trace)
        samples = post_passes(gl, samples, masks, settings, len(scene.photos), gains, timer,
                              pools={f.id: f.building for f in local})
    else:
        missing = [f.id for f in targets if f.id not in resampled.samples]
        if missing:
            raise ValueError(f"resampled: no samples of facade {missing[0]}")
        samples = {i: list(resampled.samples[f.id]) for i, f in enumerate(targets)}
        reports, skipped = list(resampled.photos), list(resampled.skipped)
        # the resampling happened there (its mosaic, of the passes up to trim, is not this bake's)
        for stage, seconds in resampled.timings.items():
            if stage not in ("total", "mosaic"):
                timer.seconds[stage] = timer.seconds.get(stage, 0.0) + seconds
        t_all -= resampled.timings.get("total", 0.0) - resampled.timings.get("mosaic", 0.0)
        # trim ran when the samples were kept
        samples = post_passes(gl, samples, masks, replace(settings, trim=False), len(scene.photos), gains, timer,
                              pools={f.id: f.building for f in local})
    textures: dict[int, object] = {}
    used: dict[int, dict] = {}      # per chart, {photo: (mean incidence, mean GSD)} of its kept samples
    with timer.stage("mosaic"):
        # in groups of PASS_GROUP_BYTES of samples, each group's samples dropped once its textures
        # exist unless kept (issue 14 point 5: the samples and the textures were both the city's)
        for group in pass_groups(samples, None):
            part = [local[i] for i in group]
            if settings.blend:
                # the group at once: two batched distance passes and one blend dispatch per group
                # (a facade's texture does not depend on the others: chunked bakes stay identical)
                got = blend_facades(gl, {f.id: samples[f.id] for f in part}, masks, settings)
            else:
                got = {f.id: mosaic_facade(samples[f.id], masks[f.id], f.texel_size) for f in part}
            # what the model shows where no photo saw (issue 15; per facade, so chunks stay identical)
            # and the per-texel quality layer (source photo, incidence, GSD, status)
            for f in part:
                got[f.id] = deliver(got[f.id], [s.rgba[..., 3] for s in samples[f.id]], settings.holes,
                                    settings.hole_colour)
            # batched over facades; a facade's layer depends on its own texels only
            for f, q in zip(part, facades_quality(part, [got[f.id] for f in part], scene.photos)):
                got[f.id].quality = q
            for f in part:
                used[f.id] = {s.photo: (s.mean_incidence_deg, s.mean_gsd_m) for s in samples[f.id]}
                if not keep_samples:
                    samples[f.id] = []
            textures.update(got)
            release_free_heap()
    timer.seconds["total"] = time.perf_counter() - t_all
    result = BakeResult(scene, settings, all_facades, {targets[i].id: textures[i] for i in range(len(local))}, layout,
                        [f.id for f in targets], reports, timer.seconds,
                        {targets[i].id: samples[i] for i in range(len(local))} if keep_samples else None,
                        {targets[i].id: used[i] for i in range(len(local))},
                        [f"{s['file']}: {s['reason']}" for s in skipped], skipped)
    if out is not None:

        with timer.stage("export"):
            write_output(result, Path(out), overwrite=overwrite, write_facade_pngs=write_facade_pngs)
        timer.seconds["total"] = time.perf_counter() - t_all
    return result


def _decode(photo) -> np.ndarray:
    """The default photo loader: ``photo.load()`` (a Photo, or a ReducedPhoto at its decode scale)."""
    return photo.load()


@dataclass(frozen=True)
class _Charts:
    """The facades being baked and their per-chart arrays (chart i = local[i] = targets[i])."""

    all_facades: list[Facade]       # every facade of the scene (all of them occlude)
    targets: list[Facade]           # the baked ones, scene ids
    local: list[Facade]             # the same, renumbered 0..n-1 for the GPU passes
    layout: AtlasLayout
    masks: list[np.ndarray]         # (h, w) bool polygon texels
    corners: np.ndarray             # (n, 5, 3) float64 world: texture-rectangle corners and centre
    centres: _TexelCentres          # centres[i][flat]: (n, 3) float64 texel centres relative to the local origin


class _TexelCentres:
    """``centres[i][flat]``: (n, 3) float64 centres of chart i's texels at the row-major indices
    ``flat``, relative to the local origin (``Facade.texel_centres_at``: the values of the whole
    grid). The passes ask for a few hundred texels a facade; every chart's grid at once took 24 bytes
    a texel (305 MB on the realistic city, issue 14 point 5)."""

    def __init__(self, facades: list[Facade], origin: np.ndarray):
        self._facades, self._origin = facades, origin

    def __getitem__(self, i: int) -> _ChartCentres:
        return _ChartCentres(self._facades[i], self._origin)


@dataclass(frozen=True)
class _ChartCentres:
    facade: Facade
    origin: np.ndarray

    def __getitem__(self, flat: np.ndarray) -> np.ndarray:
        return self.facade.texel_centres_at(flat, self.origin)


def resample_photos(gl: GLContext, scene: Scene, settings: BakeSettings, photos: list[Photo], charts: _Charts,
                    timer: "_Timer", progress: Progress, *, load, prune: bool, trace: dict | None = None):
    """Per photo (paper 2.2-2.4): visibility, depth + facade-ID z-buffer, texture-space resampling,
    imaging geometry; decoding one photo ahead in a thread. Returns ({chart: [FacadeSample]},
    [PhotoReport], [skipped photo]).

    Unless ``prune`` (which keeps every sample that fills a texel) or RANK_PHOTOS is off, each
    facade's photos are ranked first (``_rank``: the mosaic's score estimated from the depth + ID
    pass at a few texel centres, no photo decoded) and a photo resamples only the facades where it
    can be among the max_photos_per_facade kept (``_plan``); a photo with none is not decoded. A
    planned photo that cannot be decoded is replaced by the next-ranked ones in a second round."""
    local, masks, centres = charts.local, charts.masks, charts.centres
    samples: dict[int, list[FacadeSample]] = {f.id: [] for f in local}
    reports: dict[int, PhotoReport] = {}
    skipped: list[dict] = []
    photo_index = {p.id: i for i, p in enumerate(scene.photos)}
    ranked = RANK_PHOTOS and not prune
    renderer = resampler = probe = None
    pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="fxtex-decode")
    try:
        with timer.stage("gl setup"):
            # every building occludes, whatever subset is being baked
            renderer = DepthIdRenderer(gl, facade_mesh(scene.buildings, charts.all_facades, scene.origin))
            depth_ids = np.array([f.id for f in charts.targets])
            resampler = Resampler(gl, local, charts.layout, scene.origin, depth_ids=depth_ids)
        with timer.stage("decode scale"):
            # each photo's decode scale (issue 14.4) from every facade of the city it sees, not this bake's
            # (chunks decode a photo alike); SceneError for a frame over the GL texture limit
            shifts = decode_shifts(photos, charts.all_facades, settings.max_incidence_deg,
                                   int(gl.ctx.info["GL_MAX_TEXTURE_SIZE"]))

        def request(k: int):
            return photos[k] if not shifts[k] else ReducedPhoto(photos[k], shifts[k])
        plan = None
        if ranked:
            with timer.stage("rank"):
                probes = [probe_texels(m) for m in masks]
                probe = RankProbe(gl, [centres[i][probes[i]] for i in range(len(local))],
                                  np.array([f.normal for f in local]).reshape(-1, 3), depth_ids)
                candidates = _rank(scene, settings, photos, charts, renderer, probe, progress)
                plan = _plan(candidates, len(photos), settings.max_photos_per_facade)

        def one_round(plan, first: bool) -> set[int]:
            """Resample the planned (or every visible) facade of each photo; returns the photos
            that could not be decoded."""
            todo = [k for k in range(len(photos)) if plan is None or len(plan[k])]
            failed = set()
            if first:
                for k in range(len(photos)):
                    if plan is not None and not len(plan[k]):
                        # ranked out of every facade it sees: not decoded
                        reports[k] = PhotoReport(photos[k].id, facades_visible=int(charts_seen[k]))
            pending = pool.submit(load, request(todo[0])) if todo else None
            for j, k in enumerate(todo):
                photo = photos[k]
                t_photo = time.perf_counter()
                rep = reports.get(k) or PhotoReport(photo.id)
                with timer.stage("decode (waiting)"):
                    try:
                        image = pending.result()
                    except SceneError as exc:   # corrupt or vanished file: go on without it
                        image = None
                        skipped.append(_skipped(photo, exc))
                        log.warning("skipped photo %s: %s", photo.id, exc)
                pending = pool.submit(load, request(todo[j + 1])) if j + 1 < len(todo) else None
                if image is None:
                    failed.add(k)
                    if trace is not None:
                        trace.setdefault(photo.id, {"served": []})["tried"] = None if plan is None else plan[k]
                    reports.pop(k, None)
                    progress("photos", j + 1, len(todo), photo.id)
                    continue
                cam = photo.camera
                if plan is None:
                    with timer.stage("visibility"):
                        vis = visible_facades(local, cam, charts.corners)
                    rep.facades_visible = int(len(vis))
                    if trace is not None:
                        trace.setdefault(photo.id, {"served": []})["seen"] = vis
                else:
                    vis = plan[k]
                    rep.facades_visible = int(charts_seen[k])
                if len(vis):
                    with timer.stage("depth + id"):
                        # rasterised inside the box of these charts only, drawing the buildings that can reach it;
                        # its pixels are those of the whole frame's render of every building (render.py)
                        renderer.render(cam, scene.origin, _depth_box(cam, charts.corners[vis]))
                    with timer.stage("resample"):
                        resampler.upload_photo(image, shifts[k], (cam.calibration.width, cam.calibration.height))
                        tex = resampler.resample(cam, scene.origin, renderer, vis, settings.max_incidence_deg)
                    with timer.stage("imaging geometry"):
                        for fid, s in _samples(photo_index[photo.id], tex, masks, centres, local, cam, scene.origin):
                            if prune:
                                _keep_sample(samples[fid], s, masks[fid], settings.texel_size)
                            else:
                                _keep_best(samples[fid], s, settings)
                            rep.facades_served += 1
                            if trace is not None:
                                trace.setdefault(photo.id, {"served": []})["served"].append(fid)
                rep.seconds += time.perf_counter() - t_photo
                reports[k] = rep
                progress("photos", j + 1, len(todo), photo.id)
            return failed

        charts_seen = [len(c) for c in candidates.seen] if ranked else None
        if trace is not None and ranked:
            for k, seen in enumerate(candidates.seen):
                trace.setdefault(photos[k].id, {"served": []})["seen"] = seen
        failed = one_round(plan, True)
        if ranked and failed and any(len(plan[k]) for k in failed):
            # the facades those photos would have served take their next-ranked photos instead
            again = _plan(candidates, len(photos), settings.max_photos_per_facade, exclude=failed)
            extra = [np.setdiff1d(again[k], plan[k]) if k not in failed else np.zeros(0, np.int64)
                     for k in range(len(photos))]
            one_round(extra, False)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
        for obj in (renderer, resampler, probe):
            if obj is not None:
                obj.release()
    return samples, [reports[k] for k in sorted(reports)], skipped


@dataclass
class _Candidates:
    """The ranking's result: seen[k] = the charts photo k sees (visible_facades); contested[c]:
    more than max_photos_per_facade photos see chart c (only those are ranked: the others resample
    every photo that sees them, as without the ranking); per contested chart, the (estimated score,
    scene photo index, k) of every photo whose probes found it usable."""

    seen: list[np.ndarray]
    contested: np.ndarray
    per_chart: list[list[tuple[float, int, int]]]


def _rank(scene: Scene, settings: BakeSettings, photos: list[Photo], charts: _Charts, renderer: DepthIdRenderer,
          probe: RankProbe, progress: Progress) -> _Candidates:
    """Every photo's estimated score of every facade it sees, before any is resampled: the depth +
    ID pass as the resample would draw it, then the resample's usability test at the probed texel
    centres (RankProbe): coverage = usable share of the probes; mean incidence and GSD over (at
    most STATS_TEXELS of) the usable probes, as ``_samples`` takes them over the usable texels."""
    local = charts.local
    photo_index = {p.id: i for i, p in enumerate(scene.photos)}
    per_chart = [[] for _ in local]
    seen = [visible_facades(local, p.camera, charts.corners) for p in photos]
    # a chart's photos are all in this bake's list (a chunk opens every photo that sees its facades)
    counts = np.bincount(np.concatenate(seen + [np.zeros(0, np.int64)]), minlength=len(local))
    contested = counts > settings.max_photos_per_facade
    for k, photo in enumerate(photos):
        cam = photo.camera
        vis = seen[k][contested[seen[k]]]
        progress("rank", k + 1, len(photos), photo.id)
        if not len(vis):
            continue
        renderer.render(cam, scene.origin, _depth_box(cam, charts.corners[vis]))
        rows, counts = probe.rows(vis)
        usable = probe.status_rows(cam, scene.origin, renderer, rows, settings.max_incidence_deg) == STATUS_USABLE
        # per chart (all at once): its usable probes, and of those every max(1, n // STATS_TEXELS)-th
        # from the first, for the means; a chart without a usable probe supplies (almost) nothing
        # and is not resampled
        ends = np.cumsum(counts)
        before = np.concatenate([[0], np.cumsum(usable)])
        n_usable = before[ends] - before[ends - counts]
        chart = np.repeat(np.arange(len(vis)), counts)
        stride = np.maximum(1, n_usable // STATS_TEXELS)
        rank = before[1:] - 1 - before[(ends - counts)[chart]]       # index among its chart's usable probes
        pick = usable & (rank % stride[chart] == 0)
        has = n_usable > 0
        if not has.any():
            continue
        n_pick = np.bincount(chart[pick], minlength=len(vis))[has]
        fids = vis[has]
        pts = probe.points(rows[pick]) + scene.origin
        normals = np.repeat(np.array([local[fid].normal for fid in fids]).reshape(-1, 3), n_pick, axis=0)
        inc = incidence_angle(pts, normals, cam.exterior.position)
        gsd = ground_sampling_distance(pts, cam, normals=normals, incidence_deg=inc)
        starts = np.concatenate([[0], np.cumsum(n_pick)[:-1]])
        ok = np.isfinite(gsd)
        n_ok = np.add.reduceat(ok.astype(np.float64), starts)
        mean_inc = np.add.reduceat(inc, starts) / n_pick.astype(np.float64)
        mean_gsd = np.add.reduceat(np.where(ok, gsd, 0.0), starts) / np.maximum(n_ok, 1)
        mean_gsd[n_ok == 0] = np.nan
        cover = n_usable[has] / counts[has]
        pi = photo_index[photo.id]
        for fid, cov, mi, mg in zip(fids.tolist(), cover.tolist(), mean_inc.tolist(), mean_gsd.tolist()):
            score = photo_score(FacadeSample(pi, None, cov, mi, mg), settings.texel_size)
            if score > 0:
                per_chart[fid].append((score, pi, k))
    return _Candidates(seen, contested, per_chart)


def _plan(candidates: _Candidates, n_photos: int, keep: int, exclude: set[int] = frozenset()) -> list[np.ndarray]:
    """Per photo k, the charts it resamples: for each chart, its ``keep`` best photos by estimated
    score (ties by photo index, as _keep_best) and every other whose estimate is within RANK_MARGIN
    of the keep-th best (the estimate comes from probes, the kept samples from every texel).
    Uncontested charts: every photo that sees them. A chart's plan depends on its own candidates
    only, so chunks plan as the whole city."""
    plan = [[] for _ in range(n_photos)]
    for k, vis in enumerate(candidates.seen):
        if k not in exclude:
            plan[k].extend(vis[~candidates.contested[vis]].tolist())
    for fid, cands in enumerate(candidates.per_chart):
        if not candidates.contested[fid]:
            continue
        cands = sorted((c for c in cands if c[2] not in exclude), key=lambda c: (-c[0], c[1]))
        if len(cands) > keep:
            floor = cands[keep - 1][0] * (1.0 - RANK_MARGIN)
            cands = cands[:keep] + [c for c in cands[keep:] if c[0] >= floor]
        for _, _, k in cands:
            plan[k].append(fid)
    return [np.array(sorted(p), np.int64) for p in plan]


def _depth_box(camera, corners: np.ndarray) -> tuple[int, int, int, int] | None:
    """(x, y, w, h) pixels of the frame that the resample of these charts can read from the depth
    + id buffers: the box of their texture rectangles' projected edges (BOX_EDGE_POINTS a side;
    a rectangle's image lies within that of its edges), grown by BOX_MARGIN_PX and clipped to the
    frame. None (the whole frame) when a point is not projectable or the box is most of the frame.
    corners : (n, 5, 3) float64 world (visibility.facade_corners)."""

    cal = camera.calibration
    t = np.linspace(0.0, 1.0, BOX_EDGE_POINTS)[None, None, :, None]
    a = corners[:, :4, None, :]
    b = np.roll(corners[:, :4], -1, axis=1)[:, :, None, :]
    uv = project((a + t * (b - a)).reshape(-1, 3), camera)
    if not len(uv) or not np.isfinite(uv).all():
        return None
    x0, y0 = np.floor(uv.min(axis=0)).astype(np.int64) - BOX_MARGIN_PX
    x1, y1 = np.floor(uv.max(axis=0)).astype(np.int64) + BOX_MARGIN_PX + 1
    x0, y0 = max(int(x0), 0), max(int(y0), 0)
    x1, y1 = min(int(x1), cal.width), min(int(y1), cal.height)
    if x1 <= x0 or y1 <= y0:
        return 0, 0, 1, 1      # wholly off the frame: the resample reads no depth
    if (x1 - x0) * (y1 - y0) > BOX_MAX_SHARE * cal.width * cal.height:
        return None
    return x0, y0, x1 - x0, y1 - y0


def _skipped(photo, exc: Exception) -> dict:
    """{"photo", "file", "reason"} of a photo whose decode raised ``exc`` (a SceneError "<file>: <why>")."""
    file = str(photo.image) if isinstance(photo.image, Path) else photo.id
    reason = str(exc)
    return {"photo": photo.id, "file": file, "reason": reason[len(file) + 2:] if reason.startswith(file + ": ") else reason}


def _keep_best(kept: list[FacadeSample], sample: FacadeSample, settings: BakeSettings) -> None:
    """Add ``sample`` to one facade's ``kept`` samples, keeping only the max_photos_per_facade best
    by score (ties by photo index): memory is bounded by facades x that cap, however many photos
    the scene has, and photos beyond it add little (each texel is seen by the best few)."""
    sample.score = photo_score(sample, settings.texel_size)
    if sample.score <= 0:
        return
    kept.append(sample)
    kept.sort(key=lambda s: (-s.score, s.photo))
    del kept[settings.max_photos_per_facade:]


def _keep_sample(kept: list[FacadeSample], sample: FacadeSample, mask: np.ndarray, texel_size: float) -> None:
    """Add ``sample`` to one facade's ``kept`` samples (left in mosaic_facade's rank order) and drop
    every sample whose usable polygon texels all lie in those of higher-ranked samples: master +
    fill takes every texel from the highest-ranked sample that has it, so such a sample fills
    nothing, and the texture is the same without it."""
    sample.score = photo_score(sample, texel_size)
    if sample.score <= 0:       # mosaic_facade ranks only samples with a positive score
        return
    kept.append(sample)
    kept.sort(key=lambda s: (-s.score, s.photo))
    covered = np.zeros(mask.shape, bool)
    keep = []
    for s in kept:
        usable = (s.rgba[..., 3] == STATUS_USABLE) & mask
        if (usable & ~covered).any():
            keep.append(s)
            covered |= usable
    kept[:] = keep


def _usable(rgba: np.ndarray) -> np.ndarray:
    """(h, w) bool: alpha == STATUS_USABLE, of an (h, w, 4) uint8 texture. A contiguous one is
    tested a texel (4 bytes, alpha the most significant as little-endian) at a time, which
    takes half the time of comparing its strided alpha bytes."""
    if rgba.dtype == np.uint8 and rgba.shape[-1:] == (4,) and rgba.flags.c_contiguous and STATUS_USABLE == 255:
        return rgba.view("<u4")[..., 0] >= np.uint32(0xFF000000)
    return rgba[..., 3] == STATUS_USABLE


def _samples(photo_index: int, textures: dict[int, np.ndarray], masks: list, centres: list, facades: list,
             camera, origin: np.ndarray):
    """(facade id, FacadeSample) for every resampled facade of one photo that supplies a polygon
    texel, with its coverage and mean incidence / ground sampling distance.

    The means are taken over at most STATS_TEXELS usable texels per facade (evenly strided): the
    score needs means, not every texel. All facades' points go through the camera model at once."""
    picked, order = [], []
    for fid, rgba in textures.items():
        idx = np.flatnonzero(_usable(rgba) & masks[fid])
        n, n_mask = len(idx), int(np.count_nonzero(masks[fid]))
        if n == 0 or n_mask == 0:
            continue
        idx = idx[:: max(1, len(idx) // STATS_TEXELS)]
        picked.append(centres[fid][idx])
        order.append((fid, rgba, n / n_mask, len(idx)))
    if not order:
        return []
    pts = np.concatenate(picked) + origin
    normals = np.concatenate([np.broadcast_to(facades[fid].normal, (k, 3)) for fid, _, _, k in order])
    inc = incidence_angle(pts, normals, camera.exterior.position)
    gsd = ground_sampling_distance(pts, camera, normals=normals, incidence_deg=inc)
    starts = np.cumsum([0] + [k for *_, k in order])[:-1]
    counts = np.array([k for *_, k in order], np.float64)
    mean_inc = np.add.reduceat(inc, starts) / counts
    ok = np.isfinite(gsd)
    mean_gsd = np.add.reduceat(np.where(ok, gsd, 0.0), starts) / np.maximum(np.add.reduceat(ok.astype(np.float64), starts), 1)
    mean_gsd[np.add.reduceat(ok.astype(np.float64), starts) == 0] = np.nan
    return [(fid, FacadeSample(photo_index, rgba, cov, float(mi), float(mg)))
            for (fid, rgba, cov, _), mi, mg in zip(order, mean_inc, mean_gsd)]

