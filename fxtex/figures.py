"""Pictures of the method: the paper's Figure 14 for one facade, as one PNG strip.

``figure14_strip`` lays out six panels of the facade's size (texels; ``scale`` x scale pixels each),
left to right, each with a small caption above (Pillow's default font):

  A  master       the master photo's texture as resampled (every texel it has a colour for,
                  occluded ones included): what the photo shows
  B  occluded     the same with the texels it cannot supply painted black (occluded by the
                  building model, outside the frame, grazing; paper 2.4)
  C  trimmed      after NCC border trimming (fxtex.stages.trim; paper 2.5): removed texels red, the rest
                  as in B; "trim: n/a" when trimming fails
  D  slave        the photo that fills most of the master's holes, its own unusable texels black
  E  direct fill  master + fill in score order (fxtex.stages.mosaic, no blending); texels no photo
                  supplies black
  F  blended      the same with distance-weighted buffer zones (fxtex.stages.blend; paper 2.6);
                  "blend: n/a" when blending fails

Texels outside the facade polygon are grey in every panel. The samples must be the photos'
samples before trimming, i.e. from ``bake(..., keep_samples=True)`` with trim, consensus and blend
off (balance may be on: it only changes colours); the consensus pass is not part of the paper's
sequence and is not shown.

``fxtex figure SCENE FACADE_ID -o strip.png`` (``register_cli``) bakes that facade and writes the
strip."""
from __future__ import annotations

import logging
from dataclasses import replace
from pathlib import Path
from typing import Mapping

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from .errors import OutputError
from .gl.context import GLContext
from .pipeline import bake
from .stages.blend import blend_facade
from .stages.mosaic import NO_PHOTO, mosaic_facade, photo_score
from .stages.resample import STATUS_NONE, STATUS_OUTSIDE, STATUS_TRIMMED, STATUS_USABLE
from .stages.trim import trim_samples

log = logging.getLogger(__name__)

#: pixels between panels, and the caption band's height above them
GAP_PX = 4
CAPTION_PX = 14
#: colours (sRGB): strip background, texels outside the polygon, removed by trimming, unusable
BACKGROUND_RGB = (255, 255, 255)
OUTSIDE_RGB = (150, 150, 150)
TRIMMED_RGB = (230, 30, 30)
HOLE_RGB = (0, 0, 0)
CAPTION_RGB = (0, 0, 0)
#: panel captions, in order
CAPTIONS = ("(A) master", "(B) occluded", "(C) trimmed", "(D) slave", "(E) direct fill", "(F) blended")


def _samples_of(result_or_samples, facade_id: int, mask: np.ndarray | None):
    """(samples, mask, texel size or None, photo names) from a BakeResult or from samples + mask."""
    if hasattr(result_or_samples, "textures") and hasattr(result_or_samples, "samples"):
        result = result_or_samples
        if result.samples is None:
            raise ValueError("figure14_strip: the BakeResult holds no samples; bake with keep_samples=True")
        if facade_id not in result.samples:
            raise ValueError(f"figure14_strip: facade {facade_id} was not baked (baked: {sorted(result.samples)[:10]} ...)")
        if result.settings.trim or result.settings.consensus:
            raise ValueError("figure14_strip: the samples were already trimmed or voted on; bake with "
                             "trim=False, consensus=False so that the figure shows each step")
        names = {i: p.id for i, p in enumerate(result.scene.photos)}
        return list(result.samples[facade_id]), result.textures[facade_id].mask, result.settings.texel_size, names
    if isinstance(result_or_samples, Mapping):
        samples = list(result_or_samples[facade_id])
    else:
        samples = list(result_or_samples)
    if mask is None:
        raise ValueError("figure14_strip: pass mask= (the facade's (h, w) bool polygon texels) with bare samples")
    return samples, np.asarray(mask, bool), None, {}


def _panel(rgb: np.ndarray, mask: np.ndarray, holes: np.ndarray | None = None, trimmed: np.ndarray | None = None) -> np.ndarray:
    out = np.array(rgb[..., :3], np.uint8, copy=True)
    if holes is not None:
        out[holes] = HOLE_RGB
    if trimmed is not None:
        out[trimmed] = TRIMMED_RGB
    out[~mask] = OUTSIDE_RGB
    return out


def _blank(mask: np.ndarray) -> np.ndarray:
    out = np.full(mask.shape + (3,), OUTSIDE_RGB, np.uint8)
    out[mask] = (200, 200, 200)
    return out


def _caption(text: str, width: int) -> np.ndarray:
    """(CAPTION_PX, width, 3) uint8: ``text`` in Pillow's default font, clipped to the width."""

    img = Image.new("RGB", (max(width, 1), CAPTION_PX), BACKGROUND_RGB)
    ImageDraw.Draw(img).text((1, 1), text, fill=CAPTION_RGB, font=ImageFont.load_default())
    return np.asarray(img)[:, :width]


def _trimmed(gl, samples, mask, settings):
    """Trimmed samples, or None when trimming fails."""
    try:
        return trim_samples(gl, {0: samples}, {0: mask}, settings)[0]
    except Exception as exc:  # noqa: BLE001 -- another engineer's pass: the figure shows n/a instead
        log.warning("figure: trimming failed (%s); panel C shows n/a", exc)
        return None


def _blended(gl, samples, mask, settings):
    try:
        return blend_facade(gl, samples, mask, settings)
    except Exception as exc:  # noqa: BLE001 -- as _trimmed
        log.warning("figure: blending failed (%s); panel F shows n/a", exc)
        return None


