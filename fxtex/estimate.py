"""What a bake will need, before it starts: texels, atlas pages and bytes, memory (issue 9).

A unit slip (``texel_size = 0.001``, millimetres for metres) multiplies the texels by 10,000: the
estimate lets ``fxtex info`` show the figure and ``fxtex bake`` refuse it (``max_texels``) before
any chunk is planned or anything written. Everything here follows from the facades' texture
sizes (``Facade.size``, texels) and the atlas packing; nothing is allocated.

Memory model (bytes, upper-bound style; the farm bakes at most one chunk of
``AUTO_CHUNK_TEXELS`` texels per process when the chunk count is automatic):
  per texel of the chunk being baked  TEXEL_WORK_BYTES (texel centres float64 24, mask 1, final
                                      RGBA 4, source photo int32 4) + SAMPLE_BYTES (RGBA 4) per
                                      kept photo sample (max_photos_per_facade)
  merge                               every atlas page as RGBA8 (4 bytes per page texel)"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .errors import SceneError
from .scene.facades import extract_facades
from .scene.topology import triangle_vector_areas
from .settings import BakeSettings
from .stages.atlas import PAGE_SIZE, pack_charts

#: bytes per texel held by a bake besides the photo samples (see the module docstring)
TEXEL_WORK_BYTES = 24 + 1 + 4 + 4
#: bytes per texel of each photo's resampled sample kept for the passes
SAMPLE_BYTES = 4
#: a scene whose surface area / texel_size² times this is under max_texels is taken to be under
#: it without extracting the facades (charts are bounding rectangles of planar polygons: a few
#: times their area at most, for the gable triangles and L shapes of LOD2 models; unitless)
SURE_UNDER_FACTOR = 16.0
#: texels per chunk when fxtex picks the chunk count (fxtex.farm.plan.AUTO_CHUNK_TEXELS)
CHUNK_TEXELS = 1 << 24


@dataclass(frozen=True)
class BakeEstimate:
    """facades : charts baked (walls and roofs). texels : their texels (sum of width x height).
    area_m2 : their polygon area, square metres. texel_size : metres. pages : atlas pages;
    page_texels : texels of all pages (charts, gutters and padding); atlas_bytes : the pages as
    RGBA8 in memory. memory_bytes : estimated peak working memory of one bake process (module
    docstring); chunks : how many chunks of CHUNK_TEXELS an automatic bake would plan."""

    facades: int
    texels: int
    area_m2: float
    texel_size: float
    pages: int
    page_texels: int
    atlas_bytes: int
    memory_bytes: int
    chunks: int

    def line(self) -> str:
        """One line for ``fxtex info``."""
        return (f"{self.texels:,} texels on {self.facades} facades ({self.area_m2:,.0f} m² at "
                f"{self.texel_size:g} m), atlas {self.pages} page{'s' if self.pages != 1 else ''} "
                f"({format_bytes(self.atlas_bytes)} RGBA), about {format_bytes(self.memory_bytes)} of memory "
                f"per bake process, {self.chunks} chunk{'s' if self.chunks != 1 else ''}")


def format_bytes(n: float) -> str:
    """Bytes as '1.5 GiB' (binary units)."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if abs(n) < 1024 or unit == "PiB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024.0
    return f"{n:.1f} PiB"


