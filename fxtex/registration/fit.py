"""``register()``: refine every photo's exterior orientation against the building model (issue 12).

Model-to-image "moving edges", per photo, coarse to fine over a grey pyramid of the photo:
1. points every ``register_edge_spacing_px`` pixels along the model's creases and boundaries
   (edges.py), kept where the depth + facade-ID pass (stages/render.py, at 1/4 of the photo's
   size, at the published pose and again for the finest level if the pose moved) shows one of the
   edge's two facades on one side and nothing nearer on either side (hidden edges removed,
   silhouettes kept);
2. for each point the photo's grey profile along the projected edge normal gives the nearest
   gradient peak of the edge's polarity (image.py), a signed normal distance;
3. Gauss-Newton on the six parameters (position shift in metres, a small rotation vector in the
   camera frame composed with the current M) with an analytic Jacobian through the full camera
   model (distortion included), Tukey weights per point (trees, cars, windows, exposure
   differences) and, on the finest level, per model edge (a whole edge matched to a parallel
   line), re-matching every iteration.
Safety: a photo whose refinement does not converge, moves more than ``register_max_shift_m`` /
``register_max_rotation_deg``, matches too few edges or does not lower the per-edge cost keeps
its published orientation (kept=False, with the reason); one the fit would move by less than
MIN_MOVE_PX is confirmed: kept=True with refined == published and a zero correction. docs/design.md
"Registration" has the measurements behind the constants."""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Callable

import numpy as np

from ..camera import Calibration, Camera, ExteriorOrientation, _distortion_jacobian, distort, opk_from_rotation
from ..errors import SceneError
from ..gl.context import GLContext
from ..scene.model import Photo, Scene
from ..settings import BakeSettings
from ..stages.render import DepthIdRenderer, facade_mesh
from .edges import EdgePoints, ModelEdges, model_edges, sample_edges
from .image import edge_offsets, grey_pyramid
from .result import PhotoRegistration, RegistrationResult

log = logging.getLogger(__name__)

#: progress(stage, done, total, detail), as bake()'s
Progress = Callable[[str, int, int, str], None]

#: pyramid levels (level L: the photo reduced 2^L times); the fit starts on the coarsest
LEVELS = 3
#: search half-width along each edge normal, pixels of the level being fitted
SEARCH_RADIUS = 6
#: points per photo at most (the spacing grows to fit); 6 parameters need far fewer
MAX_POINTS = 1000
#: the depth + ID pass is rendered this many times smaller than the photo (visibility needs no
#: finer grid; it is the pass's cost per pixel, and its read-back, that matter)
RENDER_REDUCTION = 4
#: the visibility is rendered again for the finest level when the points moved more than this
#: (median, pixels) since it was rendered
REVISIT_PX = 2.0
#: side pixels looked at on either side of an edge point, pixels of the depth pass's grid
SIDE_OFFSET = 1.5
#: a surface this much nearer than the edge point (metres, plus 2 pixel footprints) hides it
HIDE_TOLERANCE_M = 0.3
#: gradient peaks: at least this many grey levels per pixel and this share of the profile's largest
MIN_GRADIENT = 3.0
PEAK_SHARE = 0.25
#: an edge's points take only peaks of the edge's polarity (image.edge_offsets), voted anew
#: every iteration (REVOTE) or once a level
POLARITY = True
REVOTE = True
#: Tukey's constant (times the robust sigma) and the sigma's floor, pixels of the level
TUKEY_C = 4.685
MIN_SIGMA = 0.5
#: edge-level weights (_edge_weights) on the levels up to EDGE_MAX_LEVEL: Tukey's constant
#: EDGE_C x the median edge offset, at least EDGE_C_MIN level pixels; then (POLISH) the finest
#: level once more with the constant fixed at POLISH_C
EDGE_WEIGHTS = True
EDGE_MAX_LEVEL = 0
EDGE_C = 3.0
EDGE_C_MIN = 0.65
POLISH = True
POLISH_C = 0.65
#: the fit has converged when the last step moved the points by less than this (median, pixels of level 0)
CONVERGED_PX = 0.02
#: ... on the coarser levels, pixels of the level (they only need to bring it within reach of the next)
CONVERGED_COARSE = 0.1
#: at least this many matched points (inliers) on the finest level
MIN_POINTS = 40
#: weak prior on the correction (it only fixes directions the edges leave free): one pixel of
#: residual at this shift / rotation
PRIOR_SHIFT_M = 5.0
PRIOR_ROTATION_RAD = np.radians(1.0)
#: the safety cost (_edge_cost): points within this normal distance (pixels) count, and
SAFETY_C_PX = 3.0
#: ... Tukey's constant for an edge's mean normal distance, pixels
SAFETY_EDGE_C_PX = 1.0
#: ... and the refinement is kept only when it lowers that cost by at least this share
MIN_GAIN = 0.0
#: ... and moves the model's edge points by at least this much (median, pixels)
MIN_MOVE_PX = 0.25


