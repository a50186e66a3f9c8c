"""Scores a bake against the ground truth of a synthetic scene (fxtex.synth), with oracles that do
not use fxtex's renderer: visibility by ray casting (``Truth.visible``), true colours from the
truth textures (``Truth.sample_lowpass``).

Takes a BakeResult (fxtex.pipeline.bake) and the scene's ``Truth`` (load_truth); gives an
``Evaluation`` (``evaluate_bake``).

Figures, over a seeded random sample of polygon texels of every baked wall and roof:
- coverage: covered texels / texels that some photo can see (oracle: in frame, facing, incidence
  below the bake's max_incidence_deg, unhidden by any scene triangle);
- PSNR (dB) of covered texels against the true texture low-pass filtered to the photos'
  resolution (Gaussian, sigma = 0.5 x max(texel size, the facade's mean ground sampling distance));
- leak: share of covered texels whose luminance differs from the truth's by more than
  LEAK_LUMINANCE (they show another surface)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from ..camera import Camera, ExteriorOrientation, incidence_angle, project
from ..output.result import BakeResult
from ..stages.mosaic import NO_PHOTO
from .truth import Truth

#: luminance difference (of 1.0 = white) above which a covered texel counts as a leak
LEAK_LUMINANCE = 0.25
_LUMA = np.array([0.2126, 0.7152, 0.0722])


@dataclass
class Evaluation:
    texels: int = 0                 # sampled polygon texels (with a truth face)
    seeable: int = 0                # ... that some photo can see
    covered: int = 0                # ... that the bake covers
    covered_seeable: int = 0
    psnr_db: float = float("nan")
    leak_rate: float = float("nan")
    per_facade: dict[int, dict] = field(default_factory=dict)

    @property
    def coverage(self) -> float:
        return self.covered_seeable / self.seeable if self.seeable else float("nan")

    def summary(self) -> str:
        return (f"coverage {100 * self.coverage:.2f}% of {self.seeable} seeable texels, "
                f"PSNR {self.psnr_db:.2f} dB, leak {100 * self.leak_rate:.3f}% of {self.covered} covered")


def evaluate_bake(result: BakeResult, truth: Truth, texels_per_facade: int = 400, seed: int = 0,
                  facade_ids=None) -> Evaluation:
    """Evaluate ``result`` (from bake()) against ``truth`` (fxtex.synth.load_truth)."""
    rng = np.random.default_rng(seed)
    settings = result.settings
    ev = Evaluation()
    sq_err, n_err, leaks = 0.0, 0, 0
    facades = {f.id: f for f in result.facades}
    ids = sorted(result.textures) if facade_ids is None else facade_ids
    for fid in ids:
        fa = facades[fid]
        tex = result.textures[fid]
        rows, cols = np.nonzero(tex.mask)
        if rows.size == 0:
            continue
        pick = rng.choice(rows.size, size=min(texels_per_facade, rows.size), replace=False)
        rows, cols = rows[pick], cols[pick]
        pts = fa.texel_centres()[rows, cols]
        normals = np.broadcast_to(fa.normal, pts.shape)
        has_truth = truth.face_at(pts, normals) >= 0
        seeable = np.zeros(len(pts), bool)
        for c in truth.cameras:
            inc = incidence_angle(pts, fa.normal, c.position)
            cand = has_truth & (inc < settings.max_incidence_deg) & ~seeable
            if cand.any():
                idx = np.flatnonzero(cand)
                seeable[idx] = truth.visible(pts[idx], c.label, normals[idx])
        covered = (tex.source[rows, cols] != NO_PHOTO) & has_truth
        gsds = [g for (_, g) in (result.photo_means or {}).get(fid, {}).values() if np.isfinite(g)]
        sigma = 0.5 * max(fa.texel_size, float(np.mean(gsds)) if gsds else fa.texel_size)
        ref = truth.sample_lowpass(pts[covered], normals[covered], sigma)
        got = tex.rgba[rows[covered], cols[covered], :3].astype(np.float64)
        ok = np.isfinite(ref).all(axis=1)
        err = got[ok] - ref[ok]
        sq_err += float((err ** 2).sum())
        n_err += int(err.size)
        leak = np.abs((err @ _LUMA) / 255.0) > LEAK_LUMINANCE
        leaks += int(leak.sum())
        ev.texels += int(has_truth.sum())
        ev.seeable += int(seeable.sum())
        ev.covered += int(ok.sum())
        ev.covered_seeable += int((covered & seeable).sum())
        ev.per_facade[fid] = {"seeable": int(seeable.sum()), "covered_seeable": int((covered & seeable).sum()),
                              "covered": int(ok.sum()), "leaks": int(leak.sum()),
                              "rmse": float(np.sqrt((err ** 2).mean())) if err.size else float("nan")}
    if n_err:
        mse = sq_err / n_err
        ev.psnr_db = float(10 * np.log10(255.0 ** 2 / mse)) if mse > 0 else float("inf")
        ev.leak_rate = leaks / ev.covered
    return ev


# --------------------------------------------------------------------------------------------
# The measure: leaks behind unmodelled occluders (synthetic scenes with ground truth)
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LeakCount:
    """Leaks over one set of texels, for each bake compared (in the order given).

    texels : sampled texels in the set; covered[i] / leaks[i] : of them, covered by bake i, and
    covered with a luminance more than evaluate.LEAK_LUMINANCE from the truth's."""

    texels: int
    covered: tuple[int, ...]
    leaks: tuple[int, ...]

    def rate(self, i: int) -> float:
        return self.leaks[i] / self.covered[i] if self.covered[i] else float("nan")

    def reduction(self, i: int = 1, base: int = 0) -> float:
        """1 - rate(i) / rate(base): the share of the leak that bake i removes (NaN: no leak to remove)."""
        r0 = self.rate(base)
        return 1.0 - self.rate(i) / r0 if r0 > 0 else float("nan")


