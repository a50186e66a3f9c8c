"""The frame camera model of Agisoft Metashape, float64 numpy (spec: shared/conventions.md §3-§6).

Frames
- world: projected metres (E, N, H), possibly large (1e5-1e7 m); always float64 here.
- PATB camera frame: x right, y up, z backward. The exterior orientation's rotation ``M`` maps
  world -> PATB (``X_patb = M (X_world - C)``), exactly the r11..r33 of the Omega-Phi-Kappa export.
- CV camera frame: x right, y down, z forward (``X_cv = FLIP M (X_world - C)``).
- pixels: Metashape convention, x right, y down, the centre of the top-left pixel at (0.5, 0.5);
  the array index of (u, v) is (row, col) = (v - 0.5, u - 0.5).

The GLSL twin of this module is ``shaders/include/camera.glsl``; ``tests/test_camera_glsl.py`` keeps
the two equal. Uniform names there are ``cam_<field>`` of the dataclasses below.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FLIP = np.diag([1.0, -1.0, -1.0])

#: pixel -> ray inversion stops when the re-projected pixel is this close (pixels).
UNDISTORT_TOLERANCE_PX = 1e-6
UNDISTORT_MAX_ITERATIONS = 50


def _rx(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rz(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_from_opk(omega: float, phi: float, kappa: float) -> np.ndarray:
    """World -> camera(PATB) rotation ``M = (Rx(omega) Ry(phi) Rz(kappa))^T`` from degrees.

    This is the matrix r11..r33 of the Metashape/Pix4D Omega-Phi-Kappa export (row-major)."""
    o, p, k = np.radians([omega, phi, kappa])
    return (_rx(o) @ _ry(p) @ _rz(k)).T


def opk_from_rotation(M: np.ndarray) -> tuple[float, float, float]:
    """(omega, phi, kappa) in degrees from a world -> PATB rotation (atan2, conventions.md §1)."""
    M = np.asarray(M, dtype=np.float64)
    omega = np.degrees(np.arctan2(-M[2, 1], M[2, 2]))
    phi = np.degrees(np.arcsin(np.clip(M[2, 0], -1.0, 1.0)))
    kappa = np.degrees(np.arctan2(-M[1, 0], M[0, 0]))
    return float(omega), float(phi), float(kappa)


@dataclass(frozen=True)
class Calibration:
    """Interior orientation of one sensor, Metashape frame model.

    f, cx, cy, b1, b2 in pixels (cx, cy are offsets from the image centre); k1..k4, p1..p4 are
    dimensionless and act on normalised image coordinates x = X/Z. p1, p2 in Metashape order
    (OpenCV's p1 is Metashape's p2)."""

    width: int
    height: int
    f: float
    cx: float = 0.0
    cy: float = 0.0
    b1: float = 0.0
    b2: float = 0.0
    k1: float = 0.0
    k2: float = 0.0
    k3: float = 0.0
    k4: float = 0.0
    p1: float = 0.0
    p2: float = 0.0
    p3: float = 0.0
    p4: float = 0.0

    @property
    def foldback_r2(self) -> float:
        """Squared undistorted radius where the radial polynomial folds back (d(r rad)/dr = 0);
        points at or past it are not projectable. ``inf`` when it never folds back."""
        # d(r(1 + k1 r^2 + k2 r^4 + k3 r^6 + k4 r^8))/dr = 1 + 3k1 s + 5k2 s^2 + 7k3 s^3 + 9k4 s^4, s = r^2
        coeffs = [9 * self.k4, 7 * self.k3, 5 * self.k2, 3 * self.k1, 1.0]
        while coeffs and coeffs[0] == 0.0:
            coeffs.pop(0)
        if len(coeffs) <= 1:
            return float("inf")
        roots = np.roots(coeffs)
        real = roots[(np.abs(roots.imag) < 1e-12) & (roots.real > 0)].real
        return float(real.min()) if real.size else float("inf")


@dataclass(frozen=True)
class ExteriorOrientation:
    """Position and attitude of one photo.

    position : (3,) float64, projected metres (E, N, H): the perspective centre C.
    rotation : (3, 3) float64, world -> camera(PATB) (the export's r11..r33)."""

    position: np.ndarray
    rotation: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "position", np.asarray(self.position, dtype=np.float64).reshape(3))
        object.__setattr__(self, "rotation", np.asarray(self.rotation, dtype=np.float64).reshape(3, 3))

    @classmethod
    def from_opk(cls, position, omega: float, phi: float, kappa: float) -> "ExteriorOrientation":
        return cls(position, rotation_from_opk(omega, phi, kappa))

    @property
    def rotation_cv(self) -> np.ndarray:
        """World -> CV camera rotation, FLIP @ M."""
        return FLIP @ self.rotation

    @property
    def optical_axis(self) -> np.ndarray:
        """Unit viewing direction in world (the camera looks along it): -M[2, :]."""
        return -self.rotation[2, :]


