"""Writes a synthetic scene folder: ``write_synthetic_scene(out, spec)``.

Takes a ``SynthSpec`` and an output folder; gives, assembled in a temporary sibling and renamed
into place (never half written), the folder shared/scene-format.md describes (scene.toml,
buildings.obj, calibration.xml, exterior.txt, images/*.jpg) and the ground truth in ``truth/``
(truth.json and one PNG per textured face). Same spec, same files, byte for byte.

``_plan`` lays the city out and lowers the height steps between neighbours until every wall is
seen by MIN_VIEWS_PER_WALL photos. buildings.obj is written as real exports are: a seeded share of
polygons with reversed winding (``flipped_in_obj`` in truth.json), quads either as quads or as two
triangles, gable ends (pentagons) and L outlines (concave hexagons, starting at a convex corner, so
a plain fan would fold over) as n-gons; float64 vertices repr-exact."""
from __future__ import annotations

import dataclasses
import json
import logging
import os
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from ..errors import FxtexError, OutputError
from .city import _City, _far_ground, _frame, _make_city, _make_occluders
from .photographer import _calibration, _Cam, _DrawItem, _make_cameras, _opk_from_m, _photograph, _textured_triangles
from .spec import SynthSpec, _cv2, _rng
from .textures import (
    GROUND_TEXEL_M,
    GROUND_TILE_TEXELS,
    TEXTURE_LEVEL_STEP,
    _flat_roof_texture,
    _ground_textures,
    _occluder_textures,
    _occluder_uv,
    _pitched_roof_texture,
    _to_u8,
    _wall_texture,
)
from .truth import Truth, _face_records, _truth_dict

log = logging.getLogger(__name__)

#: fixed calibration date, so that two runs with the same seed write identical files.
CALIBRATION_DATE = "2024-05-01T12:00:00Z"
#: wall tops fall by this times the mean street width per lot away from the tower; each retry
#: (a wall seen by fewer than MIN_VIEWS_PER_WALL photos) multiplies it by HEIGHT_STEP_RETRY.
HEIGHT_STEP_PER_GAP = 1.0
HEIGHT_STEP_RETRY = 0.8
HEIGHT_STEP_ATTEMPTS = 6
#: ... and lowers the tower by this (metres)
TOWER_DROP_RETRY_M = 1.5
MIN_VIEWS_PER_WALL = 2


# --------------------------------------------------------------------------------------------
# The scene writer
# --------------------------------------------------------------------------------------------
def write_synthetic_scene(out: Path, spec: SynthSpec | None = None, overwrite: bool = False,
                          model_format: str = "obj") -> Path:
    """Write a synthetic scene folder and its ground truth to ``out``; returns ``out``.

    The folder is assembled in a temporary sibling and renamed into place, so ``out`` is never left
    half written. An existing non-empty ``out`` is refused (OutputError) unless ``overwrite``.
    model_format "cityjson": the city also as buildings.city.json, which scene.toml names
    (fxtex.synth.citymodel_grid; the vertices then lie on its millimetre grid)."""
    _cv2()
    spec = spec or SynthSpec()
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise OutputError(f"{out}: exists and is not a folder")
    if out.is_dir() and any(out.iterdir()) and not overwrite:
        raise OutputError(f"{out}: folder exists and is not empty (use --overwrite)")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent))
    try:
        os.chmod(tmp, 0o755)
        if model_format == "obj":
            _write_scene_into(tmp, spec)
        else:
            _write_scene_into(tmp, spec, model_format)
        if out.exists():
            old = out.with_name(f".{out.name}.old-{os.getpid()}")
            out.rename(old)
            tmp.rename(out)
            shutil.rmtree(old)
        else:
            tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


