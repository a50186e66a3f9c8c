"""Material alpha for the hole policy ``mask`` (issue 15): which atlas pages have holes a viewer
must cut out, and their alpha files for OBJ viewers.

Under ``mask`` a page's alpha is 0 exactly on the facade texels no photo saw (holes.apply_policy
gives the texels outside a facade's polygon alpha 255, so an alpha test never cuts a facade's
edge). A page with such a texel inside one of its charts gets, in model.glb, ``alphaMode: MASK``
with ``alphaCutoff`` ALPHA_CUTOFF, and in model.mtl ``map_d atlas_<k>_mask.png``: a grey + alpha
PNG whose grey and alpha are both the page's alpha (255 delivered, 0 hole), since OBJ loaders
read map_d's grey (three.js: its green channel) or its alpha (Blender). Pages without a hole,
and every page under the other policies, stay opaque."""
from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from PIL import Image

if TYPE_CHECKING:
    from .result import BakeResult

#: glTF alphaCutoff of a masked page (the middle: bilinear sampling puts a hole's edge there)
ALPHA_CUTOFF = 0.5


def mask_file(page: int) -> str:
    return f"atlas_{page}_mask.png"


def page_alpha(png: bytes) -> np.ndarray:
    """(h, w) uint8 alpha of an atlas page PNG."""
    with Image.open(io.BytesIO(png)) as im:
        return np.asarray(im.getchannel("A"))


def write_alpha_masks(result: BakeResult, folder: Path, pngs: Sequence[bytes]) -> list[int]:
    """Under settings.holes == "mask": the pages (indices) holding a hole inside a chart, each
    one's ``mask_file`` written into ``folder``; [] under the other policies (nothing written)."""
    if getattr(result.settings, "holes", "fill") != "mask":
        return []
    lay = result.layout
    masked = []
    for k, png in enumerate(pngs):
        charts = np.flatnonzero(lay.page == k).tolist()
        if not charts:
            continue
        alpha = page_alpha(png)
        # per chart (a Python step per chart, vectorised over its texels)
        if not any((alpha[int(lay.y[c]):int(lay.y[c] + lay.h[c]), int(lay.x[c]):int(lay.x[c] + lay.w[c])] == 0).any()
                   for c in charts):
            continue
        la = np.repeat(alpha[..., None], 2, axis=2)
        buf = io.BytesIO()
        Image.fromarray(la, "LA").save(buf, format="PNG", compress_level=6)
        (folder / mask_file(k)).write_bytes(buf.getvalue())
        masked.append(k)
    return masked
