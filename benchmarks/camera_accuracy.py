"""Prints the camera model's accuracy figures (issue 2): numpy vs the conventions.md test vectors,
numpy vs cv2.projectPoints over the whole frame, the GLSL twin vs numpy at a large projected
origin (through the real headless context), and pixel -> ray -> pixel round trips.

    .venv/bin/python benchmarks/camera_accuracy.py"""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from camera_vectors import CAMERA, CAMERA_B, LOCAL_ORIGIN, POINTS, UV, UV_B  # noqa: E402
from test_camera import cv2_project, random_frame_points  # noqa: E402

from fxtex.camera import Calibration, Camera, pixel_to_ray, project  # noqa: E402
from fxtex.gl import GLContext  # noqa: E402
from fxtex.gl.check import project_on_gpu  # noqa: E402


def main():
    rng = np.random.default_rng(0)
    print(f"test vectors (5 points):         max |numpy - spec| = {np.abs(project(POINTS, CAMERA) - UV).max():.2e} px"
          f"  (with B1, B2: {np.abs(project(POINTS, CAMERA_B) - UV_B).max():.2e} px)")
    pts = random_frame_points(CAMERA, 100_000, rng)
    print(f"vs cv2.projectPoints (100k pts): max |numpy - OpenCV| = {np.abs(project(pts, CAMERA) - cv2_project(pts, CAMERA, LOCAL_ORIGIN)).max():.2e} px")
    gl = GLContext.shared()
    full = Camera(Calibration(**{**CAMERA_B.calibration.__dict__, "k4": 1e-4, "p3": 0.01, "p4": -0.002}), CAMERA.exterior)
    for name, cam in (("no B, K4, P3, P4", CAMERA), ("all terms", full)):
        pts = random_frame_points(cam, 100_000, rng)
        got = project_on_gpu(gl, pts, cam, LOCAL_ORIGIN)
        err = np.abs(got[:, :2] - project(pts, cam))
        print(f"GLSL twin vs numpy ({name:>15}, 100k pts, origin E 5e5 N 4.4e6, {gl.renderer}): "
              f"max {err.max():.2e} px, 99.9th pct {np.percentile(err, 99.9):.2e} px")
    for name, cam in (("test camera", CAMERA), ("all terms", full)):
        cal = cam.calibration
        uv = rng.uniform([0, 0], [cal.width, cal.height], size=(100_000, 2))
        o, d = pixel_to_ray(uv, cam)
        print(f"pixel -> ray -> pixel ({name}, 100k px): max {np.abs(project(o + 700.0 * d, cam) - uv).max():.2e} px")


if __name__ == "__main__":
    main()