@dataclass(frozen=True)
class OccluderLeak:
    """behind : sampled polygon texels (with a truth face) behind an unmodelled occluder, i.e. whose
    ray to the reference bake's master photo of the facade is blocked by an occluder triangle of
    truth.json and by no building or ground triangle (Truth.visible with and without the occluders);
    seen : those of them that at least ``min_photos`` photos see (oracle with the occluders, incidence
    below max_incidence_deg): the texels a consensus can fix; seen_model : those that at least
    ``min_photos`` photos see when the occluders are ignored (what the building model alone says);
    model_unseen : those of seen_model that no photo sees (every ray to the wall crosses an occluder):
    no choice among the photos can give them the wall's colour."""

    behind: int
    seen: LeakCount
    seen_model: LeakCount
    model_unseen: LeakCount


def _segment_point_distance(start: np.ndarray, ends: np.ndarray, point: np.ndarray) -> np.ndarray:
    d = ends - start
    t = np.clip((d @ (point - start)) / np.maximum((d * d).sum(axis=1), 1e-300), 0.0, 1.0)
    return np.linalg.norm(start + t[:, None] * d - point, axis=1)


def _behind_occluders(reference, truth, stride: int):
    """The texels behind the scene's occluders, facade by facade: for each baked facade of
    ``reference`` (a BakeResult), the sampled polygon texels (every stride-th, row-major) whose ray
    to the facade's master photo crosses an occluder's bounding sphere and is blocked by an occluder
    and nothing else. Yields (facade id, rows, cols, P (n, 3) world points, n_seen, n_model, ref):
    the photos that see each point with the occluders and without them (incidence below
    max_incidence_deg), and the true colour low-passed as in evaluate_bake (sigma = 0.5 x max(texel
    size, the facade's mean GSD)). ``truth`` : fxtex.synth.load_truth of the scene."""
    model_only = Truth(truth.folder, dict(truth.data, occluders=[]))
    spheres = []
    for oc in truth.data.get("occluders", []):
        v = np.asarray(oc["vertices"], np.float64)
        c = v.mean(axis=0)
        spheres.append((c, float(np.linalg.norm(v - c, axis=1).max())))
    if not spheres:
        return
    max_inc = reference.settings.max_incidence_deg
    facades = {f.id: f for f in reference.facades}
    for fid in sorted(reference.textures):
        tex = reference.textures[fid]
        if tex.master < 0:
            continue
        fa = facades[fid]
        photo = reference.scene.photos[tex.master]
        centre = photo.camera.exterior.position
        rows, cols = np.nonzero(tex.mask)
        rows, cols = rows[::stride], cols[::stride]
        pts = fa.texel_centres()[rows, cols]
        # only rays that pass through an occluder's bounding sphere can be blocked by it
        near = np.zeros(len(pts), bool)
        for c, r in spheres:
            near |= _segment_point_distance(centre, pts, c) <= r
        idx = np.flatnonzero(near)
        if idx.size == 0:
            continue
        normals = np.broadcast_to(fa.normal, (idx.size, 3))
        behind = (model_only.visible(pts[idx], photo.id, normals) & ~truth.visible(pts[idx], photo.id, normals)
                  & (truth.face_at(pts[idx], normals) >= 0))
        idx = idx[behind]
        if idx.size == 0:
            continue
        P = pts[idx]
        normals = np.broadcast_to(fa.normal, P.shape)
        n_seen = np.zeros(len(P), np.int64)
        n_model = np.zeros(len(P), np.int64)
        for cam in truth.cameras:
            ok = incidence_angle(P, fa.normal, cam.position) < max_inc
            n_seen += truth.visible(P, cam.label, normals) & ok
            n_model += model_only.visible(P, cam.label, normals) & ok
        gsds = [g for (_, g) in reference.photo_means.get(fid, {}).values() if np.isfinite(g)]
        sigma = 0.5 * max(fa.texel_size, float(np.mean(gsds)) if gsds else fa.texel_size)
        yield fid, rows[idx], cols[idx], P, n_seen, n_model, truth.sample_lowpass(P, normals, sigma)