def figure14_panels(result_or_samples, facade_id: int, gl: GLContext, settings, *,
                    mask: np.ndarray | None = None) -> list[tuple[str, np.ndarray]]:
    """The six panels of ``figure14_strip`` as (caption, (h, w, 3) uint8) pairs, one texel a pixel."""
    samples, mask, texel_size, names = _samples_of(result_or_samples, facade_id, mask)
    texel_size = texel_size or settings.texel_size
    if not samples:
        raise ValueError(f"figure14_strip: no photo supplies facade {facade_id}")
    for s in samples:
        if s.rgba.shape[:2] != mask.shape:
            raise ValueError(f"figure14_strip: sample of photo {s.photo} is {s.rgba.shape[:2]}, mask {mask.shape}")
    ranked = sorted(samples, key=lambda s: (-photo_score(s, texel_size), s.photo))
    master = ranked[0]
    unusable = master.rgba[..., 3] != STATUS_USABLE
    no_colour = np.isin(master.rgba[..., 3], (STATUS_NONE, STATUS_OUTSIDE))
    panels = [(CAPTIONS[0], _panel(master.rgba, mask, holes=no_colour)),
              (CAPTIONS[1], _panel(master.rgba, mask, holes=unusable))]

    trimmed = _trimmed(gl, samples, mask, settings)
    if trimmed is None:
        panels.append(("trim: n/a", _blank(mask)))
        after = samples
    else:
        after = trimmed
        t_master = next(s for s in trimmed if s.photo == master.photo)
        cut = t_master.rgba[..., 3] == STATUS_TRIMMED
        panels.append((CAPTIONS[2], _panel(master.rgba, mask, holes=unusable, trimmed=cut)))
    by_photo = {s.photo: s for s in after}

    holes = (by_photo[master.photo].rgba[..., 3] != STATUS_USABLE) & mask
    slaves = [by_photo[s.photo] for s in ranked[1:]]
    if slaves:
        fills = [int(((s.rgba[..., 3] == STATUS_USABLE) & holes).sum()) for s in slaves]
        slave = slaves[int(np.argmax(fills))]  # first of the best-ranked on ties
        panels.append((f"{CAPTIONS[3]} {names.get(slave.photo, f'photo {slave.photo}')}", _panel(slave.rgba, mask, holes=slave.rgba[..., 3] != STATUS_USABLE)))
    else:
        panels.append(("slave: none", _blank(mask)))

    direct = mosaic_facade([replace(s) for s in after], mask, texel_size)
    panels.append((CAPTIONS[4], _panel(direct.rgba, mask, holes=direct.source == NO_PHOTO)))
    blended = _blended(gl, [replace(s) for s in after], mask, settings)
    if blended is None:
        panels.append(("blend: n/a", _blank(mask)))
    else:
        panels.append((CAPTIONS[5], _panel(blended.rgba, mask, holes=blended.source == NO_PHOTO)))
    return panels


def figure14_strip(result_or_samples, facade_id: int, gl: GLContext, settings, *, mask: np.ndarray | None = None,
                   scale: int = 1) -> np.ndarray:
    """The paper's Figure-14 sequence for one facade (module docstring) as one image.

    result_or_samples : a BakeResult from ``bake(..., keep_samples=True)`` with trim, consensus and
    blend off, or the facade's samples ([FacadeSample], or {facade id: [FacadeSample]}) with
    ``mask`` ((h, w) bool polygon texels). settings : BakeSettings (texel_size, trim_*, blend_*).
    scale : pixels per texel (nearest neighbour). Returns (CAPTION_PX + h scale, 6 w scale + 5 GAP_PX, 3)
    uint8 sRGB for a facade of w x h texels; the same input gives the same pixels."""
    if int(scale) != scale or scale < 1:
        raise ValueError(f"scale = {scale!r}: a positive integer")
    scale = int(scale)
    panels = figure14_panels(result_or_samples, facade_id, gl, settings, mask=mask)
    h, w = panels[0][1].shape[:2]
    pw, ph = w * scale, h * scale
    out = np.full((CAPTION_PX + ph, len(panels) * pw + (len(panels) - 1) * GAP_PX, 3), BACKGROUND_RGB, np.uint8)
    for i, (caption, img) in enumerate(panels):
        x = i * (pw + GAP_PX)
        out[:CAPTION_PX, x:x + pw] = _caption(caption, pw)
        out[CAPTION_PX:, x:x + pw] = np.repeat(np.repeat(img, scale, axis=0), scale, axis=1)
    return out


def write_png(path: str | Path, image: np.ndarray, overwrite: bool = False) -> Path:
    """Write an (h, w, 3) uint8 image as PNG; refuses to replace a file unless ``overwrite``."""

    path = Path(path)
    if path.exists() and not overwrite:
        raise OutputError(f"{path}: exists; pass --overwrite to replace it")
    Image.fromarray(np.ascontiguousarray(image)).save(path, optimize=False)
    return path


def strip_for_scene(scene, facade_id: int, gl: GLContext | None = None, scale: int = 1, settings=None) -> np.ndarray:
    """Bake one facade of a loaded scene and return its ``figure14_strip``."""

    settings = settings or scene.settings
    gl = gl or GLContext.shared()
    result = bake(scene, replace(settings, trim=False, consensus=False, blend=False), facade_ids=[facade_id],
                  keep_samples=True, gl=gl)
    return figure14_strip(result, facade_id, gl, settings, scale=scale)
