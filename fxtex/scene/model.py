"""What a scene is: buildings (float64 world coordinates), sensors, photos with their exterior
orientations, and the local origin that everything handed to the GPU is relative to.

Plain dataclasses; ``fxtex.scene.load`` builds them from a scene folder or from Python objects.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..camera import Calibration, Camera, ExteriorOrientation
from ..errors import SceneError
from ..settings import BakeSettings
from .building import Building
from .facades import extract_facades
from .images import decode_image

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Sensor:
    """One physical camera: its calibration and where it came from (the calibration file)."""

    label: str
    calibration: Calibration
    source: str = ""


@dataclass
class Photo:
    """One oriented photo. ``image`` is a path (decoded only on ``load()``) or an (h, w, 3) uint8 array.

    id : the PhotoID of the orientation file (camera label).
    sensor : index into Scene.sensors."""

    id: str
    sensor: int
    exterior: ExteriorOrientation
    image: Path | np.ndarray
    calibration: Calibration

    @property
    def camera(self) -> Camera:
        return Camera(self.calibration, self.exterior)

    @property
    def name(self) -> str:
        """The image's file name, or the id for an in-memory image."""
        return self.image.name if isinstance(self.image, Path) else self.id

    def load(self) -> np.ndarray:
        """Decode the photo: (h, w, 3) uint8 RGB, row 0 at the top, the stored pixel grid (no EXIF
        rotation). An in-memory image is returned as is (not copied)."""
        if isinstance(self.image, np.ndarray):
            return self.image
        pixels = decode_image(self.image)
        cal = self.calibration
        if pixels.shape[:2] != (cal.height, cal.width):
            raise SceneError(f"{self.image}: decoded image is {pixels.shape[1]} x {pixels.shape[0]} px, "
                             f"its calibration says {cal.width} x {cal.height} px")
        return pixels


@dataclass
class Scene:
    """Everything a bake reads. ``origin`` (3,) float64 world metres is the local origin that every
    float32/GPU stage subtracts first (the buildings' bounding-box centre rounded to whole metres).

    photos are sorted by id; ``files`` names the inputs ("scene", "buildings", "exterior") when
    the scene was loaded from a folder."""

    buildings: list[Building]
    sensors: list[Sensor]
    photos: list[Photo]
    origin: np.ndarray
    settings: BakeSettings = field(default_factory=BakeSettings)
    root: Path | None = None
    warnings: list[str] = field(default_factory=list)
    files: dict[str, Path] = field(default_factory=dict)
    #: photos left out by load_scene(skip_unusable_photos=True): {"photo", "file", "reason"}
    skipped: list[dict] = field(default_factory=list)
    #: the buildings' coordinate reference system ("EPSG:2056"): CityJSON referenceSystem, CityGML
    #: srsName, or scene.toml [crs]; None where unknown (3D Tiles then refuse with a clear error)
    crs: str | None = None
    #: the city model as read (CityJSON/CityGML reader's document), for the writers that give it
    #: back textured; None for mesh formats
    source_model: Any = None
    #: where the photos' orientations come from when not the loaded ones: the report.json record
    #: fxtex.registration.apply puts here ({"enabled", "source", "seconds", "photos_refused",
    #: "photos": {PhotoID: PhotoRegistration.as_dict() less the id}}); None = as loaded
    registration: dict | None = None

    @cached_property
    def facades(self) -> list:
        """The planar facades (walls, roofs, floors) of all buildings at ``settings.texel_size``
        (fxtex.facades.extract_facades; computed once)."""

        return extract_facades(self.buildings, self.settings.texel_size)

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) float64 world metres: min and max corner of all building vertices."""
        return _bounds(self.buildings)

    def find_photo(self, name: str) -> Photo | None:
        """The photo whose id, or image file name, equals ``name`` with or without its extension."""
        for key in (lambda p: p.id, lambda p: p.name, lambda p: Path(p.id).stem, lambda p: Path(p.name).stem):
            for candidate in (name, Path(name).stem):
                hits = [p for p in self.photos if key(p) == candidate]
                if len(hits) == 1:
                    return hits[0]
        return None


def _bounds(buildings: Sequence[Building]) -> np.ndarray:
    if not buildings:
        raise SceneError("no buildings: the local origin is the buildings' bounding-box centre")
    lo = np.min([b.vertices.min(axis=0) for b in buildings], axis=0)
    hi = np.max([b.vertices.max(axis=0) for b in buildings], axis=0)
    return np.stack([lo, hi]).astype(np.float64)


def local_origin(buildings: Sequence[Building]) -> np.ndarray:
    """(3,) float64 world metres: the centre of the buildings' bounding box, rounded to whole metres
    (photos are not included). Float32/GPU stages work in ``world - origin``."""
    lo, hi = _bounds(buildings)
    return np.round(0.5 * (lo + hi)).astype(np.float64)
