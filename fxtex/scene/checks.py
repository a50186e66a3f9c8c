"""Scene checks that warn rather than fail: lens distortion that folds the frame, and buildings far
from every photo (another coordinate system?). Each returns the warning lines ``load_scene``
puts in ``Scene.warnings``.
"""
from __future__ import annotations

import logging
import math
from typing import Sequence

import numpy as np

from ..camera import Calibration, frame_projectability
from .building import Building
from .model import Photo

log = logging.getLogger(__name__)


#: How many file names a warning about skipped images lists before "...".
WARNING_NAME_LIMIT = 5
#: Warn when more than this fraction of a frame cannot be projected onto (distortion_warnings).
FOLDED_FRAME_FRACTION = 0.01
#: Warn when the distortion scales the frame's border by more than this factor (or 1 / it).
DISTORTION_SCALE_LIMIT = 4.0
#: A building is far from the photos when its nearest camera is more than FAR_FACTOR times the
#: photos' typical distance to the model and more than FAR_MIN_M away (far_building_warning).
FAR_FACTOR = 20.0
FAR_MIN_M = 5000.0
#: No aerial photo sees a model farther than this from every camera centre (metres).
FAR_MODEL_M = 50_000.0
#: Cameras sampled (strided) for the photos' typical distance to the model.
FAR_SAMPLE_CAMERAS = 16


def distortion_warnings(cal: Calibration, source: str) -> list[str]:
    """Warnings for a calibration whose distortion leaves part of the frame unusable.

    By camera.frame_projectability (a 33 x 33 grid over the frame, inverted at once): more than
    FOLDED_FRAME_FRACTION of the frame past the radial fold-back or not invertible (no world
    point lands there: e.g. k1 = 1e30, 0 % coverage), or the frame's border scaled by more than
    DISTORTION_SCALE_LIMIT (the photo sees a field of view that many times too small or large).
    ``source`` names the calibration file in the message."""

    fp = frame_projectability(cal)
    terms = ", ".join(f"{n} = {getattr(cal, n):g}" for n in ("k1", "k2", "k3", "k4", "p1", "p2", "p3", "p4")
                      if getattr(cal, n) != 0.0) or "no radial terms"
    out = []
    if fp.not_projectable > FOLDED_FRAME_FRACTION:
        where = ("everywhere but the principal point" if fp.from_radius < 0.05 else
                 f"beyond {100 * fp.from_radius:.0f}% of the half-diagonal from the principal point")
        out.append(f"{source}: the lens distortion ({terms}) folds the frame: {100 * fp.not_projectable:.1f}% of it "
                   f"({where}) is past the radial fold-back or cannot be inverted, so no world point lands there "
                   "and those pixels give no texture; check k1..k4 and p1..p4 (sign, units, a value in the wrong term)")
    elif math.isfinite(fp.border_scale) and not (1 / DISTORTION_SCALE_LIMIT <= fp.border_scale <= DISTORTION_SCALE_LIMIT):
        out.append(f"{source}: the lens distortion ({terms}) scales the frame's border by {fp.border_scale:.3g}x "
                   "(undistorted / distorted radius; a real frame lens stays near 1): check k1..k4 and p1..p4")
    for msg in out:
        log.info(msg)
    return out


def far_building_warning(buildings: Sequence[Building], photos: Sequence[Photo], source: str) -> str | None:
    """A warning naming the buildings that lie far from every photo (another coordinate system?).

    Rule: d_ref = the median, over at most FAR_SAMPLE_CAMERAS strided cameras, of the distance from
    the camera to the nearest building centre (bounding-box centre): the photos' typical distance
    to the model. A building is far when the distance from its centre to the box around all
    camera centres exceeds max(FAR_FACTOR * d_ref, FAR_MIN_M) (a lower bound of its distance to
    the nearest camera). If every building is more than FAR_MODEL_M from that box (the whole model
    off, so d_ref is no reference), it says so instead. All in world
    metres, 3D. ``source`` names the buildings file. None when nothing is far or there are no photos."""
    if not photos or not buildings:
        return None
    sizes = np.array([len(b.vertices) for b in buildings])
    starts = np.r_[0, np.cumsum(sizes)[:-1]]
    every = np.concatenate([b.vertices for b in buildings])
    centres = 0.5 * (np.minimum.reduceat(every, starts, axis=0) + np.maximum.reduceat(every, starts, axis=0))
    cams = np.array([p.exterior.position for p in photos])
    sample = cams[:: max(1, len(cams) // FAR_SAMPLE_CAMERAS)]
    with np.errstate(over="ignore", invalid="ignore"):       # 1e300 m coordinates: inf is far enough
        # squared distances sample x buildings as |s|^2 - 2 s.c + |c|^2, relative to a camera (precision)
        c = centres - cams[0]
        q = sample - cams[0]
        d2 = (q * q).sum(axis=1)[:, None] - 2.0 * (q @ c.T) + (c * c).sum(axis=1)[None, :]
        d_ref = float(np.median(np.sqrt(np.maximum(d2.min(axis=1), 0.0))))
        lo, hi = cams.min(axis=0), cams.max(axis=0)
        d_box = np.linalg.norm(np.maximum(0.0, np.maximum(lo - centres, centres - hi)), axis=1)
    limit = max(FAR_FACTOR * d_ref, FAR_MIN_M)
    far = np.flatnonzero(d_box > limit)
    if d_box.min() > FAR_MODEL_M:
        return (f"{source}: every building is more than {d_box.min():.3g} m from the box around the cameras "
                "(another coordinate system or unit than the exterior file?): no photo can texture the model")
    if not len(far):
        return None
    names = ", ".join(buildings[i].source or buildings[i].name for i in far[:WARNING_NAME_LIMIT])
    more = ", ..." if len(far) > WARNING_NAME_LIMIT else ""
    return (f"{source}: {len(far)} of {len(buildings)} building(s) lie far from every photo ({d_box[far].min():.3g} m "
            f"or more from the cameras, which are typically {d_ref:.3g} m from the model): {names}{more}. Another "
            "coordinate system? They get no texture, widen the model's extent and move the local origin, which costs "
            "the other buildings precision and the bake time")
