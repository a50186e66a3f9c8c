"""Texture coordinates of the written models: where a world point lies on the atlas.

The one code path for every writer (OBJ/GLB in export.py, CityJSON, CityGML, 3D Tiles): a point's
atlas texel position is (X, Y) = the facade's chart position (layout.x, layout.y; row 0 at the
top of the page) + ``Facade.world_to_texel`` (col, row) (``atlas_texels``); normalised by the
page's size (W, H):

    OBJ, CityJSON, CityGML (origin at the image's lower left):  u = X / W, v = 1 - Y / H  (``bottom_up_uv``)
    glTF (origin at the upper left):                             u = X / W, v = Y / H

City models: every source polygon (Building.surfaces) has all its triangles in one facade
(facades._whole_polygons), so each ring of a polygon takes the texture coordinates of that
facade's chart: ``SurfaceTexcoords(result).ring(building, surface, points)``.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..scene.facades import Facade
    from .result import BakeResult


def atlas_texels(layout, chart: int, facade: Facade, points: np.ndarray) -> np.ndarray:
    """(n, 2) float64 atlas texel position (X, Y) on the chart's page of world points
    ((n, 3) float64 metres, projected onto the facade's plane along its normal)."""
    col_row = facade.world_to_texel(points)
    return col_row + np.array([layout.x[chart], layout.y[chart]], np.float64)


def bottom_up_uv(texel: np.ndarray, page_size: tuple[int, int]) -> np.ndarray:
    """(n, 2) float64 (u, v) = (X / W, 1 - Y / H) of atlas texel positions ``texel`` ((n, 2)) on a
    page of ``page_size`` = (W, H) texels: the OBJ / CityJSON / CityGML convention (v up)."""
    w, h = page_size
    return np.column_stack([texel[:, 0] / w, 1.0 - texel[:, 1] / h])


class SurfaceTexcoords:
    """Texture coordinates of city-model polygons on a bake's atlas.

    result : a BakeResult, or anything with its ``scene`` (buildings), ``facades``, ``layout``
    and ``atlas_facades`` (the farm's merge builds one); of the buildings only those with
    ``surfaces`` / ``face_surface`` (city models) have polygons."""

    def __init__(self, result: BakeResult):
        self.result = result
        self.layout = result.layout
        self.chart_of = {fid: i for i, fid in enumerate(result.atlas_facades)}
        self.facade_by_id = {f.id: f for f in result.facades}
        self._surface_facade: dict[int, np.ndarray] = {}
        by_building: dict[int, list] = {}
        for f in result.facades:
            by_building.setdefault(f.building, []).append(f)
        self._by_building = by_building

    def surface_facades(self, building: int) -> np.ndarray:
        """(n_surfaces,) int64 facade id of each of building ``building``'s source polygons
        (the facade holding its first triangle; -1 for a polygon with no triangles)."""
        got = self._surface_facade.get(building)
        if got is not None:
            return got
        b = self.result.scene.buildings[building]
        out = np.full(len(b.surfaces), -1, np.int64)
        if b.face_surface is not None and len(b.surfaces):
            tri_facade = np.full(len(b.faces), -1, np.int64)
            for f in self._by_building.get(building, []):
                tri_facade[f.triangles] = f.id
            fs = np.asarray(b.face_surface, np.int64)
            # the first triangle of each polygon (all its triangles are in one facade)
            order = np.argsort(fs, kind="stable")
            first = np.r_[True, fs[order][1:] != fs[order][:-1]]
            out[fs[order][first]] = tri_facade[order][first]
        self._surface_facade[building] = out
        return out

    def facade_page(self, facade_id: int) -> int:
        """The atlas page of a baked facade, -1 when it was not baked (no chart)."""
        c = self.chart_of.get(int(facade_id), -1)
        return -1 if c < 0 else int(self.layout.page[c])

    def ring(self, building: int, surface: int, points: np.ndarray) -> tuple[int, np.ndarray] | None:
        """(page, uv) of one ring of source polygon ``surface`` (index into Building.surfaces) of
        building ``building`` (index into scene.buildings): uv (k, 2) float64 bottom-up texture
        coordinates (``bottom_up_uv``) of the ring's points ((k, 3) float64 world metres, as
        read); None when the polygon's facade was not baked (or it has no triangles)."""
        fid = int(self.surface_facades(building)[surface])
        if fid < 0:
            return None
        c = self.chart_of.get(fid, -1)
        if c < 0:
            return None
        page = int(self.layout.page[c])
        texel = atlas_texels(self.layout, c, self.facade_by_id[fid], np.asarray(points, np.float64))
        return page, bottom_up_uv(texel, self.layout.page_sizes[page])


def ring_texcoords(texcoords: SurfaceTexcoords, building: int, surface: int,
                   points: np.ndarray) -> tuple[int, np.ndarray] | None:
    """``texcoords.ring(building, surface, points)``: (atlas page, (k, 2) float64 (u, v) with v
    up) of one ring of a source polygon, None when not textured."""
    return texcoords.ring(building, surface, points)