def _plan(spec: SynthSpec):
    """City, cameras, faces and occluders such that every wall is seen by MIN_VIEWS_PER_WALL photos
    (lowering the height steps between neighbours until it is, or giving up with a warning)."""
    cal = _calibration(spec)
    step = HEIGHT_STEP_PER_GAP
    for attempt in range(HEIGHT_STEP_ATTEMPTS):
        city = _make_city(spec, step, attempt * TOWER_DROP_RETRY_M)
        cams = _make_cameras(spec, city)
        faces = _face_records(city, spec.truth_texel_m)
        occluders = _make_occluders(spec, city)
        truth = Truth(Path("."), _truth_dict(spec, city, cams, cal, faces, occluders))
        for f in faces:
            f["seen_by"] = truth.coverage(f["id"])
        lacking = [f"{f['building']} face {f['id']}" for f in faces if f["kind"] == "wall" and len(f["seen_by"]) < MIN_VIEWS_PER_WALL]
        if not lacking:
            break
        log.info("height step %.2f: %d walls seen by fewer than %d photos; lowering", step, len(lacking), MIN_VIEWS_PER_WALL)
        step *= HEIGHT_STEP_RETRY
    else:
        log.warning("walls seen by fewer than %d photos: %s", MIN_VIEWS_PER_WALL, ", ".join(lacking))
    return city, cams, cal, faces, occluders


def _write_scene_into(root: Path, spec: SynthSpec, model_format: str = "obj") -> None:
    t0 = time.perf_counter()
    city, cams, cal, faces, occluders = _plan(spec)
    if model_format != "obj":                 # issue 13: one geometry for the OBJ and the city model
        from . import citymodel_grid as citymodel_files   # on use: only city-model scenes
        city, faces = citymodel_files.on_model_grid(spec, city, faces, model_format)
    cams = _with_gross_error(spec, cams)
    origin = city.origin
    log.info("layout: %d buildings, %d faces, %d photos (%.1f s)", len(city.buildings), len(faces), len(cams), time.perf_counter() - t0)
    (root / "images").mkdir()
    tdir = root / "truth"
    (tdir / "textures").mkdir(parents=True)

    written = _written_polys(spec, city)
    obj_lines = _write_obj(root / "buildings.obj", spec, city, written)
    _write_calibration(root / "calibration.xml", cal)
    _write_exterior(root / "exterior.txt", cams)
    _write_toml(root / "scene.toml", spec)
    if model_format != "obj":
        citymodel_files.write_city_model(root, spec, city, written, model_format)

    ts = spec.truth_texel_m
    textures: dict[str, np.ndarray] = {}
    items: list[_DrawItem] = []
    for face in faces:
        bi, pi = face["_key"]
        b = city.buildings[bi]
        P = b.vertices[b.polys[pi].verts]
        o, u, v, n, size, poly2d = _frame(P, ts)
        frng = _rng(spec.seed, 8, bi, pi)
        if face["kind"] == "wall":
            img = _wall_texture(frng, size, ts, poly2d, float(o[2] - b.ground_z), b)
        elif b.shape in ("gable", "hip"):
            img = _pitched_roof_texture(frng, size, ts, poly2d, b)
        else:
            img = _flat_roof_texture(frng, size, ts, poly2d, b)
        img = _to_u8(img, TEXTURE_LEVEL_STEP)
        _write_png(tdir / face["png"], img)
        key = Path(face["png"]).stem
        textures[key] = img
        w, h = size
        uv = np.column_stack([poly2d[:, 0] / (w * ts), 1.0 - poly2d[:, 1] / (h * ts)])
        fan = np.array([[0, i, i + 1] for i in range(1, len(P) - 1)])
        items.append(_DrawItem(_textured_triangles(P, fan, uv, origin), key))
        face["obj_line"] = obj_lines[(bi, pi)]
        face["flipped_in_obj"], face["triangulated_in_obj"] = written[(bi, pi)]
    log.info("%d faces textured (%.1f s)", len(faces), time.perf_counter() - t0)

    near, ext, tile = _ground_textures(spec, city)
    textures["ground_near"], textures["ground_far"] = near, tile
    a0, a1, b0, b1 = ext
    Pn = city.to_world(np.array([[a0, b0], [a1, b0], [a1, b1], [a0, b1]]), city.ground_z)
    uvn = np.array([[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]])
    quad = np.array([[0, 1, 2], [0, 2, 3]])
    Pf = _far_ground(city)
    uvf = (Pf[:, :2] - Pf[0, :2]) / (GROUND_TILE_TEXELS * GROUND_TEXEL_M)
    items.insert(0, _DrawItem(_textured_triangles(Pf, quad, uvf, origin), "ground_far", ground=True))
    items.insert(1, _DrawItem(_textured_triangles(Pn, quad, uvn, origin), "ground_near", ground=True))
    if occluders:
        textures.update(_occluder_textures(spec))
        for oc in occluders:
            axis = city.rotation[:, 0]
            if oc["kind"] == "car":
                d = (oc["vertices"][1] - oc["vertices"][0])[:2]
                axis = np.append(d / np.linalg.norm(d), 0.0)
            uv = _occluder_uv(oc["kind"], oc["vertices"], axis, city.ground_z)
            items.append(_DrawItem(_textured_triangles(oc["vertices"], oc["triangles"], uv, origin), oc["texture"]))

    _photograph(spec, cal, cams, items, textures, origin, {"ground_far", "foliage", "bark"}, root / "images")

    truth = _truth_dict(spec, city, cams, cal, faces, occluders)
    if spec.gross_error_photo >= 0:
        truth["cameras"][spec.gross_error_photo]["gross_error"] = True
    (tdir / "truth.json").write_text(json.dumps(truth, indent=1) + "\n")
    log.info("synthetic scene: %d buildings, %d faces, %d photos (%.1f s)", len(city.buildings), len(faces), len(cams), time.perf_counter() - t0)