def _count_leaks(count: list, results: Sequence, fid: int, rows, cols, sel, ref) -> None:
    """Adds the texels ``sel`` of one facade to ``count`` = [texels, (covered per result), (leaks
    per result)]: a covered texel leaks where its luminance differs from the truth's ``ref`` by more
    than LEAK_LUMINANCE."""
    count[0] += int(sel.sum())
    r, c = rows[sel], cols[sel]
    for i, res in enumerate(results):
        t = res.textures[fid]
        cov = t.source[r, c] != NO_PHOTO
        err = t.rgba[r, c, :3][cov].astype(np.float64) - ref[sel][cov]
        count[1][i] += int(cov.sum())
        count[2][i] += int((np.abs(err @ _LUMA) / 255.0 > LEAK_LUMINANCE).sum())


def occluder_leak(reference, results: Sequence, truth, *, min_photos: int = 3, stride: int = 1) -> OccluderLeak:
    """Leak rates of ``results`` (BakeResults of one synthetic scene) behind its occluders.

    reference : the BakeResult whose master photos define "behind" (the plain bake); the set is the
    same for every result. truth : fxtex.synth.load_truth of the scene. stride : every stride-th
    polygon texel (row-major) of every baked facade is sampled. True colours: the truth low-passed as
    in evaluate_bake (sigma = 0.5 x max(texel size, the facade's mean GSD))."""

    counts = {k: [0, np.zeros(len(results), np.int64), np.zeros(len(results), np.int64)]
              for k in ("seen", "seen_model", "model_unseen")}
    behind_total = 0
    for fid, rows, cols, P, n_seen, n_model, ref in _behind_occluders(reference, truth, stride):
        behind_total += len(P)
        finite = np.isfinite(ref).all(axis=1)
        for key, sel in (("seen", n_seen >= min_photos), ("seen_model", n_model >= min_photos),
                         ("model_unseen", (n_model >= min_photos) & (n_seen == 0))):
            _count_leaks(counts[key], results, fid, rows, cols, sel & finite, ref)
    lc = {k: LeakCount(v[0], tuple(int(x) for x in v[1]), tuple(int(x) for x in v[2])) for k, v in counts.items()}
    return OccluderLeak(behind_total, lc["seen"], lc["seen_model"], lc["model_unseen"])


