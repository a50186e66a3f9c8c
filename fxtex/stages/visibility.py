"""Visibility and imaging-geometry analysis per photo and facade (paper 2.2 and 2.3).

A facade is worth resampling from a photo when it faces the camera (incidence < 90 degrees at its
centre: for a plane that holds for every point of it) and its polygon is not wholly outside the
frame or behind the camera. The per-texel incidence threshold (``max_incidence_deg``) and the
occlusion test are applied per texel in the resample pass."""
from __future__ import annotations

import numpy as np

from ..camera import Camera, incidence_angle, project
from ..scene.facades import Facade


def facade_corners(facade: Facade) -> np.ndarray:
    """(4, 3) float64 world corners of the facade's texture rectangle, then its centre: (5, 3)."""
    ts = facade.texel_size
    w, h = facade.size
    uv = np.array([(0, 0), (w, 0), (w, h), (0, h), (w / 2, h / 2)], float) * ts
    return facade.origin + uv[:, :1] * facade.u_axis + uv[:, 1:] * facade.v_axis


def visible_facades(facades: list[Facade], camera: Camera, corners: np.ndarray | None = None) -> np.ndarray:
    """Ids of the facades this camera may see: front-facing and not wholly off the frame.

    corners : optional (n, 5, 3) float64 from ``facade_corners`` for every facade (cache it across
    photos). Conservative: a facade partly behind the camera is kept."""
    if not facades:
        return np.zeros(0, np.int64)
    if corners is None:
        corners = np.stack([facade_corners(f) for f in facades])
    normals = np.stack([f.normal for f in facades])
    n = len(facades)
    centre = corners[:, 4]
    facing = incidence_angle(centre, normals, camera.exterior.position) < 90.0
    uv = project(corners[:, :4].reshape(-1, 3), camera).reshape(n, 4, 2)
    cal = camera.calibration
    behind = np.isnan(uv[..., 0])
    # all four corners beyond one side of the frame; a NaN corner (behind the camera) compares
    # False, so a facade partly behind the camera is never called off-frame
    with np.errstate(invalid="ignore"):
        off = (
            (uv[..., 0] < 0).all(axis=1) | (uv[..., 0] > cal.width).all(axis=1)
            | (uv[..., 1] < 0).all(axis=1) | (uv[..., 1] > cal.height).all(axis=1)
        )
    keep = facing & ~behind.all(axis=1) & ~off
    return np.nonzero(keep)[0].astype(np.int64)
