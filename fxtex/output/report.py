"""report.json's records that do not depend on the output's files: one facade's entry (coverage,
the photos used and their texels, mean incidence in degrees and GSD in metres, hole counts), the
registration record, and fxtex's version. ``export.report_from_entries`` assembles the file; the
farm's chunks write facade entries with ``facade_report``."""
from __future__ import annotations

import math
import tomllib
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..scene.facades import Facade
from ..stages.mosaic import NO_PHOTO, FacadeTexture

if TYPE_CHECKING:
    from .result import BakeResult


def _finite(x) -> float | None:
    return float(x) if x is not None and math.isfinite(float(x)) else None


def _photo_means(result: BakeResult, fid: int) -> dict[int, tuple[float, float]]:
    """{photo index: (mean incidence deg, mean GSD m)} of one facade, from result.samples when
    kept, else from result.photo_means (empty when neither has it)."""
    if result.samples is not None and fid in result.samples:
        return {s.photo: (s.mean_incidence_deg, s.mean_gsd_m) for s in result.samples[fid]}
    return dict(result.photo_means.get(fid, {}))


def _weighted_mean(counts: dict[int, int], means: dict[int, float]) -> float | None:
    num = den = 0.0
    for photo, n in counts.items():
        m = means.get(photo)
        if m is not None and math.isfinite(m):
            num += n * m
            den += n
    return num / den if den > 0 else None


def facade_report(result: BakeResult, facade: Facade, chart: int) -> dict:
    """One facade's entry of report.json. Photo statistics count the texels inside the polygon
    (FacadeTexture.mask) that each photo supplied; mean incidence / GSD are the per-photo means
    (over the texels each photo could supply) weighted by those counts."""
    photos = result.scene.photos
    building = result.scene.buildings[facade.building]
    entry = {"id": int(facade.id), "building": building.name, "building_index": int(facade.building),
             "kind": facade.kind, "area_m2": float(facade.area), "texel_size_m": float(facade.texel_size),
             "size_texels": [int(facade.size[0]), int(facade.size[1])], "baked": chart >= 0, "chart": None,
             "polygon_texels": 0, "covered_texels": 0, "coverage": 0.0, "master_photo": None,
             "photos_used": [], "texels_by_photo": {}, "mean_incidence_deg": None, "mean_gsd_m": None,
             "hole_texels": 0, "filled_texels": 0, "completed_texels": 0}
    tex: FacadeTexture | None = result.textures.get(facade.id)
    if chart < 0 or tex is None:
        return entry
    lay = result.layout
    entry["chart"] = {"page": int(lay.page[chart]), "x": int(lay.x[chart]), "y": int(lay.y[chart]),
                      "w": int(lay.w[chart]), "h": int(lay.h[chart])}
    src = tex.source[tex.mask]
    ids, n = np.unique(src[src != NO_PHOTO], return_counts=True)
    counts = dict(zip(ids.tolist(), n.tolist()))
    used = [p for p in tex.ranking if counts.get(p, 0) > 0]
    used += sorted(p for p in counts if p not in used)     # a source outside the ranking (not from mosaic_facade)
    means = _photo_means(result, facade.id)
    entry.update(
        polygon_texels=int(tex.mask.sum()), covered_texels=int(n.sum()), coverage=float(tex.coverage),
        master_photo=photos[tex.master].id if tex.master != NO_PHOTO else None,
        photos_used=[photos[p].id for p in used],
        texels_by_photo={photos[p].id: int(counts[p]) for p in used},
        mean_incidence_deg=_finite(_weighted_mean(counts, {p: m[0] for p, m in means.items()})),
        mean_gsd_m=_finite(_weighted_mean(counts, {p: m[1] for p, m in means.items()})),
        # the hole policy (issue 15): polygon texels no photo saw, those given the policy's
        # content, those copied from the facade's structure (complete)
        hole_texels=int(tex.hole_texels), filled_texels=int(tex.filled_texels),
        completed_texels=int(tex.completed_texels))
    return entry


#: report.json's "registration" of a scene whose orientations are the loaded ones
NO_REGISTRATION = {"enabled": False, "source": "off", "exterior": None, "seconds": 0.0, "photos_refused": []}


def registration_report(scene) -> tuple[dict, dict]:
    """report.json's top-level "registration" ({"enabled", "source": "fit" | "file:<name>" | "off",
    "exterior", "seconds", "photos_refused"}) and {PhotoID: the photo record's "registration"
    (PhotoRegistration.as_dict() less the id)} from ``scene.registration`` (fxtex.registration.apply)."""
    record = getattr(scene, "registration", None) or {}
    top = {k: record.get(k, v) for k, v in NO_REGISTRATION.items()}
    top["photos_refused"] = list(top["photos_refused"])
    return top, dict(record.get("photos") or {})


def fxtex_version() -> str:
    """fxtex's version: the installed distribution's, else pyproject.toml's (source checkout)."""

    try:
        return metadata.version("fxtex")
    except metadata.PackageNotFoundError:
        pass
    try:

        pyproject = Path(__file__).resolve().parents[2] / "pyproject.toml"     # fxtex/output/ -> the checkout
        return str(tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]["version"])
    except (OSError, KeyError, ValueError):
        return "unknown"
