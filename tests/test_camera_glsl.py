"""The GLSL twin (shaders/include/camera.glsl), run through a real EGL context, equals the numpy model."""
import numpy as np
from camera_vectors import CAMERA, CAMERA_B, EO, LOCAL_ORIGIN, NOT_PROJECTABLE, POINTS, UV
from test_camera import random_frame_points  # noqa: F401  (reuses the OpenCV-built frame points)

from fxtex.camera import Calibration, Camera, project
from fxtex.gl.check import project_on_gpu


def test_glsl_camera_matches_the_test_vectors(gl_clean):
    out = project_on_gpu(gl_clean, POINTS, CAMERA, LOCAL_ORIGIN)
    assert (out[:, 3] == 1.0).all()
    assert np.abs(out[:, :2] - UV).max() < 0.01


def test_glsl_camera_matches_numpy_over_the_frame_at_a_large_origin(gl_clean):
    rng = np.random.default_rng(7)
    for cam in (CAMERA, CAMERA_B, Camera(Calibration(**{**CAMERA.calibration.__dict__, "k4": 1e-4, "p3": 0.01, "p4": -0.002}), EO)):
        pts = random_frame_points(cam, 20000, rng)
        want = project(pts, cam)
        got = project_on_gpu(gl_clean, pts, cam, LOCAL_ORIGIN)
        ok = np.isfinite(want[:, 0])
        assert ok.all()
        assert (got[:, 3] == 1.0).all()
        assert np.abs(got[:, :2] - want).max() < 0.01


def test_glsl_camera_rejects_what_numpy_rejects(gl_clean):
    out = project_on_gpu(gl_clean, NOT_PROJECTABLE, CAMERA, LOCAL_ORIGIN)
    assert (out[:, 3] == 0.0).all()


def test_glsl_needs_the_local_origin():
    """Sensitivity: the same points in raw UTM float32 are off by pixels (conventions.md §6.2)."""
    raw = POINTS.astype(np.float32).astype(np.float64)
    cam32 = Camera(CAMERA.calibration, type(EO)(EO.position.astype(np.float32).astype(np.float64), EO.rotation))
    assert np.abs(project(raw, cam32) - UV).max() > 0.2
