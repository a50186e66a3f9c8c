"""What a bake gives back (``fxtex.bake``): the textures of the baked facades as plain arrays, the
atlas layout they sit in, and what each photo contributed. Everything ``fxtex.output`` writes is
made from a ``BakeResult``."""
from __future__ import annotations

from dataclasses import dataclass, field

from ..scene.facades import Facade
from ..scene.model import Scene
from ..settings import BakeSettings
from ..stages.atlas import AtlasLayout
from ..stages.mosaic import FacadeSample, FacadeTexture


@dataclass
class PhotoReport:
    """One photo's part in a bake: facades it could see, facades it served, seconds spent on it."""

    id: str
    facades_served: int = 0
    facades_visible: int = 0
    seconds: float = 0.0


@dataclass
class BakeResult:
    """What bake() made, as plain arrays.

    facades : the scene's facades (all of them; ``textures`` holds the baked subset).
    textures : {facade id: FacadeTexture} (rgba (h, w, 4) uint8, source photo per texel, mask).
    samples : {facade id: [FacadeSample]} every photo's resampled texture, when keep_samples.
    layout : the atlas layout of the baked facades (chart i = facade ``atlas_facades[i]``)."""

    scene: Scene
    settings: BakeSettings
    facades: list[Facade]
    textures: dict[int, FacadeTexture]
    layout: AtlasLayout
    atlas_facades: list[int]
    photos: list[PhotoReport]
    timings: dict[str, float] = field(default_factory=dict)
    samples: dict[int, list[FacadeSample]] | None = None
    #: {facade id: {photo index: (mean incidence deg, mean GSD m)}} over the texels each photo
    #: could supply (FacadeSample's means, kept without the textures; report.json uses them)
    photo_means: dict[int, dict[int, tuple[float, float]]] = field(default_factory=dict)
    #: what the bake skipped and went on without: one line each ("<file>: <reason>")
    warnings: list[str] = field(default_factory=list)
    #: photos that could not be decoded: {"photo": id, "file": path, "reason": why}; the facades
    #: they would have served were filled from the other photos
    skipped_photos: list[dict] = field(default_factory=list)
