"""The synthetic photographer: camera placement, a GL pinhole render and OpenCV's lens distortion.

Takes the spec, the city and the textured triangles to draw; gives the cameras (``_make_cameras``:
true pose, written pose with optional noise, per-photo gain), the calibration dict
(``_calibration``), the OpenCV intrinsics of conventions.md §5 (``_cv_intrinsics``, which
``Truth.project`` uses too) and one JPEG per camera (``_photograph``).

How the photographer stays independent of fxtex.camera
------------------------------------------------------
The photos are the ground truth *for* fxtex's camera model (fxtex/camera.py and its GLSL twin
shaders/include/camera.glsl), so this package imports neither and shares none of their code:

- Orientations are built from a perspective centre C and a look-at target: the rows of R_cv are
  the camera's x (right), y (down) and z (forward) axes in world; ``M = FLIP @ R_cv``; omega, phi,
  kappa come from M with the atan2 formulas of conventions.md §1 (``_opk_from_m``, own code).
- GL renders an *undistorted pinhole* view with its own program ``shaders/synth_photo.glsl``, whose
  only input is a 4x4 matrix built here in numpy from R_cv, C and a pinhole K
  (``_gl_view_projection``); there is no lens model on the GPU.
- The lens is applied by OpenCV alone (conventions.md §5 mapping: ``K = [[f + B1, 0, w/2 + cx - 0.5],
  [0, f, h/2 + cy - 0.5], [0, 0, 1]]``, ``dist = [K1, K2, P2, P1, K3]``): for every distorted pixel
  centre of a 2x supersampled photo, ``cv2.undistortPoints`` gives the undistorted ray, ``cv2.remap``
  samples the pinhole render there, and ``cv2.resize(INTER_AREA)`` averages each 2x2 block.
- ``Truth.project`` is ``cv2.projectPoints`` with the same mapping (+0.5 px to Metashape pixels)
  and ``Truth.visible`` a numpy Moller-Trumbore ray cast against every triangle of the scene
  (buildings, ground, occluders): no fxtex renderer takes part.
Hence B2 = K4 = P3 = P4 = 0 always (OpenCV cannot express them)."""
from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import FxtexError
from ..gl.context import GLContext
from .city import _City
from .spec import DIRECTION_AZIMUTH_DEG, FLIP, SynthSpec, _cv2, _rng
from .textures import _to_u8

log = logging.getLogger(__name__)

#: GL clip planes of the pinhole render, metres from the camera.
GL_NEAR_M, GL_FAR_M = 10.0, 20000.0
#: extra pinhole-render pixels around the undistorted footprint of the photo (bilinear support).
PINHOLE_MARGIN_PX = 3
#: cv2.undistortPoints iteration (it runs a fixed 5 iterations otherwise: too few at the corners).
UNDISTORT_ITERATIONS, UNDISTORT_EPS_PX = 100, 1e-10
#: the undistortion map must reproduce every distorted pixel centre this well (pixels).
UNDISTORT_CHECK_PX = 1e-4
#: clear colour (RGB, 0..1) of the pinhole render where nothing is drawn.
SKY_RGB = (0.62, 0.72, 0.86)


# --------------------------------------------------------------------------------------------
# Cameras
# --------------------------------------------------------------------------------------------
@dataclass
class _Cam:
    label: str
    position: np.ndarray          # (3,) true C
    rotation_cv: np.ndarray       # (3, 3) true R_cv (rows: camera x right, y down, z forward in world)
    written_position: np.ndarray
    written_rotation: np.ndarray  # M written to exterior.txt
    gain: np.ndarray              # (3,) per-channel gain applied to the photo

    @property
    def rotation(self) -> np.ndarray:
        return FLIP @ self.rotation_cv


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _opk_from_m(M: np.ndarray) -> tuple[float, float, float]:
    """conventions.md §1: omega = atan2(-M[2,1], M[2,2]), phi = asin(M[2,0]), kappa = atan2(-M[1,0], M[0,0]) (degrees)."""
    return (math.degrees(math.atan2(-M[2, 1], M[2, 2])), math.degrees(math.asin(max(-1.0, min(1.0, M[2, 0])))),
            math.degrees(math.atan2(-M[1, 0], M[0, 0])))


