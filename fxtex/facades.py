"""Planar facades: building meshes split into planar polygons, outward normals, texture frames."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Facade:
    """One planar polygon of a building (a wall, a roof plane or a floor) and its texture frame.

    The texture is ``size = (width, height)`` texels of ``texel_size`` metres. Texel (row, col) has
    its centre at ``origin + (col + 0.5) * texel_size * u_axis + (height - row - 0.5) * texel_size * v_axis``
    (row 0 at the top, as in an image). u is horizontal (along the wall; along the slope's
    horizontal for roofs; east for flat roofs), v is up the facade, ``normal = u x v`` points out
    of the building.

    id : index of the facade in the scene (stable: buildings in order, then facades by first triangle).
    building : index into Scene.buildings.
    kind : "wall", "roof" or "floor".
    triangles : (k,) int64 indices into the building's faces.
    origin, u_axis, v_axis, normal : (3,) float64, world metres / unit vectors.
    area : polygon area, square metres."""

    id: int
    building: int
    kind: str
    triangles: np.ndarray
    normal: np.ndarray
    origin: np.ndarray
    u_axis: np.ndarray
    v_axis: np.ndarray
    size: tuple[int, int]
    texel_size: float
    area: float