@dataclass(frozen=True)
class Camera:
    """A calibrated, oriented photo camera: interior + exterior orientation."""

    calibration: Calibration
    exterior: ExteriorOrientation


def world_to_camera_cv(points: np.ndarray, exterior: ExteriorOrientation) -> np.ndarray:
    """points : (n, 3) float64 world metres -> (n, 3) float64 metres in the CV camera frame.

    C is subtracted in float64 first, so large coordinates lose nothing."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return (points - exterior.position) @ exterior.rotation_cv.T


def distort(x: np.ndarray, y: np.ndarray, cal: Calibration) -> tuple[np.ndarray, np.ndarray]:
    """Undistorted normalised (x, y) -> distorted normalised (x', y') (Metashape frame model)."""
    r2 = x * x + y * y
    rad = 1.0 + r2 * (cal.k1 + r2 * (cal.k2 + r2 * (cal.k3 + r2 * cal.k4)))
    t = 1.0 + r2 * (cal.p3 + r2 * cal.p4)
    xd = x * rad + (cal.p1 * (r2 + 2.0 * x * x) + 2.0 * cal.p2 * x * y) * t
    yd = y * rad + (cal.p2 * (r2 + 2.0 * y * y) + 2.0 * cal.p1 * x * y) * t
    return xd, yd


def normalized_to_pixel(xd: np.ndarray, yd: np.ndarray, cal: Calibration) -> tuple[np.ndarray, np.ndarray]:
    """Distorted normalised coordinates -> Metashape pixels (u, v)."""
    u = 0.5 * cal.width + cal.cx + xd * (cal.f + cal.b1) + yd * cal.b2
    v = 0.5 * cal.height + cal.cy + yd * cal.f
    return u, v


def pixel_to_normalized(u: np.ndarray, v: np.ndarray, cal: Calibration) -> tuple[np.ndarray, np.ndarray]:
    """Metashape pixels -> distorted normalised coordinates (inverse of normalized_to_pixel)."""
    yd = (np.asarray(v, dtype=np.float64) - 0.5 * cal.height - cal.cy) / cal.f
    xd = (np.asarray(u, dtype=np.float64) - 0.5 * cal.width - cal.cx - yd * cal.b2) / (cal.f + cal.b1)
    return xd, yd


def project(points: np.ndarray, camera: Camera) -> np.ndarray:
    """World points -> distorted Metashape pixels.

    points : (n, 3) float64, world metres.
    Returns (n, 2) float64 pixels (u, v); NaN where the point is not projectable: behind or at the
    perspective centre (Z_cv <= 0) or past the distortion polynomial's fold-back radius. Points
    outside the frame are returned as they fall (use ``in_frame``)."""
    cal = camera.calibration
    xc = world_to_camera_cv(points, camera.exterior)
    z = xc[:, 2]
    ok = z > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.where(ok, xc[:, 0] / np.where(ok, z, 1.0), np.nan)
        y = np.where(ok, xc[:, 1] / np.where(ok, z, 1.0), np.nan)
    r2 = x * x + y * y
    ok &= r2 < cal.foldback_r2
    xd, yd = distort(x, y, cal)
    u, v = normalized_to_pixel(xd, yd, cal)
    uv = np.stack([u, v], axis=1)
    uv[~ok] = np.nan
    return uv


def in_frame(uv: np.ndarray, cal: Calibration) -> np.ndarray:
    """(n, 2) pixels -> (n,) bool: inside the image rectangle [0, w] x [0, h] (NaN -> False)."""
    uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    with np.errstate(invalid="ignore"):
        return (uv[:, 0] >= 0) & (uv[:, 0] <= cal.width) & (uv[:, 1] >= 0) & (uv[:, 1] <= cal.height)


def undistort(xd: np.ndarray, yd: np.ndarray, cal: Calibration) -> tuple[np.ndarray, np.ndarray]:
    """Distorted normalised (x', y') -> undistorted (x, y), by Newton iteration on the forward model.

    Iterates until the forward model reproduces the input within UNDISTORT_TOLERANCE_PX (in
    pixels, i.e. scaled by f) for every point, or UNDISTORT_MAX_ITERATIONS; points that do not
    converge (past the fold-back) come back NaN."""
    xd = np.asarray(xd, dtype=np.float64)
    yd = np.asarray(yd, dtype=np.float64)
    x, y = xd.copy(), yd.copy()
    tol = UNDISTORT_TOLERANCE_PX / cal.f
    for _ in range(UNDISTORT_MAX_ITERATIONS):
        fx, fy = distort(x, y, cal)
        ex, ey = fx - xd, fy - yd
        if np.all(np.nan_to_num(np.hypot(ex, ey), nan=0.0) < tol):
            break
        j11, j12, j21, j22 = _distortion_jacobian(x, y, cal)
        det = j11 * j22 - j12 * j21
        with np.errstate(divide="ignore", invalid="ignore"):
            x = x - (j22 * ex - j12 * ey) / det
            y = y - (-j21 * ex + j11 * ey) / det
    fx, fy = distort(x, y, cal)
    bad = ~(np.hypot(fx - xd, fy - yd) < 10 * tol) | ~(x * x + y * y < cal.foldback_r2)
    x = np.where(bad, np.nan, x)
    y = np.where(bad, np.nan, y)
    return x, y


def _distortion_jacobian(x, y, cal: Calibration):
    """Partial derivatives of distort() with respect to (x, y)."""
    r2 = x * x + y * y
    rad = 1.0 + r2 * (cal.k1 + r2 * (cal.k2 + r2 * (cal.k3 + r2 * cal.k4)))
    drad = cal.k1 + r2 * (2 * cal.k2 + r2 * (3 * cal.k3 + r2 * 4 * cal.k4))  # d rad / d r2
    t = 1.0 + r2 * (cal.p3 + r2 * cal.p4)
    dt = cal.p3 + 2 * cal.p4 * r2  # d t / d r2
    tx = cal.p1 * (r2 + 2 * x * x) + 2 * cal.p2 * x * y
    ty = cal.p2 * (r2 + 2 * y * y) + 2 * cal.p1 * x * y
    # d r2/dx = 2x, d r2/dy = 2y
    j11 = rad + x * drad * 2 * x + (cal.p1 * 6 * x + 2 * cal.p2 * y) * t + tx * dt * 2 * x
    j12 = x * drad * 2 * y + (cal.p1 * 2 * y + 2 * cal.p2 * x) * t + tx * dt * 2 * y
    j21 = y * drad * 2 * x + (cal.p2 * 2 * x + 2 * cal.p1 * y) * t + ty * dt * 2 * x
    j22 = rad + y * drad * 2 * y + (cal.p2 * 6 * y + 2 * cal.p1 * x) * t + ty * dt * 2 * y
    return j11, j12, j21, j22


def pixel_to_ray(uv: np.ndarray, camera: Camera) -> tuple[np.ndarray, np.ndarray]:
    """Distorted Metashape pixels -> world rays.

    uv : (n, 2) float64 pixels.
    Returns (origin (3,) float64 world metres = C, directions (n, 3) float64 unit vectors in world);
    NaN directions where the pixel cannot be inverted."""
    uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    cal = camera.calibration
    xd, yd = pixel_to_normalized(uv[:, 0], uv[:, 1], cal)
    x, y = undistort(xd, yd, cal)
    d_cv = np.stack([x, y, np.ones_like(x)], axis=1)
    d = d_cv @ camera.exterior.rotation_cv  # (R_cv^T d_cv^T)^T
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return camera.exterior.position.copy(), d


def incidence_angle(points: np.ndarray, normals: np.ndarray, position: np.ndarray) -> np.ndarray:
    """Angle in degrees between each surface normal and the surface-to-camera vector.

    points : (n, 3) float64 world metres; normals : (n, 3) or (3,) outward unit normals;
    position : (3,) float64 perspective centre. 0 = seen head-on, >= 90 = seen from behind."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    to_cam = np.asarray(position, dtype=np.float64) - points
    to_cam /= np.linalg.norm(to_cam, axis=1, keepdims=True)
    normals = np.asarray(normals, dtype=np.float64)
    if normals.ndim == 1:
        # one normal for every point (a facade's): its length once, not once per point; the same
        # row-wise norm, so the figures are those of the per-point form bit for bit
        n = np.broadcast_to(normals, points.shape)
        cos = np.einsum("ij,ij->i", to_cam, n) / np.linalg.norm(normals.reshape(1, 3), axis=1)
    else:
        n = np.broadcast_to(normals, points.shape)
        cos = np.einsum("ij,ij->i", to_cam, n) / np.linalg.norm(n, axis=1)
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def ground_sampling_distance(points: np.ndarray, camera: Camera, normals: np.ndarray | None = None, *,
                             incidence_deg: np.ndarray | None = None) -> np.ndarray:
    """Footprint of one pixel at each point, metres per pixel.

    Without normals: on a plane parallel to the image plane (Z_cv / f, the photogrammetric GSD).
    With outward normals (n, 3) or (3,): along the surface's most stretched direction, i.e. the
    range / f divided by cos(incidence angle). Lens distortion's local scale is ignored
    (it changes the figure by a few per cent at most at the frame corners). NaN behind the camera.
    incidence_deg : ``incidence_angle(points, normals, position)`` when the caller has it already
    (it is not computed twice)."""
    xc = world_to_camera_cv(points, camera.exterior)
    z = xc[:, 2]
    rng = np.linalg.norm(xc, axis=1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if normals is None:
            return np.where(z > 0, z / camera.calibration.f, np.nan)
        # Perpendicular to the ray a pixel covers about range / f; on the surface it stretches by
        # 1 / cos(incidence) along the direction of steepest view.
        inc = incidence_angle(points, normals, camera.exterior.position) if incidence_deg is None else incidence_deg
        gsd = rng / camera.calibration.f / np.cos(np.radians(inc))
        return np.where((z > 0) & (inc < 90.0), gsd, np.nan)


#: Grid of frame samples per side used by frame_projectability (corners and edges included).
FRAME_SAMPLES = 33


@dataclass(frozen=True)
class FrameProjectability:
    """How much of a calibration's frame any world point can land on (frame_projectability).

    not_projectable : fraction (0..1) of an even grid over the frame whose pixels cannot be
        inverted: past the radial fold-back (d(r rad)/dr <= 0, the test ``project`` applies) or
        where the distortion cannot be undone; no world point projects there.
    from_radius : smallest distance of such a pixel from the principal point, as a fraction of
        the frame's half-diagonal (NaN when every pixel is projectable).
    border_scale : max over the projectable border samples of undistorted / distorted normalised
        radius (1 = no distortion; > 1 barrel, < 1 pincushion); NaN if none is projectable."""

    not_projectable: float
    from_radius: float
    border_scale: float


def frame_projectability(cal: Calibration, samples: int = FRAME_SAMPLES) -> FrameProjectability:
    """Sample ``samples`` x ``samples`` pixels evenly over the frame [0, w] x [0, h] (corners and
    edges included) and invert the distortion at each (``undistort``, which returns NaN past the
    fold-back radius and where Newton does not converge). Vectorised: one undistort call."""
    u, v = np.meshgrid(np.linspace(0.0, cal.width, samples), np.linspace(0.0, cal.height, samples))
    u, v = u.ravel(), v.ravel()
    with np.errstate(all="ignore"):          # absurd terms (k1 = 1e30) overflow; NaN is the answer
        xd, yd = pixel_to_normalized(u, v, cal)
        x, y = undistort(xd, yd, cal)
        bad = ~(np.isfinite(x) & np.isfinite(y))
        radius = np.hypot(u - 0.5 * cal.width - cal.cx, v - 0.5 * cal.height - cal.cy) / np.hypot(
            0.5 * cal.width, 0.5 * cal.height)
        border = ((u == 0) | (u == cal.width) | (v == 0) | (v == cal.height)) & ~bad
        rd = np.hypot(xd, yd)
        scale = np.hypot(x, y)[border] / rd[border]
    return FrameProjectability(
        not_projectable=float(bad.mean()),
        from_radius=float(radius[bad].min()) if bad.any() else float("nan"),
        border_scale=float(scale[np.isfinite(scale)].max()) if np.isfinite(scale).any() else float("nan"))