def _m_from_opk(o: float, p: float, k: float) -> np.ndarray:
    return (_rx(math.radians(o)) @ _ry(math.radians(p)) @ _rz(math.radians(k))).T


def _look_at(C: np.ndarray, target: np.ndarray, roll_deg: float) -> np.ndarray:
    """R_cv whose rows are camera x (right), y (down), z (forward) in world."""
    z = target - C
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    r = math.radians(roll_deg)
    x, y = math.cos(r) * x + math.sin(r) * y, -math.sin(r) * x + math.cos(r) * y
    return np.stack([x, y, z])


def _make_cameras(spec: SynthSpec, city: _City) -> list[_Cam]:
    rng = _rng(spec.seed, 2)
    noise = _rng(spec.seed, 6)
    rng_m = spec.gsd_m * spec.focal
    k = spec.photos_per_direction
    cams = []
    for d in spec.directions:
        for j in range(k):
            lateral = (j - (k - 1) / 2) * (0.6 * city.radius / max(k - 1, 1)) if k > 1 else 0.0
            along = (0.15 * city.radius) * (1 if j % 2 else -1) if k > 1 else 0.0
            az = math.radians(DIRECTION_AZIMUTH_DEG[d] + rng.uniform(-4.0, 4.0))
            tilt = math.radians(spec.off_nadir_deg + rng.uniform(-3.0, 3.0))
            roll = rng.uniform(-1.5, 1.5)
            dh = np.array([math.sin(az), math.cos(az), 0.0])
            right = np.array([math.cos(az), -math.sin(az), 0.0])
            target = city.centre + lateral * right + along * dh
            C = target - rng_m * math.sin(tilt) * dh + np.array([0.0, 0.0, rng_m * math.cos(tilt)])
            C = np.round(C, 4)  # written exactly by the 10-decimal position fields
            R_cv = _look_at(C, target, roll)
            M = FLIP @ R_cv
            Cw = np.round(C + noise.normal(0.0, 1.0, 3) * spec.position_noise_m, 4)
            if spec.angle_noise_deg > 0:
                o, p, kk = np.array(_opk_from_m(M)) + noise.normal(0.0, spec.angle_noise_deg, 3)
                Mw = _m_from_opk(o, p, kk)
            else:
                noise.normal(0.0, 1.0, 3)
                Mw = M.copy()
            gain = np.clip(1.0 + noise.normal(0.0, 1.0, 3) * spec.gain_jitter, 0.5, 1.5)
            cams.append(_Cam(f"OBL_{d}{j + 1:02d}", C, R_cv, Cw, Mw, gain))
    return cams


def _calibration(spec: SynthSpec) -> dict:
    return dict(width=spec.width, height=spec.height, f=spec.focal, cx=spec.cx, cy=spec.cy, b1=spec.b1, b2=0.0,
                k1=spec.k1, k2=spec.k2, k3=spec.k3, k4=0.0, p1=spec.p1, p2=spec.p2, p3=0.0, p4=0.0)


def _cv_intrinsics(cal: dict):
    """conventions.md §5: OpenCV K and dist (k1, k2, p1_cv = P2, p2_cv = P1, k3)."""
    K = np.array([[cal["f"] + cal["b1"], 0.0, cal["width"] / 2 + cal["cx"] - 0.5],
                  [0.0, cal["f"], cal["height"] / 2 + cal["cy"] - 0.5], [0.0, 0.0, 1.0]])
    if cal.get("b2", 0.0) or cal.get("k4", 0.0) or cal.get("p3", 0.0) or cal.get("p4", 0.0):
        raise FxtexError("B2, K4, P3, P4 have no OpenCV equivalent; the synthetic camera keeps them 0")
    dist = np.array([cal["k1"], cal["k2"], cal["p2"], cal["p1"], cal["k3"]])
    return K, dist


# --------------------------------------------------------------------------------------------
# The photographer: GL pinhole render + OpenCV distortion
# --------------------------------------------------------------------------------------------
@dataclass
class _Pinhole:
    fp: float
    cxp: float
    cyp: float
    size: tuple[int, int]
    map_x: np.ndarray   # (S h, S w) float32 pinhole-render column of each supersampled photo pixel
    map_y: np.ndarray


