"""One building model as read: float64 world vertices, triangles, and where each came from. The
mesh readers make it; topology and facades work on it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np


@dataclass(frozen=True, slots=True)  # slots: a 1 GB CityGML file holds ~1.5 M of them
class SourceSurface:
    """One polygon of a city model as delivered (CityJSON, CityGML; issue 13).

    id : the polygon's identity in its file: CityGML the polygon's gml:id (a deterministic one where it
        has none), CityJSON the boundary path "geometry/shell/surface" (e.g. "0/0/3").
    semantic : the semantic surface type (WallSurface, RoofSurface, GroundSurface, ClosureSurface,
        OuterCeilingSurface, OuterFloorSurface, ...) or None where the file gives none.
    semantic_id : CityGML: the gml:id of the thematic surface (bldg:WallSurface ...) holding it."""

    id: str
    semantic: str | None = None
    semantic_id: str | None = None


@dataclass(frozen=True)
class Building:
    """One building model.

    vertices : (n, 3) float64, world metres (E, N, H), exactly as read.
    faces : (m, 3) int64 triangle vertex indices (the input's polygons fan-triangulated).
    source : where it came from, for messages ("buildings.obj: object b07").
    face_lines : (m,) int64 input line of each triangle's polygon (0 where unknown).
    object_id : the city object's id (CityJSON key, CityGML gml:id); None for OBJ/PLY/GLB.
    attributes : the object's attributes as read (JSON types), empty for mesh formats.
    surfaces, face_surface : the source polygons and, per triangle, the index of its polygon in
        ``surfaces`` ((m,) int64); empty / None for mesh formats."""

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    source: str = ""
    face_lines: np.ndarray | None = None
    object_id: str | None = None
    attributes: Mapping[str, Any] = field(default_factory=dict)
    surfaces: tuple[SourceSurface, ...] = ()
    face_surface: np.ndarray | None = None