# --------------------------------------------------------------------------------------------
# Issue 15 point 3: leaks where few photos (or none) see the wall past an occluder
# --------------------------------------------------------------------------------------------
#: the sets of few_view_leak: (name, fewest, most photos that see the wall texel, occluders included)
FEW_VIEW_SETS = (("seen by none", 0, 0), ("seen by 1-2", 1, 2))


def few_view_leak(reference, results: Sequence, truth, *, stride: int = 1) -> dict[str, LeakCount]:
    """Leaks behind occluders where a consensus of 3+ photos cannot help: {set name: LeakCount}
    for the sets of FEW_VIEW_SETS, i.e. the texels behind an occluder (as in ``occluder_leak``:
    the ray to the reference bake's master photo of the facade crosses an occluder and nothing
    else) that no photo, or only one or two photos, see (oracle with the occluders, incidence below
    max_incidence_deg), while one or more photos would see them were there no occluders (what the
    bake's building model says). "seen by 1-2" is the issue's measure: the share of delivered
    (covered) texels there that show the tree (luminance more than LEAK_LUMINANCE from the truth's,
    low-passed as in evaluate_bake) instead of the wall that one or two photos do show; "seen by
    none" is where no choice of photo can show the wall (a hole is the honest answer). The sets are
    those of the reference, the same for every result."""
    counts = {name: [0, np.zeros(len(results), np.int64), np.zeros(len(results), np.int64)]
              for name, _, _ in FEW_VIEW_SETS}
    for fid, rows, cols, P, n_seen, n_model, ref in _behind_occluders(reference, truth, stride):
        for name, lo, hi in FEW_VIEW_SETS:
            sel = (n_seen >= lo) & (n_seen <= hi) & (n_model >= 1) & np.isfinite(ref).all(axis=1)
            _count_leaks(counts[name], results, fid, rows, cols, sel, ref)
    return {k: LeakCount(v[0], tuple(int(x) for x in v[1]), tuple(int(x) for x in v[2])) for k, v in counts.items()}


def pose_reprojection_errors(scene, truth: Truth, orientations=None) -> dict[str, float]:
    """Per photo: the mean pixel distance between the projections, through the true pose and
    through ``orientations[photo id]`` (an ExteriorOrientation; default the scene's published
    ones), of the model's vertices that the photo sees (``Truth.visible``: in frame, unhidden by
    any scene triangle, trees and cars included). Both through fxtex.camera (float64, the
    scene's calibration, distortion included). NaN for a photo that sees no vertex."""
    verts = np.unique(np.concatenate([b.vertices for b in scene.buildings]), axis=0)
    out: dict[str, float] = {}
    for photo in scene.photos:
        cam = truth.camera(photo.id)
        seen = truth.visible(verts, photo.id)
        if not seen.any():
            out[photo.id] = float("nan")
            continue
        ext = orientations[photo.id] if orientations is not None else photo.exterior
        true_uv = project(verts[seen], Camera(photo.calibration, ExteriorOrientation(cam.position, cam.rotation)))
        uv = project(verts[seen], Camera(photo.calibration, ext))
        out[photo.id] = float(np.nanmean(np.linalg.norm(uv - true_uv, axis=1)))
    return out


def error_median(errors: dict[str, float]) -> float:
    """Median over photos of pose_reprojection_errors (NaN photos left out), pixels."""
    v = np.array([x for x in errors.values() if np.isfinite(x)])
    return float(np.median(v)) if v.size else float("nan")


def error_p95(errors: dict[str, float]) -> float:
    """95th percentile over photos of pose_reprojection_errors (NaN photos left out), pixels."""
    v = np.array([x for x in errors.values() if np.isfinite(x)])
    return float(np.percentile(v, 95)) if v.size else float("nan")