def _undistortion_map(spec: SynthSpec, cal: dict) -> _Pinhole:
    """For every pixel centre of the S-times supersampled distorted photo, its place in the pinhole render."""
    cv2 = _cv2()
    S = spec.supersample
    K, dist = _cv_intrinsics(cal)
    W, H = cal["width"], cal["height"]
    # OpenCV pixel coordinates (centre of the top-left photo pixel at 0, 0) of the sub-pixel centres
    us = (np.arange(S * W) + 0.5) / S - 0.5
    vs = (np.arange(S * H) + 0.5) / S - 0.5
    uu, vv = np.meshgrid(us, vs)
    pts = np.stack([uu.ravel(), vv.ravel()], axis=1).reshape(-1, 1, 2)
    crit = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, UNDISTORT_ITERATIONS, UNDISTORT_EPS_PX)
    if hasattr(cv2, "undistortPointsIter"):
        xy = cv2.undistortPointsIter(pts, K, dist, None, None, crit)
    else:
        xy = cv2.undistortPoints(pts, K, dist, None, None, None, crit)
    xy = xy.reshape(-1, 2)
    # check: re-distorting the rays must give the pixel centres back (a sparse subset)
    sub = np.arange(0, len(xy), max(len(xy) // 20000, 1))
    obj = np.column_stack([xy[sub], np.ones(len(sub))])
    back, _ = cv2.projectPoints(obj, np.zeros(3), np.zeros(3), K, dist)
    err = float(np.max(np.abs(back.reshape(-1, 2) - pts.reshape(-1, 2)[sub])))
    if not err < UNDISTORT_CHECK_PX:
        raise FxtexError(f"cv2.undistortPoints did not converge (max {err:.3g} px): distortion too strong for the frame")
    fp = S * cal["f"]
    xmin, ymin = xy.min(axis=0)
    xmax, ymax = xy.max(axis=0)
    cxp = -xmin * fp + PINHOLE_MARGIN_PX
    cyp = -ymin * fp + PINHOLE_MARGIN_PX
    size = (int(math.ceil((xmax - xmin) * fp)) + 2 * PINHOLE_MARGIN_PX + 1, int(math.ceil((ymax - ymin) * fp)) + 2 * PINHOLE_MARGIN_PX + 1)
    map_x = (xy[:, 0] * fp + cxp).reshape(S * H, S * W).astype(np.float32)
    map_y = (xy[:, 1] * fp + cyp).reshape(S * H, S * W).astype(np.float32)
    log.debug("pinhole render %s px, undistortion check %.2g px", size, err)
    return _Pinhole(fp, cxp, cyp, size, map_x, map_y)


def _gl_view_projection(R_cv: np.ndarray, C: np.ndarray, origin: np.ndarray, ph: _Pinhole) -> np.ndarray:
    """4x4 float64 clip <- local (world - origin) for the pinhole render.

    Eye frame = GL's (x right, y up, z backward) = FLIP @ R_cv. Window x = fp X/Z + cxp + 0.5, so a
    render pixel's centre sits at OpenCV column fp X/Z + cxp; y is mirrored so that the image read
    back and flipped upside down has row fp Y/Z + cyp."""
    Wp, Hp = ph.size
    E = FLIP @ R_cv
    view = np.eye(4)
    view[:3, :3] = E
    view[:3, 3] = -E @ (C - origin)
    n, f = GL_NEAR_M, GL_FAR_M
    proj = np.zeros((4, 4))
    proj[0, 0] = 2 * ph.fp / Wp
    proj[0, 2] = -(2 * (ph.cxp + 0.5) / Wp - 1)
    proj[1, 1] = 2 * ph.fp / Hp
    proj[1, 2] = -(1 - 2 * (ph.cyp + 0.5) / Hp)
    proj[2, 2] = -(f + n) / (f - n)
    proj[2, 3] = -2 * f * n / (f - n)
    proj[3, 2] = -1.0
    return proj @ view


@dataclass
class _DrawItem:
    vertices: np.ndarray   # (3k, 5) float32: local xyz, u, t
    texture: str           # key into the texture dict
    ground: bool = False


def _textured_triangles(P: np.ndarray, tris: np.ndarray, uv: np.ndarray, origin: np.ndarray) -> np.ndarray:
    loc = (P - origin)[tris.ravel()]
    return np.column_stack([loc, uv[tris.ravel()]]).astype(np.float32)


def _photograph(spec: SynthSpec, cal: dict, cams: list[_Cam], items: list[_DrawItem], textures: dict, origin: np.ndarray,
                repeat: set[str], images_dir: Path) -> None:
    """Render, distort and write one JPEG per camera."""
    cv2 = _cv2()
    t0 = time.perf_counter()
    ph = _undistortion_map(spec, cal)
    log.info("undistortion map %dx%d -> pinhole %dx%d (%.1f s)", ph.map_x.shape[1], ph.map_x.shape[0], *ph.size, time.perf_counter() - t0)
    gl = GLContext.shared()
    ctx = gl.ctx
    prog = gl.program("synth_photo")
    previous_fbo = ctx.fbo   # bound again before ours is released (moderngl rebinds ctx.fbo after creating one)
    made = []
    try:
        gltex = {}
        for key, img in textures.items():
            tex = ctx.texture((img.shape[1], img.shape[0]), 3, np.ascontiguousarray(img).tobytes(), alignment=1)
            made.append(tex)
            tex.build_mipmaps()
            tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
            tex.anisotropy = 16.0
            tex.repeat_x = tex.repeat_y = key in repeat
            gltex[key] = tex
        ground = [it for it in items if it.ground]
        solid = sorted((it for it in items if not it.ground), key=lambda it: it.texture)
        ordered = ground + solid
        data = np.concatenate([it.vertices for it in ordered])
        ranges, first = [], 0
        for it in ordered:
            ranges.append((first, len(it.vertices), gltex[it.texture], it.ground))
            first += len(it.vertices)
        vbo = ctx.buffer(data.tobytes())
        made.append(vbo)
        vao = ctx.vertex_array(prog, [(vbo, "3f 2f", "in_pos", "in_uv")])
        made.append(vao)
        colour = ctx.renderbuffer(ph.size, 4)
        made.append(colour)
        depth = ctx.depth_renderbuffer(ph.size)
        made.append(depth)
        fbo = ctx.framebuffer([colour], depth)
        made.append(fbo)
        sampler = prog.get("synth_texture", None)
        if sampler is not None:
            sampler.value = 0
        S = spec.supersample
        for cam in cams:
            t1 = time.perf_counter()
            mvp = _gl_view_projection(cam.rotation_cv, cam.position, origin, ph)
            prog["synth_mvp"].write(mvp.T.astype("f4").tobytes())
            fbo.use()
            ctx.viewport = (0, 0, *ph.size)
            fbo.clear(*SKY_RGB, 1.0, depth=1.0)
            ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE)
            for first, count, tex, is_ground in ranges:
                if is_ground:
                    tex.use(location=0)
                    vao.render(ctx.TRIANGLES, vertices=count, first=first)
            ctx.enable(ctx.DEPTH_TEST)
            for first, count, tex, is_ground in ranges:
                if not is_ground:
                    tex.use(location=0)
                    vao.render(ctx.TRIANGLES, vertices=count, first=first)
            ctx.disable(ctx.DEPTH_TEST)
            gl.check("synth photo render")
            raw = np.frombuffer(fbo.read(components=3, alignment=1), dtype=np.uint8).reshape(ph.size[1], ph.size[0], 3)
            pin = np.ascontiguousarray(raw[::-1])
            big = cv2.remap(pin, ph.map_x, ph.map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
            photo = cv2.resize(big, (spec.width, spec.height), interpolation=cv2.INTER_AREA) if S > 1 else big
            if np.any(cam.gain != 1.0):
                photo = _to_u8(photo.astype(np.float32) * cam.gain.astype(np.float32))
            ok, buf = cv2.imencode(".jpg", cv2.cvtColor(photo, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, spec.jpeg_quality])
            if not ok:
                raise FxtexError(f"JPEG encoding failed for {cam.label}")
            (images_dir / f"{cam.label}.jpg").write_bytes(buf.tobytes())
            log.info("photo %s (%.1f s)", cam.label, time.perf_counter() - t1)
    finally:
        ctx.disable(ctx.DEPTH_TEST)
        if previous_fbo is not None:
            previous_fbo.use()
        for obj in reversed(made):
            obj.release()
