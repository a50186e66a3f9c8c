"""Combining the photos of each facade (first version: master photo, then fill; paper 2.5 without
blending — seamless blending, trimming and colour balancing are later passes).

Per facade the photos are ranked by a score; the best is the master, and the texels it does not
supply are filled from the others in score order. Per texel the index of the photo that supplied
it is kept. Texels no photo sees stay alpha 0.

Score of a photo for a facade (all terms in [0, 1], higher is better):
    coverage * mean cos(incidence) * min(1, texel_size / mean GSD)
i.e. how much of the facade it supplies, how square-on it sees it, and whether its resolution
(ground sampling distance on the facade) matches the texture's texel size."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .resample import STATUS_USABLE

NO_PHOTO = -1


@dataclass
class FacadeSample:
    """One photo's resampled texture of one facade.

    rgba : (h, w, 4) uint8, alpha = resample STATUS_* (255 usable).
    coverage : share of the facade's polygon texels this photo can supply, [0, 1].
    mean_incidence_deg, mean_gsd_m : over those texels (NaN when none)."""

    photo: int
    rgba: np.ndarray
    coverage: float
    mean_incidence_deg: float
    mean_gsd_m: float
    score: float = 0.0


@dataclass
class FacadeTexture:
    """The combined texture of one facade.

    rgba : (h, w, 4) uint8, alpha 255 where a photo supplied the texel, 0 elsewhere.
    source : (h, w) int32 photo index per texel, NO_PHOTO where none.
    mask : (h, w) bool, texels whose centre lies in the facade polygon.
    ranking : photo indices in score order (master first).

    After the hole policy (stages/holes.py ``deliver``; issue 15): rgba holds what the model
    delivers (policy colour/complete: the unseen polygon texels' content at alpha 255; mask: alpha
    255 outside the polygon), content and reason are (h, w) uint8 holes.CONTENT_* / REASON_* per
    texel, the counts are of polygon texels (unseen; given the policy's content; copied from the
    facade's structure), quality is the texture's (h, w, 4) uint16 quality layer (output/quality.py)."""

    rgba: np.ndarray
    source: np.ndarray
    mask: np.ndarray
    ranking: list[int] = field(default_factory=list)
    scores: list[float] = field(default_factory=list)
    content: np.ndarray | None = None
    reason: np.ndarray | None = None
    hole_texels: int = 0
    filled_texels: int = 0
    completed_texels: int = 0
    quality: np.ndarray | None = None

    @property
    def coverage(self) -> float:
        n = int(self.mask.sum())
        return float((self.source[self.mask] != NO_PHOTO).sum() / n) if n else 0.0

    @property
    def master(self) -> int:
        return self.ranking[0] if self.ranking else NO_PHOTO


def photo_score(sample: FacadeSample, texel_size: float) -> float:
    """The ranking score above; 0 for a photo that supplies nothing."""
    if sample.coverage <= 0 or not np.isfinite(sample.mean_gsd_m):
        return 0.0
    resolution = min(1.0, texel_size / sample.mean_gsd_m)
    return float(sample.coverage * np.cos(np.radians(sample.mean_incidence_deg)) * resolution)


def mosaic_facade(samples: list[FacadeSample], mask: np.ndarray, texel_size: float) -> FacadeTexture:
    """Master + fill in score order (ties broken by photo index, so runs are reproducible)."""
    h, w = mask.shape
    rgba = np.zeros((h, w, 4), np.uint8)
    source = np.full((h, w), NO_PHOTO, np.int32)
    for s in samples:
        s.score = photo_score(s, texel_size)
    ranked = sorted((s for s in samples if s.score > 0), key=lambda s: (-s.score, s.photo))
    for s in ranked:
        # only polygon texels: outside it the rectangle shows other surfaces; the atlas fill
        # extends the facade's own colours there instead
        fill = (s.rgba[..., 3] == STATUS_USABLE) & mask & (source == NO_PHOTO)
        rgba[fill, :3] = s.rgba[fill, :3]
        rgba[fill, 3] = 255
        source[fill] = s.photo
    return FacadeTexture(rgba, source, mask, [s.photo for s in ranked], [s.score for s in ranked])
