"""One building model as read: float64 world vertices, triangles, and where each came from. The
mesh readers make it; topology and facades work on it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Building:
    """One building model.

    vertices : (n, 3) float64, world metres (E, N, H), exactly as read.
    faces : (m, 3) int64 triangle vertex indices (the input's polygons fan-triangulated).
    source : where it came from, for messages ("buildings.obj: object b07").
    face_lines : (m,) int64 input line of each triangle's polygon (0 where unknown)."""

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    source: str = ""
    face_lines: np.ndarray | None = None