def estimate_bake(facades: Sequence, settings=None, *, layout: bool = True, floors: bool = False) -> BakeEstimate:
    """The estimate for baking ``facades`` (fxtex.scene.facades.Facade, sizes at the bake's texel size;
    floors are left out, as the bake does, unless ``floors``: facades chosen by id). settings : BakeSettings (max_photos_per_facade;
    default BakeSettings()). layout : pack the charts for the page count (cheap: the same
    packing the bake does, no pixels); False gives a lower bound of pages from the texel count."""

    settings = settings or BakeSettings()
    baked = [f for f in facades if floors or f.kind != "floor"]
    sizes = np.array([f.size for f in baked], np.int64).reshape(-1, 2)
    texels = int((sizes[:, 0] * sizes[:, 1]).sum())
    area = float(sum(f.area for f in baked))
    ts = float(baked[0].texel_size) if baked else float(settings.texel_size)
    if layout and len(sizes):
        lay = pack_charts(sizes)
        page_texels = int(sum(w * h for w, h in lay.page_sizes))
        pages = len(lay.page_sizes)
    else:
        page_texels = texels
        pages = -(-texels // (PAGE_SIZE * PAGE_SIZE)) if texels else 0
    chunks = max(1, -(-texels // CHUNK_TEXELS))
    per_texel = TEXEL_WORK_BYTES + SAMPLE_BYTES * int(settings.max_photos_per_facade)
    memory = min(texels, CHUNK_TEXELS) * per_texel + 4 * page_texels
    return BakeEstimate(len(baked), texels, area, ts, pages, page_texels, 4 * page_texels, memory, chunks)


def check_estimate(est: BakeEstimate, settings, source: str = "max_texels") -> None:
    """Raise SceneError when ``est.texels`` exceeds ``settings.max_texels``: the figure, the memory
    it implies and the likely cause (a texel size given in mm or cm instead of metres)."""

    if est.texels <= settings.max_texels:
        return
    ts = est.texel_size
    hint = ""
    if ts < 0.01:
        # the usual slip: millimetres or centimetres typed where metres are meant
        guess = next((ts * k for k in (100.0, 1000.0) if 0.02 <= ts * k <= 0.5), None)
        hint = (f"; texel_size = {ts:g} m: did you mean {guess:g} (metres per texel)?" if guess
                else f"; texel_size = {ts:g} m is very fine (it is metres per texel)")
    raise SceneError(f"{source}: the bake would need {est.texels:,} texels ({est.pages} atlas page{'s' if est.pages != 1 else ''}, "
                     f"{format_bytes(est.atlas_bytes)} of atlas), over max_texels = {settings.max_texels:,.0f}"
                     f"{hint}; raise --max-texels (or [bake] max_texels) if this is meant")


def check_size(scene, settings: BakeSettings | None = None, facade_ids: Sequence[int] | None = None,
               source: str = "max_texels") -> None:
    """Refuse (SceneError, check_estimate's message, led by ``source``) a bake of ``scene``
    (fxtex.scene.model.Scene; settings default scene.settings; facade_ids as pipeline.bake) whose
    texel estimate exceeds settings.max_texels, before anything is planned or written. The CLI
    and the API (pipeline.bake) both call this."""

    settings = settings or scene.settings
    # the surface area bounds the texels cheaply (square metres); only a bake that may come near
    # the limit pays for the facades
    if surface_area(scene.buildings) / settings.texel_size ** 2 * SURE_UNDER_FACTOR < settings.max_texels:
        return
    # the scene's cached facades where the texel size is the scene's (a farm process's chunk
    # bakes check the same scene again and again)
    facades = (scene.facades if settings.texel_size == scene.settings.texel_size
               else extract_facades(scene.buildings, settings.texel_size))
    if facade_ids is not None:
        wanted = set(int(i) for i in facade_ids)
        facades = [f for f in facades if f.id in wanted]
    # the texel count alone decides; the packing is only needed for the message when refused
    est = estimate_bake(facades, settings, layout=False, floors=facade_ids is not None)
    if est.texels > settings.max_texels:
        check_estimate(estimate_bake(facades, settings, floors=facade_ids is not None), settings, str(source))


def surface_area(buildings: Sequence) -> float:
    """Total triangle area of ``buildings`` (fxtex.scene.building.Building), square metres: all
    buildings at once (a farm chunk's bake checks the whole city's bound again), each relative
    to its own lowest corner (float64 precision at projected coordinates)."""
    used = [b for b in buildings if len(b.faces)]
    if not used:
        return 0.0
    nv = np.array([len(b.vertices) for b in used], np.int64)
    nf = np.array([len(b.faces) for b in used], np.int64)
    vstart = np.r_[0, np.cumsum(nv)[:-1]]
    vertices = np.concatenate([np.asarray(b.vertices, np.float64) for b in used])
    faces = np.concatenate([np.asarray(b.faces, np.int64) for b in used]) + np.repeat(vstart, nf)[:, None]
    local = vertices - np.repeat(np.minimum.reduceat(vertices, vstart, axis=0), nv, axis=0)
    return float(np.linalg.norm(triangle_vector_areas(local, faces), axis=1).sum())