def register(scene: Scene, settings: BakeSettings | None = None, *, progress: Progress | None = None,
             gl: GLContext | None = None, load: Callable[[Photo], np.ndarray] | None = None) -> RegistrationResult:
    """Refined exterior orientations of every photo of ``scene`` (in scene order).

    settings : the register_* knobs (default scene.settings; ``register`` itself is for the callers
    that decide whether to fit, e.g. the farm, and is not looked at here). gl : the GL context (default the
    process's). load : decodes a photo ((h, w, 3) uint8; default Photo.load). A photo that cannot
    be read keeps its published orientation (kept=False, reason says why). Deterministic."""
    settings = settings or scene.settings
    progress = progress or (lambda *a: None)
    t0 = time.perf_counter()
    load = load or Photo.load
    facades = scene.facades
    edges = model_edges(scene.buildings, facades)
    gl = gl or GLContext.shared()
    mesh = facade_mesh(scene.buildings, facades, scene.origin)
    renderers: dict[tuple[int, int], DepthIdRenderer] = {}
    out = []
    try:
        for k, photo in enumerate(scene.photos):
            try:
                image = load(photo)
            except SceneError as exc:
                out.append(_refused(photo, f"photo could not be read: {exc}"))
            else:
                out.append(_register_photo(photo, image, edges, settings, gl, mesh, renderers, scene.origin))
            progress("register", k + 1, len(scene.photos), photo.id)
    finally:
        for r in renderers.values():
            r.release()
    knobs = {k: getattr(settings, k) for k in ("register_max_shift_m", "register_max_rotation_deg",
                                               "register_edge_spacing_px", "register_max_iterations")}
    return RegistrationResult(out, time.perf_counter() - t0, knobs)


def _refused(photo: Photo, reason: str, before: float = float("nan"), after: float = float("nan"),
             iterations: int = 0, refined: ExteriorOrientation | None = None) -> PhotoRegistration:
    """The published orientation kept; ``refined``: the fit's pose, reported as tried_*."""
    ext = photo.exterior
    tried = _corrections(ext, refined) if refined is not None else ((0.0,) * 3, (0.0,) * 3)
    return PhotoRegistration(photo.id, ext, ext, (0.0,) * 3, (0.0,) * 3, before, after, False, reason, iterations,
                             *tried)


def _corrections(a: ExteriorOrientation, b: ExteriorOrientation):
    d_pos = tuple(float(x) for x in b.position - a.position)
    oa, ob = opk_from_rotation(a.rotation), opk_from_rotation(b.rotation)
    d_ang = tuple(float((y - x + 180.0) % 360.0 - 180.0) for x, y in zip(oa, ob))
    return d_pos, d_ang


# ---------------------------------------------------------------------------------------------
# camera model with its Jacobian
# ---------------------------------------------------------------------------------------------
def rotation_vector_matrix(w: np.ndarray) -> np.ndarray:
    """Rodrigues: the rotation by |w| radians about w/|w| ((3,) float64)."""
    th = float(np.linalg.norm(w))
    K = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    if th < 1e-12:
        return np.eye(3) + K
    return np.eye(3) + np.sin(th) / th * K + (1 - np.cos(th)) / th ** 2 * (K @ K)


