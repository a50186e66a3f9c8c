"""The scene: buildings, sensors, photos with exterior orientations, and the local origin.

``load_scene(path)`` reads a scene folder (shared/scene-format.md); ``make_scene(...)`` builds the
same ``Scene`` in Python from arrays, meshes and images, for users baking inside their own code."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .camera import Calibration, Camera, ExteriorOrientation
from .settings import BakeSettings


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


@dataclass(frozen=True)
class Sensor:
    """One physical camera: its calibration and where it came from."""

    label: str
    calibration: Calibration
    source: str = ""


@dataclass
class Photo:
    """One oriented photo. ``image`` is a path (decoded only on ``load()``) or an (h, w, 3) uint8 array."""

    id: str
    sensor: int
    exterior: ExteriorOrientation
    image: Path | np.ndarray
    calibration: Calibration

    @property
    def camera(self) -> Camera:
        return Camera(self.calibration, self.exterior)

    def load(self) -> np.ndarray:
        """Decode the photo: (h, w, 3) uint8 RGB, row 0 at the top."""
        raise NotImplementedError


@dataclass
class Scene:
    """Everything a bake reads. ``origin`` (3,) float64 world metres is the local origin that every
    float32/GPU stage subtracts first."""

    buildings: list[Building]
    sensors: list[Sensor]
    photos: list[Photo]
    origin: np.ndarray
    settings: BakeSettings = field(default_factory=BakeSettings)
    root: Path | None = None
    warnings: list[str] = field(default_factory=list)
