"""What a synthetic scene is made of: ``SynthSpec`` (sizes, lens, noise, seed) and its presets,
plus the helpers every part of fxtex.synth shares (seeded random streams, the optional OpenCV).

Takes nothing from the rest of fxtex.synth; gives ``SynthSpec``, ``PRESETS``, ``FLIP`` (OpenCV <->
PATB camera axes), ``DIRECTION_AZIMUTH_DEG``, ``_rng(seed, *stream)`` and ``_cv2()``."""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import FxtexError

#: OpenCV camera axes (x right, y down, z forward) <-> PATB's (x right, y up, z backward): M = FLIP @ R_cv.
FLIP = np.diag([1.0, -1.0, -1.0])
#: look azimuth of each view direction, degrees clockwise from north (a camera looking N sits south of the city).
DIRECTION_AZIMUTH_DEG = {"N": 0.0, "E": 90.0, "S": 180.0, "W": 270.0}


@dataclass(frozen=True)
class SynthSpec:
    """What ``write_synthetic_scene`` makes. Lengths in metres, image quantities in pixels.

    n_buildings : lots of the block grid (ceil(sqrt(n)) columns), one building each.
    width, height : photo size. focal_px : f (None: 1.25 * width, about 44 degrees across).
    gsd_m : slant range / f at each photo's ground target (sets the flying distance).
    off_nadir_deg : tilt of the optical axis from the vertical (jittered by +-3 degrees).
    directions, photos_per_direction : view azimuths (look directions N, E, S, W) and stations each.
    k1, k2, k3, p1, p2 (Metashape order), b1, cx, cy : calibration written and photographed
        (B2 = K4 = P3 = P4 = 0: OpenCV, the photographer's lens, has no such terms).
    truth_texel_m : metres per texel of the true textures (keep below gsd_m / 4).
    supersample : the pinhole render and the remap run at this multiple of the photo size.
    origin : (E, N, H) near which the city lies (a seeded offset of a few hundred metres is added).
    city_rotation_deg : the street grid's rotation from grid north.
    flipped_fraction : share of polygons written with reversed winding (at least one).
    triangulated_fraction : share of quads written as two triangles.
    jpeg_quality : photo JPEG quality.
    position_noise_m, angle_noise_deg : Gaussian errors (sigma, metres and degrees per Omega/Phi/Kappa
        angle) of the *written* exterior orientation (photos always use the true pose; truth.json has
        both; ``fxtex synth --pose-sigma M,DEG``).
    gross_error_photo : index (exterior.txt order) of one photo whose written pose gets a gross error on
        top of the noise, -1 for none: its centre moved by gross_error_m metres and its attitude turned
        by gross_error_deg degrees, each about a seeded random direction (``--gross-error K``).
    gain_jitter : standard deviation of a per-photo, per-channel colour gain (1 = unchanged).
    occluders : trees and cars rendered into the photos and the visibility oracle, not into
        buildings.obj or the texture truth.
    seed : every random choice derives from it; same spec, same files, byte for byte."""

    n_buildings: int = 6
    width: int = 1600
    height: int = 1200
    focal_px: float | None = None
    gsd_m: float = 0.15
    off_nadir_deg: float = 45.0
    directions: tuple[str, ...] = ("N", "E", "S", "W")
    photos_per_direction: int = 2
    k1: float = -0.1
    k2: float = 0.04
    k3: float = -0.008
    p1: float = 0.0004
    p2: float = -0.0003
    b1: float = 0.4
    cx: float = 6.5
    cy: float = -4.25
    truth_texel_m: float = 0.025
    supersample: int = 2
    origin: tuple[float, float, float] = (500000.0, 4400000.0, 50.0)
    city_rotation_deg: float = 7.0
    flipped_fraction: float = 0.10
    triangulated_fraction: float = 0.3
    jpeg_quality: int = 92
    position_noise_m: float = 0.0
    angle_noise_deg: float = 0.0
    gain_jitter: float = 0.0
    occluders: int = 0
    seed: int = 0
    gross_error_photo: int = -1
    gross_error_m: float = 5.0
    gross_error_deg: float = 1.0

    def __post_init__(self):
        def bad(name, why):
            raise ValueError(f"SynthSpec.{name} = {getattr(self, name)!r}: {why}")

        if self.n_buildings < 1:
            bad("n_buildings", "need at least one building")
        if self.width < 64 or self.height < 64:
            bad("width", "photos must be at least 64 x 64 pixels")
        if self.focal_px is not None and not self.focal_px > 0:
            bad("focal_px", "must be positive")
        if not 0.01 <= self.gsd_m <= 2.0:
            bad("gsd_m", "expected 0.01 .. 2 m")
        if not 20.0 <= self.off_nadir_deg <= 60.0:
            bad("off_nadir_deg", "oblique views need 20 .. 60 degrees")
        if not self.directions or any(d not in DIRECTION_AZIMUTH_DEG for d in self.directions):
            bad("directions", "use N, E, S, W")
        if self.photos_per_direction < 1:
            bad("photos_per_direction", "need at least one")
        if not 0 < self.truth_texel_m <= self.gsd_m / 2:
            bad("truth_texel_m", f"must be positive and well below the GSD {self.gsd_m} m")
        if self.supersample < 1 or int(self.supersample) != self.supersample:
            bad("supersample", "a positive integer")
        if not 0 <= self.flipped_fraction <= 1 or not 0 <= self.triangulated_fraction <= 1:
            bad("flipped_fraction", "fractions are 0 .. 1")
        if not 1 <= self.jpeg_quality <= 100:
            bad("jpeg_quality", "1 .. 100")
        if self.position_noise_m < 0 or self.angle_noise_deg < 0 or self.gain_jitter < 0 or self.occluders < 0:
            bad("position_noise_m", "noise terms and occluder count must be >= 0")
        if not -1 <= self.gross_error_photo < self.n_photos:
            bad("gross_error_photo", f"a photo index 0 .. {self.n_photos - 1}, or -1 for none")
        if not (self.gross_error_m >= 0 and 0 <= self.gross_error_deg <= 45):
            bad("gross_error_m", "the gross error is >= 0 m and 0 .. 45 degrees")

    @property
    def focal(self) -> float:
        """f in pixels."""
        return float(self.focal_px) if self.focal_px is not None else 1.25 * self.width

    @property
    def n_photos(self) -> int:
        return len(self.directions) * self.photos_per_direction

    @property
    def bake_texel_m(self) -> float:
        """The [bake] texel_size written to scene.toml: the photos' GSD at their targets, to 1 cm."""
        return round(self.gsd_m, 2)

    @classmethod
    def preset(cls, name: str, **overrides) -> "SynthSpec":
        """``small`` (the demo: 6 buildings, 8 photos of 1000 x 750), ``medium`` (9 buildings, 12
        photos of 1600 x 1200) or ``large`` (16 buildings, 12 photos of 1600 x 1200)."""
        if name not in PRESETS:
            raise ValueError(f"unknown synth size {name!r} (one of {', '.join(PRESETS)})")
        return replace(cls(**PRESETS[name]), **overrides)


PRESETS: dict[str, dict] = {
    "small": dict(n_buildings=6, width=1000, height=750, photos_per_direction=2, truth_texel_m=0.035),
    "medium": dict(n_buildings=9, width=1600, height=1200, photos_per_direction=3),
    "large": dict(n_buildings=16, width=1600, height=1200, photos_per_direction=3),
}


def _cv2():
    """The cv2 module, or FxtexError naming the extra to install."""
    try:
        import cv2  # optional dependency (the [synth] extra): needed only to make a scene or to project or low-pass a Truth
    except ImportError:
        raise FxtexError('the synthetic photographer needs OpenCV: pip install "fxtex[synth]"') from None
    return cv2


def _rng(seed: int, *stream: int) -> np.random.Generator:
    """An independent random stream per purpose, so changing one part never shifts another."""
    return np.random.default_rng([int(seed), *[int(s) for s in stream]])
