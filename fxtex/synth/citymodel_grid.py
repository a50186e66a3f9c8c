"""The synthetic city as a city model (issue 13): ``fxtex synth --model-format cityjson|citygml``
(CityGML: citygml_files.write_citygml_city, float64 coordinates as they are). scene_files calls it;
citymodel_files (synthetic photos of a given model) re-exports it.

``on_model_grid(spec, city, faces)`` puts every vertex on the city model's millimetre grid
(CityJSON stores integer vertices: ``world = i * 0.001 + translate``, computed as the CityJSON
reader computes it), before anything is written or photographed, so buildings.obj, the city
model, the photos and the truth are one geometry, bit for bit; ``write_city_model`` writes
``buildings.city.json`` (CityJSON 2.0: one Building per synthetic building, LOD 2 MultiSurface
with WallSurface / RoofSurface / GroundSurface semantics, the polygons in buildings.obj's order and
winding, a quad buildings.obj splits in two triangles as one quad) and points scene.toml's
``[buildings] path`` at it. buildings.obj is written as always (truth.json's obj_line refers to it).
"""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np

from ..errors import FxtexError
from .city import _City
from .citygml_files import write_citygml_city
from .spec import SynthSpec
from .truth import _face_records

MODEL_FORMATS = ("obj", "cityjson", "citygml")
CITYJSON_FILE = "buildings.city.json"
#: metres per integer step of the written vertices (CityJSON transform.scale)
GRID_M = 0.001
SEMANTIC = {"wall": "WallSurface", "roof": "RoofSurface", "floor": "GroundSurface"}


def check_model_format(model_format: str) -> str:
    if model_format not in MODEL_FORMATS:
        raise FxtexError(f"--model-format: expected one of {', '.join(MODEL_FORMATS)}, got {model_format!r}")
    return model_format


def _translate(city: _City) -> np.ndarray:
    """The transform's translate: the city's minimum corner, floored to whole metres."""
    lo = np.min([b.vertices.min(axis=0) for b in city.buildings], axis=0)
    return np.floor(lo)


def on_model_grid(spec: SynthSpec, city: _City, faces: list[dict], model_format: str = "cityjson"
                  ) -> tuple[_City, list[dict]]:
    """``city`` with every vertex moved to the nearest point of the millimetre grid (at most
    0.87 mm), and its truth face records recomputed (each keeps the old record's ``seen_by``)."""
    check_model_format(model_format)
    if model_format != "cityjson":            # OBJ and CityGML keep float64 coordinates as they are
        return city, faces
    t = _translate(city)
    scale = np.full(3, GRID_M)
    blds = []
    for b in city.buildings:
        q = np.round((b.vertices - t) / scale)
        blds.append(dataclasses.replace(b, vertices=q * scale + t))    # the CityJSON reader's arithmetic
    out = dataclasses.replace(city, buildings=blds)
    new = _face_records(out, spec.truth_texel_m)
    for old, f in zip(faces, new):
        if "seen_by" in old:
            f["seen_by"] = old["seen_by"]
    return out, new


def write_city_model(root: Path, spec: SynthSpec, city: _City, written: dict, model_format: str) -> None:
    """buildings.city.json into the scene folder ``root`` and scene.toml pointed at it."""
    check_model_format(model_format)
    if model_format == "obj":
        return
    if model_format == "citygml":
        write_citygml_city(root, spec, city, written)
        return
    t = _translate(city)
    vertices: list = []
    objects = {}
    for bi, b in enumerate(city.buildings):
        base = len(vertices)
        q = np.round((b.vertices - t) / GRID_M).astype(np.int64)
        vertices += q.tolist()
        boundaries, values, kinds = [], [], []
        for pi, p in enumerate(b.polys):
            flipped, _ = written[(bi, pi)]
            vs = list(p.verts)
            if flipped:                          # as buildings.obj writes it (same triangles)
                vs = [vs[0]] + vs[1:][::-1]
            if p.concave:
                vs = vs[1:] + vs[:1]
            boundaries.append([[base + i for i in vs]])
            kind = SEMANTIC[p.kind]
            if kind not in kinds:
                kinds.append(kind)
            values.append(kinds.index(kind))
        objects[b.name] = {
            "type": "Building",
            "attributes": {"shape": b.shape, "roofType": b.shape, "measuredHeight": round(float(b.top_z - b.ground_z), 3)},
            "geometry": [{"type": "MultiSurface", "lod": "2", "boundaries": boundaries,
                          "semantics": {"surfaces": [{"type": k} for k in kinds], "values": values}}]}
    doc = {"type": "CityJSON", "version": "2.0",
           "transform": {"scale": [GRID_M] * 3, "translate": [float(x) for x in t]},
           "metadata": {"title": f"fxtex synthetic city (seed {spec.seed})"},
           "CityObjects": objects, "vertices": vertices}
    (root / CITYJSON_FILE).write_text(json.dumps(doc, separators=(",", ":")) + "\n")
    toml = root / "scene.toml"
    text = toml.read_text()
    toml.write_text(text.replace('path = "buildings.obj"', f'path = "{CITYJSON_FILE}"', 1))