def _axis_rotation(axis: np.ndarray, deg: float) -> np.ndarray:
    """(3, 3) rotation by ``deg`` degrees about the unit ``axis`` (Rodrigues' formula; own code, as
    the rest of fxtex.synth)."""
    a = np.radians(deg)
    K = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + np.sin(a) * K + (1.0 - np.cos(a)) * (K @ K)


def _with_gross_error(spec: SynthSpec, cams: list[_Cam]) -> list[_Cam]:
    """``cams`` with spec.gross_error_photo's *written* pose moved by gross_error_m metres and turned
    by gross_error_deg degrees (each about a direction drawn from its own seeded stream; the written
    centre rounded to 0.1 mm as every other); unchanged (the same list) when there is none."""
    if spec.gross_error_photo < 0:
        return cams
    rng = _rng(spec.seed, 12)
    shift, axis = rng.normal(0.0, 1.0, 3), rng.normal(0.0, 1.0, 3)
    shift, axis = shift / np.linalg.norm(shift), axis / np.linalg.norm(axis)
    c = cams[spec.gross_error_photo]
    # the camera turned about a world axis: camera -> world R' = Ra R, so M' = R'^T = M Ra^T
    bad = dataclasses.replace(c, written_position=np.round(c.written_position + shift * spec.gross_error_m, 4),
                              written_rotation=c.written_rotation @ _axis_rotation(axis, spec.gross_error_deg).T)
    return cams[:spec.gross_error_photo] + [bad] + cams[spec.gross_error_photo + 1:]


# --------------------------------------------------------------------------------------------
# Writers
# --------------------------------------------------------------------------------------------
def _r(x) -> str:
    """repr-exact decimal of a float64 (round-trips bit for bit)."""
    return repr(float(x))


def _written_polys(spec: SynthSpec, city: _City):
    """Per building, per polygon: (flipped, triangulated) as written to buildings.obj."""
    rng = _rng(spec.seed, 7)
    polys = [(bi, pi, p) for bi, b in enumerate(city.buildings) for pi, p in enumerate(b.polys)]
    n = len(polys)
    n_flip = max(1, int(round(spec.flipped_fraction * n))) if spec.flipped_fraction > 0 else 0
    flip = set(int(i) for i in rng.choice(n, size=min(n_flip, n), replace=False))
    tri = set()
    for i, (bi, pi, p) in enumerate(polys):
        if len(p.verts) == 4 and rng.random() < spec.triangulated_fraction:
            tri.add(i)
    out = {}
    for i, (bi, pi, p) in enumerate(polys):
        out[(bi, pi)] = (i in flip, i in tri)
    return out