@lru_cache(maxsize=64)
def _foldback_r2(cal: Calibration) -> float:
    return cal.foldback_r2          # np.roots: ~1 ms, once per calibration and level


def project_jacobian(points: np.ndarray, cal: Calibration, C: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pixels (m, 2) of world ``points`` through (C, M) (as fxtex.camera.project) and their
    derivatives (m, 2, 6) with respect to (dC (metres, world), dw (radians)) of the pose
    C + dC, R(dw) M (dw: a rotation vector in the PATB camera frame). NaN where behind."""
    Xp = (points - C) @ M.T                                  # PATB
    Xc = Xp * np.array([1.0, -1.0, -1.0])                    # CV frame
    z = Xc[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        iz = np.where(z > 0, 1.0 / z, np.nan)
    x, y = Xc[:, 0] * iz, Xc[:, 1] * iz
    xd, yd = distort(x, y, cal)
    u = 0.5 * cal.width + cal.cx + xd * (cal.f + cal.b1) + yd * cal.b2
    v = 0.5 * cal.height + cal.cy + yd * cal.f
    # dXp/d(dC) = -M ; dXp/d(dw) = -[Xp]x
    m = len(points)
    dXp = np.empty((m, 3, 6))
    dXp[:, :, :3] = -M[None]
    dXp[:, 0, 3:] = np.stack([np.zeros(m), Xp[:, 2], -Xp[:, 1]], axis=1)
    dXp[:, 1, 3:] = np.stack([-Xp[:, 2], np.zeros(m), Xp[:, 0]], axis=1)
    dXp[:, 2, 3:] = np.stack([Xp[:, 1], -Xp[:, 0], np.zeros(m)], axis=1)
    dXc = dXp * np.array([1.0, -1.0, -1.0])[None, :, None]
    dx = (dXc[:, 0] - x[:, None] * dXc[:, 2]) * iz[:, None]
    dy = (dXc[:, 1] - y[:, None] * dXc[:, 2]) * iz[:, None]
    j11, j12, j21, j22 = _distortion_jacobian(x, y, cal)
    dxd = j11[:, None] * dx + j12[:, None] * dy
    dyd = j21[:, None] * dx + j22[:, None] * dy
    J = np.stack([(cal.f + cal.b1) * dxd + cal.b2 * dyd, cal.f * dyd], axis=1)
    uv = np.stack([u, v], axis=1)
    r2 = x * x + y * y
    bad = ~(z > 0) | ~(r2 < _foldback_r2(cal))
    uv[bad] = np.nan
    return uv, J


def image_normals(J: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """Unit image normals (m, 2) of the projected edges from project_jacobian's J: the image
    tangent is d(uv)/dP . direction = -d(uv)/dC . direction, turned 90 degrees."""
    t = -np.einsum("mkp,mp->mk", J[:, :, :3], direction)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    return np.stack([-t[:, 1], t[:, 0]], axis=1)


def reduced_calibration(cal: Calibration, s: int) -> Calibration:
    """The calibration whose pixel (u, v) is the photo's (u, v) / s (pixel centres kept at
    half-integers), on a frame of ceil(w / s) x ceil(h / s)."""
    w, h = -(-cal.width // s), -(-cal.height // s)
    return replace(cal, width=w, height=h, f=cal.f / s, b1=cal.b1 / s, b2=cal.b2 / s,
                   cx=cal.cx / s + 0.5 * (cal.width / s - w), cy=cal.cy / s + 0.5 * (cal.height / s - h))


# ---------------------------------------------------------------------------------------------
# one photo
# ---------------------------------------------------------------------------------------------
@dataclass
class _Level:
    img: np.ndarray
    scale: int


def _visible(pts: EdgePoints, cal: Calibration, C: np.ndarray, M: np.ndarray, gl, mesh, renderers, origin) -> np.ndarray:
    """(m,) bool: edge points the depth + ID pass at (C, M) shows unhidden (see the module doc)."""
    s = RENDER_REDUCTION
    rcal = reduced_calibration(cal, s)
    key = (rcal.width, rcal.height)
    if key not in renderers:
        renderers[key] = DepthIdRenderer(gl, mesh)
    rend = renderers[key]
    rend.render(Camera(rcal, ExteriorOrientation(C, M)), origin)
    ids, dist = rend.read()
    uv, J = project_jacobian(pts.points, rcal, C, M)
    nrm = image_normals(J, pts.direction)
    rng = np.linalg.norm(pts.points - C, axis=1)
    tol = HIDE_TOLERANCE_M + 2.0 * rng / rcal.f
    ok = np.isfinite(uv).all(axis=1)
    shows = np.zeros(len(uv), bool)
    h, w = ids.shape
    for sign in (1.0, -1.0):
        q = uv + sign * SIDE_OFFSET * nrm
        with np.errstate(invalid="ignore"):
            col = np.floor(q[:, 0]).astype(np.int64, casting="unsafe")
            row = np.floor(q[:, 1]).astype(np.int64, casting="unsafe")
        inside = ok & (col >= 0) & (row >= 0) & (col < w) & (row < h)
        col, row = np.where(inside, col, 0), np.where(inside, row, 0)
        fid = ids[row, col].astype(np.int64) - 1
        d = dist[row, col].astype(np.float64)
        own = (fid == pts.facades[:, 0]) | ((fid == pts.facades[:, 1]) & (pts.facades[:, 1] >= 0))
        nearer = (d > 0) & (d < rng - tol) & ~own
        ok &= inside & ~nearer
        shows |= own
    return ok & shows


def _visible_points(edges: ModelEdges, settings: BakeSettings, cal: Calibration, C, M, gl, mesh, renderers, origin) -> EdgePoints:
    """Edge points every register_edge_spacing_px pixels at (C, M), those visible there."""
    pts = sample_edges(edges, Camera(cal, ExteriorOrientation(C, M)), settings.register_edge_spacing_px, MAX_POINTS)
    return pts.subset(_visible(pts, cal, C, M, gl, mesh, renderers, origin)) if len(pts) else pts


def _match(level: _Level, pts: EdgePoints, cal: Calibration, C, M, polarity: np.ndarray | None = None):
    """Normal distances at (C, M): (residual (m,) pixels of level 0, NaN unmatched; Jacobian rows
    (m, 6) of the residual; polarity (m,) of each point's edge, as given or voted here)."""
    uv, J = project_jacobian(pts.points, cal, C, M)
    nrm = image_normals(J, pts.direction)
    s = level.scale
    off, _, polarity = edge_offsets(level.img, uv / s, nrm, SEARCH_RADIUS, min_gradient=MIN_GRADIENT,
                                    peak_share=PEAK_SHARE, groups=pts.edge if POLARITY else None, polarity=polarity)
    # the point should move by +off along the normal: residual = n . (uv - edge) = -off
    res = -off * s
    Jn = np.einsum("mk,mkp->mp", nrm, J)
    return res, Jn, polarity


def _tukey_weights(res: np.ndarray, sigma_floor: float) -> tuple[np.ndarray, float]:
    ok = np.isfinite(res)
    r = np.where(ok, res, 0.0)
    if ok.sum() < 6:
        return np.zeros_like(r), float("nan")
    med = np.median(r[ok])
    sigma = max(1.4826 * float(np.median(np.abs(r[ok] - med))), sigma_floor)
    c = TUKEY_C * sigma
    w = np.where(ok & (np.abs(r) < c), (1 - (r / c) ** 2) ** 2, 0.0)
    return w, sigma


def _edge_weights(res: np.ndarray, w: np.ndarray, edge: np.ndarray, s: int, adaptive: bool = True) -> np.ndarray:
    """(m,) Tukey weights of each point's model edge by the edge's mean residual: an edge whose
    every point sits at one offset from the image line (a coping band as bright as the wall below
    it: the image's edge is the band's inner side, 1-2 px inside the roof) is a wrong match as a
    whole, yet its points agree, so the per-point weights keep it and it pulls the pose. The
    constant is EDGE_C x the median edge offset, at least EDGE_C_MIN level pixels: far from the
    solution every edge is off and none is singled out."""
    r = np.where(w > 0, res, 0.0)
    sw = np.bincount(edge, weights=w)
    mean = np.bincount(edge, weights=w * r) / np.maximum(sw, 1e-12)
    have = sw > 0
    if not have.any():
        return np.ones_like(w)
    c = max(EDGE_C * float(np.median(np.abs(mean[have]))), EDGE_C_MIN * s) if adaptive else POLISH_C * s
    we = np.where(np.abs(mean) < c, (1 - (mean / c) ** 2) ** 2, 0.0)
    return we[edge]


def _edge_cost(res: np.ndarray, edge: np.ndarray) -> float:
    """The safety cost, per model edge: Tukey's rho (constant SAFETY_EDGE_C_PX) of the mean normal
    distance of the edge's points within SAFETY_C_PX, weighted by its points; an edge with fewer
    than 3 such points costs the most. Per edge, not per point: a pose that moves every edge by
    half a pixel to put a few wrong edges (copings) nearer their image lines must cost more than
    the pose that fits the many right ones exactly, which per-point costs do not see (their
    rho barely grows over half a pixel)."""
    ok = np.isfinite(res) & (np.abs(np.nan_to_num(res)) < SAFETY_C_PX)
    r = np.where(ok, res, 0.0)
    n = np.bincount(edge, weights=ok.astype(np.float64))
    total = np.bincount(edge).astype(np.float64)
    mean = np.bincount(edge, weights=r) / np.maximum(n, 1)
    c = SAFETY_EDGE_C_PX
    rho = np.where((n >= 3) & (np.abs(mean) < c), 1 - (1 - (np.minimum(np.abs(mean), c) / c) ** 2) ** 3, 1.0)
    return float((rho * total).sum() / max(total.sum(), 1.0))


def _register_photo(photo: Photo, image: np.ndarray, edges: ModelEdges, settings: BakeSettings, gl, mesh,
                    renderers, origin) -> PhotoRegistration:
    cal = photo.calibration
    ext0 = photo.exterior
    C0, M0 = ext0.position.copy(), ext0.rotation.copy()
    pyr = grey_pyramid(image, LEVELS)
    C, M = C0.copy(), M0.copy()
    prior = np.r_[np.full(3, 1.0 / PRIOR_SHIFT_M), np.full(3, 1.0 / PRIOR_ROTATION_RAD)]
    iterations = 0
    converged = False
    # points on the finest level's spacing, visible at the published pose; coarser levels take
    # every 2^L-th (the spacing in their own pixels stays the same)
    pts_all = _visible_points(edges, settings, cal, C, M, gl, mesh, renderers, origin)
    uv_seen = project_jacobian(pts_all.points, cal, C, M)[0]
    polarity = None
    # the finest level twice: the second pass ("polish") with the edge weights' constant fixed
    # at POLISH_C, once the pose is near enough for the wrong edges to stand out
    stages = [(L, False) for L in range(LEVELS - 1, -1, -1)] + ([(0, True)] if POLISH else [])
    for L, polish in stages:
        s = 2 ** L
        level = _Level(pyr[L], s)
        if L == 0 and not polish:
            moved = np.nanmedian(np.linalg.norm(project_jacobian(pts_all.points, cal, C, M)[0] - uv_seen, axis=1))
            if moved > REVISIT_PX:       # visibility of the finest level at the pose reached
                pts_all = _visible_points(edges, settings, cal, C, M, gl, mesh, renderers, origin)
        pts = pts_all.subset(slice(None, None, s))
        if len(pts) < MIN_POINTS:
            return _refused(photo, f"too few model edges in view ({len(pts_all)} points)")
        converged = False
        polarity = None
        tol = CONVERGED_PX if L == 0 else CONVERGED_COARSE * s
        for _ in range(settings.register_max_iterations):
            iterations += 1
            res, Jn, polarity = _match(level, pts, cal, C, M, None if REVOTE else polarity)
            w, sigma = _tukey_weights(res, MIN_SIGMA * s)
            if EDGE_WEIGHTS and L <= EDGE_MAX_LEVEL:
                w = w * _edge_weights(res, w, pts.edge, s, adaptive=not polish)
            if (w > 0).sum() < MIN_POINTS:
                break
            r = np.where(w > 0, res, 0.0)
            # total correction so far, for the prior (position in metres, rotation vector)
            dC = C - C0
            dw = _rotation_vector(M @ M0.T)
            A = (Jn * w[:, None]).T @ Jn + np.diag(prior ** 2)
            b = (Jn * w[:, None]).T @ r + prior ** 2 * np.r_[dC, dw]
            try:
                step = -np.linalg.solve(A, b)
            except np.linalg.LinAlgError:
                break
            move = np.abs(Jn @ step)
            med_move = float(np.median(move[w > 0]))
            # a step that would jump past the search window is cut back
            lim = 0.5 * SEARCH_RADIUS * s
            if med_move > lim:
                step *= lim / med_move
            C = C + step[:3]
            M = rotation_vector_matrix(step[3:]) @ M
            if med_move < tol:
                converged = True
                break
    refined = ExteriorOrientation(C, _orthonormal(M))
    # safety: the same points (visible at the refined pose) on the full-resolution photo
    level0 = _Level(pyr[0], 1)
    res_after, _, _ = _match(level0, pts, cal, C, M, polarity)
    res_before, _, _ = _match(level0, pts, cal, C0, M0, polarity)
    cost_after, cost_before = _edge_cost(res_after, pts.edge), _edge_cost(res_before, pts.edge)
    log.debug("%s cost %.4f -> %.4f", photo.id, cost_before, cost_after)
    before = _median_abs(res_before)
    after = _median_abs(res_after)
    shift = float(np.linalg.norm(C - C0))
    angle = float(np.degrees(np.linalg.norm(_rotation_vector(M @ M0.T))))
    if not converged:
        return _refused(photo, "did not converge", before, after, iterations, refined)
    if shift > settings.register_max_shift_m:
        return _refused(photo, f"correction {shift:.2f} m over the cap {settings.register_max_shift_m:g} m",
                        before, after, iterations, refined)
    if angle > settings.register_max_rotation_deg:
        return _refused(photo, f"correction {angle:.3f} deg over the cap {settings.register_max_rotation_deg:g} deg",
                        before, after, iterations, refined)
    move = float(np.nanmedian(np.linalg.norm(project_jacobian(pts.points, cal, C, M)[0]
                                             - project_jacobian(pts.points, cal, C0, M0)[0], axis=1)))
    if move < MIN_MOVE_PX:
        # confirmed: an exact orientation moves by the fit's own bias (measured <= 0.17 px on the
        # synthetic cities), so a correction that small is not told apart from it, and not
        # needed. Kept, with a zero correction: not a refusal (no warning); tried_* has the move.
        tried = _corrections(ext0, refined)
        return PhotoRegistration(photo.id, ext0, ext0, (0.0,) * 3, (0.0,) * 3, before, before, True, "", iterations,
                                 *tried)
    if not cost_after < (1.0 - MIN_GAIN) * cost_before:
        return _refused(photo, f"no lower cost ({cost_before:.3f} -> {cost_after:.3f})", before, after, iterations, refined)
    d_pos, d_ang = _corrections(ext0, refined)
    return PhotoRegistration(photo.id, ext0, refined, d_pos, d_ang, before, after, True, "", iterations, d_pos, d_ang)


def _median_abs(res: np.ndarray) -> float:
    ok = np.isfinite(res)
    return float(np.median(np.abs(res[ok]))) if ok.any() else float("nan")


def _rotation_vector(R: np.ndarray) -> np.ndarray:
    """Inverse Rodrigues for small and moderate angles (< 180 degrees)."""
    c = np.clip((np.trace(R) - 1) / 2, -1.0, 1.0)
    th = np.arccos(c)
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if th < 1e-9:
        return 0.5 * v
    return th / (2 * np.sin(th)) * v


def _orthonormal(M: np.ndarray) -> np.ndarray:
    u, _, vt = np.linalg.svd(M)
    return u @ vt
