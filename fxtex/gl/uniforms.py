"""Sets the uniforms of shaders/include/camera.glsl from the numpy camera model."""
from __future__ import annotations

import dataclasses

import numpy as np

from ..camera import Calibration, Camera


def camera_uniforms(camera: Camera, origin: np.ndarray) -> dict:
    """Uniform values for the GLSL camera: ``cam_<field>`` of the calibration, the perspective centre
    relative to ``origin`` ((3,) float64 world metres; subtracted in float64) and the CV rotation."""
    cal = camera.calibration
    out = {f"cam_{f.name}": float(getattr(cal, f.name)) for f in dataclasses.fields(Calibration)}
    out["cam_foldback_r2"] = float(min(cal.foldback_r2, 3.0e38))
    out["cam_position"] = tuple((camera.exterior.position - np.asarray(origin, np.float64)).astype(np.float32))
    # GLSL matrices are column-major: hand over the transpose's rows, i.e. the matrix's columns.
    out["cam_rotation_cv"] = tuple(camera.exterior.rotation_cv.T.astype(np.float32).ravel())
    return out


def set_uniforms(program, values: dict) -> None:
    """Assign the uniforms the program actually uses (the compiler drops unused ones)."""
    for name, value in values.items():
        if name in program:
            program[name].value = value