def _write_obj(path: Path, spec: SynthSpec, city: _City, written) -> dict:
    """buildings.obj; returns {(building, poly): first 1-based 'f' line}."""
    lines = [f"# fxtex synthetic city (fxtex.synth, seed {spec.seed}): {len(city.buildings)} buildings",
             "# projected metres (E, N, H), float64 written repr-exact; polygons and triangles mixed"]
    lines_of = {}
    base = 1
    for bi, b in enumerate(city.buildings):
        lines.append(f"o {b.name}")
        for x, y, z in b.vertices:
            lines.append(f"v {_r(x)} {_r(y)} {_r(z)}")
        for pi, p in enumerate(b.polys):
            flipped, triangulated = written[(bi, pi)]
            vs = list(p.verts)
            if flipped:
                vs = [vs[0]] + vs[1:][::-1]
            if p.concave:
                vs = vs[1:] + vs[:1]   # start at a convex corner: a naive fan would fold over
            lines_of[(bi, pi)] = len(lines) + 1
            if triangulated:
                for t in ((vs[0], vs[1], vs[2]), (vs[0], vs[2], vs[3])):
                    lines.append("f " + " ".join(str(base + i) for i in t))
            else:
                lines.append("f " + " ".join(str(base + i) for i in vs))
        base += len(b.vertices)
    path.write_text("\n".join(lines) + "\n")
    return lines_of


def _write_calibration(path: Path, cal: dict) -> None:
    # b2, k4, p3, p4 are 0 and left out, as Metashape leaves out terms it did not fit
    body = [("projection", "frame"), ("width", str(cal["width"])), ("height", str(cal["height"]))]
    body += [(k, _r(cal[k])) for k in ("f", "cx", "cy", "b1", "k1", "k2", "k3", "p1", "p2")]
    body.append(("date", CALIBRATION_DATE))
    text = '<?xml version="1.0" encoding="UTF-8"?>\n<calibration>\n'
    text += "".join(f"  <{k}>{v}</{k}>\n" for k, v in body) + "</calibration>\n"
    path.write_text(text)


def _write_exterior(path: Path, cams: list[_Cam]) -> None:
    out = [f"# Cameras ({len(cams)})", "# PhotoID, X, Y, Z, Omega, Phi, Kappa, r11, r12, r13, r21, r22, r23, r31, r32, r33"]
    for c in cams:
        M = c.written_rotation
        o, p, k = _opk_from_m(M)
        vals = [f"{x:.10f}" for x in c.written_position] + [f"{a:.16f}" for a in (o, p, k)] + [f"{m:.16f}" for m in M.ravel()]
        out.append("\t".join([c.label] + vals))
    path.write_text("\n".join(out) + "\n")


def _write_toml(path: Path, spec: SynthSpec) -> None:
    path.write_text(
        f"# Synthetic scene written by fxtex.synth (seed {spec.seed}, {spec.n_buildings} buildings, {spec.n_photos} photos);\n"
        "# ground truth textures and poses in truth/.\n"
        '[buildings]\npath = "buildings.obj"\n\n'
        '[[sensors]]\ncalibration = "calibration.xml"\nimages = "images/*.jpg"\n\n'
        '[exterior]\npath = "exterior.txt"\n\n'
        f"[bake]\ntexel_size = {spec.bake_texel_m!r}\n")


def _write_png(path: Path, img: np.ndarray) -> None:
    cv2 = _cv2()
    ok, buf = cv2.imencode(".png", cv2.cvtColor(img, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_PNG_COMPRESSION, 6])
    if not ok:
        raise FxtexError(f"PNG encoding failed for {path.name}")
    path.write_bytes(buf.tobytes())
