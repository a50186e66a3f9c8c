"""Runs the shared GLSL camera (shaders/camera_check.glsl) on a batch of points: the twin test's
GPU side, and a diagnostic for a user's orientation on their own driver."""
from __future__ import annotations

import numpy as np

from ..camera import Camera
from .context import GLContext
from .uniforms import camera_uniforms, set_uniforms

_GROUP = 64


def project_on_gpu(gl: GLContext, points: np.ndarray, camera: Camera, origin: np.ndarray) -> np.ndarray:
    """points : (n, 3) float64 world metres -> (n, 4) float32 (u, v, Z_cv, ok) from the GLSL camera.

    The points are made relative to ``origin`` in float64 before they become float32."""
    local = np.zeros((len(points), 4), np.float32)
    local[:, :3] = np.asarray(points, np.float64) - np.asarray(origin, np.float64)
    prog = gl.program("camera_check")
    src = gl.ctx.buffer(local.tobytes())
    dst = gl.ctx.buffer(reserve=max(local.nbytes, 16))
    try:
        src.bind_to_storage_buffer(0)
        dst.bind_to_storage_buffer(1)
        set_uniforms(prog, camera_uniforms(camera, origin))
        prog["n_points"].value = len(points)
        prog.run((len(points) + _GROUP - 1) // _GROUP)
        return np.frombuffer(dst.read(), np.float32).reshape(-1, 4)[: len(points)].copy()
    finally:
        src.release()
        dst.release()
